#pragma once
// Knot insertion and Bezier extraction on homogeneous control points, generic in
// the number type so that the certified paths can extract exact (Exact) or
// enclosed (Interval) Bezier patches from a NURBS surface.
#include <string>
#include <vector>

#include <regionmill/kernel/error.h>
#include <regionmill/kernel/knot_vector.h>
#include <regionmill/kernel/number_text.h>
#include <regionmill/kernel/number_types.h>
#include <regionmill/kernel/vec.h>

namespace regionmill {

template <class T>
Arr4<T> lerp(const Arr4<T>& a, const Arr4<T>& b, const T& alpha) {
  const T beta = num<T>(1.0) - alpha;
  return {beta * a[0] + alpha * b[0], beta * a[1] + alpha * b[1], beta * a[2] + alpha * b[2],
          beta * a[3] + alpha * b[3]};
}

/// Bezier control points (p+1, homogeneous) of the span [t_s, t_{s+1}], by
/// blossoming: b_k = blossom(t_s^(p-k), t_{s+1}^k).
/// @param pts the p+1 homogeneous control points d_{s-p} .. d_s
/// @throws ArgumentError unless p <= s < count() with t_s < t_{s+1}, and pts.size() == p+1
template <class T>
std::vector<Arr4<T>> bezier_span_points(const KnotVector& kv, int s,
                                        const std::vector<Arr4<T>>& pts) {
  const int p = kv.degree();
  if (s < p || s >= kv.count() || !(kv[s] < kv[s + 1]))
    throw ArgumentError("bezier_span_points: span " + std::to_string(s) +
                        " is not a non-empty span of the knot vector");
  if (pts.size() != static_cast<std::size_t>(p + 1))
    throw ArgumentError("bezier_span_points: " + std::to_string(pts.size()) +
                        " control points for degree " + std::to_string(p) + ", not " +
                        std::to_string(p + 1));
  const double a = kv[s], b = kv[s + 1];
  std::vector<Arr4<T>> out(static_cast<std::size_t>(p + 1));
  std::vector<Arr4<T>> d(static_cast<std::size_t>(p + 1));
  for (int k = 0; k <= p; ++k) {
    d = pts;  // d[i - (s-p)] = d_i
    for (int r = 1; r <= p; ++r) {
      const double x = (r <= p - k) ? a : b;
      for (int i = s; i >= s - p + r; --i) {
        const T alpha = diff<T>(x, kv[i]) / diff<T>(kv[i + p + 1 - r], kv[i]);
        const int li = i - (s - p);
        d[li] = lerp(d[li - 1], d[li], alpha);
      }
    }
    out[k] = d[p];
  }
  return out;
}

/// Boehm insertion of t (once) into a curve of homogeneous points.
/// Returns the new control points; the new knot vector is kv with t added.
/// @throws ArgumentError unless kv.front() < t < kv.back(), kv.multiplicity(t) < degree
///         and pts.size() == kv.count()
template <class T>
std::vector<Arr4<T>> insert_knot_once(const KnotVector& kv, const std::vector<Arr4<T>>& pts,
                                      double t) {
  const int p = kv.degree();
  if (!(kv.front() < t && t < kv.back()))
    throw ArgumentError("insert_knot_once: " + format_double(t) + " is not inside (" +
                        format_double(kv.front()) + ", " + format_double(kv.back()) + ")");
  if (kv.multiplicity(t) >= p)
    throw ArgumentError("insert_knot_once: " + format_double(t) + " has multiplicity " +
                        std::to_string(kv.multiplicity(t)) + ", the degree is " +
                        std::to_string(p));
  if (pts.size() != static_cast<std::size_t>(kv.count()))
    throw ArgumentError("insert_knot_once: " + std::to_string(pts.size()) + " control points for " +
                        std::to_string(kv.count()) + " basis functions");
  const int s = kv.find_span(t);
  const int n = static_cast<int>(pts.size());
  std::vector<Arr4<T>> out;
  out.reserve(static_cast<std::size_t>(n + 1));
  for (int i = 0; i <= n; ++i) {
    if (i <= s - p) {
      out.push_back(pts[i]);
    } else if (i > s) {
      out.push_back(pts[i - 1]);
    } else {
      const T alpha = diff<T>(t, kv[i]) / diff<T>(kv[i + p], kv[i]);
      out.push_back(lerp(pts[i - 1], pts[i], alpha));
    }
  }
  return out;
}

}  // namespace regionmill
