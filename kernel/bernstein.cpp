#include <regionmill/kernel/bernstein.h>

#include <cmath>
#include <stdexcept>
#include <type_traits>

#include <regionmill/kernel/detail/bernstein_ops.h>
#include <regionmill/kernel/error.h>

namespace regionmill {

const char* to_string(CoefficientSign s) {
  switch (s) {
    case CoefficientSign::Positive:
      return "positive";
    case CoefficientSign::Negative:
      return "negative";
    case CoefficientSign::Zero:
      return "zero";
    case CoefficientSign::Mixed:
      return "mixed";
  }
  return "mixed";
}

namespace detail {

/// Row of binomials C(n, 0..n) as T.
template <class T>
std::vector<T> binomial_row(int n) {
  // Rows up to 56 are exact in double (C(56, 28) < 2^53): a table built once by
  // Pascal's rule (integer sums below 2^53 are exact), instead of GMP per call.
  constexpr int kTable = 56;
  if (n >= 0 && n <= kTable) {
    static const std::vector<std::vector<double>> table = [] {
      std::vector<std::vector<double>> t(kTable + 1);
      t[0] = {1.0};
      for (int m = 1; m <= kTable; ++m) {
        t[m].assign(static_cast<std::size_t>(m + 1), 1.0);
        for (int k = 1; k < m; ++k) t[m][k] = t[m - 1][k - 1] + t[m - 1][k];
      }
      return t;
    }();
    const std::vector<double>& row = table[static_cast<std::size_t>(n)];
    std::vector<T> r(row.size());
    for (std::size_t k = 0; k < row.size(); ++k) r[k] = num<T>(row[k]);
    return r;
  }
  std::vector<T> r(static_cast<std::size_t>(n + 1));
  for (int k = 0; k <= n; ++k) r[k] = binomial<T>(n, k);
  return r;
}

/// One de Casteljau pass: returns left and right coefficient sequences.
template <class T>
std::pair<std::vector<T>, std::vector<T>> casteljau_split(std::vector<T> c, const T& t) {
  const int n = static_cast<int>(c.size()) - 1;
  std::vector<T> left(c.size()), right(c.size());
  const T s = num<T>(1.0) - t;
  left[0] = c[0];
  right[n] = c[n];
  for (int r = 1; r <= n; ++r) {
    for (int i = 0; i <= n - r; ++i) c[i] = s * c[i] + t * c[i + 1];
    left[r] = c[0];
    right[n - r] = c[n - r];
  }
  return {std::move(left), std::move(right)};
}

namespace {
bool is_half(double t) {
  return t == 0.5;
}
bool is_half(const Interval& t) {
  return t.inf() == 0.5 && t.sup() == 0.5;
}
}  // namespace

template <class T>
bool halving_applies(const T& t, const std::vector<T>& c, int degree) {
  if constexpr (std::is_same_v<T, Exact>) {
    return false;  // rationals: the general pass (no rounding to save)
  } else {
    if (!is_half(t) || degree > 1000) return false;
    if constexpr (std::is_same_v<T, double>) {
      // Intervals may overflow to an unbounded enclosure, which stays valid; doubles not.
      const double bound = std::ldexp(1.0, 1000 - degree);
      for (double x : c)
        if (!(std::abs(x) < bound)) return false;
    }
    return true;
  }
}

template <class T>
const std::vector<T>& halving_scales() {
  static const std::vector<T> scale = [] {
    std::vector<T> s(1001);
    for (int r = 0; r <= 1000; ++r) s[static_cast<std::size_t>(r)] = num<T>(std::ldexp(1.0, -r));
    return s;
  }();
  return scale;
}

template <class T>
void casteljau_halves(std::vector<T>& w, const std::vector<T>& scale, T* left, T* right,
                      std::size_t stride) {
  const std::size_t n = w.size() - 1;
  left[0] = w[0];
  right[n * stride] = w[n];
  for (std::size_t r = 1; r <= n; ++r) {
    for (std::size_t i = 0; i + r <= n; ++i) w[i] = w[i] + w[i + 1];
    left[r * stride] = w[0] * scale[r];
    right[(n - r) * stride] = w[n - r] * scale[r];
  }
}

/// The value by the full de Casteljau pass (convex combinations).
template <class T>
T casteljau_pass(std::vector<T> c, const T& t) {
  const int n = static_cast<int>(c.size()) - 1;
  const T s = num<T>(1.0) - t;
  for (int r = 1; r <= n; ++r)
    for (int i = 0; i <= n - r; ++i) c[i] = s * c[i] + t * c[i + 1];
  return c[0];
}

template <class T>
T casteljau_value(std::vector<T> c, const T& t) {
  return casteljau_pass(std::move(c), t);
}

/// Interval values at a point t of [0, 1] by the nested (Horner) form of the Bernstein
/// sum, n steps instead of de Casteljau's n (n + 1) / 2: with r = t / (1 - t) <= 1,
/// f(t) = (1 - t)^n sum_i c_i C(n, i) r^i (mirrored for t > 1/2). Every step is an
/// interval operation, so the value is enclosed; the enclosure is wider than de
/// Casteljau's by about n ulps of max |c_i| (the terms c_i C(n, i) t^i (1 - t)^(n - i)
/// sum to at most max |c_i|). The sign maps evaluate numerators of degree up to
/// (44, 76) along every sample line of the parabolic strips this way.
template <>
Interval casteljau_value<Interval>(std::vector<Interval> c, const Interval& t) {
  const int n = static_cast<int>(c.size()) - 1;
  if (n < 2 || t.inf() != t.sup() || !(t.inf() >= 0 && t.inf() <= 1))
    return casteljau_pass(std::move(c), t);
  thread_local std::vector<std::vector<Interval>> rows;
  if (rows.size() <= static_cast<std::size_t>(n)) rows.resize(static_cast<std::size_t>(n) + 1);
  std::vector<Interval>& binom = rows[static_cast<std::size_t>(n)];
  if (binom.empty()) binom = binomial_row<Interval>(n);
  const bool mirror = t.inf() > 0.5;
  const Interval near = mirror ? Interval(1.0) - t : t;  // the end t is closer to
  const Interval far = Interval(1.0) - near;
  const Interval r = near / far;
  Interval acc;
  if (!mirror) {
    acc = c[n] * binom[n];
    for (int i = n - 1; i >= 0; --i) acc = acc * r + c[i] * binom[i];
  } else {
    acc = c[0] * binom[0];
    for (int i = 1; i <= n; ++i) acc = acc * r + c[i] * binom[i];
  }
  Interval scale(1.0);
  for (int k = 0; k < n; ++k) scale = scale * far;
  return acc * scale;
}

/// Exact values by one homogeneous Horner pass in integers: with t = p / q and the
/// coefficients c_i = a_i / L over their common denominator L,
/// f(t) = sum_i a_i C(n, i) p^i (q - p)^(n - i) / (L q^n). The rational de Casteljau
/// reduces every intermediate by a gcd, which made exact evaluation of the curvature
/// numerators (degree up to (44, 76)) cost milliseconds per point.
template <>
Exact casteljau_value<Exact>(std::vector<Exact> c, const Exact& t) {
  const int n = static_cast<int>(c.size()) - 1;
  mpz_t l, p, q, y, ypow, acc, term, binom;
  for (mpz_ptr z : {l, p, q, y, ypow, acc, term, binom}) mpz_init(z);
  mpz_set_ui(l, 1);
  for (const Exact& x : c) mpz_lcm(l, l, mpq_denref(x.mpq()));
  mpz_set(p, mpq_numref(t.mpq()));
  mpz_set(q, mpq_denref(t.mpq()));
  mpz_sub(y, q, p);
  mpz_set_ui(ypow, 1);
  // acc = sum_{i >= k} b_i p^(i - k) y^(n - i) after step k, b_i = a_i C(n, i).
  for (int k = n; k >= 0; --k) {
    const Exact& x = c[static_cast<std::size_t>(k)];
    mpz_divexact(term, l, mpq_denref(x.mpq()));
    mpz_mul(term, term, mpq_numref(x.mpq()));
    mpz_bin_uiui(binom, static_cast<unsigned long>(n), static_cast<unsigned long>(k));
    mpz_mul(term, term, binom);
    mpz_mul(term, term, ypow);
    mpz_mul(acc, acc, p);
    mpz_add(acc, acc, term);
    mpz_mul(ypow, ypow, y);
  }
  // The denominator L q^n.
  mpz_pow_ui(q, q, static_cast<unsigned long>(n));
  mpz_mul(l, l, q);
  Exact r;
  mpq_set_num(r.mpq(), acc);
  mpq_set_den(r.mpq(), l);
  mpq_canonicalize(r.mpq());
  for (mpz_ptr z : {l, p, q, y, ypow, acc, term, binom}) mpz_clear(z);
  return r;
}

template <class T>
CoefficientSign coefficient_sign_of(const std::vector<T>& c) {
  bool pos = true, neg = true, zero = true;
  for (const T& x : c) {
    pos = pos && certainly_positive(x);
    neg = neg && certainly_negative(x);
    zero = zero && exactly_zero(x);
  }
  if (zero) return CoefficientSign::Zero;
  if (pos) return CoefficientSign::Positive;
  if (neg) return CoefficientSign::Negative;
  return CoefficientSign::Mixed;
}

template <class T>
std::pair<T, T> coefficient_range_of(const std::vector<T>& c) {
  T lo = c.front(), hi = c.front();
  for (const T& x : c) {
    lo = lattice_min(lo, x);
    hi = lattice_max(hi, x);
  }
  return {lo, hi};
}

template std::pair<double, double> coefficient_range_of(const std::vector<double>&);
template std::pair<Interval, Interval> coefficient_range_of(const std::vector<Interval>&);
template std::pair<Exact, Exact> coefficient_range_of(const std::vector<Exact>&);
template std::vector<double> binomial_row<double>(int);
template std::vector<Interval> binomial_row<Interval>(int);
template std::vector<Exact> binomial_row<Exact>(int);
template std::pair<std::vector<double>, std::vector<double>> casteljau_split(std::vector<double>,
                                                                             const double&);
template std::pair<std::vector<Interval>, std::vector<Interval>> casteljau_split(
    std::vector<Interval>, const Interval&);
template std::pair<std::vector<Exact>, std::vector<Exact>> casteljau_split(std::vector<Exact>,
                                                                           const Exact&);
template bool halving_applies(const double&, const std::vector<double>&, int);
template bool halving_applies(const Interval&, const std::vector<Interval>&, int);
template bool halving_applies(const Exact&, const std::vector<Exact>&, int);
template const std::vector<double>& halving_scales<double>();
template const std::vector<Interval>& halving_scales<Interval>();
template void casteljau_halves(std::vector<double>&, const std::vector<double>&, double*, double*,
                               std::size_t);
template void casteljau_halves(std::vector<Interval>&, const std::vector<Interval>&, Interval*,
                               Interval*, std::size_t);
template double casteljau_value(std::vector<double>, const double&);
template CoefficientSign coefficient_sign_of(const std::vector<double>&);
template CoefficientSign coefficient_sign_of(const std::vector<Interval>&);
template CoefficientSign coefficient_sign_of(const std::vector<Exact>&);

}  // namespace detail

template <class T>
Bernstein<T>::Bernstein(int n) {
  if (n < 0) throw ArgumentError("Bernstein: negative degree");
  c_.assign(static_cast<std::size_t>(n + 1), num<T>(0.0));
}

template <class T>
Bernstein<T>::Bernstein(std::vector<T> c) : c_(std::move(c)) {
  if (c_.empty()) throw ArgumentError("Bernstein: no coefficients");
}

template <class T>
T Bernstein<T>::evaluate(const T& t) const {
  [[maybe_unused]] RoundingGuard<T> guard;
  return detail::casteljau_value(c_, t);
}

template <class T>
Bernstein<T> Bernstein<T>::derivative() const {
  [[maybe_unused]] RoundingGuard<T> guard;
  const int n = degree();
  if (n == 0) return Bernstein(0);
  std::vector<T> d(static_cast<std::size_t>(n));
  const T nn = num<T>(static_cast<double>(n));
  for (int i = 0; i < n; ++i) d[i] = nn * (c_[i + 1] - c_[i]);
  return Bernstein(std::move(d));
}

template <class T>
Bernstein<T> Bernstein<T>::elevate(int m) const {
  if (m < degree()) throw ArgumentError("Bernstein::elevate: target degree below degree");
  if (m == degree()) return *this;
  // Elevation is the product with the constant 1 written in degree m - n.
  return multiply(
      *this, Bernstein(std::vector<T>(static_cast<std::size_t>(m - degree() + 1), num<T>(1.0))));
}

template <class T>
std::pair<Bernstein<T>, Bernstein<T>> Bernstein<T>::split(const T& t) const {
  [[maybe_unused]] RoundingGuard<T> guard;
  if constexpr (!std::is_same_v<T, Exact>) {
    if (detail::halving_applies(t, c_, degree())) {
      std::vector<T> w = c_, left(c_.size()), right(c_.size());
      detail::casteljau_halves(w, detail::halving_scales<T>(), left.data(), right.data(), 1);
      return {Bernstein(std::move(left)), Bernstein(std::move(right))};
    }
  }
  auto lr = detail::casteljau_split(c_, t);
  return {Bernstein(std::move(lr.first)), Bernstein(std::move(lr.second))};
}

template <class T>
Bernstein<T> Bernstein<T>::restrict(const T& a, const T& b) const {
  [[maybe_unused]] RoundingGuard<T> guard;
  const T one = num<T>(1.0);
  std::vector<T> c = c_;
  if (!exactly_zero(a)) c = detail::casteljau_split(std::move(c), a).second;
  // On [a, 1] the point b sits at (b - a) / (1 - a).
  if (!exactly_zero(b - one)) c = detail::casteljau_split(std::move(c), (b - a) / (one - a)).first;
  return Bernstein(std::move(c));
}

template <class T>
CoefficientSign Bernstein<T>::coefficient_sign() const {
  return detail::coefficient_sign_of(c_);
}

template <class T>
std::pair<T, T> Bernstein<T>::coefficient_range() const {
  return detail::coefficient_range_of(c_);
}

template <class T>
Bernstein<T> Bernstein<T>::add(const Bernstein& a, const Bernstein& b, bool subtract) {
  [[maybe_unused]] RoundingGuard<T> guard;
  const int n = std::max(a.degree(), b.degree());
  const Bernstein ea = a.elevate(n), eb = b.elevate(n);
  std::vector<T> c(static_cast<std::size_t>(n + 1));
  for (int i = 0; i <= n; ++i) c[i] = subtract ? ea.c_[i] - eb.c_[i] : ea.c_[i] + eb.c_[i];
  return Bernstein(std::move(c));
}

template <class T>
Bernstein<T> Bernstein<T>::multiply(const Bernstein& a, const Bernstein& b) {
  [[maybe_unused]] RoundingGuard<T> guard;
  const int m = a.degree(), n = b.degree();
  const std::vector<T> bm = detail::binomial_row<T>(m), bn = detail::binomial_row<T>(n),
                       bmn = detail::binomial_row<T>(m + n);
  std::vector<T> fa(a.c_.size()), fb(b.c_.size());
  for (int i = 0; i <= m; ++i) fa[i] = bm[i] * a.c_[i];
  for (int j = 0; j <= n; ++j) fb[j] = bn[j] * b.c_[j];
  std::vector<T> h(static_cast<std::size_t>(m + n + 1), num<T>(0.0));
  for (int i = 0; i <= m; ++i)
    for (int j = 0; j <= n; ++j) h[i + j] = h[i + j] + fa[i] * fb[j];
  for (int k = 0; k <= m + n; ++k) h[k] = h[k] / bmn[k];
  return Bernstein(std::move(h));
}

template <class T>
Bernstein<T> Bernstein<T>::scale(const Bernstein& a, const T& s) {
  [[maybe_unused]] RoundingGuard<T> guard;
  std::vector<T> c = a.c_;
  for (T& x : c) x = s * x;
  return Bernstein(std::move(c));
}

template class Bernstein<double>;
template class Bernstein<Interval>;
template class Bernstein<Exact>;

}  // namespace regionmill
