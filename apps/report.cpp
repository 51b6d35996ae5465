// `regionmill report SURFACE [--tool-radius R --scallop H] --out DIR`: parse, compute
// with the same library calls as classify / mesh / mill, write one report.html.
#include "report.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <ostream>

#include <regionmill/classification/region_map.h>
#include <regionmill/gouge/gouge_cross_check.h>
#include <regionmill/io/classification_json.h>
#include <regionmill/io/document_set.h>
#include <regionmill/io/input_error.h>
#include <regionmill/io/mill_job.h>
#include <regionmill/io/number_text.h>
#include <regionmill/io/regions_svg.h>
#include <regionmill/io/report_html.h>
#include <regionmill/io/toolpath_json.h>
#include <regionmill/io/toolpath_svg.h>
#include <regionmill/mesh/tessellation.h>
#include <regionmill/toolpath/toolpath_planner.h>
#include "commands.h"
#include "phase.h"
#include "progress_printer.h"
#include "region_totals_json.h"

namespace regionmill::cli {
namespace {

/// The 3-D views draw every face: coarser meshes are asked for until there are at most
/// this many (each face is drawn once per view).
constexpr std::size_t kMaxViewFaces = 30000;

double number_option(const ParsedArgs& args, const char* option, double lo, double hi,
                     double fallback, const char* what) {
  const std::string* t = args.value(option);
  if (!t) return fallback;
  const ParsedDouble d = parse_double(*t);
  if (d.status != NumberStatus::Ok || !(d.value >= lo && d.value <= hi))
    throw UsageError(std::string(option) + " must be " + what + ", not '" + *t + "'", "report");
  return d.value;
}

double positive_option(const ParsedArgs& args, const char* option) {
  const std::string* t = args.value(option);
  const ParsedDouble d = parse_double(*t);
  if (d.status != NumberStatus::Ok || !(d.value > 0) || !std::isfinite(d.value))
    throw UsageError(
        std::string(option) + " must be a positive number (model units), not '" + *t + "'",
        "report");
  return d.value;
}

}  // namespace

bool report_requested(const ParsedArgs& args, const char* command) {
  if (!args.has("--report")) return false;
  if (!args.value("--out"))
    throw UsageError(
        "--report needs --out DIR (report.html is written there with the other outputs)", command);
  return true;
}

int run_report(const ParsedArgs& args, std::ostream& out, std::ostream& err) {
  const std::string* dir = args.value("--out");
  if (!dir) throw UsageError("--out DIR is required (report.html is written there)", "report");
  RegionMapOptions ro;
  ro.tolerance = number_option(args, "--tolerance", 1e-9, 0.1, ro.tolerance,
                               "a number in [1e-9, 0.1] (relative to each Bezier patch)");
  ro.flip_normals = args.has("--flip-normals");
  TessellationOptions to;
  to.chordal_relative = number_option(args, "--chordal", 1e-4, 0.1, 5e-3,
                                      "a number in [1e-4, 0.1] (relative to the box diagonal)");
  to.flip_normals = ro.flip_normals;
  const bool mill = args.value("--tool-radius") || args.value("--scallop");
  MillOptions mo;
  if (mill) {
    if (!args.value("--tool-radius") || !args.value("--scallop"))
      throw UsageError("--tool-radius and --scallop go together (the toolpath needs both)",
                       "report");
    // As `mill` with only these options given (apps/mill.cpp).
    mo.tool_radius = positive_option(args, "--tool-radius");
    mo.ball_radius = mo.tool_radius;
    mo.scallop = positive_option(args, "--scallop");
    mo.chordal = 0.1 * mo.scallop;
    mo.region_tolerance = ro.tolerance;
    mo.flip_normals = ro.flip_normals;
    check_mill_options(mo);
  }
  const bool quiet = args.has("--quiet");
  const std::string& surface_path = args.positionals.at(0);
  ProgressPrinter progress(err);
  if (!quiet) ro.progress = to.progress = mo.progress = progress.fn();

  // The output folder is checked and locked before any work.
  DocumentSet documents(*dir, {"report.html"});
  const LoadedModel m = load_model(args);  // names its own phase, with the file
  const Model& model = m.model;
  if (!quiet) err << "report: classifying " << model.surfaces.size() << " surface(s)\n";
  const Phase phase("the region map");
  const RegionMap map = compute_region_map(model, ro);
  ReportDocuments docs = report_documents(
      m, surface_path, ro.flip_normals,
      write_classification_json(model, map, classification_info(m, surface_path, ro)),
      write_regions_svg(model, map, regions_svg_options(m, surface_path)), "regionmill report");

  // The 3-D views: the tagged mesh, coloured by f:region, with the region map's curves.
  if (!quiet) err << "report: meshing for the 3-D views\n";
  const Phase mesh_phase("the mesh");
  TaggedMesh tm = tessellate(model, to);
  for (int k = 0; k < 4 && tm.mesh.number_of_faces() > kMaxViewFaces; ++k) {
    to.chordal_relative *= 2;
    tm = tessellate(model, to);
  }
  {
    const ParabolicHausdorff ph = parabolic_hausdorff(tm, map);
    const nlohmann::ordered_json j = {
        {"surface_file", surface_path},
        {"chordal", tm.chordal},
        {"chordal_relative", to.chordal_relative},
        {"vertices", tm.mesh.number_of_vertices()},
        {"faces", tm.mesh.number_of_faces()},
        {"parabolic_polylines", tm.parabolic.size()},
        {"crossings_inserted", tm.stats.crossings},
        {"areas",
         {{"mesh", region_totals_json(mesh_region_areas(tm))},
          {"symbolic", region_totals_json(map.totals)}}},
        {"cross_check",
         {{"parabolic_hausdorff",
           {{"mesh_to_symbolic", ph.mesh_to_symbolic},
            {"symbolic_to_mesh", ph.symbolic_to_mesh},
            {"bound", tm.chordal},
            {"within_bound",
             ph.mesh_to_symbolic <= tm.chordal && ph.symbolic_to_mesh <= tm.chordal}}}}},
        {"timing", {{"tessellation_seconds", tm.stats.seconds}}}};
    docs.mesh_json = j.dump(1) + "\n";
    const auto region = tm.mesh.property_map<Mesh::Face_index, RegionLabel>("f:region").first;
    std::vector<MeshViewTriangle> triangles;
    triangles.reserve(tm.mesh.number_of_faces());
    for (const Mesh::Face_index f : tm.mesh.faces()) {
      MeshViewTriangle t;
      int i = 0;
      for (const Mesh::Vertex_index v : tm.mesh.vertices_around_face(tm.mesh.halfedge(f))) {
        if (i == 3) break;
        const MeshPoint& p = tm.mesh.point(v);
        t.p[static_cast<std::size_t>(i++)] = Vec3(p.x(), p.y(), p.z());
      }
      if (i != 3) continue;
      t.colour = region_colour(region[f]);
      triangles.push_back(std::move(t));
    }
    std::vector<std::vector<Vec3>> curves;
    for (const ParabolicCurve& c : map.curves) {
      curves.push_back(c.xyz);
      if (c.closed && c.xyz.size() > 2) curves.back().push_back(c.xyz.front());
    }
    MeshViewOptions vo;
    vo.title = "Mesh coloured by region (" + std::to_string(triangles.size()) +
               " faces), parabolic curves in black";
    for (const RegionLabel l :
         {RegionLabel::Convex, RegionLabel::Concave, RegionLabel::Saddle, RegionLabel::Developable,
          RegionLabel::Flat, RegionLabel::Undecided})
      vo.legend.emplace_back(region_colour(l), to_string(l));
    vo.legend.emplace_back("#111111", "parabolic curve");
    docs.mesh_svg = write_mesh_view_svg(triangles, curves, vo);
  }

  if (mill) {
    if (!quiet) err << "report: planning the toolpath\n";
    const Phase toolpath_phase("the toolpath");
    // As `mill` plans it: the tool side found (auto), or flipped with --flip-normals.
    MillJobOptions jo;
    jo.plan = mo;
    jo.source = surface_path;
    jo.orientation = ro.flip_normals ? Orientation::Flip : Orientation::Auto;
    jo.documents = false;
    const MillJob j = run_mill_job(m, jo);
    docs.toolpath_json =
        write_toolpath_json(j.result, {surface_path, m.index, mo, jo.orientation, j.sides});
    docs.toolpath_svg = toolpath_svg_text(m, j.result);
  }
  // Everything is generated before anything is written: a failure leaves no report.
  const Phase report_phase("the report");
  const std::string html = write_report_html(docs);
  documents.write("report.html", html);
  documents.commit();
  const std::string path = documents.path("report.html");
  out << "wrote " << path << " (" << html.size() << " bytes): " << model.surfaces.size()
      << " surface(s), " << map.curves.size() << " parabolic curves, " << map.stats.undecided
      << " undecided cells" << (mill ? ", toolpath" : "") << "\n";
  return 0;
}

}  // namespace regionmill::cli
