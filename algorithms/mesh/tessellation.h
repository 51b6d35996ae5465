#pragma once
// Tagged triangle mesh of a model: a CGAL::Surface_mesh over Epick points,
// adaptive to a chordal tolerance, conforming along the Bezier seams of each surface,
// with certified per-vertex labels, and split along the parabolic set K = 0 so that
// every face carries one region. The parabolic polylines are chains of mesh edges.
//
// A surface without trims is meshed from its (u, v) grid. A trimmed surface
// is meshed by a constrained Delaunay triangulation of its trimmed (u, v) domain: the
// trim loops, resampled to the grid's spacing, are the constraints, the grid points
// inside the loops (away from them) are the other vertices, and only the triangles in
// the trimmed face are kept; vertices on the loops are evaluated on the surface and
// labelled and split like the grid's. The mesh of a trimmed face covers the polygon of
// its loops (as RegionMap and inside_trims read them) and nothing outside it.
//
// Including this header pulls in CGAL's Surface_mesh (slow to compile): include it
// only where the mesh itself is needed.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

#include <array>
#include <string>
#include <vector>

#include <regionmill/classification/region_map.h>
#include <regionmill/classification/surface_label.h>
#include <regionmill/kernel/error.h>
#include <regionmill/kernel/model.h>
#include <regionmill/kernel/progress.h>

namespace regionmill {

using MeshKernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using MeshPoint = MeshKernel::Point_3;
using MeshVector = MeshKernel::Vector_3;
using Mesh = CGAL::Surface_mesh<MeshPoint>;

/// Value of the "v:uv" property: where on the model a vertex lies.
struct SurfaceUV {
  int surface = -1;
  double u = 0, v = 0;
};

struct TessellationOptions {
  /// Absolute chordal tolerance (distance between a triangle and the surface, estimated
  /// from sampled second derivatives). 0 means chordal_relative * control-box diagonal.
  double chordal = 0;
  /// Default 1e-3 of the model's control-box diagonal: visually smooth parabolic
  /// polylines, and fast enough for interactive use.
  double chordal_relative = 1e-3;
  /// Bounds on the number of grid intervals per Bezier span and direction.
  int min_segments_per_span = 2;
  int max_segments_per_span = 512;
  /// Reverse every surface's normal (XOR with each surface's flip_normal), as RegionMapOptions.
  bool flip_normals = false;
  /// Certified curvature labels per vertex, and with them the K = 0 split and the
  /// parabolic polylines. false: the shape only (every vertex Degenerate with K NaN, every
  /// face Undecided, no polylines), for callers that need no signs and no time for them.
  bool classify = true;
  /// Insert the K = 0 crossings and split faces by the sign of K.
  bool split_parabolic = true;
  /// Also extract the sign jumps of K across seams between separate surfaces (boundary
  /// edges of one surface along a boundary of another whose faces there have the other
  /// sign) as "discontinuity" polylines: the borders of the sign regions that are not
  /// K = 0, needed by the gouge check. Default on.
  bool seam_sign_changes = true;
  /// Bisection steps for a crossing, valid 1..60: the certified bracket shrinks to
  /// 2^-steps of the edge's parameter segment; the inserted vertex is its midpoint.
  int crossing_steps = 30;
  /// Reports "tessellation" surfaces meshed (kernel/progress.h); empty: none.
  ProgressFn progress;
};

/// A parabolic polyline of the mesh: a chain of mesh edges on K = 0 (or on a jump of the
/// sign of K across a C1 seam inside a surface), of one kind.
struct MeshPolyline {
  /// "interior": edges between faces of opposite K sign; "boundary": boundary edges of a
  /// surface along which K = 0 (kappa vanishes identically on the patch edge, or K = 0
  /// runs within 1e-6 of the edge: the teapot handle's end loop and the body's top circle);
  /// "discontinuity": boundary edges of a surface along a seam with another surface where
  /// K jumps sign without vanishing (TessellationOptions::seam_sign_changes). The names
  /// are ParabolicCurve::kind's.
  CurveKind kind = CurveKind::Interior;
  std::vector<Mesh::Vertex_index> vertices;
  std::vector<int> surface;  ///< per vertex
  std::vector<Vec2> uv;      ///< per vertex, in that surface's (u, v)
  std::vector<Vec3> xyz;     ///< per vertex
  bool closed = false;       ///< the last vertex connects back to the first (not repeated)
};

struct TessellationStats {
  long grid_vertices = 0;  ///< before welding
  long welded = 0;         ///< grid vertices merged into another (seams, collapsed edges)
  long crossings = 0;      ///< vertices inserted on K = 0
  /// Crossings that closed on an edge end (K jumps across a C1 seam there): the end vertex
  /// stands for the crossing, its label being the other patch's one-sided value.
  long snapped = 0;
  long dropped_triangles = 0;  ///< triangles with a repeated vertex (collapsed edges), skipped
  long rejected_faces = 0;     ///< faces Surface_mesh refused (would be non-manifold); 0 normally
  long trimmed_surfaces = 0;   ///< surfaces meshed by the constrained Delaunay path (with trims)
  long trim_vertices = 0;      ///< vertices on trim loops (resampled) used by the mesh
  double seconds = 0;
};

/// The tagged mesh. Property maps on `mesh` (all present):
///  "v:uv" SurfaceUV, "v:normal" MeshVector (unit normal of the exact surface, flipped as
///  the surface's normal is; zero where undefined), "v:K" double (Gaussian curvature,
///  NaN where n = 0), "v:sign" SurfaceLabel (certified label at the vertex's (u, v)),
///  "v:parabolic" bool (vertex on the mesh's parabolic set: an inserted crossing, a
///  point where K = 0 exactly, or a vertex on a C1 seam inside a surface where K jumps
///  sign; the vertices of "discontinuity" polylines between surfaces are not flagged:
///  K is not 0 there), "f:region" RegionLabel,
///  "f:ksign" int (sign of K on the face).
struct TaggedMesh {
  Mesh mesh;
  /// All kinds; chains stop at surface boundaries (seams between surfaces are not merged).
  std::vector<MeshPolyline> parabolic;
  double chordal = 0;  ///< the absolute tolerance used
  TessellationStats stats;
};

/// @throws ArgumentError for options out of range or an empty model
TaggedMesh tessellate(const Model& model, const TessellationOptions& options = {});

/// A triangle of the tessellation, facing the side its surface's normal points to.
struct SoupTriangle {
  std::array<Vec3, 3> p;
  int surface = 0;  ///< model surface index
};

/// The triangles tessellate() would build its mesh from, without the mesh (no
/// connectivity, no polylines): for callers that need the shape only, and cheaper where
/// a vertex joins very many faces (a collapsed edge welded to one point).
/// @throws ArgumentError as tessellate
std::vector<SoupTriangle> tessellate_soup(const Model& model, const TessellationOptions& options);

/// The parabolic polylines as segments, all kinds (for GougeClassifier: the borders of the
/// sign regions, as the symbolic gouge check uses all of the region map's curves).
std::vector<std::array<Vec3, 2>> parabolic_segments(const TaggedMesh& m);
/// Faces whose region is concave or saddle (the strict-mode gouge primitives).
std::vector<std::array<Vec3, 3>> concave_saddle_triangles(const TaggedMesh& m);
/// 3-D area of the mesh faces per region label.
RegionTotals mesh_region_areas(const TaggedMesh& m);
/// The same per model surface (`surfaces` entries; faces of other surfaces are skipped).
std::vector<RegionTotals> mesh_region_areas_by_surface(const TaggedMesh& m, std::size_t surfaces);

}  // namespace regionmill
