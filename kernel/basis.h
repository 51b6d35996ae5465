#pragma once
// B-spline basis functions and their first and second derivatives on one span,
// generic in the number type (double, Bounded, Interval, Exact).
//
// Cox-de Boor in the form whose every term is non-negative on the span:
//   N_{i,r} = (u - t_i)/(t_{i+r} - t_i) N_{i,r-1} + (t_{i+r+1} - u)/(t_{i+r+1} - t_{i+1})
//   N_{i+1,r-1} N'_{i,r} = r [ N_{i,r-1}/(t_{i+r} - t_i) - N_{i+1,r-1}/(t_{i+r+1} - t_{i+1}) ]
// Only the r+1 functions that are non-zero on the span are formed, and then no
// denominator vanishes, so no 0/0 convention is needed.
#include <array>
#include <type_traits>
#include <vector>

#include <regionmill/kernel/knot_vector.h>
#include <regionmill/kernel/number_types.h>

namespace regionmill {

/// Scratch storage of n <= N values: an uninitialised stack array for trivial
/// number types (double, Bounded), a heap vector of exactly n for the others
/// (Exact), so that neither pays for the kMaxDegree bound.
template <class T, std::size_t N>
class Buffer {
 public:
  static constexpr bool kStack = std::is_trivially_default_constructible_v<T>;
  explicit Buffer(std::size_t n) {
    if constexpr (!kStack) v_.resize(n);
  }
  T& operator[](std::size_t i) { return data()[i]; }
  const T& operator[](std::size_t i) const { return data()[i]; }
  T* data() {
    if constexpr (kStack)
      return a_.data();
    else
      return v_.data();
  }
  const T* data() const {
    if constexpr (kStack)
      return a_.data();
    else
      return v_.data();
  }

 private:
  std::conditional_t<kStack, std::array<T, N>, std::array<T, 0>> a_;
  std::conditional_t<kStack, std::array<T, 0>, std::vector<T>> v_;
};

/// d(k, j) = k-th derivative of N_{span-p+j, p} at u, k = 0..2, j = 0..p.
template <class T>
struct BasisValues {
  int span = 0;
  int degree = 0;
  Buffer<T, 3 * (kMaxDegree + 1)> values;
  explicit BasisValues(int p) : degree(p), values(static_cast<std::size_t>(3 * (p + 1))) {}
  T& d(int k, int j) { return values[static_cast<std::size_t>(k * (degree + 1) + j)]; }
  const T& d(int k, int j) const { return values[static_cast<std::size_t>(k * (degree + 1) + j)]; }
};

namespace detail {
/// Reciprocal knot differences on span s: inv[r][i - (s - p)] = 1 / (t_{i+r} - t_i)
/// for the functions N_{i,r} that are non-zero on the span (r = 1..p); one division
/// each, then every recursion step multiplies.
template <class T>
class SpanInverses {
 public:
  explicit SpanInverses(int p) : p_(p), inv_(static_cast<std::size_t>(p * (p + 1) / 2)) {}
  /// Entry for level r (1..p) and local index li (p-r+1..p), stored triangularly.
  T& operator()(int r, int li) {
    return inv_[static_cast<std::size_t>(r * (r - 1) / 2 + li - (p_ - r + 1))];
  }
  const T& operator()(int r, int li) const {
    return inv_[static_cast<std::size_t>(r * (r - 1) / 2 + li - (p_ - r + 1))];
  }

 private:
  int p_;
  Buffer<T, kMaxDegree*(kMaxDegree + 1) / 2> inv_;
};

/// Derivative of the degree-r functions on the span from the degree-(r-1) values
/// `lower` (r values): out[j] = d/du N_{s-r+j, r}, j = 0..r.
template <class T>
void derivative_from_lower(int p, int s, int r, const SpanInverses<T>& iv, const T* lower, T* out) {
  const T rr = num<T>(static_cast<double>(r));
  for (int j = 0; j <= r; ++j) {
    const int i = s - r + j;
    const int li = i - (s - p);
    T acc;
    if (j >= 1 && j <= r - 1) {
      acc = lower[j - 1] * iv(r, li) - lower[j] * iv(r, li + 1);
    } else if (j >= 1) {
      acc = lower[j - 1] * iv(r, li);
    } else {
      acc = -(lower[j] * iv(r, li + 1));
    }
    out[j] = rr * acc;
  }
}
}  // namespace detail

/// Basis values and derivatives up to order `order` (0..2) at u on span `span`.
/// P >= 0 fixes the degree at compile time (then P == kv.degree()), which lets the
/// compiler unroll the hot low-degree cases; P = -1 is the general code.
/// Callers guarantee kv.contains(u) and span == kv.find_span(u) (or a span whose closure
/// holds u): NurbsSurface and NurbsCurve check their parameters before they get here;
/// unchecked in this innermost loop.
template <class T, int P = -1>
BasisValues<T> basis_derivatives(const KnotVector& kv, int span, double u, int order = 2) {
  const int p = P >= 0 ? P : kv.degree();
  BasisValues<T> out(p);
  out.span = span;
  // 1/(t_{i+r} - t_i) for i = s-r+1 .. s (the others are not needed): all positive.
  detail::SpanInverses<T> iv(p);
  const T one = num<T>(1.0);
  for (int r = 1; r <= p; ++r)
    for (int i = span - r + 1; i <= span; ++i)
      iv(r, i - (span - p)) = one / diff<T>(kv[i + r], kv[i]);
  // Levels of the triangle: keep degree p-1 and p-2 for the derivatives.
  const std::size_t n1 = static_cast<std::size_t>(p + 1);
  Buffer<T, kMaxDegree + 1> cur(n1), prev(n1), lvl1(n1), lvl2(n1);
  cur[0] = one;
  lvl1[0] = cur[0];
  lvl2[0] = cur[0];
  for (int r = 1; r <= p; ++r) {
    for (int j = 0; j < r; ++j) prev[j] = cur[j];
    for (int j = 0; j <= r; ++j) {
      const int i = span - r + j;
      const int li = i - (span - p);
      // N_{i,r} = (u - t_i)/(t_{i+r} - t_i) N_{i,r-1} + (t_{i+r+1} - u)/(t_{i+r+1} - t_{i+1})
      // N_{i+1,r-1}
      if (j >= 1 && j <= r - 1) {
        cur[j] = diff<T>(u, kv[i]) * iv(r, li) * prev[j - 1] +
                 diff<T>(kv[i + r + 1], u) * iv(r, li + 1) * prev[j];
      } else if (j >= 1) {
        cur[j] = diff<T>(u, kv[i]) * iv(r, li) * prev[j - 1];
      } else {
        cur[j] = diff<T>(kv[i + r + 1], u) * iv(r, li + 1) * prev[j];
      }
    }
    if (r == p - 1)
      for (int j = 0; j <= r; ++j) lvl1[j] = cur[j];
    if (r == p - 2)
      for (int j = 0; j <= r; ++j) lvl2[j] = cur[j];
  }
  for (int j = 0; j <= p; ++j) out.d(0, j) = cur[j];
  if (order >= 1) detail::derivative_from_lower(p, span, p, iv, lvl1.data(), &out.d(1, 0));
  if (order >= 2) {
    if (p < 2) {
      for (int j = 0; j <= p; ++j) out.d(2, j) = num<T>(0.0);
    } else {
      Buffer<T, kMaxDegree + 1> d1lower(n1);  // derivatives of degree p-1 functions
      detail::derivative_from_lower(p, span, p - 1, iv, lvl2.data(), d1lower.data());
      detail::derivative_from_lower(p, span, p, iv, d1lower.data(), &out.d(2, 0));
    }
  }
  return out;
}

/// The static filter's basis: values in double plus, for each derivative order,
/// magnitudes m(k, j) (the absolute sums of the monomials, see static_filter.h)
/// and one rounding depth per order. Values of order 0 have no cancellation, so
/// their magnitude is the value itself.
template <int N = kMaxDegree + 1>
struct FilteredBasis {
  int degree = 0;
  double v[3][N];
  double m[3][N];
  int depth[3];
};

/// Capacity of the fixed-degree buffers: P + 1 when the degree is known.
template <int P>
constexpr int basis_capacity() {
  return P >= 0 ? P + 1 : kMaxDegree + 1;
}

/// The same recursion as basis_derivatives<Bounded>, with the depths bounded in
/// closed form: inv = 1/(t - t') has depth 2, each level adds at most 6, each
/// derivative step at most 5 (so order 0: 6p, 1: 6p - 1, 2: 6p - 2).
/// Callers guarantee what basis_derivatives' do (homogeneous_derivatives' callers check).
template <int P = -1>
FilteredBasis<basis_capacity<P>()> filtered_basis(const KnotVector& kv, int span, double u) {
  constexpr int N = basis_capacity<P>();
  const int p = P >= 0 ? P : kv.degree();
  FilteredBasis<N> out;
  out.degree = p;
  double inv[N][N + 1];
  for (int r = 1; r <= p; ++r)
    for (int i = span - r + 1; i <= span; ++i) inv[r][i - (span - p)] = 1.0 / (kv[i + r] - kv[i]);
  double cur[N], prev[N], lvl1[N], lvl2[N];
  cur[0] = lvl1[0] = lvl2[0] = 1.0;
  for (int r = 1; r <= p; ++r) {
    for (int j = 0; j < r; ++j) prev[j] = cur[j];
    for (int j = 0; j <= r; ++j) {
      const int i = span - r + j;
      const int li = i - (span - p);
      double acc = 0.0;
      if (j >= 1) acc = (u - kv[i]) * inv[r][li] * prev[j - 1];
      if (j <= r - 1) acc += (kv[i + r + 1] - u) * inv[r][li + 1] * prev[j];
      cur[j] = acc;
    }
    if (r == p - 1)
      for (int j = 0; j <= r; ++j) lvl1[j] = cur[j];
    if (r == p - 2)
      for (int j = 0; j <= r; ++j) lvl2[j] = cur[j];
  }
  // Derivative of degree r from values vl (magnitudes ml) of degree r - 1.
  auto derive = [&](int r, const double* vl, const double* ml, double* vo, double* mo) {
    for (int j = 0; j <= r; ++j) {
      const int li = (span - r + j) - (span - p);
      double a = 0.0, b = 0.0, ma = 0.0, mb = 0.0;
      if (j >= 1) a = vl[j - 1] * inv[r][li], ma = ml[j - 1] * inv[r][li];
      if (j <= r - 1) b = vl[j] * inv[r][li + 1], mb = ml[j] * inv[r][li + 1];
      vo[j] = r * (a - b);
      mo[j] = r * (ma + mb);
    }
  };
  for (int j = 0; j <= p; ++j) out.v[0][j] = out.m[0][j] = cur[j];
  derive(p, lvl1, lvl1, out.v[1], out.m[1]);
  if (p >= 2) {
    double d1v[N], d1m[N];
    derive(p - 1, lvl2, lvl2, d1v, d1m);
    derive(p, d1v, d1m, out.v[2], out.m[2]);
  } else {
    for (int j = 0; j <= p; ++j) out.v[2][j] = out.m[2][j] = 0.0;
  }
  out.depth[0] = 6 * p;
  out.depth[1] = 6 * p - 1;
  out.depth[2] = 6 * p - 2;
  return out;
}

}  // namespace regionmill
