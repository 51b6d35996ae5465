// `regionmill example NAME`
#include <functional>
#include <ostream>
#include <utility>

#include <regionmill/io/surface_json.h>
#include <regionmill/kernel/analytic_surfaces.h>
#include "commands.h"

namespace regionmill::cli {

namespace {

using Maker = std::function<NurbsSurface()>;

const std::vector<std::pair<std::string, Maker>>& makers() {
  static const std::vector<std::pair<std::string, Maker>> table = {
      {"sphere-octant", [] { return analytic::sphere_octant(); }},
      {"torus", [] { return analytic::torus(); }},
      {"cylinder", [] { return analytic::cylinder(); }},
      {"saddle", [] { return analytic::saddle(); }},
      {"monkey-saddle", [] { return analytic::monkey_saddle(); }},
      {"plane", [] { return analytic::plane(); }},
      // A cubic S-shaped profile swept along y: a generalised cylinder, K == 0
      // exactly, with both signs of the other principal curvature.
      {"extrusion",
       [] {
         return analytic::extrusion({0, 1, 2, 3}, {0, 2}, {0, 1, -1, 0});
       }},
  };
  return table;
}

}  // namespace

const std::vector<std::string>& example_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const auto& m : makers()) n.push_back(m.first);
    return n;
  }();
  return names;
}

int run_example(const ParsedArgs& args, std::ostream& out, std::ostream& /*err*/) {
  const std::string& name = args.positionals.at(0);
  for (const auto& [n, make] : makers()) {
    if (n != name) continue;
    Model m;
    m.units = "mm";
    m.surfaces.push_back({n, make(), args.has("--flip-normals"), {}, {}, {}});
    out << write_surface_json(m);
    return 0;
  }
  std::string list;
  for (const std::string& n : example_names()) list += (list.empty() ? "" : ", ") + n;
  throw UsageError("unknown example '" + name + "' (choose one of: " + list + ")", "example");
}

}  // namespace regionmill::cli
