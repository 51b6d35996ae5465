#pragma once
// Distance primitives shared by the stages (the mesher's trim clearance, the mesh-vs-map
// Hausdorff distances, the gouge cross-check and proximity, the planner's chord test). The
// independent toolpath check keeps its own on purpose (algorithms/verify/toolpath_check.cpp).
#include <algorithm>

namespace regionmill {

/// The parameter t in [0, 1] of the point a + t (b - a) of the segment [a, b] nearest to
/// p (0 when a == b), for Vec2 or Vec3.
template <class V>
double nearest_segment_parameter(const V& p, const V& a, const V& b) {
  const V d = b - a;
  const double l2 = d.squaredNorm();
  return l2 > 0 ? std::clamp((p - a).dot(d) / l2, 0.0, 1.0) : 0.0;
}

/// Euclidean distance from p to the segment [a, b] (a point when a == b), for Vec2 or
/// Vec3. Rounded as computed, not enclosed: for measurements, not for certificates.
template <class V>
double point_segment_distance(const V& p, const V& a, const V& b) {
  const V d = b - a;
  const double t = nearest_segment_parameter(p, a, b);
  return (p - (a + t * d)).norm();
}

}  // namespace regionmill
