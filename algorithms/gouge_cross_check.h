#pragma once
// Issue 4's cross-check (c): "within r of the parabolic set" decided two independent
// ways for sample points — the mesh path (AABB tree over the mesh's parabolic
// polylines, exact predicates) and the symbolic path (Bernstein subdivision of
// min_w ||P - R(w)||^2 - r^2 over the region map's curves) — and their disagreements,
// which may only occur within the band the two curve sets are apart (their Hausdorff
// distance).
#include <vector>

#include "algorithms/region_map.h"
#include "algorithms/tessellation.h"

namespace regionmill {

struct GougeCrossCheck {
  double radius = 0;
  /// Symmetric Hausdorff distance between the mesh polylines and the symbolic curves,
  /// sampled at vertices and segment midpoints of both: the stated band.
  double band = 0;
  double mesh_to_symbolic = 0, symbolic_to_mesh = 0;  ///< the two one-sided parts
  long points = 0, agree = 0, disagree = 0;
  /// Disagreements farther than `band` from the sphere |P - R| = r: 0 unless a path is wrong.
  long outside_band = 0;
  long symbolic_undecided = 0;  ///< points the interval subdivision could not decide (not counted)
};

/// @pre r > 0
GougeCrossCheck cross_check_gouge(const TaggedMesh& mesh, const RegionMap& map,
                                  const std::vector<Vec3>& points, double r);

}  // namespace regionmill
