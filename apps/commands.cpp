#include "apps/commands.h"

namespace regionmill::cli {

namespace {
std::string join(const std::vector<std::string>& v, const char* sep) {
  std::string s;
  for (const std::string& x : v) s += (s.empty() ? "" : sep) + x;
  return s;
}
}  // namespace

const std::vector<OptionSpec>& common_options() {
  static const std::vector<OptionSpec> options = {
      {"--help", "", "show this help and exit"},
      {"--version", "", "print the version and exit"},
      {"--flip-normals", "", "reverse every surface's normal (XOR with its own flip_normal)"},
      {"--quiet", "", "no notes or progress on standard error (errors still are)"},
  };
  return options;
}

const std::vector<Command>& commands() {
  static const std::vector<Command> table = {
      {{"info",
        {"SURFACE"},
        {},
        "JSON summary of a surface file",
        "Prints a JSON summary of SURFACE on standard output: units, and per surface its\n"
        "index, name, degrees, control point and knot counts, whether it is rational, its\n"
        "Bezier patch counts, flip_normal and the box of its control points; plus the box\n"
        "of the whole model."},
       run_info},
      {{"classify",
        {"SURFACE"},
        {{"--points", "CSV",
          "classify the points listed in CSV: a header row naming the columns\n"
          "surface, u, v (any order; other columns ignored), '#' lines are comments"},
         {"--tolerance", "T", "region map: smallest cell, relative to each Bezier patch (default 1e-4)"},
         {"--out", "DIR", "region map: write classification.json, regions.svg, parabolic.obj to DIR"}},
        "certified curvature class of surface points",
        "With --points CSV, prints one CSV row per input point on standard output:\n"
        "  surface,u,v,x,y,z,K,label,certificate\n"
        "where label is convex, concave, saddle, parabolic, developable, flat or degenerate\n"
        "and certificate says which arithmetic proved it (interval or exact). Labels are\n"
        "never guessed: every sign is decided rigorously."},
       run_classify},
      {{"example",
        {"NAME"},
        {},
        "write an exact analytic example surface as JSON",
        "Prints the analytic surface NAME as surface JSON on standard output. NAME is one of:\n"
        "  " +
            join(example_names(), ", ") +
            "\nWith --flip-normals the surface is written with flip_normal true."},
       run_example},
  };
  return table;
}

}  // namespace regionmill::cli
