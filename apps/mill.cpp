// `regionmill mill`: parse, plan, link, write.
#include "mill.h"

#include <malloc.h>

#include <cmath>
#include <filesystem>
#include <future>
#include <ostream>
#include <sstream>
#include <utility>
#include <vector>

#include <regionmill/io/apt_writer.h>
#include <regionmill/io/atomic_file.h>
#include <regionmill/io/classification_json.h>
#include <regionmill/io/gcode_writer.h>
#include <regionmill/io/input_error.h>
#include <regionmill/io/number_text.h>
#include <regionmill/io/regions_svg.h>
#include <regionmill/io/report_html.h>
#include <regionmill/io/toolpath_json.h>
#include <regionmill/io/toolpath_svg.h>
#include <regionmill/toolpath/toolpath_linking.h>
#include <regionmill/toolpath/toolpath_planner.h>
#include "commands.h"
#include "report.h"

#include <regionmill/kernel/error.h>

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

bool all_vertical(const Toolpath& tp) {
  for (const Pass& p : tp.passes)
    for (const ClPoint& c : p.cl)
      if (c.axis != Vec3::UnitZ()) return false;
  return true;
}

}  // namespace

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

int run_mill(const ParsedArgs& args, std::ostream& out, std::ostream& err) {
  // Planning and the documents allocate and free many blocks of a megabyte and more,
  // which glibc maps and unmaps one by one, so every reuse faults the pages in again
  // (costly in a virtual machine). Keep freed memory in the heap for reuse instead (it is
  // returned at exit): on the teapot about a fifth fewer page faults. (With tcmalloc, the
  // program's allocator where it is installed, these only tune glibc's unused heap.)
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  MillOptions o;
  o.tool_radius = positive(args, "--tool-radius", 0, true);
  o.ball_radius = positive(args, "--ball-radius", o.tool_radius, false);
  o.scallop = positive(args, "--scallop", 0, true);
  if (!(o.scallop < o.ball_radius))
    throw UsageError("--scallop must be smaller than the ball radius", "mill");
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
  if (!(o.chordal < o.scallop))
    throw UsageError("--chordal must be smaller than --scallop", "mill");
  if (const std::string* t = args.value("--tolerance")) {
    const ParsedDouble d = parse_double(*t);
    if (d.status != NumberStatus::Ok || !(d.value >= 1e-9 && d.value <= 0.1))
      throw UsageError("--tolerance must be a number in [1e-9, 0.1], not '" + *t + "'", "mill");
    o.region_tolerance = d.value;
  }
  o.flip_normals = args.has("--flip-normals");
  o.interference = choice(args, "--interference", true, {{"on", true}, {"off", false}});
  o.tool_length = positive(args, "--tool-length", 0, false);
  if (args.value("--max-tilt")) {
    const double deg = positive(args, "--max-tilt", 60, false);
    if (!(deg <= 90)) throw UsageError("--max-tilt must be in (0, 90] degrees", "mill");
    o.max_tilt = deg * 3.14159265358979323846 / 180;
  }
  if (const std::string* n = args.value("--max-check-positions")) {
    const ParsedDouble d = parse_double(*n);
    if (d.status != NumberStatus::Ok || !(d.value >= 0 && d.value <= 1e15) ||
        d.value != std::floor(d.value))
      throw UsageError("--max-check-positions must be a whole number >= 0, not '" + *n + "'",
                       "mill");
    o.max_check_positions = static_cast<long>(d.value);
  }
  const bool quiet = args.has("--quiet");
  const bool report = report_requested(args, "mill");

  const LoadedModel m = load_model(args);
  if (!quiet) err << "mill: planning " << m.model.surfaces.size() << " surface(s)\n";
  // With --faces the rest of the part is still there: the tool must clear it too.
  MillResult r;
  try {
    r = plan_toolpath(m.model, o, m.index, m.selection ? &m.whole : nullptr);
  } catch (const ToolpathLimitError& e) {
    throw UsageError(std::string(e.what()) + " (or raise --max-check-positions)", "mill");
  }
  const MillSummary& s = r.summary;
  if (const std::string* dir = args.value("--out")) {
    std::error_code ec;
    std::filesystem::create_directories(*dir, ec);
    if (ec) throw InputError(*dir, "", "cannot create the output folder: " + ec.message());
    const std::filesystem::path d(*dir);
    // Machine: 3-axis G-code when every axis is +z (ball-axis z and no flat end), else the
    // A/C table-table kinematics (io/gcode_writer.h) with the pivots given here.
    GcodeOptions g;
    const Kinematics machine =
        choice(args, "--machine", all_vertical(r.toolpath) ? Kinematics::Xyz : Kinematics::AcTable,
               {{"xyz", Kinematics::Xyz}, {"ac-table", Kinematics::AcTable}});
    g.kinematics = machine;
    g.ac.c_axis = pair_option(args, "--c-axis", g.ac.c_axis);
    g.ac.a_axis = pair_option(args, "--a-axis", g.ac.a_axis);
    // A generic table-table machine: A may turn the part fully over (a teapot's base
    // normals point down); a real machine's travel is given with --a-limits.
    const Vec2 limits = pair_option(args, "--a-limits", Vec2(-180, 180));
    g.ac.a_min = limits.x(), g.ac.a_max = limits.y();
    if (machine == Kinematics::Xyz && !all_vertical(r.toolpath))
      throw UsageError(
          "--machine xyz needs a vertical tool axis everywhere: use --ball-axis z and "
          "--strategy ball-only, or --machine ac-table",
          "mill");
    LinkOptions lo;
    lo.feed_flat = o.feed_flat;
    lo.feed_ball = o.feed_ball;
    const std::vector<Move> moves = link_toolpath(r.toolpath, lo);
    ToolpathReportInfo info{args.positionals.at(0), m.index, o};
    // Everything is generated before anything is written: a failure leaves no new file.
    // The four documents are independent: generated side by side (megabytes of text).
    auto apt_job = std::async(std::launch::async, [&] { return write_apt(r.toolpath, moves); });
    auto svg_job = std::async(std::launch::async, [&] { return toolpath_svg_text(m, r); });
    auto json_job = std::async(std::launch::async, [&] { return write_toolpath_json(r, info); });
    std::string ngc;
    std::string ngc_error;
    try {
      ngc = write_gcode(r.toolpath, moves, g);
    } catch (const ArgumentError& e) {
      ngc_error = e.what();
    }
    const std::string apt = apt_job.get();
    const std::string svg = svg_job.get();
    const std::string report_json = json_job.get();
    if (!ngc_error.empty())
      // The toolpath is fine; this machine cannot reach it.
      throw UsageError("the G-code machine cannot follow the toolpath: " + ngc_error, "mill");
    // --report: report.html from this plan's documents (its region map, report.json and
    // toolpath.svg as written here; nothing is planned again).
    std::string html;
    if (report) {
      RegionMapOptions ro;
      ro.tolerance = o.region_tolerance;
      ro.flip_normals = o.flip_normals;
      const std::string& file = args.positionals.at(0);
      ReportDocuments docs = report_documents(
          m, file, o.flip_normals,
          write_classification_json(m.model, r.regions, classification_info(m, file, ro)),
          write_regions_svg(m.model, r.regions, regions_svg_options(m, file)),
          "regionmill mill --report");
      docs.toolpath_json = report_json;
      docs.toolpath_svg = svg;
      html = write_report_html(docs);
    }
    // Written side by side too (each write ends with an fsync); a failure is reported in
    // this order, after every write has ended.
    const std::pair<const char*, const std::string*> files[] = {{"toolpath.apt", &apt},
                                                                {"toolpath.ngc", &ngc},
                                                                {"toolpath.svg", &svg},
                                                                {"report.json", &report_json},
                                                                {"report.html", &html}};
    std::vector<std::future<void>> writes;
    for (const auto& [name, text] : files) {
      if (!report && text == &html) continue;
      const std::string path = (d / name).string();
      writes.push_back(
          std::async(std::launch::async, [path, text] { write_file_atomically(path, *text); }));
    }
    for (std::future<void>& w : writes) w.wait();
    for (std::future<void>& w : writes) w.get();
  }
  const double total = s.total_length();
  out << "passes: " << s.flat_passes << " flat, " << s.ball_passes << " ball";
  if (s.unreachable_passes) out << ", " << s.unreachable_passes << " unreachable (not emitted)";
  out << "\nlength: flat " << format_double(s.flat_length) << ", ball "
      << format_double(s.ball_length) << ", total " << format_double(total) << " " << m.model.units
      << "\n"
      << "ball-only length: " << format_double(s.ball_only_length) << "; ratio "
      << format_double(s.ball_only_length > 0 ? total / s.ball_only_length : 0.0) << "\n"
      << "time: " << format_double(s.flat_time + s.ball_time) << " min (ball-only "
      << format_double(s.ball_only_time) << " min)\n"
      << interference_line(r) << "gouge trimming: " << r.gouge.symbolic.size() << " symbolic / "
      << r.gouge.aabb.size() << " AABB intervals, max boundary difference "
      << format_double(r.cross_check.max_boundary_difference)
      << (r.cross_check.agree ? " (agree)" : " (DISAGREE)") << "\n";
  if (!quiet) err << "mill: done in " << format_double(s.seconds) << " s\n";
  return 0;
}

}  // namespace regionmill::cli
