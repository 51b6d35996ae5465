// `regionmill verify SURFACE --toolpath DIR/report.json`.
#include "verify.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

#include <regionmill/io/input_error.h>
#include <regionmill/io/number_text.h>
#include <regionmill/io/toolpath_report_reader.h>
#include <regionmill/kernel/error.h>
#include <regionmill/verify/toolpath_check.h>
#include "commands.h"
#include "progress_printer.h"

namespace regionmill::cli {

namespace {

/// verify --json "coverage.failures": samples uncovered (scallop null) or above h.
nlohmann::json failures(const ToolpathCheckResult& r) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& [at, s] : r.failures)
    a.push_back({{"surface", at.surface},
                 {"u", at.u},
                 {"v", at.v},
                 {"xyz", {at.point.x(), at.point.y(), at.point.z()}},
                 {"scallop", std::isfinite(s) ? nlohmann::json(s) : nlohmann::json(nullptr)}});
  return a;
}

/// verify --json "gouge.passes": one entry per pass with a gouge.
nlohmann::json gouging_passes(const ToolpathCheckResult& r) {
  nlohmann::json a = nlohmann::json::array();
  for (const PassGouge& g : r.gouging_passes)
    a.push_back(
        {{"pass", g.pass},
         {"surface", g.surface},
         {"tool", g.tool == ToolKind::Flat ? "flat" : "ball"},
         {"positions", g.positions},
         {"max_depth", g.max_depth},
         {"max_at",
          {{"point", g.max_at.point},
           {"fraction", g.max_at.fraction},
           {"surface", g.max_at.surface},
           {"xyz", {g.max_at.point_xyz.x(), g.max_at.point_xyz.y(), g.max_at.point_xyz.z()}}}}});
  return a;
}

}  // namespace

namespace {

double positive_option(const ParsedArgs& args, const char* name, double lo, double hi) {
  const std::string* t = args.value(name);
  const ParsedDouble d = parse_double(*t);
  if (d.status != NumberStatus::Ok || !(d.value >= lo && d.value <= hi) || !(d.value > 0))
    throw UsageError(std::string(name) + " must be a number > 0 (at most " + format_double(hi) +
                         "), not '" + *t + "'",
                     "verify");
  return d.value;
}

nlohmann::json spot(const SurfaceSpot& s) {
  if (s.surface < 0) return nullptr;
  return {{"surface", s.surface},
          {"u", s.u},
          {"v", s.v},
          {"xyz", {s.point.x(), s.point.y(), s.point.z()}}};
}

/// A count to three significant digits ("1.53e+09").
std::string approx(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3g", x);
  return b;
}

/// A limit of the check and where it came from.
struct Limit {
  double value = 0;
  std::string source;
};

/// The check's limits: the user's where given, else the report's. A report planned for
/// looser limits than the given ones fails whatever is measured: its toolpath was not
/// planned to meet them (and a report whose parameters.scallop was raised must not
/// pass as planned to the user's).
struct Limits {
  Limit scallop, gouge;
  double report_scallop = 0, report_gouge = 0;
  std::vector<std::string> looser;  ///< one sentence per given limit the report exceeds
};

Limits limits_of(const ParsedArgs& args, const ToolpathReport& report,
                 const ToolpathCheckOptions& o) {
  Limits l;
  // The tolerance the report implies is the one the check derives by default.
  l.report_scallop = report.toolpath.scallop;
  l.report_gouge = o.gouge_relative * l.report_scallop;
  const bool scallop_given = args.value("--scallop") != nullptr;
  l.scallop =
      scallop_given ? Limit{o.scallop, "given"} : Limit{l.report_scallop, "from the report"};
  if (args.value("--gouge-tolerance"))
    l.gouge = {o.gouge_tolerance, "given"};
  else
    l.gouge = {o.gouge_relative * l.scallop.value,
               scallop_given ? "from --scallop: h / 2" : "from the report: h / 2"};
  if (scallop_given && l.report_scallop > l.scallop.value)
    l.looser.push_back("the report's parameters.scallop " + format_double(l.report_scallop) +
                       " is looser than --scallop " + format_double(l.scallop.value) +
                       ": the toolpath was planned for a larger scallop");
  if (args.value("--gouge-tolerance") && l.report_gouge > l.gouge.value)
    l.looser.push_back("the report's gouge tolerance " + format_double(l.report_gouge) +
                       " (h / 2 of its parameters.scallop) is looser than --gouge-tolerance " +
                       format_double(l.gouge.value));
  return l;
}

/// Refuses CL tips and CC points farther from the model's control box than ten times its
/// diagonal: no tool position of a toolpath for this model lies there (a tool tip is
/// within a tool diameter of the surface), and the check's trees and grids span them.
void check_near_model(const ToolpathReport& report, const Model& model, const std::string& file,
                      const std::string& surface_file) {
  const Box3 box = model.control_box();
  const double reach = 10 * box.diagonal();
  auto check = [&](const Vec3& p, const std::string& place, const char* what) {
    // stableNorm: a point 1e308 away is that far, not inf.
    const double d = (box.lo - p).cwiseMax(p - box.hi).cwiseMax(0.0).stableNorm();
    if (!(d <= reach))
      throw InputError(file, place,
                       std::string(what) + " (" + format_double(p.x()) + ", " +
                           format_double(p.y()) + ", " + format_double(p.z()) + ") is " +
                           format_double(d) + " from the box of " + surface_file +
                           ", more than 10 times its diagonal " + format_double(box.diagonal()));
  };
  for (std::size_t i = 0; i < report.toolpath.passes.size(); ++i) {
    const std::string path = "passes[" + std::to_string(i) + "]";
    const std::vector<ClPoint>& cl = report.toolpath.passes[i].cl;
    for (std::size_t k = 0; k < cl.size(); ++k)
      check(cl[k].tip, path + ".cl[" + std::to_string(k) + "]", "the tool tip");
    const std::vector<Vec3>& cc = report.cc[i];
    for (std::size_t k = 0; k < cc.size(); ++k)
      check(cc[k], path + ".cc[" + std::to_string(k) + "]", "the contact point");
  }
}

// The check's options from the command line (before the report is read).
ToolpathCheckOptions check_options(const ParsedArgs& args) {
  ToolpathCheckOptions o;
  if (args.value("--scallop")) o.scallop = positive_option(args, "--scallop", 0, 1e300);
  if (args.value("--gouge-tolerance"))
    o.gouge_tolerance = positive_option(args, "--gouge-tolerance", 0, 1e300);
  if (args.value("--samples")) {
    const ParsedInteger n = parse_integer(*args.value("--samples"));
    if (n.status != NumberStatus::Ok || n.value < 100 || n.value > 100'000'000)
      throw UsageError(
          "--samples must be an integer in [100, 1e8], not '" + *args.value("--samples") + "'",
          "verify");
    o.target_samples = static_cast<long>(n.value);
    o.max_samples = std::max(o.max_samples, o.target_samples);
  }
  if (args.value("--density")) o.samples_per_stepover = positive_option(args, "--density", 0, 1000);
  if (const std::string* t = args.value("--max-positions")) {
    const ParsedInteger n = parse_integer(*t);
    if (n.status != NumberStatus::Ok || n.value < 1 || n.value > 1'000'000'000'000)
      throw UsageError("--max-positions must be an integer in [1, 1e12], not '" + *t + "'",
                       "verify");
    o.max_positions = static_cast<long>(n.value);
  }
  // The tool length defaults to the one the planner checked interference with.
  if (args.value("--tool-length")) o.tool_length = positive_option(args, "--tool-length", 0, 1e300);
  return o;
}

// The report's passes, faces and flipped surfaces must name surfaces of the model, and
// its points lie near it.
void check_report_fits(const ToolpathReport& report, const Model& model,
                       const std::string& report_path, const std::string& model_path) {
  const int count = static_cast<int>(model.surfaces.size());
  for (std::size_t i = 0; i < report.toolpath.passes.size(); ++i)
    if (report.toolpath.passes[i].surface >= count)
      throw InputError(report_path, "passes[" + std::to_string(i) + "].surface",
                       "surface " + std::to_string(report.toolpath.passes[i].surface) +
                           " is not in " + model_path + " (" + std::to_string(count) +
                           " surfaces)");
  for (int f : report.toolpath.faces)
    if (f >= count)
      throw InputError(report_path, "faces",
                       "face " + std::to_string(f) + " is not in " + model_path + " (" +
                           std::to_string(count) + " surfaces)");
  for (int f : report.toolpath.flipped_surfaces)
    if (f >= count)
      throw InputError(report_path, "tool_sides",
                       "surface " + std::to_string(f) + " is not in " + model_path + " (" +
                           std::to_string(count) + " surfaces)");
  check_near_model(report, model, report_path, model_path);
}

void print_json(std::ostream& out, const ToolpathCheckResult& r, const Limits& limits,
                const ToolpathReport& report, bool pass) {
  const nlohmann::json j = {
      {"passed", pass},
      {"limits",
       {{"scallop", {{"value", limits.scallop.value}, {"source", limits.scallop.source}}},
        {"gouge_tolerance", {{"value", limits.gouge.value}, {"source", limits.gouge.source}}},
        {"report", {{"scallop", limits.report_scallop}, {"gouge_tolerance", limits.report_gouge}}},
        {"report_looser", limits.looser},
        {"ok", limits.looser.empty()}}},
      {"scallop",
       {{"limit", r.scallop_limit},
        {"max", r.max_scallop},
        {"p99", r.p99_scallop},
        {"mean", r.mean_scallop},
        {"max_at", spot(r.max_scallop_at)},
        {"over_limit", r.over_limit},
        {"ok", r.scallop_ok()}}},
      {"coverage",
       {{"samples", r.samples},
        {"boundary_samples", r.boundary_samples},
        {"uncovered", r.uncovered},
        {"uncovered_boundary", r.uncovered_boundary},
        {"uncovered_fraction", r.uncovered_fraction},
        {"inaccessible", r.inaccessible},
        {"access_tolerance", r.access_tolerance},
        {"inaccessible_max_scallop", r.inaccessible_max_scallop},
        {"failing_checked", r.failing_checked},
        {"failures", failures(r)},
        {"first_uncovered_at", spot(r.first_uncovered_at)},
        {"skipped_trimmed", r.skipped_trimmed},
        {"skipped_degenerate", r.skipped_degenerate},
        {"sample_spacing", r.sample_spacing},
        {"search_radius", r.search_radius}}},
      {"gouge",
       {{"tolerance", r.gouge_tolerance},
        {"max_depth", r.max_gouge},
        {"gouging_positions", r.gouging_positions},
        {"tool_positions", r.tool_positions},
        {"sweep_positions", r.sweep_positions},
        {"max_at", r.max_gouge_at.pass < 0 ? nlohmann::json(nullptr)
                                           : nlohmann::json{{"pass", r.max_gouge_at.pass},
                                                            {"point", r.max_gouge_at.point},
                                                            {"fraction", r.max_gouge_at.fraction},
                                                            {"surface", r.max_gouge_at.surface},
                                                            {"xyz",
                                                             {r.max_gouge_at.point_xyz.x(),
                                                              r.max_gouge_at.point_xyz.y(),
                                                              r.max_gouge_at.point_xyz.z()}}}},
        {"passes", gouging_passes(r)},
        {"mesh_triangles", r.mesh_triangles},
        {"mesh_chordal", r.mesh_chordal},
        {"ok", r.gouge_ok()}}},
      {"area",
       {{"total", r.area},
        {"flat", r.area_flat},
        {"ball", r.area_ball},
        {"inaccessible", r.area_inaccessible},
        {"failing", r.area_failing}}},
      {"move_error", r.move_error},
      {"swept_pieces", r.primitives},
      {"unreachable_passes", report.unreachable},
      {"seconds",
       {{"total", r.seconds},
        {"scallop", r.seconds_scallop},
        {"mesh", r.seconds_mesh},
        {"gouge", r.seconds_gouge}}}};
  out << j.dump(2) << "\n";
}

void print_text(std::ostream& out, const ToolpathCheckResult& r, const Limits& limits,
                const ToolpathReport& report, const std::string& model_path,
                const std::string& report_path, const std::string& units, bool pass) {
  std::ostringstream s;
  s << (pass ? "PASS" : "FAIL") << ": " << model_path << " with " << report_path << "\n";
  s << "  limits: scallop h " << limits.scallop.value << " (" << limits.scallop.source
    << "), gouge tolerance " << limits.gouge.value << " (" << limits.gouge.source << ")\n";
  for (const std::string& l : limits.looser) s << "  limits: " << l << "\n";
  s << "  scallop: max " << r.max_scallop << ", p99 " << r.p99_scallop << " (limit h "
    << r.scallop_limit << "; " << r.over_limit << " samples above)";
  if (r.max_scallop_at.surface >= 0)
    s << " at surface " << r.max_scallop_at.surface << " (u, v) = (" << r.max_scallop_at.u << ", "
      << r.max_scallop_at.v << ")";
  s << "\n  coverage: " << r.samples << " samples (spacing " << r.sample_spacing << "), uncovered "
    << r.uncovered << " (fraction " << r.uncovered_fraction << ", " << r.uncovered_boundary
    << " on the domain boundary)";
  if (r.inaccessible > 0)
    s << "; " << r.inaccessible
      << " inaccessible (every tool position touching them enters the model deeper than "
      << r.access_tolerance << "; not counted)";
  s << "\n";
  if (r.area > 0) {
    auto pc = [&](double x) {
      char b[32];
      std::snprintf(b, sizeof b, "%.1f %%", 100 * x / r.area);
      return std::string(b);
    };
    s << "  area: " << r.area << " " << units << "^2 sampled; cut by the flat end "
      << pc(r.area_flat) << ", by the ball end " << pc(r.area_ball) << ", inaccessible "
      << pc(r.area_inaccessible);
    if (r.area_failing > 0) s << ", failing " << pc(r.area_failing);
    s << "\n";
  }
  s << "  gouge: max depth " << r.max_gouge << " (tolerance " << r.gouge_tolerance
    << ", mesh error <= " << r.mesh_chordal << "), " << r.gouging_positions << " of "
    << r.tool_positions + r.sweep_positions << " tool positions";
  if (r.sweep_positions > 0)
    s << " (" << r.sweep_positions << " of them where a turning axis swings the holder)";
  if (r.max_gouge_at.pass >= 0 && r.max_gouge > 0)
    s << "; deepest at pass " << r.max_gouge_at.pass << " point " << r.max_gouge_at.point;
  s << "\n";
  if (report.unreachable > 0)
    s << "  note: the report lists " << report.unreachable << " unreachable passes\n";
  out << s.str();
}

}  // namespace

int run_verify(const ParsedArgs& args, std::ostream& out, std::ostream& err) {
  const std::string* report_path = args.value("--toolpath");
  if (!report_path) throw UsageError("verify needs --toolpath DIR/report.json", "verify");
  ToolpathCheckOptions o = check_options(args);
  // The report is read first: a bad report is cheaper to find than a large model.
  const ToolpathReport report = read_toolpath_report(*report_path);
  // The normals are the ones the toolpath was planned for (the report's flip_normals),
  // so o.flip_normals (one more reversal) stays false: --flip-normals may only restate
  // the report, as reversing them again would check the tool against the wrong side.
  if (args.has("--flip-normals") && !report.toolpath.flip_normals)
    throw InputError(*report_path, "flip_normals",
                     "false, but --flip-normals was given (verify takes the normals from the "
                     "report): re-plan with 'mill --flip-normals' or drop the flag");
  if (!args.value("--tool-length")) o.tool_length = report.toolpath.tool_length;
  o.exempt_inaccessible = !args.has("--no-exemption");
  const Limits limits = limits_of(args, report, o);
  // The check uses exactly the limits printed.
  o.scallop = limits.scallop.value;
  o.gouge_tolerance = limits.gouge.value;
  // Counted before the model is read: a tiny h or tool radius in a report would make the
  // check allocate without bound.
  const ToolpathCheckWork work = estimate_check_work(report.toolpath, o);
  if (!(work.total() <= static_cast<double>(o.max_positions)))
    throw LimitError("verify would split the moves into about " + approx(work.total()) +
                     " tool positions and swept pieces, more than the limit " +
                     std::to_string(o.max_positions) +
                     " (--max-positions N raises it): their spacing shrinks like sqrt(h r), "
                     "here with h " +
                     format_double(limits.scallop.value) + " (" + limits.scallop.source + ")");
  const LoadedModel m = load_model(args);
  check_report_fits(report, m.model, *report_path, args.positionals.at(0));
  ProgressPrinter progress(err);
  if (!args.has("--quiet")) {
    err << "regionmill: verifying " << report.toolpath.passes.size() << " passes against "
        << args.positionals.at(0) << "\n";
    o.progress = progress.fn();
  }
  const ToolpathCheckResult r = check_toolpath(m.model, report.toolpath, o);
  const bool pass = r.passed() && limits.looser.empty();
  if (args.has("--json")) {
    print_json(out, r, limits, report, pass);
  } else {
    print_text(out, r, limits, report, args.positionals.at(0), *report_path, m.model.units, pass);
  }
  return pass ? 0 : kExitCheckFailed;
}

}  // namespace regionmill::cli
