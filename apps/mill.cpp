// `regionmill mill`: parse the options, run the mill job (io/mill_job.h), report.
#include "mill.h"

#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <ostream>
#include <sstream>
#include <string>
#include <utility>

#include <regionmill/io/document_set.h>
#include <regionmill/io/gcode_writer.h>
#include <regionmill/io/input_error.h>
#include <regionmill/io/loaded_model.h>
#include <regionmill/io/mill_job.h>
#include <regionmill/io/number_text.h>
#include <regionmill/kernel/error.h>
#include <regionmill/toolpath/tool_side.h>
#include <regionmill/toolpath/toolpath_planner.h>
#include "commands.h"
#include "phase.h"
#include "progress_printer.h"
#include "report.h"

namespace regionmill::cli {
namespace {

double positive(const ParsedArgs& args, const char* option, double fallback, bool required) {
  const std::string* t = args.value(option);
  if (!t) {
    if (required) throw UsageError(std::string(option) + " is required", "mill");
    return fallback;
  }
  const ParsedDouble d = parse_double(*t);
  if (d.status != NumberStatus::Ok || !(d.value > 0))
    throw UsageError(
        std::string(option) + " must be a positive number (model units), not '" + *t + "'", "mill");
  return d.value;
}

template <class E>
E choice(const ParsedArgs& args, const char* option, E fallback,
         std::initializer_list<std::pair<const char*, E>> names) {
  const std::string* t = args.value(option);
  if (!t) return fallback;
  std::string list;
  for (const auto& [n, e] : names) {
    if (*t == n) return e;
    list += (list.empty() ? "" : ", ") + std::string(n);
  }
  throw UsageError(std::string(option) + " must be one of " + list + ", not '" + *t + "'", "mill");
}

// "X,Y" as two finite numbers.
Vec2 pair_option(const ParsedArgs& args, const char* option, Vec2 fallback) {
  const std::string* t = args.value(option);
  if (!t) return fallback;
  const std::size_t comma = t->find(',');
  if (comma != std::string::npos) {
    const ParsedDouble a = parse_double(t->substr(0, comma)),
                       b = parse_double(t->substr(comma + 1));
    if (a.status == NumberStatus::Ok && b.status == NumberStatus::Ok) return Vec2(a.value, b.value);
  }
  throw UsageError(std::string(option) + " must be two numbers 'A,B', not '" + *t + "'", "mill");
}

// A whole number >= 0 (a bound on work; 0: none).
long count_option(const ParsedArgs& args, const char* option, long fallback) {
  const std::string* n = args.value(option);
  if (!n) return fallback;
  const ParsedDouble d = parse_double(*n);
  if (d.status != NumberStatus::Ok || !(d.value >= 0 && d.value <= 1e15) ||
      d.value != std::floor(d.value))
    throw UsageError(std::string(option) + " must be a whole number >= 0, not '" + *n + "'",
                     "mill");
  return static_cast<long>(d.value);
}

}  // namespace

/// The tool sides auto found: how many surfaces are milled from the other side of their
/// normal, and what the sides rest on.
std::string tool_side_line(const std::vector<ToolSide>& sides) {
  int flipped = 0;
  std::map<ToolSideBasis, int> by_basis;
  for (const ToolSide& t : sides) {
    flipped += t.flip;
    ++by_basis[t.basis];
  }
  std::ostringstream s;
  s << "tool side (auto): " << flipped << " of " << sides.size()
    << " surface(s) milled from the other side of their normal;";
  const char* sep = " ";
  for (const auto& [basis, n] : by_basis) {
    s << sep << n << " " << to_string(basis);
    sep = ", ";
  }
  s << "\n";
  return s.str();
}

/// The interference check's line of the summary ("" when it is off).
std::string interference_line(const MillResult& r) {
  const InterferenceReport& x = r.interference;
  if (!x.enabled) return "";
  std::ostringstream s;
  s << "interference: " << x.positions_checked << " positions checked against " << x.mesh_triangles
    << " triangles; " << x.flat_to_ball << " flat -> ball, " << x.tilted
    << " ball axes tilted (max " << format_double(x.max_tilt_used * 180 / 3.14159265358979323846)
    << " deg), " << x.shifted << " moved across their iso curve, " << x.inaccessible
    << " inaccessible (not emitted)\n";
  return s.str();
}

/// The areas' line of the summary: which share each tool cuts, and the flat end's best.
std::string area_line(const MillResult& r) {
  const ToolAreas& a = r.areas;
  if (!(a.totals.total > 0)) return "";
  auto pc = [&](double x) {
    char b[32];
    std::snprintf(b, sizeof b, "%.1f %%", 100 * a.share(x));
    return std::string(b);
  };
  std::ostringstream s;
  s << "area: " << format_double(a.totals.total) << " " << r.toolpath.units << "^2; flat end "
    << pc(a.totals.flat) << ", ball end " << pc(a.totals.ball);
  if (a.totals.unreachable > 0) s << ", unreachable " << pc(a.totals.unreachable);
  if (a.totals.unassigned > 0) s << ", no pass " << pc(a.totals.unassigned);
  s << "; convex " << pc(a.totals.convex) << ", of it farther than r from parabolic curves "
    << pc(a.totals.flat_eligible()) << "\n";
  return s.str();
}

int run_mill(const ParsedArgs& args, std::ostream& out, std::ostream& err) {
  MillJobOptions job;
  MillOptions& o = job.plan;
  o.tool_radius = positive(args, "--tool-radius", 0, true);
  o.ball_radius = positive(args, "--ball-radius", o.tool_radius, false);
  o.scallop = positive(args, "--scallop", 0, true);
  o.strategy = choice(args, "--strategy", MillStrategy::Adaptive,
                      {{"adaptive", MillStrategy::Adaptive},
                       {"paper", MillStrategy::Paper},
                       {"ball-only", MillStrategy::BallOnly}});
  o.gouge_check = choice(args, "--gouge-check", GougeCheck::Paper,
                         {{"paper", GougeCheck::Paper}, {"strict", GougeCheck::Strict}});
  o.ball_axis = choice(args, "--ball-axis", BallAxis::Normal,
                       {{"normal", BallAxis::Normal}, {"z", BallAxis::Z}});
  o.direction = choice(
      args, "--direction", DirectionChoice::Auto,
      {{"auto", DirectionChoice::Auto}, {"u", DirectionChoice::U}, {"v", DirectionChoice::V}});
  o.feed_flat = positive(args, "--feed-flat", o.feed_flat, false);
  o.feed_ball = positive(args, "--feed-ball", o.feed_ball, false);
  o.chordal = positive(args, "--chordal", 0.1 * o.scallop, false);
  if (const std::string* t = args.value("--tolerance")) {
    const ParsedDouble d = parse_double(*t);
    if (d.status != NumberStatus::Ok || !(d.value >= 1e-9 && d.value <= 0.1))
      throw UsageError("--tolerance must be a number in [1e-9, 0.1], not '" + *t + "'", "mill");
    o.region_tolerance = d.value;
  }
  job.orientation = choice(
      args, "--orientation", args.has("--flip-normals") ? Orientation::Flip : Orientation::Auto,
      {{"auto", Orientation::Auto}, {"as-is", Orientation::AsIs}, {"flip", Orientation::Flip}});
  if (args.has("--flip-normals") && job.orientation != Orientation::Flip)
    throw UsageError("--flip-normals is --orientation flip: give one of them", "mill");
  // As before --orientation: a flipped plan is the one with every normal reversed.
  o.flip_normals = job.orientation == Orientation::Flip;
  o.interference = choice(args, "--interference", true, {{"on", true}, {"off", false}});
  o.tool_length = positive(args, "--tool-length", 0, false);
  if (args.value("--max-tilt")) {
    const double deg = positive(args, "--max-tilt", 60, false);
    if (!(deg <= 90)) throw UsageError("--max-tilt must be in (0, 90] degrees", "mill");
    o.max_tilt = deg * 3.14159265358979323846 / 180;
  }
  o.max_check_positions = count_option(args, "--max-check-positions", o.max_check_positions);
  o.max_cl_points = count_option(args, "--max-cl-points", o.max_cl_points);
  // The planner's own checks (scallop below the ball radius, chordal below the scallop),
  // before a large file is read.
  check_mill_options(o);
  if (args.value("--machine"))
    job.machine = choice(args, "--machine", Kinematics::Xyz,
                         {{"xyz", Kinematics::Xyz}, {"ac-table", Kinematics::AcTable}});
  job.gcode.ac.c_axis = pair_option(args, "--c-axis", job.gcode.ac.c_axis);
  job.gcode.ac.a_axis = pair_option(args, "--a-axis", job.gcode.ac.a_axis);
  const Vec2 limits = pair_option(args, "--a-limits", Vec2(job.gcode.ac.a_min, job.gcode.ac.a_max));
  job.gcode.ac.a_min = limits.x(), job.gcode.ac.a_max = limits.y();
  try {
    check_gcode_options(job.gcode);  // the machine's rules, before any work
  } catch (const ArgumentError& e) {
    throw UsageError(std::string(e.what()) + " (--a-limits, --a-axis, --c-axis)", "mill");
  }
  const std::string* dir = args.value("--out");
  job.documents = dir != nullptr;
  job.report_html = report_requested(args, "mill");
  job.source = args.positionals.at(0);
  const bool quiet = args.has("--quiet");

  // The output folder is checked and locked before any work.
  std::optional<DocumentSet> documents;
  if (dir) documents.emplace(*dir, mill_document_names());
  const LoadedModel m = load_model(args);  // names its own phase, with the file
  if (!quiet) err << "mill: planning " << m.model.surfaces.size() << " surface(s)\n";
  ProgressPrinter progress(err);
  if (!quiet) job.plan.progress = progress.fn();
  MillJob j;
  try {
    const Phase phase("the toolpath");
    j = run_mill_job(m, job);
  } catch (const ToolpathLimitError& e) {
    const char* option = e.bound() == ToolpathLimitError::Bound::ClPoints ? "--max-cl-points"
                                                                          : "--max-check-positions";
    throw UsageError(std::string(e.what()) + " (or raise " + option + ")", "mill");
  } catch (const MachineError& e) {
    if (e.problem() == MachineError::Problem::AxisNotVertical)
      throw UsageError(
          "--machine xyz needs a vertical tool axis everywhere: use --ball-axis z and "
          "--strategy ball-only, or --machine ac-table",
          "mill");
    throw UsageError(e.what(), "mill");
  }
  if (documents) {
    const Phase phase("writing the documents");
    write_mill_documents(j.documents, *documents);
  }
  const MillResult& r = j.result;
  const MillSummary& s = r.summary;
  if (job.orientation == Orientation::Auto) out << tool_side_line(j.sides);
  const double total = s.total_length();
  out << "passes: " << s.flat_passes << " flat, " << s.ball_passes << " ball";
  if (s.unreachable_passes) out << ", " << s.unreachable_passes << " unreachable (not emitted)";
  out << "\nlength: flat " << format_double(s.flat_length) << ", ball "
      << format_double(s.ball_length) << ", total " << format_double(total) << " " << m.model.units
      << "\n"
      << "ball-only length: " << format_double(s.ball_only_length) << "; on the surface (CC) "
      << format_double(s.cc_length) << " against " << format_double(s.ball_only_cc_length);
  if (s.unreachable_cc_length > 0)
    out << " (" << format_double(s.accessible_ball_only_cc_length())
        << " over the area reached, less the unreachable pieces' "
        << format_double(s.unreachable_cc_length) << ")";
  out << "; ratio "
      << (s.mostly_unreachable() ? std::string("not given (most planned passes are unreachable)")
                                 : format_double(s.ratio_to_ball_only()))
      << "\n"
      << area_line(r) << "time: " << format_double(s.flat_time + s.ball_time) << " min (ball-only "
      << format_double(s.ball_only_time) << " min)\n"
      << interference_line(r) << "gouge trimming: " << r.gouge.symbolic.size() << " symbolic / "
      << r.gouge.aabb.size() << " AABB intervals, max boundary difference "
      << format_double(r.cross_check.max_boundary_difference)
      << (r.cross_check.agree ? " (agree)" : " (DISAGREE)") << "\n";
  if (s.many_unreachable())
    err << "mill: warning: " << s.unreachable_passes << " of " << s.planned_passes()
        << " planned passes are unreachable (not emitted): "
        << (job.orientation == Orientation::Auto
                ? "the tool cannot get at them along any axis within --max-tilt (neighbouring "
                  "faces, the holder; --ball-axis z reaches only upward normals)"
                : "if the part is milled from the wrong side, --orientation auto finds the side")
        << "; report.json lists them under \"unreachable\"\n";
  if (!quiet) err << "mill: done in " << format_double(s.seconds) << " s\n";
  return 0;
}

}  // namespace regionmill::cli
