// `regionmill classify SURFACE --points CSV`
#include <charconv>
#include <memory>
#include <ostream>
#include <vector>

#include "algorithms/point_classifier.h"
#include "apps/commands.h"
#include "io/input_error.h"
#include "io/points_csv.h"
#include "io/surface_reader.h"

namespace regionmill::cli {

namespace {

/// Shortest text that reads back to x: messages should show what the user wrote.
std::string shortest(double x) {
  char buf[64];
  const std::to_chars_result r = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, r.ptr);
}

std::string domain_text(const NurbsSurface& s) {
  return "[" + shortest(s.knots_u().front()) + ", " + shortest(s.knots_u().back()) + "] x [" +
         shortest(s.knots_v().front()) + ", " + shortest(s.knots_v().back()) + "]";
}

/// Every point must name an existing surface and lie in its domain; checked for
/// all rows before any output so that a bad row never leaves a partial CSV.
void check_points(const std::vector<ParamPoint>& points, const Model& model,
                  const std::string& csv_path, const std::string& surface_path) {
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
    if (!ms.surface.contains(p.u, p.v))
      throw InputError(csv_path, place,
                       "(u, v) = (" + shortest(p.u) + ", " + shortest(p.v) +
                           ") is outside the domain " + domain_text(ms.surface) + " of surface " +
                           std::to_string(p.surface) + " (\"" + ms.name + "\")");
  }
}

}  // namespace

int run_classify(const ParsedArgs& args, std::ostream& out, std::ostream& err) {
  const std::string* csv_path = args.value("--points");
  // Classifying a whole surface into a region map needs no point list; until that
  // mode exists, --points is what makes a classify request complete.
  if (!csv_path)
    throw UsageError("classify needs --points CSV (the parameter points to classify)", "classify");
  const std::string& surface_path = args.positionals.at(0);
  const Model model = read_model(surface_path);
  const std::vector<ParamPoint> points = read_points_csv(*csv_path);
  check_points(points, model, *csv_path, surface_path);

  const bool flip_all = args.has("--flip-normals");
  // One classifier per surface, built when first needed: it caches patch shapes.
  std::vector<std::unique_ptr<PointClassifier>> classifiers(model.surfaces.size());
  std::vector<ClassifiedPoint> rows;
  rows.reserve(points.size());
  std::size_t interval = 0, exact = 0;
  for (const ParamPoint& p : points) {
    const ModelSurface& ms = model.surfaces[static_cast<std::size_t>(p.surface)];
    std::unique_ptr<PointClassifier>& c = classifiers[static_cast<std::size_t>(p.surface)];
    if (!c) c = std::make_unique<PointClassifier>(ms.surface, ms.flip_normal != flip_all);
    const PointLabel l = c->classify(p.u, p.v);
    const std::string cert = contract_name(l.certificate);
    (cert == "exact" ? exact : interval) += 1;
    rows.push_back(
        {p.surface, p.u, p.v, ms.surface.evaluate(p.u, p.v), l.K, to_string(l.label), cert});
  }
  out << write_classified_csv(rows);
  if (!args.has("--quiet"))
    err << "regionmill: classified " << rows.size() << (rows.size() == 1 ? " point" : " points")
        << " (certificates: " << interval << " interval, " << exact << " exact)\n";
  return 0;
}

}  // namespace regionmill::cli
