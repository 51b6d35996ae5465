#include <regionmill/kernel/bernstein2.h>

#include <stdexcept>
#include <type_traits>

#include <regionmill/kernel/detail/bernstein_ops.h>
#include <regionmill/kernel/error.h>

namespace regionmill {

template <class T>
Bernstein2<T>::Bernstein2(int m, int n) : m_(m), n_(n) {
  if (m < 0 || n < 0) throw ArgumentError("Bernstein2: negative degree");
  c_.assign(static_cast<std::size_t>((m + 1) * (n + 1)), num<T>(0.0));
}

template <class T>
Bernstein2<T>::Bernstein2(int m, int n, std::vector<T> c) : m_(m), n_(n), c_(std::move(c)) {
  if (m < 0 || n < 0) throw ArgumentError("Bernstein2: negative degree");
  if (c_.size() != static_cast<std::size_t>((m + 1) * (n + 1)))
    throw ArgumentError("Bernstein2: coefficient count does not match the degrees");
}

template <class T>
T Bernstein2<T>::evaluate(const T& s, const T& t) const {
  return at_u(s).evaluate(t);
}

template <class T>
Bernstein<T> Bernstein2<T>::at_u(const T& s) const {
  [[maybe_unused]] RoundingGuard<T> guard;
  std::vector<T> out(static_cast<std::size_t>(n_ + 1)), col(static_cast<std::size_t>(m_ + 1));
  for (int j = 0; j <= n_; ++j) {
    for (int i = 0; i <= m_; ++i) col[i] = c_[idx(i, j)];
    out[j] = detail::casteljau_value(col, s);
  }
  return Bernstein<T>(std::move(out));
}

template <class T>
Bernstein<T> Bernstein2<T>::at_v(const T& t) const {
  [[maybe_unused]] RoundingGuard<T> guard;
  std::vector<T> out(static_cast<std::size_t>(m_ + 1)), row(static_cast<std::size_t>(n_ + 1));
  for (int i = 0; i <= m_; ++i) {
    for (int j = 0; j <= n_; ++j) row[j] = c_[idx(i, j)];
    out[i] = detail::casteljau_value(row, t);
  }
  return Bernstein<T>(std::move(out));
}

template <class T>
Bernstein2<T> Bernstein2<T>::derivative_u() const {
  [[maybe_unused]] RoundingGuard<T> guard;
  if (m_ == 0) return Bernstein2(0, n_);
  Bernstein2 d(m_ - 1, n_);
  const T mm = num<T>(static_cast<double>(m_));
  for (int i = 0; i < m_; ++i)
    for (int j = 0; j <= n_; ++j) d(i, j) = mm * (c_[idx(i + 1, j)] - c_[idx(i, j)]);
  return d;
}

template <class T>
Bernstein2<T> Bernstein2<T>::derivative_v() const {
  [[maybe_unused]] RoundingGuard<T> guard;
  if (n_ == 0) return Bernstein2(m_, 0);
  Bernstein2 d(m_, n_ - 1);
  const T nn = num<T>(static_cast<double>(n_));
  for (int i = 0; i <= m_; ++i)
    for (int j = 0; j < n_; ++j) d(i, j) = nn * (c_[idx(i, j + 1)] - c_[idx(i, j)]);
  return d;
}

template <class T>
Bernstein2<T> Bernstein2<T>::elevate(int m, int n) const {
  if (m < m_ || n < n_) throw ArgumentError("Bernstein2::elevate: target degree below degree");
  if (m == m_ && n == n_) return *this;
  const int r = m - m_, s = n - n_;
  return multiply(
      *this,
      Bernstein2(r, s, std::vector<T>(static_cast<std::size_t>((r + 1) * (s + 1)), num<T>(1.0))));
}

template <class T>
std::pair<Bernstein2<T>, Bernstein2<T>> Bernstein2<T>::split_u(const T& s) const {
  [[maybe_unused]] RoundingGuard<T> guard;
  Bernstein2 a(m_, n_), b(m_, n_);
  std::vector<T> col(static_cast<std::size_t>(m_ + 1));
  if constexpr (!std::is_same_v<T, Exact>) {
    if (detail::halving_applies(s, c_, m_)) {
      const std::vector<T>& scale = detail::halving_scales<T>();
      for (int j = 0; j <= n_; ++j) {
        for (int i = 0; i <= m_; ++i) col[i] = c_[idx(i, j)];
        detail::casteljau_halves(col, scale, &a.c_[idx(0, j)], &b.c_[idx(0, j)],
                                 static_cast<std::size_t>(n_ + 1));
      }
      return {std::move(a), std::move(b)};
    }
  }
  for (int j = 0; j <= n_; ++j) {
    for (int i = 0; i <= m_; ++i) col[i] = c_[idx(i, j)];
    auto lr = detail::casteljau_split(col, s);
    for (int i = 0; i <= m_; ++i) {
      a(i, j) = lr.first[i];
      b(i, j) = lr.second[i];
    }
  }
  return {std::move(a), std::move(b)};
}

template <class T>
std::pair<Bernstein2<T>, Bernstein2<T>> Bernstein2<T>::split_v(const T& t) const {
  [[maybe_unused]] RoundingGuard<T> guard;
  Bernstein2 a(m_, n_), b(m_, n_);
  std::vector<T> row(static_cast<std::size_t>(n_ + 1));
  if constexpr (!std::is_same_v<T, Exact>) {
    if (detail::halving_applies(t, c_, n_)) {
      const std::vector<T>& scale = detail::halving_scales<T>();
      for (int i = 0; i <= m_; ++i) {
        for (int j = 0; j <= n_; ++j) row[j] = c_[idx(i, j)];
        detail::casteljau_halves(row, scale, &a.c_[idx(i, 0)], &b.c_[idx(i, 0)], 1);
      }
      return {std::move(a), std::move(b)};
    }
  }
  for (int i = 0; i <= m_; ++i) {
    for (int j = 0; j <= n_; ++j) row[j] = c_[idx(i, j)];
    auto lr = detail::casteljau_split(row, t);
    for (int j = 0; j <= n_; ++j) {
      a(i, j) = lr.first[j];
      b(i, j) = lr.second[j];
    }
  }
  return {std::move(a), std::move(b)};
}

namespace {

/// One de Casteljau split of w (destroyed) at t, writing the kept half to out[k * stride]
/// with the operations of split_u / split_v (casteljau_halves where they take it, else
/// casteljau_split's): the coefficients are theirs exactly. `halves` says which applies.
template <class T>
void keep_half(std::vector<T>& w, const T& t, bool halves, bool keep_right, T* out,
               std::size_t stride, std::vector<T>& other) {
  const std::size_t n = w.size() - 1;
  if constexpr (!std::is_same_v<T, Exact>) {
    if (halves) {
      // Both halves into the scratch (one stride for both), the kept one copied out.
      other.resize(2 * (n + 1));
      detail::casteljau_halves(w, detail::halving_scales<T>(), other.data(), other.data() + (n + 1),
                               1);
      const T* kept = other.data() + (keep_right ? n + 1 : 0);
      for (std::size_t k = 0; k <= n; ++k) out[k * stride] = kept[k];
      return;
    }
  }
  const T s = num<T>(1.0) - t;
  if (keep_right) {
    // Level r leaves w[n - r] final (the right half's coefficient n - r): after the last
    // level w is the right half.
    for (std::size_t r = 1; r <= n; ++r)
      for (std::size_t i = 0; i + r <= n; ++i) w[i] = s * w[i] + t * w[i + 1];
    for (std::size_t k = 0; k <= n; ++k) out[k * stride] = w[k];
    return;
  }
  out[0] = w[0];
  for (std::size_t r = 1; r <= n; ++r) {
    for (std::size_t i = 0; i + r <= n; ++i) w[i] = s * w[i] + t * w[i + 1];
    out[r * stride] = w[0];
  }
}

}  // namespace

template <class T>
void Bernstein2<T>::keep_u(const T& s, bool keep_right, std::vector<T>& w, std::vector<T>& other) {
  bool halves = false;
  if constexpr (!std::is_same_v<T, Exact>) halves = detail::halving_applies(s, c_, m_);
  w.resize(static_cast<std::size_t>(m_ + 1));
  for (int j = 0; j <= n_; ++j) {
    for (int i = 0; i <= m_; ++i) w[static_cast<std::size_t>(i)] = c_[idx(i, j)];
    keep_half(w, s, halves, keep_right, &c_[idx(0, j)], static_cast<std::size_t>(n_ + 1), other);
  }
}

template <class T>
void Bernstein2<T>::keep_v(const T& t, bool keep_right, std::vector<T>& w, std::vector<T>& other) {
  bool halves = false;
  if constexpr (!std::is_same_v<T, Exact>) halves = detail::halving_applies(t, c_, n_);
  w.resize(static_cast<std::size_t>(n_ + 1));
  for (int i = 0; i <= m_; ++i) {
    for (int j = 0; j <= n_; ++j) w[static_cast<std::size_t>(j)] = c_[idx(i, j)];
    keep_half(w, t, halves, keep_right, &c_[idx(i, 0)], 1, other);
  }
}

template <class T>
Bernstein2<T> Bernstein2<T>::restrict(const T& s0, const T& s1, const T& t0, const T& t1) const {
  [[maybe_unused]] RoundingGuard<T> guard;
  const T one = num<T>(1.0);
  // Split in place, keeping one half each time: the coefficients of
  // split_u(s0).second, then split_u((s1 - s0) / (1 - s0)).first, and so on along v,
  // without the halves thrown away and their allocations.
  Bernstein2 f = *this;
  std::vector<T> w, other;
  if (!exactly_zero(s0)) f.keep_u(s0, true, w, other);
  if (!exactly_zero(s1 - one)) f.keep_u((s1 - s0) / (one - s0), false, w, other);
  if (!exactly_zero(t0)) f.keep_v(t0, true, w, other);
  if (!exactly_zero(t1 - one)) f.keep_v((t1 - t0) / (one - t0), false, w, other);
  return f;
}

template <class T>
CoefficientSign Bernstein2<T>::coefficient_sign() const {
  return detail::coefficient_sign_of(c_);
}

template <class T>
Bernstein2<T> Bernstein2<T>::transposed() const {
  Bernstein2 r(n_, m_);
  for (int i = 0; i <= m_; ++i)
    for (int j = 0; j <= n_; ++j) r(j, i) = c_[idx(i, j)];
  return r;
}

template <class T>
Bernstein<T> Bernstein2<T>::edge_s0() const {
  return Bernstein<T>(std::vector<T>(c_.begin(), c_.begin() + (n_ + 1)));
}

template <class T>
Bernstein<T> Bernstein2<T>::edge_s1() const {
  return Bernstein<T>(std::vector<T>(c_.end() - (n_ + 1), c_.end()));
}

template <class T>
Bernstein<T> Bernstein2<T>::edge_t0() const {
  std::vector<T> e(static_cast<std::size_t>(m_ + 1));
  for (int i = 0; i <= m_; ++i) e[i] = c_[idx(i, 0)];
  return Bernstein<T>(std::move(e));
}

template <class T>
Bernstein<T> Bernstein2<T>::edge_t1() const {
  std::vector<T> e(static_cast<std::size_t>(m_ + 1));
  for (int i = 0; i <= m_; ++i) e[i] = c_[idx(i, n_)];
  return Bernstein<T>(std::move(e));
}

template <class T>
std::pair<T, T> Bernstein2<T>::coefficient_range() const {
  return detail::coefficient_range_of(c_);
}

template <class T>
Bernstein2<T> Bernstein2<T>::add(const Bernstein2& a, const Bernstein2& b, bool subtract) {
  [[maybe_unused]] RoundingGuard<T> guard;
  const int m = std::max(a.m_, b.m_), n = std::max(a.n_, b.n_);
  const Bernstein2 ea = a.elevate(m, n), eb = b.elevate(m, n);
  std::vector<T> c(ea.c_.size());
  for (std::size_t k = 0; k < c.size(); ++k)
    c[k] = subtract ? ea.c_[k] - eb.c_[k] : ea.c_[k] + eb.c_[k];
  return Bernstein2(m, n, std::move(c));
}

template <class T>
Bernstein2<T> Bernstein2<T>::multiply(const Bernstein2& a, const Bernstein2& b) {
  [[maybe_unused]] RoundingGuard<T> guard;
  // Scaled form: multiply by the binomials, convolve, divide by the product's binomials.
  const int m1 = a.m_, n1 = a.n_, m2 = b.m_, n2 = b.n_;
  const std::vector<T> bm1 = detail::binomial_row<T>(m1), bn1 = detail::binomial_row<T>(n1),
                       bm2 = detail::binomial_row<T>(m2), bn2 = detail::binomial_row<T>(n2),
                       bm = detail::binomial_row<T>(m1 + m2), bn = detail::binomial_row<T>(n1 + n2);
  std::vector<T> fa(a.c_.size()), fb(b.c_.size());
  for (int i = 0; i <= m1; ++i)
    for (int j = 0; j <= n1; ++j) fa[a.idx(i, j)] = (bm1[i] * bn1[j]) * a.c_[a.idx(i, j)];
  for (int i = 0; i <= m2; ++i)
    for (int j = 0; j <= n2; ++j) fb[b.idx(i, j)] = (bm2[i] * bn2[j]) * b.c_[b.idx(i, j)];
  Bernstein2 h(m1 + m2, n1 + n2);
  for (int i = 0; i <= m1; ++i)
    for (int j = 0; j <= n1; ++j) {
      const T& x = fa[a.idx(i, j)];
      for (int k = 0; k <= m2; ++k)
        for (int l = 0; l <= n2; ++l) {
          T& y = h.c_[h.idx(i + k, j + l)];
          y = y + x * fb[b.idx(k, l)];
        }
    }
  for (int i = 0; i <= m1 + m2; ++i)
    for (int j = 0; j <= n1 + n2; ++j) h(i, j) = h(i, j) / (bm[i] * bn[j]);
  return h;
}

template <class T>
Bernstein2<T> Bernstein2<T>::scale(const Bernstein2& a, const T& s) {
  [[maybe_unused]] RoundingGuard<T> guard;
  Bernstein2 r = a;
  for (T& x : r.c_) x = s * x;
  return r;
}

template class Bernstein2<double>;
template class Bernstein2<Interval>;
template class Bernstein2<Exact>;

}  // namespace regionmill
