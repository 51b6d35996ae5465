#pragma once
// B-spline basis functions and their first and second derivatives on one span,
// generic in the number type (double, Bounded, Interval, Exact).
//
// Cox-de Boor in the form whose every term is non-negative on the span:
//   N_{i,r} = (u - t_i)/(t_{i+r} - t_i) N_{i,r-1} + (t_{i+r+1} - u)/(t_{i+r+1} - t_{i+1}) N_{i+1,r-1}
//   N'_{i,r} = r [ N_{i,r-1}/(t_{i+r} - t_i) - N_{i+1,r-1}/(t_{i+r+1} - t_{i+1}) ]
// Only the r+1 functions that are non-zero on the span are formed, and then no
// denominator vanishes, so no 0/0 convention is needed.
#include <array>

#include "kernel/knot_vector.h"
#include "kernel/number_types.h"

namespace regionmill {

/// Values d[k][j] = k-th derivative of N_{span-p+j, p} at u, k = 0..2, j = 0..p.
template <class T>
struct BasisValues {
  int span = 0;
  int degree = 0;
  std::array<std::array<T, kMaxDegree + 1>, 3> d;
};

namespace detail {
/// Derivative of the degree-r functions on the span from the degree-(r-1) values
/// `lower` (r values): out[j] = d/du N_{s-r+j, r}, j = 0..r.
template <class T>
void derivative_from_lower(const KnotVector& kv, int s, int r, const T* lower, T* out) {
  const T rr = num<T>(static_cast<double>(r));
  for (int j = 0; j <= r; ++j) {
    const int i = s - r + j;
    T acc = num<T>(0.0);
    if (j >= 1) acc = lower[j - 1] / diff<T>(kv[i + r], kv[i]);
    if (j <= r - 1) acc = acc - lower[j] / diff<T>(kv[i + r + 1], kv[i + 1]);
    out[j] = rr * acc;
  }
}
}  // namespace detail

/// Basis values and derivatives up to order `order` (0..2) at u on span `span`.
/// @pre kv.contains(u), span == kv.find_span(u) (or a span whose closure holds u)
template <class T>
BasisValues<T> basis_derivatives(const KnotVector& kv, int span, double u, int order = 2) {
  const int p = kv.degree();
  BasisValues<T> out;
  out.span = span;
  out.degree = p;
  // Levels of the triangle: keep degree p-1 and p-2 for the derivatives.
  std::array<T, kMaxDegree + 1> cur, prev, lvl1, lvl2;
  cur[0] = num<T>(1.0);
  lvl1[0] = cur[0];
  lvl2[0] = cur[0];
  for (int r = 1; r <= p; ++r) {
    for (int j = 0; j < r; ++j) prev[j] = cur[j];
    for (int j = 0; j <= r; ++j) {
      const int i = span - r + j;
      T acc = num<T>(0.0);
      if (j >= 1) acc = diff<T>(u, kv[i]) / diff<T>(kv[i + r], kv[i]) * prev[j - 1];
      if (j <= r - 1) acc = acc + diff<T>(kv[i + r + 1], u) / diff<T>(kv[i + r + 1], kv[i + 1]) * prev[j];
      cur[j] = acc;
    }
    if (r == p - 1)
      for (int j = 0; j <= r; ++j) lvl1[j] = cur[j];
    if (r == p - 2)
      for (int j = 0; j <= r; ++j) lvl2[j] = cur[j];
  }
  for (int j = 0; j <= p; ++j) out.d[0][j] = cur[j];
  if (order >= 1) detail::derivative_from_lower(kv, span, p, lvl1.data(), out.d[1].data());
  if (order >= 2) {
    if (p < 2) {
      for (int j = 0; j <= p; ++j) out.d[2][j] = num<T>(0.0);
    } else {
      std::array<T, kMaxDegree + 1> d1lower;  // derivatives of degree p-1 functions
      detail::derivative_from_lower(kv, span, p - 1, lvl2.data(), d1lower.data());
      detail::derivative_from_lower(kv, span, p, d1lower.data(), out.d[2].data());
    }
  }
  return out;
}

}  // namespace regionmill
