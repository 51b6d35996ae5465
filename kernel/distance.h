#pragma once
// Distance primitives shared by the stages (the mesher's trim clearance, the mesh-vs-map
// Hausdorff distances, the gouge cross-check). The independent toolpath check keeps its
// own on purpose (algorithms/verify/toolpath_check.cpp).
#include <algorithm>

namespace regionmill {

/// Euclidean distance from p to the segment [a, b] (a point when a == b), for Vec2 or
/// Vec3. Rounded as computed, not enclosed: for measurements, not for certificates.
template <class V>
double point_segment_distance(const V& p, const V& a, const V& b) {
  const V d = b - a;
  const double l2 = d.squaredNorm();
  const double t = l2 > 0 ? std::clamp((p - a).dot(d) / l2, 0.0, 1.0) : 0.0;
  return (p - (a + t * d)).norm();
}

}  // namespace regionmill
