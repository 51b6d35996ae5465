// The programs of examples/ (library API), run as a user would run them, with
// what they print checked against the analytic torus R = 2, r = 1: K = cos a / (r (R + r cos a))
// in [-1, 1/3]; parabolic circles z = +-1 of radius 2, length 4 pi; convex area
// 2 pi r (pi R + 2 r) = 4 pi^2 + 4 pi, saddle area 4 pi^2 - 4 pi.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "apps/cli_runner.h"  // ScratchDir, shell_quote, slurp, Csv

using namespace regionmill::test;

namespace {

const double pi = std::acos(-1.0);

CliResult run(const std::string& program, const std::vector<std::string>& args,
              const std::string& stdin_file = "/dev/null") {
  static int counter = 0;
  const std::string tag = std::to_string(++counter);
  const std::string out = scratch().file("example_out" + tag),
                    err = scratch().file("example_err" + tag);
  std::string cmd = shell_quote(program);
  for (const std::string& a : args) cmd += " " + shell_quote(a);
  cmd += " >" + shell_quote(out) + " 2>" + shell_quote(err) + " <" + shell_quote(stdin_file);
  const int raw = std::system(cmd.c_str());
  CliResult r;
  if (raw != -1 && WIFEXITED(raw)) r.status = WEXITSTATUS(raw);
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

// "name value name value ..." after `prefix:` on the line that starts with it.
std::map<std::string, double> pairs(const std::string& text, const std::string& prefix) {
  std::istringstream in(text);
  std::map<std::string, double> m;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind(prefix + ":", 0) != 0) continue;
    std::istringstream l(line.substr(prefix.size() + 1));
    std::string name;
    double value;
    while (l >> name >> value) m[name] = value;
  }
  return m;
}

struct Polyline {
  int surface = -1;
  bool closed = false;
  long vertices = 0;
  double length = 0, box[6] = {};
};

struct MeshSummary {
  long vertices = -1, faces = -1, polylines = -1;
  double chordal = -1, kmin = 0, kmax = 0;
  std::map<std::string, double> labels, regions, areas;
  std::vector<Polyline> parabolic;
};

MeshSummary parse_mesh_summary(const std::string& out) {
  MeshSummary s;
  std::istringstream in(out);
  for (std::string line; std::getline(in, line);) {
    long crossings;
    char closed[8];
    Polyline p;
    if (std::sscanf(line.c_str(), "mesh: %ld vertices, %ld faces, chordal tolerance %lf, %ld",
                    &s.vertices, &s.faces, &s.chordal, &crossings) == 4)
      continue;
    if (std::sscanf(line.c_str(), "K range: %lf %lf", &s.kmin, &s.kmax) == 2) continue;
    if (std::sscanf(line.c_str(), "parabolic polylines: %ld", &s.polylines) == 1) continue;
    int index;
    if (std::sscanf(line.c_str(),
                    "polyline %d: surface %d, %7[a-z], %ld vertices, length %lf, box %lf %lf %lf "
                    "%lf %lf %lf",
                    &index, &p.surface, closed, &p.vertices, &p.length, &p.box[0], &p.box[1],
                    &p.box[2], &p.box[3], &p.box[4], &p.box[5]) == 11) {
      p.closed = std::string(closed) == "closed";
      s.parabolic.push_back(p);
    }
  }
  s.labels = pairs(out, "vertex labels");
  s.regions = pairs(out, "face regions");
  s.areas = pairs(out, "region areas");
  return s;
}

double sum(const std::map<std::string, double>& m) {
  double t = 0;
  for (const auto& [k, v] : m) t += v;
  return t;
}

}  // namespace

TEST_CASE(
    "examples: mesh_from_nurbs tags the torus whose parabolic polylines are the circles z = +-1",
    "[examples][mesh]") {
  const CliResult r = run(REGIONMILL_EXAMPLE_MESH_FROM_NURBS, {});
  INFO(r.out << r.err);
  REQUIRE(r.status == 0);
  const MeshSummary s = parse_mesh_summary(r.out);
  REQUIRE(s.vertices > 1000);
  REQUIRE(s.faces > 2000);
  // Default chordal tolerance: 1e-3 of the control-box diagonal |(6, 6, 2)|.
  REQUIRE(s.chordal == Approx(1e-3 * std::sqrt(76.0)).epsilon(1e-9));
  // Every vertex has one label and every face one region; the torus has no concave part.
  CHECK(sum(s.labels) == s.vertices);
  CHECK(sum(s.regions) == s.faces);
  CHECK(s.labels.at("convex") > 0);
  CHECK(s.labels.at("saddle") > 0);
  CHECK(s.labels.at("parabolic") > 0);  // the circles lie on knot lines: K = 0 exactly there
  CHECK(s.labels.at("concave") == 0);
  CHECK(s.regions.at("concave") == 0);
  CHECK(s.regions.at("undecided") == 0);
  // K at the outer equator 1/3, at the inner one -1 (both are knot lines, hence vertices).
  CHECK(s.kmax == Approx(1.0 / 3).margin(1e-9));
  CHECK(s.kmin == Approx(-1.0).margin(1e-9));
  // An inscribed mesh: areas converge from below, with O(chordal) relative error.
  const double convex = 4 * pi * pi + 4 * pi, saddle = 4 * pi * pi - 4 * pi;
  CHECK(s.areas.at("convex") <= convex);
  CHECK(s.areas.at("convex") >= convex * (1 - 2 * s.chordal));
  CHECK(s.areas.at("saddle") <= saddle);
  CHECK(s.areas.at("saddle") >= saddle * (1 - 2 * s.chordal));
  // Two closed polylines on the circles: inscribed polygons whose sagitta is within the
  // chordal tolerance c, so 4 pi (1 - c / (3 R)) <= length <= 4 pi (2 sin(pi/n) n <= 2 pi).
  REQUIRE(s.polylines == 2);
  REQUIRE(s.parabolic.size() == 2);
  int top = 0, bottom = 0;
  for (const Polyline& p : s.parabolic) {
    CHECK(p.closed);
    CHECK(p.surface == 0);
    CHECK(p.vertices >= 8);
    CHECK(p.length <= 4 * pi * (1 + 1e-12));
    CHECK(p.length >= 4 * pi * (1 - s.chordal / 6));
    for (int k = 0; k < 4; k += 2) {  // x and y span [-2, 2] up to the sagitta
      CHECK(p.box[k] == Approx(-2.0).margin(s.chordal));
      CHECK(p.box[k + 1] == Approx(2.0).margin(s.chordal));
    }
    CHECK(p.box[4] == Approx(p.box[5]).margin(1e-12));  // planar: z constant
    top += std::fabs(p.box[4] - 1) < 1e-12;
    bottom += std::fabs(p.box[4] + 1) < 1e-12;
  }
  CHECK(top == 1);
  CHECK(bottom == 1);
}

TEST_CASE(
    "examples: mesh_from_nurbs reads the teapot (.bpt) with convex and saddle but no concave "
    "region",
    "[examples][mesh]") {
  const CliResult r = run(REGIONMILL_EXAMPLE_MESH_FROM_NURBS,
                          {REGIONMILL_SOURCE_DIR "/data/teapot.bpt", "--flip-normals"});
  INFO(r.out << r.err);
  REQUIRE(r.status == 0);
  const MeshSummary s = parse_mesh_summary(r.out);
  CHECK(sum(s.labels) == s.vertices);
  CHECK(sum(s.regions) == s.faces);
  CHECK(s.regions.at("convex") > 0);
  CHECK(s.regions.at("saddle") > 0);
  CHECK(s.regions.at("concave") == 0);
  CHECK(s.polylines > 0);
  CHECK(static_cast<long>(s.parabolic.size()) == s.polylines);
  for (const Polyline& p : s.parabolic) {
    CHECK(p.vertices >= 2);
    CHECK(p.length > 0);
  }
  CHECK(
      run(REGIONMILL_EXAMPLE_MESH_FROM_NURBS, {REGIONMILL_SOURCE_DIR "/data/no-such.bpt"}).status ==
      2);
}

TEST_CASE(
    "examples: gouge_points classifies CC points at known distances from the parabolic circles",
    "[examples][gouge]") {
  // Points and their exact distance to the circles z = +-1, radius 2 and, for the strict
  // mode, to the torus's saddle part (the inner half rho <= 2 of the tube |(rho, z) - (2, 0)| = 1;
  // -1: its nearest point is on a circle, so the distance is the first one).
  struct Sample {
    double x, y, z, to_curves, to_saddle;
  };
  const double c1 = std::cos(1.0), s1 = std::sin(1.0), c2 = std::cos(2.0), s2 = std::sin(2.0);
  const std::vector<Sample> samples = {
      {2, 0, 1.1, 0.1, 0.1},              // above the top circle
      {2, 0, 1.5, 0.5, 0.5},              //
      {2.2 * c1, 2.2 * s1, -1, 0.2, -1},  // outside the bottom circle (convex side)
      {1.7 * c2, 1.7 * s2, 1, 0.3,
       std::sqrt(1.09) - 1},                          // inside the top circle, near the saddle part
      {0, 0, 1, 2.0, std::sqrt(5.0) - 1},             // on the axis
      {3, 0, 0, std::sqrt(2.0), -1},                  // outer equator
      {1, 0, 0, std::sqrt(2.0), 0.0},                 // inner equator: on the saddle part
      {0.9 * c1, 0.9 * s1, 0, std::sqrt(2.21), 0.1},  // 0.1 inside the inner equator
  };
  std::string csv = "# CC points\nx,y,z\n";
  char line[128];
  for (const Sample& p : samples) {
    std::snprintf(line, sizeof line, "%.17g,%.17g,%.17g\n", p.x, p.y, p.z);
    csv += line;
  }
  const std::string file = scratch().write("cc_points.csv", csv);
  const double r = 0.25;
  for (const bool strict : {false, true}) {
    std::vector<std::string> args = {"--radius", "0.25", file};
    if (strict) args.insert(args.begin(), "--strict");
    const CliResult res = run(REGIONMILL_EXAMPLE_GOUGE_POINTS, args);
    INFO("strict " << strict << "\n" << res.out << res.err);
    REQUIRE(res.status == 0);
    double chordal = -1;
    const std::size_t at = res.err.find("chordal ");
    REQUIRE(at != std::string::npos);
    chordal = std::strtod(res.err.c_str() + at + 8, nullptr);
    REQUIRE(chordal > 0);
    const Csv out(res.out);
    REQUIRE(out.size() == samples.size());
    for (std::size_t i = 0; i < samples.size(); ++i) {
      const Sample& p = samples[i];
      INFO("point " << i);
      CHECK(out.number(i, "x") == p.x);  // printed with 17 digits: exact
      CHECK(out.number(i, "z") == p.z);
      // The mesh is within the chordal tolerance of the surface (Hausdorff), so its
      // distance differs from the exact one by at most that; the samples keep a wider margin.
      double d = p.to_curves;
      if (strict && p.to_saddle >= 0) d = std::min(d, p.to_saddle);
      REQUIRE(std::fabs(d - r) > 2 * chordal);
      CHECK(out.number(i, "closer") == (d < r ? 1 : 0));
      CHECK(out.number(i, "clearance") == Approx(d).margin(chordal));
    }
  }
  CHECK(run(REGIONMILL_EXAMPLE_GOUGE_POINTS, {file}).status == 2);  // no --radius
}
