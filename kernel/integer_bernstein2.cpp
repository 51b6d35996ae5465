#include <regionmill/kernel/integer_bernstein2.h>

#include <algorithm>
#include <cmath>

#include <regionmill/kernel/error.h>

namespace regionmill {

namespace {

CoefficientSign sign_of_range(const mpz_class* first, std::size_t count, std::size_t stride) {
  bool pos = true, neg = true, zero = true;
  for (std::size_t k = 0; k < count; ++k) {
    const int s = sgn(first[k * stride]);
    pos = pos && s > 0;
    neg = neg && s < 0;
    zero = zero && s == 0;
  }
  if (zero) return CoefficientSign::Zero;
  if (pos) return CoefficientSign::Positive;
  if (neg) return CoefficientSign::Negative;
  return CoefficientSign::Mixed;
}

/// One half of the de Casteljau split at 1/2 of the sequence w (destroyed), times 2^n:
/// level r of the pass in sums holds 2^r times the averages, so coefficient r of the
/// lower half is W_r[0] 2^(n - r) and coefficient n - r of the upper half W_r[n - r] 2^(n - r).
void half(std::vector<mpz_class>& w, bool upper, mpz_class* out, std::size_t stride) {
  const std::size_t n = w.size() - 1;
  auto put = [&](std::size_t r) {
    const std::size_t at = upper ? n - r : r;
    mpz_mul_2exp(out[at * stride].get_mpz_t(), w[upper ? n - r : 0].get_mpz_t(),
                 static_cast<mp_bitcnt_t>(n - r));
  };
  put(0);
  for (std::size_t r = 1; r <= n; ++r) {
    for (std::size_t i = 0; i + r <= n; ++i) w[i] += w[i + 1];
    put(r);
  }
}

mpz_class lcm_upto(int m) {
  mpz_class l = 1;
  for (int k = 2; k <= m; ++k)
    mpz_lcm_ui(l.get_mpz_t(), l.get_mpz_t(), static_cast<unsigned long>(k));
  return l;
}

}  // namespace

IntegerBernstein2::IntegerBernstein2(const Bernstein2<Exact>& f)
    : IntegerBernstein2(f.degree_u(), f.degree_v()) {
  mpz_class l = 1;
  for (const Exact& x : f.coefficients())
    mpz_lcm(l.get_mpz_t(), l.get_mpz_t(), mpq_denref(x.mpq()));
  for (std::size_t k = 0; k < c_.size(); ++k) {
    const Exact& x = f.coefficients()[k];
    mpz_divexact(c_[k].get_mpz_t(), l.get_mpz_t(), mpq_denref(x.mpq()));
    mpz_mul(c_[k].get_mpz_t(), c_[k].get_mpz_t(), mpq_numref(x.mpq()));
  }
  normalise();
}

void IntegerBernstein2::normalise() {
  mp_bitcnt_t common = ~mp_bitcnt_t(0);
  for (const mpz_class& z : c_)
    if (sgn(z) != 0) common = std::min(common, mpz_scan1(z.get_mpz_t(), 0));
  if (common == ~mp_bitcnt_t(0) || common == 0) return;
  for (mpz_class& z : c_) mpz_tdiv_q_2exp(z.get_mpz_t(), z.get_mpz_t(), common);
}

CoefficientSign IntegerBernstein2::coefficient_sign() const {
  return sign_of_range(c_.data(), c_.size(), 1);
}

CoefficientSign IntegerBernstein2::edge_sign(BoxEdge e) const {
  switch (e) {
    case BoxEdge::S0:
      return sign_of_range(&c_[idx(0, 0)], static_cast<std::size_t>(n_ + 1), 1);
    case BoxEdge::S1:
      return sign_of_range(&c_[idx(m_, 0)], static_cast<std::size_t>(n_ + 1), 1);
    case BoxEdge::T0:
      return sign_of_range(&c_[idx(0, 0)], static_cast<std::size_t>(m_ + 1),
                           static_cast<std::size_t>(n_ + 1));
    case BoxEdge::T1:
      return sign_of_range(&c_[idx(0, n_)], static_cast<std::size_t>(m_ + 1),
                           static_cast<std::size_t>(n_ + 1));
  }
  return CoefficientSign::Mixed;
}

IntegerBernstein2 IntegerBernstein2::quadrant(int q) const {
  if (q < 0 || q > 3) throw ArgumentError("IntegerBernstein2::quadrant: q must be 0..3");
  IntegerBernstein2 a(m_, n_), b(m_, n_);
  std::vector<mpz_class> w(static_cast<std::size_t>(m_ + 1));
  for (int j = 0; j <= n_; ++j) {
    for (int i = 0; i <= m_; ++i) w[static_cast<std::size_t>(i)] = c_[idx(i, j)];
    half(w, (q >> 1) != 0, &a.c_[idx(0, j)], static_cast<std::size_t>(n_ + 1));
  }
  w.resize(static_cast<std::size_t>(n_ + 1));
  for (int i = 0; i <= m_; ++i) {
    for (int j = 0; j <= n_; ++j) w[static_cast<std::size_t>(j)] = a.c_[idx(i, j)];
    half(w, (q & 1) != 0, &b.c_[idx(i, 0)], 1);
  }
  b.normalise();
  return b;
}

IntegerBernstein2 IntegerBernstein2::divide_edge(BoxEdge e) const {
  const bool in_s = e == BoxEdge::S0 || e == BoxEdge::S1;
  const int deg = in_s ? m_ : n_;
  if (deg == 0) throw ArgumentError("IntegerBernstein2::divide_edge: degree 0 across the edge");
  if (edge_sign(e) != CoefficientSign::Zero)
    throw ArgumentError("IntegerBernstein2::divide_edge: the polynomial does not vanish there");
  // f = s g: f_(k+1) = (k+1)/deg g_k, so g_k = f_(k+1) deg / (k+1); f = (1-s) g:
  // g_k = f_k deg / (deg - k). Times lcm(1..deg) / deg, a positive integer factor.
  const mpz_class l = lcm_upto(deg);
  IntegerBernstein2 g(in_s ? m_ - 1 : m_, in_s ? n_ : n_ - 1);
  for (int i = 0; i <= g.m_; ++i)
    for (int j = 0; j <= g.n_; ++j) {
      const int k = in_s ? i : j;
      const bool low = e == BoxEdge::S0 || e == BoxEdge::T0;
      const mpz_class& f = low ? (in_s ? c_[idx(i + 1, j)] : c_[idx(i, j + 1)]) : c_[idx(i, j)];
      mpz_divexact_ui(g.c_[g.idx(i, j)].get_mpz_t(), l.get_mpz_t(),
                      static_cast<unsigned long>(low ? k + 1 : deg - k));
      g.c_[g.idx(i, j)] *= f;
    }
  g.normalise();
  return g;
}

Bernstein2<Interval> IntegerBernstein2::enclosure() const {
  std::size_t bits = 0;
  for (const mpz_class& z : c_) bits = std::max(bits, mpz_sizeinbase(z.get_mpz_t(), 2));
  const long e = static_cast<long>(bits);  // |z| < 2^e: scaled below 1 in magnitude
  std::vector<Interval> out(c_.size());
  for (std::size_t k = 0; k < c_.size(); ++k) {
    const mpz_class& z = c_[k];
    if (sgn(z) == 0) {
      out[k] = Interval(0);
      continue;
    }
    long x = 0;
    // |z| lies in [|d|, |d| + 2^-53) 2^x (d truncated towards zero, 1/2 <= |d| < 1).
    const double d = mpz_get_d_2exp(&x, z.get_mpz_t());
    const long shift = x - e;
    if (shift < -1000) {  // below the normal range: keep only the sign's side
      out[k] = sgn(z) > 0 ? Interval(0, 0x1p-1000) : Interval(-0x1p-1000, 0);
      continue;
    }
    const double lo = d > 0 ? d : d - 0x1p-53, hi = d > 0 ? d + 0x1p-53 : d;
    out[k] =
        Interval(std::ldexp(lo, static_cast<int>(shift)), std::ldexp(hi, static_cast<int>(shift)));
  }
  return Bernstein2<Interval>(m_, n_, std::move(out));
}

}  // namespace regionmill
