#include "commands.h"

#include "mesh.h"
#include "mill.h"
#include "phase.h"
#include "read_watchdog.h"
#include "report.h"
#include "verify.h"

#include <algorithm>
#include <ostream>
#include <sstream>

#include <regionmill/io/input_error.h>
#include <regionmill/io/points_csv.h>
#include <regionmill/io/surface_reader.h>

namespace regionmill::cli {

namespace {
std::string join(const std::vector<std::string>& v, const char* sep) {
  std::string s;
  for (const std::string& x : v) s += (s.empty() ? "" : sep) + x;
  return s;
}

/// classify --points with --faces: the selection is checked against the file and every
/// --points row must name a selected face; the rows keep their file indices. The region
/// map (no --points) loads the selected faces itself (apps/classify.cpp, load_model).
int run_classify_selected(const ParsedArgs& args, std::ostream& out, std::ostream& err) {
  const std::string* csv = args.value("--points");
  if (!args.value("--faces") || !csv) return run_classify(args, out, err);
  const LoadedModel m = load_model(args);
  for (const ParamPoint& p : read_points_csv(*csv)) {
    // Negative indices are the row check's business (it names the problem better).
    if (p.surface < 0 || static_cast<std::size_t>(p.surface) >= m.file_count) continue;
    if (!std::binary_search(m.index.begin(), m.index.end(), static_cast<std::size_t>(p.surface)))
      throw InputError(*csv, line_place(p.line),
                       "surface " + std::to_string(p.surface) + " is not among the faces --faces " +
                           *m.selection + " selects");
  }
  return run_classify(args, out, err);
}
}  // namespace

OptionSpec faces_option() {
  return {"--faces", "LIST",
          "work on these faces only: indices and ranges like 0,3,5-9 (the surface\n"
          "index is the face's place in the file; outputs keep it)"};
}

LoadedModel load_model(const ParsedArgs& args) {
  const std::string& path = args.positionals.at(0);
  const std::string* text = args.value("--faces");
  const std::string command = args.command ? args.command->name : "";
  // A bad list is a usage error, reported before a large file is read.
  const std::vector<FaceRange> ranges =
      text ? parse_face_list(*text, command) : std::vector<FaceRange>{};
  CadModel file = [&] {
    // "out of memory in reading PATH": the name outlives the exception that may leave it.
    static std::string reading;
    reading = "reading " + path;
    const Phase phase(reading.c_str());
    const ReadWatchdog watchdog(path, read_timeout_seconds());
    return read_surface_file(path);
  }();
  LoadedModel m = [&] {
    if (!text) return take_all_surfaces(std::move(file));
    const std::vector<std::size_t> index =
        select_faces(ranges, file.model.surfaces.size(), path, command);
    return select_surfaces(std::move(file), index, *text);
  }();
  // Tolerances and tool sizes are fractions of the model's size: a model of (almost) no
  // size has none. `info` still describes it.
  if (command != "info" && !m.model.surfaces.empty())
    if (const std::optional<std::string> problem = model_size_problem(m.model))
      throw InputError(path, "", *problem);
  return m;
}

const std::vector<OptionSpec>& common_options() {
  static const std::vector<OptionSpec> options = {
      {"--help", "", "show this help and exit"},
      {"--version", "", "print the version and exit"},
      {"--flip-normals", "", "reverse every surface's normal (XOR with its own flip_normal)"},
      {"--quiet", "", "no notes or progress on standard error (errors still are)"},
  };
  return options;
}

// Long by nature: the table of every command with its arguments, options and help text,
// in the order `regionmill --help` lists them.
const std::vector<Command>& commands() {
  static const std::vector<Command> table = {
      {{"info",
        {"SURFACE"},
        {faces_option()},
        "JSON summary of a surface file",
        "Prints a JSON summary of SURFACE on standard output: units, and per surface its\n"
        "index, name, origin (for STEP/IGES/BREP: the face, its entity and OCCT surface\n"
        "type), degrees, control point and knot counts, whether it is rational, its\n"
        "Bezier patch counts, flip_normal, its trims (loop count, area of the trimmed\n"
        "(u, v) domain) and the box of its control points; plus the box of the listed\n"
        "surfaces."},
       run_info},
      {{"classify",
        {"SURFACE"},
        {{"--points", "CSV",
          "classify the points listed in CSV: a header row naming the columns\n"
          "surface, u, v (any order; other columns ignored), '#' lines are comments"},
         {"--tolerance", "T",
          "region map: smallest cell, relative to each Bezier patch (default 1e-4)"},
         {"--out", "DIR",
          "region map: write classification.json, regions.svg, parabolic.obj to DIR"},
         {"--report", "",
          "region map: also write DIR/report.html (see 'report') from the same\n"
          "results; no 3-D views and no toolpath (it says so)"},
         faces_option()},
        "certified curvature class of surface points",
        "With --points CSV, prints one CSV row per input point on standard output:\n"
        "  surface,u,v,x,y,z,K,label,certificate\n"
        "where label is convex, concave, saddle, parabolic, developable, flat or degenerate\n"
        "and certificate says which arithmetic proved it (interval or exact). Labels are\n"
        "never guessed: every sign is decided rigorously. With --faces, every row must\n"
        "name a selected face.\n"
        "Without --points, computes the region map of SURFACE (with --faces: of the selected\n"
        "faces only; every surface index written is the face's index in the file) and prints\n"
        "a summary, or with --out DIR writes classification.json, regions.svg and\n"
        "parabolic.obj (and with --report report.html), all or none."},
       run_classify_selected},
      {{"example",
        {"NAME"},
        {},
        "write an exact analytic example surface as JSON",
        "Prints the analytic surface NAME as surface JSON on standard output. NAME is one of:\n"
        "  " +
            join(example_names(), ", ") +
            "\nWith --flip-normals the surface is written with flip_normal true."},
       run_example},
      {{"mesh",
        {"SURFACE"},
        {{"--tool-radius", "R",
          "gouge cross-check radius, model units (default 2 % of the box diagonal)"},
         {"--chordal", "T",
          "chordal tolerance relative to the control-box diagonal (default 1e-3)"},
         {"--format", "F",
          "mesh file format with --out: ply (default, ASCII), ply-binary, off (CGAL,\n"
          "face colours), obj (CGAL, geometry only)"},
         {"--out", "DIR", "write mesh.ply (or .off/.obj), parabolic.obj and mesh.json to DIR"},
         faces_option()},
        "tagged triangle mesh, split along the parabolic curves",
        "Tessellates SURFACE into a triangle mesh (CGAL Surface_mesh) with certified\n"
        "curvature labels per vertex and one region per face, split along K = 0, and\n"
        "cross-checks it against the symbolic region map. Prints a summary, or with\n"
        "--out DIR writes mesh.ply (per-face region colour and index, per-vertex K;\n"
        "binary with --format ply-binary; mesh.off or mesh.obj with --format off|obj),\n"
        "parabolic.obj and mesh.json, all or none."},
       run_mesh},
      {{"mill",
        {"SURFACE"},
        {{"--tool-radius", "R", "flat-end radius r, model units (required)"},
         {"--ball-radius", "RHO", "ball-end radius, model units (default: R)"},
         {"--scallop", "H", "largest scallop height, model units (required, < RHO)"},
         {"--strategy", "S",
          "adaptive (default: flat-end strips get their wider step-over),\n"
          "paper (ball step-over everywhere, then F = P ∩ X) or ball-only"},
         {"--gouge-check", "G",
          "paper (default: flat end >= r from the parabolic curves) or\n"
          "strict (also >= r from every concave/saddle mesh face)"},
         {"--ball-axis", "A",
          "normal (default, 5-axis) or z (3-axis; unreachable pieces reported)"},
         {"--direction", "D", "u, v or auto (default: per surface the one with fewer passes)"},
         {"--orientation", "O",
          "the side each surface is milled from: auto (default: outward where the\n"
          "part encloses a volume, else the B-rep's side (STEP, BREP), else the side\n"
          "more of the surface is reachable from), as-is (its normal), or flip\n"
          "(the other side; --flip-normals says the same)"},
         {"--feed-flat", "F", "flat-end feed, model units per minute (default 1000)"},
         {"--feed-ball", "F", "ball-end feed, model units per minute (default 1000)"},
         {"--chordal", "T",
          "CL point spacing: chord error, model units (default H/10; taken\n"
          "out of the scallop budget)"},
         {"--tolerance", "T", "region map resolution relative to each Bezier patch (default 1e-4)"},
         {"--out", "DIR", "write toolpath.apt, toolpath.ngc, report.json, toolpath.svg to DIR"},
         {"--report", "",
          "also write DIR/report.html (see 'report') from the same plan: region\n"
          "map, toolpath and its checks; no 3-D views (it says so)"},
         {"--machine", "M",
          "G-code kinematics: xyz (3-axis; default when every axis is +z) or\n"
          "ac-table (A about X, then C about Z, table-table; default otherwise)"},
         {"--c-axis", "X,Y", "ac-table: where the C axis crosses z = 0 (default 0,0)"},
         {"--a-axis", "Y,Z", "ac-table: where the A axis crosses x = 0 (default 0,0)"},
         {"--a-limits", "MIN,MAX", "ac-table: A travel in degrees (default -180,180)"},
         {"--interference", "on|off",
          "check the tool against every surface (default on):\n"
          "flat end -> ball, ball axis tilted, else not emitted"},
         {"--tool-length", "L",
          "tool solid above the tip for the interference check\n"
          "(default: unbounded, up to the model's box)"},
         {"--max-tilt", "DEG", "largest ball-axis tilt off the normal (default 60)"},
         {"--max-check-positions", "N",
          "refuse (exit 2) a toolpath whose interference check would test\n"
          "more than about N tool positions (default 5000000; 0: no bound)"},
         {"--max-cl-points", "N",
          "refuse (exit 2) a toolpath of more than about N CL points, estimated\n"
          "before planning (default 5000000; 0: no bound)"},
         faces_option()},
        "toolpath: flat end on convex regions, ball end elsewhere",
        "Plans adaptive iso-parametric passes with scallop height <= H, splits them at the\n"
        "certified roots of K, gives convex pieces farther than R from every parabolic\n"
        "curve to the flat end (held along the normal) and the rest to the ball end, and\n"
        "prints lengths and times next to the ball-only toolpath's. The local-gouge\n"
        "trimming is computed symbolically and with the AABB tree; both are reported."},
       run_mill},
      {{"verify",
        {"SURFACE"},
        {{"--toolpath", "FILE", "the report.json of 'regionmill mill' to check (required)"},
         {"--scallop", "H",
          "allowed scallop height (default: the report's parameters.scallop;\n"
          "a report planned for a larger one fails)"},
         {"--gouge-tolerance", "T",
          "allowed gouge depth (default h / 2; a report whose h / 2 is larger\n"
          "fails)"},
         {"--samples", "N", "about N surface samples in all (default: --density)"},
         {"--density", "D", "samples across each strip between passes (default 6)"},
         {"--max-positions", "N",
          "refuse (exit 2) a toolpath whose moves would be split into more than\n"
          "N tool positions and swept pieces (default 20000000)"},
         {"--tool-length", "L",
          "gouge check: the tool solid ends L above its tip\n"
          "(default: the report's parameters.tool_length; 0 = unbounded)"},
         {"--no-exemption", "", "count inaccessible samples as failures too"},
         {"--json", "", "print the result as JSON"}},
        "independent scallop and gouge check of a toolpath",
        "Checks the toolpath in --toolpath FILE (report.json of 'regionmill mill') against\n"
        "SURFACE without the planner's code: the faces, tools, flip_normals and scallop\n"
        "height h come from the report (--flip-normals may only restate the report's\n"
        "flip_normals: given for a report planned without it, verify exits 2). Samples the\n"
        "milled faces densely (trims honoured)\n"
        "and measures at each sample the scallop: the distance along the normal to the\n"
        "swept tool solids (ball: spheres and holder; flat end: cylinders), samples with no\n"
        "tool within 10 h being uncovered; and for every tool position the depth to which\n"
        "the surface (a fine mesh of every face, AABB tree) enters the tool solid. Prints\n"
        "max/p99 scallop, uncovered fraction and max gouge depth with where they are.\n"
        "Prints the limits used and where each came from (given, or from the report).\n"
        "Exit status: 0 when scallop <= h, no sample is uncovered and gouge <= tolerance;\n"
        "3 when the check fails or the report was planned for looser limits than\n"
        "--scallop / --gouge-tolerance give; 2 on bad input."},
       run_verify},
      {{"report",
        {"SURFACE"},
        {{"--out", "DIR", "write report.html to DIR (required)"},
         {"--tolerance", "T",
          "region map: smallest cell, relative to each Bezier patch (default 1e-4)"},
         {"--tool-radius", "R",
          "also plan the toolpath (as mill): flat-end and ball radius, model units"},
         {"--scallop", "H",
          "the toolpath's largest scallop height, model units (with --tool-radius)"},
         {"--chordal", "T",
          "3-D views: mesh chordal tolerance relative to the box diagonal (default 5e-3)"},
         faces_option()},
        "certified classification report (one self-contained HTML file)",
        "Writes DIR/report.html: the model summary, region areas and fractions, parabolic\n"
        "curves and singular points, the certificate breakdown, the 3-D views' mesh and its\n"
        "cross-check, with --tool-radius R --scallop H the toolpath summary (as 'mill' with\n"
        "its other options at their defaults) and the gouge cross-check; pictures (region map,\n"
        "3-D views coloured by region, toolpath) inline; every number names its field in the\n"
        "embedded classification.json / report.json / mesh.json. No network resources, no\n"
        "scripts; written atomically when everything is computed."},
       run_report},
  };
  return table;
}

}  // namespace regionmill::cli
