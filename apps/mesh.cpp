// `regionmill mesh SURFACE [--chordal T] [--format F] [--faces LIST] [--out DIR]`.
#include "mesh.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <map>
#include <optional>
#include <ostream>
#include <vector>

#include <regionmill/classification/region_map.h>
#include <regionmill/gouge/gouge_cross_check.h>
#include <regionmill/io/document_set.h>
#include <regionmill/io/input_error.h>
#include <regionmill/io/mesh_export.h>
#include <regionmill/io/number_text.h>
#include <regionmill/io/polyline_obj.h>
#include <regionmill/mesh/tessellation.h>
#include "commands.h"
#include "phase.h"
#include "region_totals_json.h"

namespace regionmill::cli {

int run_mesh(const ParsedArgs& args, std::ostream& out, std::ostream& err) {
  const std::string& surface_path = args.positionals.at(0);
  TessellationOptions o;
  if (const std::string* t = args.value("--chordal")) {
    const ParsedDouble d = parse_double(*t);
    if (d.status != NumberStatus::Ok || !(d.value >= 1e-7 && d.value <= 0.1))
      throw UsageError(
          "--chordal must be a number in [1e-7, 0.1] (relative to the model's box diagonal), not "
          "'" +
              *t + "'",
          "mesh");
    o.chordal_relative = d.value;
  }
  MeshFormat format = MeshFormat::Ply;
  if (const std::string* f = args.value("--format")) {
    const std::optional<MeshFormat> parsed = parse_mesh_format(*f);
    if (!parsed)
      throw UsageError(
          std::string("--format must be one of ") + mesh_format_names() + ", not '" + *f + "'",
          "mesh");
    format = *parsed;
    // Only --out writes files; a silently ignored --format would hide a mistake.
    if (!args.value("--out")) throw UsageError("--format needs --out DIR", "mesh");
  }
  o.flip_normals = args.has("--flip-normals");
  const bool quiet = args.has("--quiet");
  // --faces: only the selected faces are meshed; every surface index written is the face's
  // index in the file.
  // The output folder is checked and locked before any work. Every format's mesh file is
  // of the family: a run in another format removes the earlier one.
  std::optional<DocumentSet> documents;
  if (const std::string* dir = args.value("--out"))
    documents.emplace(*dir, std::vector<std::string>{"mesh.ply", "mesh.off", "mesh.obj",
                                                     "parabolic.obj", "mesh.json"});
  const LoadedModel loaded = [&] {
    const Phase phase("reading the surface file");
    return load_model(args);
  }();
  const Model& model = loaded.model;
  const TaggedMesh tm = [&] {
    const Phase phase("the mesh");
    return tessellate(model, o);
  }();
  RegionMapOptions ro;
  ro.flip_normals = o.flip_normals;
  const RegionMap map = [&] {
    const Phase phase("the region map");
    return compute_region_map(model, ro);
  }();
  Phase checks("the cross-checks");
  const RegionTotals ma = mesh_region_areas(tm);
  const auto [checked, contradictions] = mesh_label_check(tm, map);
  const double hausdorff = parabolic_vertex_distance(tm, map);
  // Cross-check (b) proper: sampled along segments, not only at vertices; the symbolic
  // K = 0 curves and the sign jumps across seams (not K = 0) measured apart.
  const ParabolicHausdorff ph = parabolic_hausdorff(tm, map);
  std::map<std::string, long> polylines_by_kind{
      {"interior", 0}, {"boundary", 0}, {"discontinuity", 0}};
  for (const MeshPolyline& pl : tm.parabolic) ++polylines_by_kind[to_string(pl.kind)];
  // Gouge cross-check (c) on mesh vertices (every k-th, at most 4000), at the radius
  // --tool-radius or 2 % of the control-box diagonal.
  double radius = 0.02 * model.control_box().diagonal();
  if (const std::string* t = args.value("--tool-radius")) {
    const ParsedDouble d = parse_double(*t);
    if (d.status != NumberStatus::Ok || !(d.value > 0))
      throw UsageError("--tool-radius must be a positive number (model units), not '" + *t + "'",
                       "mesh");
    radius = d.value;
  }
  std::vector<Vec3> probe;
  {
    const std::size_t n = tm.mesh.number_of_vertices(), step = std::max<std::size_t>(1, n / 4000);
    std::size_t k = 0;
    for (const Mesh::Vertex_index v : tm.mesh.vertices())
      if (k++ % step == 0) {
        const MeshPoint& p = tm.mesh.point(v);
        probe.emplace_back(p.x(), p.y(), p.z());
      }
  }
  const GougeCrossCheck gc = cross_check_gouge(tm, map, probe, radius);
  if (documents) {
    const Phase phase("the documents");
    std::vector<ParabolicCurve> curves;
    for (const MeshPolyline& pl : tm.parabolic) {
      ParabolicCurve c;
      c.kind = pl.kind;
      for (const int si : pl.surface)
        c.surface.push_back(si >= 0 ? static_cast<int>(loaded.index[static_cast<std::size_t>(si)])
                                    : si);
      c.uv = pl.uv;
      c.xyz = pl.xyz;
      c.closed = pl.closed;
      for (std::size_t i = 0; i + 1 < pl.xyz.size(); ++i)
        c.length += (pl.xyz[i + 1] - pl.xyz[i]).norm();
      if (pl.closed && pl.xyz.size() > 2) c.length += (pl.xyz.front() - pl.xyz.back()).norm();
      curves.push_back(std::move(c));
    }
    const std::string mesh_name = std::string("mesh.") + file_extension(format);
    const std::vector<RegionTotals> mesh_by_surface =
        mesh_region_areas_by_surface(tm, model.surfaces.size());
    const std::vector<RegionTotals>& symbolic_by_surface = map.per_surface;
    nlohmann::json surfaces = nlohmann::json::array();
    for (std::size_t k = 0; k < model.surfaces.size(); ++k)
      surfaces.push_back({{"index", loaded.index[k]},
                          {"name", model.surfaces[k].name},
                          {"trimmed", !model.surfaces[k].trims.empty()},
                          {"areas",
                           {{"mesh", region_totals_json(mesh_by_surface[k])},
                            {"symbolic", region_totals_json(symbolic_by_surface[k])}}}});
    nlohmann::json j = {
        {"surface_file", surface_path},
        {"mesh_file", mesh_name},
        {"mesh_format", to_string(format)},
        {"chordal", tm.chordal},
        {"chordal_relative", o.chordal_relative},
        {"vertices", tm.mesh.number_of_vertices()},
        {"faces", tm.mesh.number_of_faces()},
        {"parabolic_polylines", tm.parabolic.size()},
        {"parabolic_polylines_by_kind", polylines_by_kind},
        {"crossings_inserted", tm.stats.crossings},
        {"trimmed_surfaces", tm.stats.trimmed_surfaces},
        {"trim_vertices", tm.stats.trim_vertices},
        {"areas", {{"mesh", region_totals_json(ma)}, {"symbolic", region_totals_json(map.totals)}}},
        {"cross_check",
         {{"vertices_in_certified_cells", checked},
          {"label_contradictions", contradictions},
          {"parabolic_mesh_to_symbolic_max_distance", hausdorff},
          {"parabolic_hausdorff",
           {{"mesh_to_symbolic", ph.mesh_to_symbolic},
            {"symbolic_to_mesh", ph.symbolic_to_mesh},
            {"bound", tm.chordal},
            {"within_bound",
             ph.mesh_to_symbolic <= tm.chordal && ph.symbolic_to_mesh <= tm.chordal}}},
          {"seam_sign_changes",
           {{"curves", ph.discontinuity_curves},
            {"length", ph.discontinuity_length},
            {"symbolic_to_mesh_max_distance", ph.discontinuity_to_mesh}}},
          {"gouge",
           {{"radius", gc.radius},
            {"points", gc.points},
            {"agree", gc.agree},
            {"disagree", gc.disagree},
            {"band", gc.band},
            {"band_mesh_to_symbolic", gc.mesh_to_symbolic},
            {"band_symbolic_to_mesh", gc.symbolic_to_mesh},
            {"disagreements_outside_band", gc.outside_band},
            {"symbolic_undecided", gc.symbolic_undecided}}}}},
        {"timing",
         {{"tessellation_seconds", tm.stats.seconds}, {"region_map_seconds", map.stats.seconds}}},
        {"surface_count", loaded.file_count},
        {"surfaces", surfaces}};
    if (loaded.selection) j["faces"] = *loaded.selection;
    documents->write(mesh_name, write_mesh(tm, format));
    documents->write("parabolic.obj", write_parabolic_obj(curves));
    documents->write("mesh.json", j.dump(2) + "\n");
    documents->commit();
    if (!quiet)
      err << "regionmill: wrote " << documents->dir() << "/" << mesh_name
          << ", parabolic.obj, mesh.json\n";
    return 0;
  }
  out << surface_path << ": " << model.surfaces.size() << " surfaces";
  if (loaded.selection)
    out << " (faces " << *loaded.selection << " of " << loaded.file_count << ")";
  if (tm.stats.trimmed_surfaces > 0) out << ", " << tm.stats.trimmed_surfaces << " trimmed";
  out << ", " << tm.mesh.number_of_vertices() << " vertices, " << tm.mesh.number_of_faces()
      << " faces, chordal " << tm.chordal << ", " << tm.parabolic.size()
      << " parabolic polylines\n";
  out << "  mesh areas: convex " << ma.convex << ", concave " << ma.concave << ", saddle "
      << ma.saddle << "; symbolic: convex " << map.totals.convex << ", concave "
      << map.totals.concave << ", saddle " << map.totals.saddle << "\n";
  out << "  cross-check: " << checked << " vertices in certified cells, " << contradictions
      << " contradictions; parabolic mesh-to-symbolic distance " << hausdorff << "\n";
  out << "  parabolic Hausdorff (sampled): mesh to symbolic " << ph.mesh_to_symbolic
      << ", symbolic K = 0 to mesh " << ph.symbolic_to_mesh << " (bound " << tm.chordal << "); "
      << ph.discontinuity_curves << " seam sign changes, " << ph.discontinuity_to_mesh
      << " from the mesh polylines\n";
  out << "  gouge (r = " << gc.radius << "): AABB on the mesh polylines vs symbolic on the region "
      << "map, " << gc.agree << " of " << gc.points << " points agree, " << gc.disagree
      << " disagree (" << gc.outside_band << " outside the band " << gc.band << ")\n";
  return 0;
}

}  // namespace regionmill::cli
