#pragma once
// The phases of tessellate (tessellation.h), public so that each can be run and tested
// alone: chordal_grid sizes a surface's grid, tessellate_surfaces makes every surface's
// share of the soup, build_surface_mesh turns the soup into the tagged Surface_mesh and
// parabolic_edges chains its edges along K = 0. A library user calls tessellate; this
// interface follows the implementation and may change with it.
#include <array>
#include <map>
#include <utility>
#include <vector>

#include <regionmill/mesh/tessellation.h>

namespace regionmill::detail {

/// The triangle soup of every surface, before welding into one mesh: per vertex its
/// position, surface parameters, certified label, K, unit normal (tool side), K class
/// and whether it lies on K = 0; per triangle its vertices, corner parameters, region
/// and K sign; the crossing vertices inserted on grid edges where K changes sign.
struct MeshSoup {
  std::vector<Vec3> pos;
  std::vector<SurfaceUV> uv;
  std::vector<SurfaceLabel> label;
  std::vector<double> K;
  std::vector<Vec3> normal;
  std::vector<int> kclass;  ///< -1, 0, +1 for crossing detection
  std::vector<char> parabolic;
  struct Tri {
    std::array<int, 3> v;
    std::array<Vec2, 3>
        uv;  ///< corner parameters of grid triangles (welded vertices keep their own)
    RegionLabel region;
    int ksign;
  };
  std::vector<Tri> tris;
  std::map<std::pair<int, int>, int> crossing;  ///< grid edge (vertex pair) -> its K = 0 vertex
};

/// The grid lines of a surface in u and v (every breakpoint among them), each span cut
/// evenly into as many parts as keep the chord error within `tol` (chord_sizing.h),
/// between the options' minimum and maximum per span.
std::pair<std::vector<double>, std::vector<double>> chordal_grid(const NurbsSurface& s, double tol,
                                                                 const TessellationOptions& o);

/// Every surface's share of the soup (its grid, trimmed by a constrained Delaunay
/// triangulation where it has trims, welded along its own seams, split along K = 0);
/// sets out.chordal and out.stats.
/// @throws ArgumentError for an empty model or options out of range
MeshSoup tessellate_surfaces(const Model& model, const TessellationOptions& o, TaggedMesh& out);

/// The Surface_mesh of the soup's used vertices and its faces (a face CGAL refuses is
/// counted in out.stats.rejected_faces), with the property maps v:uv, v:normal, v:K,
/// v:sign, v:parabolic, f:region, f:ksign.
void build_surface_mesh(const MeshSoup& soup, TaggedMesh& out);

/// The mesh's edges on the parabolic set (interior, surface boundary, and sign changes
/// across seams between surfaces) chained into polylines; `diag` is the model's size.
std::vector<MeshPolyline> parabolic_edges(const Model& model, const TessellationOptions& o,
                                          const Mesh& mesh, double diag);

}  // namespace regionmill::detail
