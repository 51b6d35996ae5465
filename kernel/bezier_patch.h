#pragma once
// One Bezier patch of a NURBS surface in homogeneous form, generic in the number
// type: extracting it in Exact gives the exact rational control points, in
// Interval a rigorous enclosure of them.
#include <vector>

#include <regionmill/kernel/knot_insertion.h>
#include <regionmill/kernel/nurbs_surface.h>

namespace regionmill {

template <class T>
struct BezierPatch {
  int degree_u = 0, degree_v = 0;
  double u0 = 0, u1 = 1, v0 = 0, v1 = 1;  ///< the patch's box in the surface's (u, v)
  int index_u = 0, index_v = 0;           ///< which non-empty span in u and in v
  bool rational = false;
  /// Homogeneous control points (w x, w y, w z, w), row-major: hw[i * (degree_v + 1) + j].
  std::vector<Arr4<T>> hw;
  const Arr4<T>& at(int i, int j) const {
    return hw[static_cast<std::size_t>(i * (degree_v + 1) + j)];
  }
};

/// Knot index s of the a-th non-empty span (t_s < t_{s+1}).
/// @throws NurbsError (Parameter) when a is out of range.
int nonempty_span(const KnotVector& kv, int a);

/// The Bezier patch (a, b) of a surface, control points computed in T.
/// @throws NurbsError (Parameter) when a or b is out of range.
template <class T>
BezierPatch<T> extract_bezier_patch(const NurbsSurface& s, int a, int b) {
  const int p = s.degree_u(), q = s.degree_v();
  const int su = nonempty_span(s.knots_u(), a);
  const int sv = nonempty_span(s.knots_v(), b);
  BezierPatch<T> out;
  out.degree_u = p;
  out.degree_v = q;
  out.u0 = s.knots_u()[su];
  out.u1 = s.knots_u()[su + 1];
  out.v0 = s.knots_v()[sv];
  out.v1 = s.knots_v()[sv + 1];
  out.index_u = a;
  out.index_v = b;
  out.rational = s.rational();
  // First along v for each of the p+1 rows, then along u for each of the q+1 columns.
  std::vector<std::vector<Arr4<T>>> rows(static_cast<std::size_t>(p + 1));
  for (int r = 0; r <= p; ++r) {
    const int i = su - p + r;
    std::vector<Arr4<T>> row(static_cast<std::size_t>(q + 1));
    for (int c = 0; c <= q; ++c) {
      const int j = sv - q + c;
      const T w = num<T>(s.weight(i, j));
      const Vec3& x = s.point(i, j);
      row[c] = {w * num<T>(x.x()), w * num<T>(x.y()), w * num<T>(x.z()), w};
    }
    rows[r] = bezier_span_points(s.knots_v(), sv, row);
  }
  out.hw.resize(static_cast<std::size_t>((p + 1) * (q + 1)));
  for (int c = 0; c <= q; ++c) {
    std::vector<Arr4<T>> col(static_cast<std::size_t>(p + 1));
    for (int r = 0; r <= p; ++r) col[r] = rows[r][c];
    const std::vector<Arr4<T>> bz = bezier_span_points(s.knots_u(), su, col);
    for (int r = 0; r <= p; ++r) out.hw[static_cast<std::size_t>(r * (q + 1) + c)] = bz[r];
  }
  return out;
}

}  // namespace regionmill
