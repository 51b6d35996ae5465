// `regionmill mesh SURFACE [--chordal T] [--format F] [--faces LIST] [--out DIR]`.
#include "mesh.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <optional>
#include <ostream>
#include <utility>
#include <vector>

#include <regionmill/classification/region_map.h>
#include <regionmill/gouge/gouge_cross_check.h>
#include <regionmill/io/atomic_file.h>
#include <regionmill/io/input_error.h>
#include <regionmill/io/mesh_export.h>
#include <regionmill/io/number_text.h>
#include <regionmill/io/polyline_obj.h>
#include <regionmill/kernel/distance.h>
#include <regionmill/mesh/tessellation.h>
#include "commands.h"

namespace regionmill::cli {
namespace {

bool strictly_inside(const std::vector<Vec2>& poly, const Vec2& p) {
  double size = 0;
  for (const Vec2& q : poly) size = std::max(size, (q - poly[0]).norm());
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Vec2 e = poly[(i + 1) % poly.size()] - poly[i], w = p - poly[i];
    if (e.x() * w.y() - e.y() * w.x() <= 1e-9 * size * e.norm()) return false;
  }
  return true;
}

// Mesh vertices strictly inside certified convex / concave / saddle pieces, and how many
// of them carry another label (0 unless something is wrong: both labels are certified).
std::pair<long, long> label_check(const TaggedMesh& tm, const RegionMap& map) {
  const Mesh& m = tm.mesh;
  const auto vuv = m.property_map<Mesh::Vertex_index, SurfaceUV>("v:uv").first;
  const auto vs = m.property_map<Mesh::Vertex_index, SurfaceLabel>("v:sign").first;
  std::vector<std::vector<Mesh::Vertex_index>> by_surface;
  for (const Mesh::Vertex_index v : m.vertices()) {
    const std::size_t s = static_cast<std::size_t>(vuv[v].surface);
    if (by_surface.size() <= s) by_surface.resize(s + 1);
    by_surface[s].push_back(v);
  }
  long checked = 0, contradictions = 0;
  for (const RegionPiece& p : map.pieces) {
    SurfaceLabel want;
    if (p.label == RegionLabel::Convex)
      want = SurfaceLabel::Convex;
    else if (p.label == RegionLabel::Concave)
      want = SurfaceLabel::Concave;
    else if (p.label == RegionLabel::Saddle)
      want = SurfaceLabel::Saddle;
    else
      continue;
    if (static_cast<std::size_t>(p.surface) >= by_surface.size()) continue;
    Vec2 lo = p.uv[0], hi = p.uv[0];
    for (const Vec2& q : p.uv) {
      lo = lo.cwiseMin(q);
      hi = hi.cwiseMax(q);
    }
    for (const Mesh::Vertex_index v : by_surface[static_cast<std::size_t>(p.surface)]) {
      const Vec2 q(vuv[v].u, vuv[v].v);
      if ((q.array() < lo.array()).any() || (q.array() > hi.array()).any() ||
          !strictly_inside(p.uv, q))
        continue;
      ++checked;
      contradictions += vs[v] != want;
    }
  }
  return {checked, contradictions};
}

// Largest distance from a mesh polyline vertex to the symbolic curves, sign jumps across
// C1 seams included (the mesh's K-sign boundaries contain those too): one-sided Hausdorff,
// vertices only; brute force, fine for the few thousand vertices involved.
double mesh_to_symbolic(const TaggedMesh& tm, const RegionMap& map) {
  double worst = 0;
  for (const MeshPolyline& pl : tm.parabolic) {
    for (const Vec3& p : pl.xyz) {
      double best = std::numeric_limits<double>::infinity();
      for (const ParabolicCurve& c : map.curves) {
        for (std::size_t i = 0; i + 1 < c.xyz.size(); ++i)
          best = std::min(best, point_segment_distance(p, c.xyz[i], c.xyz[i + 1]));
        if (c.closed && c.xyz.size() > 2)
          best = std::min(best, point_segment_distance(p, c.xyz.back(), c.xyz.front()));
      }
      if (std::isfinite(best)) worst = std::max(worst, best);
    }
  }
  return worst;
}

// Region areas per surface of the model: from the mesh faces (a face belongs to the surface
// of its first vertex: faces never span two surfaces) and from the region map's pieces.
std::pair<std::vector<RegionTotals>, std::vector<RegionTotals>> areas_per_surface(
    const TaggedMesh& tm, const RegionMap& map, std::size_t count) {
  std::vector<RegionTotals> mesh(count), symbolic(count);
  const Mesh& m = tm.mesh;
  const auto vuv = m.property_map<Mesh::Vertex_index, SurfaceUV>("v:uv").first;
  const auto reg = m.property_map<Mesh::Face_index, RegionLabel>("f:region").first;
  for (const Mesh::Face_index f : m.faces()) {
    std::array<Vec3, 3> x;
    int surface = -1, k = 0;
    for (const Mesh::Vertex_index v : m.vertices_around_face(m.halfedge(f))) {
      const MeshPoint& p = m.point(v);
      if (k == 0) surface = vuv[v].surface;
      if (k < 3) x[static_cast<std::size_t>(k)] = Vec3(p.x(), p.y(), p.z());
      ++k;
    }
    if (surface < 0 || static_cast<std::size_t>(surface) >= count || k != 3) continue;
    mesh[static_cast<std::size_t>(surface)].add(reg[f],
                                                0.5 * (x[1] - x[0]).cross(x[2] - x[0]).norm());
  }
  for (const RegionPiece& p : map.pieces)
    if (p.surface >= 0 && static_cast<std::size_t>(p.surface) < count)
      symbolic[static_cast<std::size_t>(p.surface)].add(p.label, p.area);
  return {mesh, symbolic};
}

nlohmann::json areas(const RegionTotals& t) {
  return {{"convex", t.convex}, {"concave", t.concave},
          {"saddle", t.saddle}, {"developable", t.developable},
          {"flat", t.flat},     {"undecided", t.undecided},
          {"total", t.total()}};
}

}  // namespace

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
  const LoadedModel loaded = load_model(args);
  const Model& model = loaded.model;
  const TaggedMesh tm = tessellate(model, o);
  RegionMapOptions ro;
  ro.flip_normals = o.flip_normals;
  const RegionMap map = compute_region_map(model, ro);
  const RegionTotals ma = mesh_region_areas(tm);
  const auto [checked, contradictions] = label_check(tm, map);
  const double hausdorff = mesh_to_symbolic(tm, map);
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
  if (const std::string* dir = args.value("--out")) {
    std::error_code ec;
    std::filesystem::create_directories(*dir, ec);
    if (ec) throw InputError(*dir, "", "cannot create the output folder: " + ec.message());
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
    const auto [mesh_by_surface, symbolic_by_surface] =
        areas_per_surface(tm, map, model.surfaces.size());
    nlohmann::json surfaces = nlohmann::json::array();
    for (std::size_t k = 0; k < model.surfaces.size(); ++k)
      surfaces.push_back(
          {{"index", loaded.index[k]},
           {"name", model.surfaces[k].name},
           {"trimmed", !model.surfaces[k].trims.empty()},
           {"areas",
            {{"mesh", areas(mesh_by_surface[k])}, {"symbolic", areas(symbolic_by_surface[k])}}}});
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
        {"areas", {{"mesh", areas(ma)}, {"symbolic", areas(map.totals)}}},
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
    write_mesh_file(*dir + "/" + mesh_name, tm, format);
    write_file_atomically(*dir + "/parabolic.obj", write_parabolic_obj(curves));
    write_file_atomically(*dir + "/mesh.json", j.dump(2) + "\n");
    if (!quiet)
      err << "regionmill: wrote " << *dir << "/" << mesh_name << ", parabolic.obj, mesh.json\n";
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
