// Library example: give a NURBS model, get the tagged CGAL mesh and the
// parabolic polylines back, with no CLI involved. Uses only the installed headers.
//
//   mesh_from_nurbs [SURFACE_FILE] [--flip-normals] [--chordal REL]
//
// Without SURFACE_FILE the model is the analytic torus R = 2, r = 1 (an exact rational
// NURBS). Prints the mesh counts, the vertex labels (v:sign), the face regions
// (f:region), the range of K (v:K), the region areas and, per parabolic polyline,
// whether it is closed, its vertex count, length and bounding box.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <limits>
#include <map>
#include <string>

#include <regionmill/classification/region_map.h>  // RegionLabel, RegionTotals
#include <regionmill/io/surface_reader.h>          // read_model (.json, .bpt, .step, ...)
#include <regionmill/kernel/analytic_surfaces.h>
#include <regionmill/mesh/tessellation.h>  // tessellate, TaggedMesh, Mesh

namespace rm = regionmill;

namespace {

int usage() {
  std::fprintf(stderr, "usage: mesh_from_nurbs [SURFACE_FILE] [--flip-normals] [--chordal REL]\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  std::string path;
  rm::TessellationOptions options;  // defaults: chordal 1e-3 of the box diagonal, split at K = 0
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--flip-normals")) {
      options.flip_normals = true;
    } else if (!std::strcmp(argv[i], "--chordal") && i + 1 < argc) {
      options.chordal_relative = std::strtod(argv[++i], nullptr);
    } else if (argv[i][0] == '-' || !path.empty()) {
      return usage();
    } else {
      path = argv[i];
    }
  }
  try {
    // 1. The model: a file (throws regionmill::InputError naming what is wrong) or the torus.
    rm::Model model;
    if (!path.empty()) {
      model = rm::read_model(path);
    } else {
      model.surfaces.push_back(
          rm::ModelSurface{"torus", rm::analytic::torus(2.0, 1.0), false, {}, "", {}});
    }
    std::printf("model: %s (%zu surface%s)\n",
                path.empty() ? "analytic torus R = 2, r = 1" : path.c_str(), model.surfaces.size(),
                model.surfaces.size() == 1 ? "" : "s");

    // 2. The tagged mesh: one call.
    const rm::TaggedMesh tm = rm::tessellate(model, options);
    const rm::Mesh& mesh = tm.mesh;
    std::printf("mesh: %zu vertices, %zu faces, chordal tolerance %.10g, %ld crossings inserted\n",
                static_cast<std::size_t>(mesh.number_of_vertices()),
                static_cast<std::size_t>(mesh.number_of_faces()), tm.chordal, tm.stats.crossings);

    // 3. The property maps tessellate() attaches (the .second flag says the map exists).
    const auto [vK, has_K] = mesh.property_map<rm::Mesh::Vertex_index, double>("v:K");
    const auto [vsign, has_sign] =
        mesh.property_map<rm::Mesh::Vertex_index, rm::SurfaceLabel>("v:sign");
    const auto [fregion, has_region] =
        mesh.property_map<rm::Mesh::Face_index, rm::RegionLabel>("f:region");
    if (!has_K || !has_sign || !has_region) {
      std::fprintf(stderr, "mesh_from_nurbs: a property map is missing\n");
      return 1;
    }
    std::map<rm::SurfaceLabel, long> labels;
    double kmin = std::numeric_limits<double>::infinity(), kmax = -kmin;
    for (const rm::Mesh::Vertex_index v : mesh.vertices()) {
      ++labels[vsign[v]];
      if (std::isfinite(vK[v])) {  // NaN where the normal vanishes (collapsed edges)
        kmin = std::min(kmin, vK[v]);
        kmax = std::max(kmax, vK[v]);
      }
    }
    std::printf("vertex labels:");
    for (const rm::SurfaceLabel l :
         {rm::SurfaceLabel::Convex, rm::SurfaceLabel::Concave, rm::SurfaceLabel::Saddle,
          rm::SurfaceLabel::Parabolic, rm::SurfaceLabel::Developable, rm::SurfaceLabel::Flat,
          rm::SurfaceLabel::Degenerate})
      std::printf(" %s %ld", rm::to_string(l), labels[l]);
    std::printf("\n");
    std::map<rm::RegionLabel, long> regions;
    for (const rm::Mesh::Face_index f : mesh.faces()) ++regions[fregion[f]];
    const rm::RegionTotals areas = rm::mesh_region_areas(tm);
    const double area[] = {areas.convex,      areas.concave, areas.saddle,
                           areas.developable, areas.flat,    areas.undecided};
    std::printf("face regions:");
    for (int r = 0; r <= static_cast<int>(rm::RegionLabel::Undecided); ++r)
      std::printf(" %s %ld", rm::to_string(static_cast<rm::RegionLabel>(r)),
                  regions[static_cast<rm::RegionLabel>(r)]);
    std::printf("\nregion areas:");
    for (int r = 0; r <= static_cast<int>(rm::RegionLabel::Undecided); ++r)
      std::printf(" %s %.10g", rm::to_string(static_cast<rm::RegionLabel>(r)), area[r]);
    std::printf("\nK range: %.10g %.10g\n", kmin, kmax);

    // 4. The parabolic polylines (chains of mesh edges between faces of opposite K sign).
    std::printf("parabolic polylines: %zu\n", tm.parabolic.size());
    for (std::size_t i = 0; i < tm.parabolic.size(); ++i) {
      const rm::MeshPolyline& pl = tm.parabolic[i];
      double length = 0;
      for (std::size_t k = 0; k + 1 < pl.xyz.size(); ++k)
        length += (pl.xyz[k + 1] - pl.xyz[k]).norm();
      if (pl.closed && pl.xyz.size() > 2) length += (pl.xyz.front() - pl.xyz.back()).norm();
      rm::Vec3 lo = pl.xyz.front(), hi = pl.xyz.front();
      for (const rm::Vec3& p : pl.xyz) {
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
      }
      std::printf(
          "polyline %zu: surface %d, %s, %zu vertices, length %.10g, box %.10g %.10g %.10g %.10g "
          "%.10g "
          "%.10g\n",
          i, pl.surface.front(), pl.closed ? "closed" : "open", pl.xyz.size(), length, lo.x(),
          hi.x(), lo.y(), hi.y(), lo.z(), hi.z());
    }
    return 0;
  } catch (const std::exception& e) {  // regionmill::Error: InputError, NurbsError, ArgumentError
    std::fprintf(stderr, "mesh_from_nurbs: %s\n", e.what());
    return 2;
  }
}
