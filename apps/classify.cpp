// `regionmill classify SURFACE --points CSV` (certified point labels) and
// `regionmill classify SURFACE [--tolerance T] [--faces LIST] [--out DIR [--report]]`
// (the region map).
#include <memory>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include <cstdio>

#include <regionmill/classification/analytic_label.h>
#include <regionmill/classification/point_classifier.h>
#include <regionmill/classification/region_map.h>
#include <regionmill/io/cad_reader.h>
#include <regionmill/io/classification_json.h>
#include <regionmill/io/document_set.h>
#include <regionmill/io/input_error.h>
#include <regionmill/io/number_text.h>
#include <regionmill/io/points_csv.h>
#include <regionmill/io/polyline_obj.h>
#include <regionmill/io/regions_svg.h>
#include <regionmill/io/report_html.h>
#include <regionmill/io/surface_reader.h>
#include "commands.h"
#include "phase.h"
#include "progress_printer.h"
#include "report.h"

namespace regionmill::cli {

namespace {

/// The domain in the parameters the rows are given in: OCCT's for a CAD face (the face's
/// map is exact at the domain's ends), the model's otherwise.
std::string domain_text(const NurbsSurface& s, const CadFace* f) {
  double u0 = s.knots_u().front(), u1 = s.knots_u().back();
  double v0 = s.knots_v().front(), v1 = s.knots_v().back();
  if (f) {
    u0 = f->u.to_occt(u0), u1 = f->u.to_occt(u1);
    v0 = f->v.to_occt(v0), v1 = f->v.to_occt(v1);
  }
  return "[" + format_double(u0) + ", " + format_double(u1) + "] x [" + format_double(v0) + ", " +
         format_double(v1) + "]";
}

/// A row's (u, v) in the model's parameters: a CAD face's rows are OCCT's (u, v) of the
/// face, mapped through its ParameterMap (the identity on B-spline faces; on a face
/// converted from an analytic surface, OCCT's angle to the rational parameter).
Vec2 model_uv(const ParamPoint& p, const std::vector<CadFace>& cad) {
  if (cad.empty()) return Vec2(p.u, p.v);
  const CadFace& f = cad[static_cast<std::size_t>(p.surface)];
  return Vec2(f.u.to_model(p.u), f.v.to_model(p.v));
}

/// Every point must name an existing surface and lie in its domain; checked for
/// all rows before any output so that a bad row never leaves a partial CSV.
void check_points(const std::vector<ParamPoint>& points, const Model& model,
                  const std::vector<CadFace>& cad, const std::string& csv_path,
                  const std::string& surface_path) {
  const std::size_t n = model.surfaces.size();
  for (const ParamPoint& p : points) {
    const std::string place = line_place(p.line);
    if (static_cast<std::size_t>(p.surface) >= n)
      throw InputError(csv_path, place,
                       "surface " + std::to_string(p.surface) + " does not exist (" + surface_path +
                           " has " + std::to_string(n) +
                           (n == 1 ? " surface, index 0)"
                                   : " surfaces, indices 0.." + std::to_string(n - 1) + ")"));
    const ModelSurface& ms = model.surfaces[static_cast<std::size_t>(p.surface)];
    const Vec2 uv = model_uv(p, cad);
    if (!ms.surface.contains(uv.x(), uv.y()))
      throw InputError(
          csv_path, place,
          "(u, v) = (" + format_double(p.u) + ", " + format_double(p.v) +
              ") is outside the domain " +
              domain_text(ms.surface,
                          cad.empty() ? nullptr : &cad[static_cast<std::size_t>(p.surface)]) +
              " of surface " + std::to_string(p.surface) + " (\"" + ms.name + "\")");
  }
}

std::string fixed(double x, int digits) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", digits, x);
  return b;
}

/// `classify SURFACE [--tolerance T] [--faces LIST] [--out DIR [--report]]`: the region
/// map of the file's surfaces, or of the faces --faces selects; every surface index
/// written (classification.json, regions.svg) is the face's index in the file.
int run_region_map(const ParsedArgs& args, std::ostream& out, std::ostream& err) {
  const std::string& surface_path = args.positionals.at(0);
  RegionMapOptions o;
  if (const std::string* t = args.value("--tolerance")) {
    const ParsedDouble d = parse_double(*t);
    if (d.status != NumberStatus::Ok || !(d.value >= 1e-9 && d.value <= 0.1))
      throw UsageError(
          "--tolerance must be a number in [1e-9, 0.1] (relative to each Bezier patch), not '" +
              *t + "'",
          "classify");
    o.tolerance = d.value;
  }
  o.flip_normals = args.has("--flip-normals");
  const bool quiet = args.has("--quiet");
  const bool report = report_requested(args, "classify");
  // The output folder is checked and locked before any work.
  std::optional<DocumentSet> documents;
  if (const std::string* dir = args.value("--out"))
    documents.emplace(*dir, std::vector<std::string>{"classification.json", "regions.svg",
                                                     "parabolic.obj", "report.html"});
  const LoadedModel m = load_model(args);  // names its own phase, with the file
  const Model& model = m.model;
  long patches = 0;
  for (const ModelSurface& s : model.surfaces) patches += s.surface.patch_count();
  ProgressPrinter progress(err);
  if (!quiet) {
    err << "regionmill: classifying " << model.surfaces.size() << " surfaces (" << patches
        << " Bezier patches) at tolerance " << o.tolerance << "\n";
    o.progress = progress.fn();
  }
  const RegionMap map = [&] {
    const Phase phase("the region map");
    return compute_region_map(model, o);
  }();
  if (documents) {
    // Everything is generated before anything is written; the documents replace the old
    // ones all at once (io/document_set.h).
    const Phase phase("the documents");
    const std::string classification =
        write_classification_json(model, map, classification_info(m, surface_path, o));
    const std::string svg = write_regions_svg(model, map, regions_svg_options(m, surface_path));
    const std::string obj = write_parabolic_obj(map.curves);
    // report.html is made from these very documents (nothing is computed again).
    const std::string html =
        report ? write_report_html(report_documents(m, surface_path, o.flip_normals, classification,
                                                    svg, "regionmill classify --report"))
               : std::string();
    documents->write("classification.json", classification);
    documents->write("regions.svg", svg);
    documents->write("parabolic.obj", obj);
    if (report) documents->write("report.html", html);
    documents->commit();
    if (!quiet)
      err << "regionmill: wrote " << documents->dir()
          << "/classification.json, regions.svg, parabolic.obj" << (report ? ", report.html" : "")
          << " (" << fixed(map.stats.seconds, 3) << " s)\n";
    return 0;
  }
  const RegionTotals& t = map.totals;
  const double total = t.total();
  auto line = [&](const char* name, double a) {
    out << "  " << name << std::string(12 - std::string(name).size(), ' ') << fixed(a, 6) << "  ("
        << fixed(100 * a / total, 3) << " %)\n";
  };
  out << surface_path << ": " << model.surfaces.size() << " surfaces";
  if (m.selection) out << " (faces " << *m.selection << " of " << m.file_count << ")";
  out << ", area " << fixed(total, 6) << " " << model.units << "^2, tolerance " << o.tolerance
      << "\n";
  line("convex", t.convex);
  line("concave", t.concave);
  line("saddle", t.saddle);
  line("developable", t.developable);
  line("flat", t.flat);
  line("undecided", t.undecided);
  long closed = 0;
  for (const ParabolicCurve& c : map.curves) closed += c.closed;
  out << "  parabolic curves: " << map.curves.size() << " (" << closed
      << " closed); singular points: " << map.singular_points.size() << "\n";
  out << "  cells: " << map.stats.cells << " (" << map.stats.interval << " interval, "
      << map.stats.exact << " exact, " << map.stats.undecided
      << " undecided), curve strips: " << map.stats.strips << ", " << fixed(map.stats.seconds, 3)
      << " s\n";
  if (map.stats.analytic_surfaces > 0)
    out << "  analytic faces: " << map.stats.analytic_surfaces << " of " << model.surfaces.size()
        << " labelled from their closed form (" << map.stats.analytic_patches << " patches)\n";
  return 0;
}

}  // namespace

int run_classify(const ParsedArgs& args, std::ostream& out, std::ostream& err) {
  const std::string* csv_path = args.value("--points");
  if (!csv_path) return run_region_map(args, out, err);
  if (args.value("--out") || args.value("--tolerance") || args.has("--report"))
    throw UsageError(
        "--points writes CSV on standard output; --out, --tolerance and --report belong to the "
        "region map",
        "classify");
  const std::string& surface_path = args.positionals.at(0);
  // CAD files: the rows are in OCCT's parameters of the faces (see model_uv).
  const CadModel file = read_surface_file(surface_path);
  const Model& model = file.model;
  const std::vector<CadFace>& cad = file.faces;
  const std::vector<ParamPoint> points = read_points_csv(*csv_path);
  check_points(points, model, cad, *csv_path, surface_path);

  const bool flip_all = args.has("--flip-normals");
  // One classifier per surface, built when first needed: it caches patch shapes.
  std::vector<std::unique_ptr<PointClassifier>> classifiers(model.surfaces.size());
  std::vector<ClassifiedPoint> rows;
  rows.reserve(points.size());
  std::size_t interval = 0, exact = 0, analytic = 0;
  for (const ParamPoint& p : points) {
    const ModelSurface& ms = model.surfaces[static_cast<std::size_t>(p.surface)];
    const bool flip = ms.flip_normal != flip_all;
    const Vec2 uv = model_uv(p, cad);
    // An analytic face's closed form decides its points, except within a few ulps of
    // where K or n vanishes: those go to its B-spline's classifier.
    std::optional<PointLabel> al;
    if (ms.analytic && ms.surface.contains(uv.x(), uv.y()))
      al = analytic_point_label(*ms.analytic, flip, uv.x(), uv.y());
    if (!al) {
      std::unique_ptr<PointClassifier>& c = classifiers[static_cast<std::size_t>(p.surface)];
      if (!c) c = std::make_unique<PointClassifier>(ms.surface, flip);
      al = c->classify(uv.x(), uv.y());
    }
    const PointLabel& l = *al;
    const std::string cert = contract_name(l.certificate);
    (cert == "exact" ? exact : cert == "analytic" ? analytic : interval) += 1;
    // The row echoes the (u, v) as given.
    rows.push_back(
        {p.surface, p.u, p.v, ms.surface.evaluate(uv.x(), uv.y()), l.K, to_string(l.label), cert});
  }
  out << write_classified_csv(rows);
  if (!args.has("--quiet"))
    err << "regionmill: classified " << rows.size() << (rows.size() == 1 ? " point" : " points")
        << " (certificates: " << interval << " interval, " << exact << " exact"
        << (analytic ? ", " + std::to_string(analytic) + " analytic" : std::string()) << ")\n";
  return 0;
}

}  // namespace regionmill::cli
