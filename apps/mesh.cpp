// `regionmill mesh SURFACE [--chordal T] [--format F] [--faces LIST] [--out DIR]`.
#include "mesh.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <map>
#include <optional>
#include <ostream>
#include <tuple>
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
#include "progress_printer.h"
#include "region_totals_json.h"

namespace regionmill::cli {
namespace {

// The tessellation options and the mesh file's format from the command line.
struct MeshCommand {
  TessellationOptions o;
  MeshFormat format = MeshFormat::Ply;
  std::optional<double> gouge_radius;  ///< --tool-radius, else 2 % of the box diagonal
};

MeshCommand mesh_command(const ParsedArgs& args) {
  MeshCommand m;
  TessellationOptions& o = m.o;
  MeshFormat& format = m.format;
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
  if (const std::string* t = args.value("--tool-radius")) {
    const ParsedDouble d = parse_double(*t);
    if (d.status != NumberStatus::Ok || !(d.value > 0) || !std::isfinite(d.value))
      throw UsageError("--tool-radius must be a positive number (model units), not '" + *t + "'",
                       "mesh");
    m.gouge_radius = d.value;
  }
  o.flip_normals = args.has("--flip-normals");
  return m;
}

// The mesh against the region map: areas, labels at the vertices, the parabolic
// polylines' distance to the symbolic curves, the gouge classification on both.
struct CrossChecks {
  RegionTotals ma;
  long checked = 0, contradictions = 0;
  double hausdorff = 0;
  ParabolicHausdorff ph;
  std::map<std::string, long> polylines_by_kind;
  GougeCrossCheck gc;
};

CrossChecks cross_checks(std::optional<double> gouge_radius, const Model& model,
                         const TaggedMesh& tm, const RegionMap& map, const ProgressFn& fn) {
  CrossChecks c;
  ProgressCounter progress(fn, "cross-checks", 4);
  c.ma = mesh_region_areas(tm);
  const MeshLabelCheck labels = mesh_label_check(tm, map);
  c.checked = labels.checked;
  c.contradictions = labels.contradictions;
  progress.step();
  c.hausdorff = parabolic_vertex_distance(tm, map);
  progress.step();
  // Cross-check (b) proper: sampled along segments, not only at vertices; the symbolic
  // K = 0 curves and the sign jumps across seams (not K = 0) measured apart.
  c.ph = parabolic_hausdorff(tm, map);
  progress.step();
  c.polylines_by_kind = {{"interior", 0}, {"boundary", 0}, {"discontinuity", 0}};
  for (const MeshPolyline& pl : tm.parabolic) ++c.polylines_by_kind[to_string(pl.kind)];
  // Gouge cross-check (c) on mesh vertices (every k-th, at most 4000), at the radius
  // --tool-radius or 2 % of the control-box diagonal.
  const double radius = gouge_radius.value_or(0.02 * model.control_box().diagonal());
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
  c.gc = cross_check_gouge(tm, map, probe, radius);
  progress.step();
  return c;
}

// The mesh's parabolic polylines as the curves parabolic.obj writes, surfaces numbered
// as in the file.
std::vector<ParabolicCurve> parabolic_curves(const TaggedMesh& tm, const LoadedModel& loaded) {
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
  return curves;
}

nlohmann::json mesh_json(const std::string& surface_path, const std::string& mesh_name,
                         MeshFormat format, const TessellationOptions& o, const LoadedModel& loaded,
                         const TaggedMesh& tm, const RegionMap& map, const CrossChecks& c) {
  const Model& model = loaded.model;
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
      {"parabolic_polylines_by_kind", c.polylines_by_kind},
      {"crossings_inserted", tm.stats.crossings},
      {"trimmed_surfaces", tm.stats.trimmed_surfaces},
      {"trim_vertices", tm.stats.trim_vertices},
      {"areas", {{"mesh", region_totals_json(c.ma)}, {"symbolic", region_totals_json(map.totals)}}},
      {"cross_check",
       {{"vertices_in_certified_cells", c.checked},
        {"label_contradictions", c.contradictions},
        {"parabolic_mesh_to_symbolic_max_distance", c.hausdorff},
        {"parabolic_hausdorff",
         {{"mesh_to_symbolic", c.ph.mesh_to_symbolic},
          {"symbolic_to_mesh", c.ph.symbolic_to_mesh},
          {"bound", tm.chordal},
          {"within_bound",
           c.ph.mesh_to_symbolic <= tm.chordal && c.ph.symbolic_to_mesh <= tm.chordal}}},
        {"seam_sign_changes",
         {{"curves", c.ph.discontinuity_curves},
          {"length", c.ph.discontinuity_length},
          {"symbolic_to_mesh_max_distance", c.ph.discontinuity_to_mesh}}},
        {"gouge",
         {{"radius", c.gc.radius},
          {"points", c.gc.points},
          {"agree", c.gc.agree},
          {"disagree", c.gc.disagree},
          {"band", c.gc.band},
          {"band_mesh_to_symbolic", c.gc.mesh_to_symbolic},
          {"band_symbolic_to_mesh", c.gc.symbolic_to_mesh},
          {"disagreements_outside_band", c.gc.outside_band},
          {"symbolic_undecided", c.gc.symbolic_undecided}}}}},
      {"timing",
       {{"tessellation_seconds", tm.stats.seconds}, {"region_map_seconds", map.stats.seconds}}},
      {"surface_count", loaded.file_count},
      {"surfaces", surfaces}};
  if (loaded.selection) j["faces"] = *loaded.selection;
  return j;
}

void print_summary(std::ostream& out, const std::string& surface_path, const LoadedModel& loaded,
                   const TaggedMesh& tm, const RegionMap& map, const CrossChecks& c) {
  const Model& model = loaded.model;
  out << surface_path << ": " << model.surfaces.size() << " surfaces";
  if (loaded.selection)
    out << " (faces " << *loaded.selection << " of " << loaded.file_count << ")";
  if (tm.stats.trimmed_surfaces > 0) out << ", " << tm.stats.trimmed_surfaces << " trimmed";
  out << ", " << tm.mesh.number_of_vertices() << " vertices, " << tm.mesh.number_of_faces()
      << " faces, chordal " << tm.chordal << ", " << tm.parabolic.size()
      << " parabolic polylines\n";
  out << "  mesh areas: convex " << c.ma.convex << ", concave " << c.ma.concave << ", saddle "
      << c.ma.saddle << "; symbolic: convex " << map.totals.convex << ", concave "
      << map.totals.concave << ", saddle " << map.totals.saddle << "\n";
  out << "  cross-check: " << c.checked << " vertices in certified cells, " << c.contradictions
      << " contradictions; parabolic mesh-to-symbolic distance " << c.hausdorff << "\n";
  out << "  parabolic Hausdorff (sampled): mesh to symbolic " << c.ph.mesh_to_symbolic
      << ", symbolic K = 0 to mesh " << c.ph.symbolic_to_mesh << " (bound " << tm.chordal << "); "
      << c.ph.discontinuity_curves << " seam sign changes, " << c.ph.discontinuity_to_mesh
      << " from the mesh polylines\n";
  out << "  gouge (r = " << c.gc.radius
      << "): AABB on the mesh polylines vs symbolic on the region "
      << "map, " << c.gc.agree << " of " << c.gc.points << " points agree, " << c.gc.disagree
      << " disagree (" << c.gc.outside_band << " outside the band " << c.gc.band << ")\n";
}

}  // namespace

int run_mesh(const ParsedArgs& args, std::ostream& out, std::ostream& err) {
  const std::string& surface_path = args.positionals.at(0);
  MeshCommand cmd = mesh_command(args);
  const bool quiet = args.has("--quiet");
  ProgressPrinter progress(err);
  if (!quiet) cmd.o.progress = progress.fn();
  const TessellationOptions& o = cmd.o;
  const MeshFormat format = cmd.format;
  // --faces: only the selected faces are meshed; every surface index written is the face's
  // index in the file.
  // The output folder is checked and locked before any work. Every format's mesh file is
  // of the family: a run in another format removes the earlier one.
  std::optional<DocumentSet> documents;
  if (const std::string* dir = args.value("--out"))
    documents.emplace(*dir, std::vector<std::string>{"mesh.ply", "mesh.off", "mesh.obj",
                                                     "parabolic.obj", "mesh.json"});
  const LoadedModel loaded = load_model(args);  // names its own phase, with the file
  const Model& model = loaded.model;
  const TaggedMesh tm = [&] {
    const Phase phase("the mesh");
    return tessellate(model, o);
  }();
  RegionMapOptions ro;
  ro.flip_normals = o.flip_normals;
  ro.progress = o.progress;
  const RegionMap map = [&] {
    const Phase phase("the region map");
    return compute_region_map(model, ro);
  }();
  Phase checking("the cross-checks");
  const CrossChecks checks = cross_checks(cmd.gouge_radius, model, tm, map, o.progress);
  if (documents) {
    const Phase phase("the documents");
    const std::vector<ParabolicCurve> curves = parabolic_curves(tm, loaded);
    const std::string mesh_name = std::string("mesh.") + file_extension(format);
    const nlohmann::json j = mesh_json(surface_path, mesh_name, format, o, loaded, tm, map, checks);
    documents->write(mesh_name, write_mesh(tm, format));
    documents->write("parabolic.obj", write_parabolic_obj(curves));
    documents->write("mesh.json", j.dump(2) + "\n");
    documents->commit();
    if (!quiet)
      err << "regionmill: wrote " << documents->dir() << "/" << mesh_name
          << ", parabolic.obj, mesh.json\n";
    return 0;
  }
  print_summary(out, surface_path, loaded, tm, map, checks);
  return 0;
}

}  // namespace regionmill::cli
