#pragma once
// The mesh path checked against the symbolic path (they share no code: each is the
// other's test). Gouge cross-check: "within r of the parabolic set" decided two independent
// ways for sample points — the mesh path (AABB tree over the mesh's parabolic
// polylines, exact predicates) and the symbolic path (Bernstein subdivision of
// min_w ||P - R(w)||^2 - r^2 over the region map's curves) — and their disagreements,
// which may only occur within the band the two curve sets are apart (their Hausdorff
// distance).
#include <vector>

#include <regionmill/classification/region_map.h>
#include <regionmill/kernel/error.h>
#include <regionmill/mesh/tessellation.h>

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

/// Parabolic cross-check: Hausdorff distances between the mesh's parabolic polylines
/// and the symbolic curves, sampled at polyline vertices and `samples` points per
/// segment. The symbolic K = 0 curves and the symbolic sign jumps ("discontinuity": K
/// changes sign across a seam without vanishing, so not K = 0) are measured apart. The
/// mesh has polylines for both (TessellationOptions::seam_sign_changes for the seams
/// between separate surfaces); its polylines of every kind are compared with all curves.
struct ParabolicHausdorff {
  /// Every mesh polyline (all kinds) to the nearest symbolic curve (all kinds).
  double mesh_to_symbolic = 0;
  /// Every symbolic K = 0 curve ("interior", "boundary") to the nearest mesh polyline.
  double symbolic_to_mesh = 0;
  /// Symbolic sign-jump curves ("discontinuity") to the nearest mesh polyline.
  double discontinuity_to_mesh = 0;
  long discontinuity_curves = 0;
  double discontinuity_length = 0;
};

/// @throws ArgumentError when samples < 1
ParabolicHausdorff parabolic_hausdorff(const TaggedMesh& mesh, const RegionMap& map,
                                       int samples = 4);

/// @throws ArgumentError unless r > 0 (finite)
GougeCrossCheck cross_check_gouge(const TaggedMesh& mesh, const RegionMap& map,
                                  const std::vector<Vec3>& points, double r);

/// Mesh vertices strictly inside certified convex, concave and saddle pieces of the region
/// map, and how many of them the mesh labels otherwise (0 unless a path is wrong: both
/// labels are certified).
struct MeshLabelCheck {
  long checked = 0;
  long contradictions = 0;
};
MeshLabelCheck mesh_label_check(const TaggedMesh& mesh, const RegionMap& map);

/// Largest distance from a vertex of the mesh's parabolic polylines to the symbolic
/// curves, sign jumps across C1 seams included (the mesh's K-sign boundaries contain those
/// too): one-sided Hausdorff at vertices only, by brute force (meant for the few thousand
/// vertices of a mesh's polylines; parabolic_hausdorff samples the segments too).
double parabolic_vertex_distance(const TaggedMesh& mesh, const RegionMap& map);

}  // namespace regionmill
