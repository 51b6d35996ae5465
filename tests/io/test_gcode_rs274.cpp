// Runs our G-code through LinuxCNC's standalone rs274ngc interpreter (Debian package
// linuxcnc-uspace, `rs274 -t TOOLS.tbl -g PROGRAM.ngc CANON.txt`) and compares its
// canonical moves, STRAIGHT_TRAVERSE / STRAIGHT_FEED(x, y, z, a, b, c) printed with 4
// decimals, with our machine poses and, through the ac-table kinematics, with the CL
// points. Without rs274 the test fails when CI=true and is skipped (with a warning)
// otherwise.
#include <sys/stat.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <regionmill/io/gcode_writer.h>
#include <regionmill/io/number_text.h>
#include <regionmill/toolpath/toolpath_linking.h>
#include "toolpath_fixtures.h"

using namespace regionmill;

namespace {

/// rs274 from REGIONMILL_RS274 or the PATH; empty when there is none.
std::string find_rs274() {
  if (const char* e = std::getenv("REGIONMILL_RS274")) return access(e, X_OK) == 0 ? e : "";
  const char* path = std::getenv("PATH");
  std::istringstream s(path ? path : "/usr/bin:/bin");
  for (std::string dir; std::getline(s, dir, ':');) {
    const std::string f = (dir.empty() ? "." : dir) + "/rs274";
    if (access(f.c_str(), X_OK) == 0) return f;
  }
  return "";
}

/// The rs274 executable, or "" after failing (CI) or warning (elsewhere).
std::string rs274_or_skip() {
  const std::string exe = find_rs274();
  if (exe.empty()) {
    const char* ci = std::getenv("CI");
    const std::string msg =
        "rs274 (LinuxCNC's G-code interpreter) not found: install Debian's linuxcnc-uspace "
        "(scripts/install-deps) or set REGIONMILL_RS274";
    if (ci && std::string(ci) == "true") FAIL(msg);
    WARN("SKIPPED: " << msg);
  }
  return exe;
}

std::string read_all(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

struct Canonical {
  bool rapid;
  double v[6];  // x y z a b c
};

struct Rs274Run {
  int status = -1;
  std::string errors;               // stderr without the "executing" banner
  std::vector<Canonical> motions;   // STRAIGHT_TRAVERSE / STRAIGHT_FEED
  std::vector<double> feed_before;  // the last SET_FEED_RATE before each motion
  std::vector<int> tools;           // CHANGE_TOOL(n), in order
  bool program_end = false;
};

Rs274Run run_rs274(const std::string& exe, const std::string& program) {
  char dir_template[] = "/tmp/regionmill-rs274-XXXXXX";
  const char* dir = mkdtemp(dir_template);
  REQUIRE(dir != nullptr);
  const std::string d = dir;
  std::ofstream(d + "/prog.ngc") << program;
  // Tool length offsets do not change the canonical coordinates; diameters as ours.
  std::ofstream(d + "/tools.tbl") << "T1 P1 Z0 D3 ;flat end\nT2 P2 Z0 D1 ;ball end\n";
  const std::string cmd =
      "cd '" + d + "' && '" + exe + "' -t tools.tbl -g prog.ngc canon.txt 2> err.txt";
  Rs274Run r;
  const int st = std::system(cmd.c_str());
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  std::istringstream err(read_all(d + "/err.txt"));
  for (std::string l; std::getline(err, l);)
    if (trim(l) != "executing" && !trim(l).empty()) r.errors += l + "\n";
  std::istringstream canon(read_all(d + "/canon.txt"));
  double feed = 0;
  for (std::string l; std::getline(canon, l);) {
    const bool traverse = l.find("STRAIGHT_TRAVERSE(") != std::string::npos;
    const bool feedmove = l.find("STRAIGHT_FEED(") != std::string::npos;
    const std::size_t open = l.find('('), close = l.rfind(')');
    if (l.find("SET_FEED_RATE(") != std::string::npos) feed = std::stod(l.substr(open + 1));
    if (l.find("CHANGE_TOOL(") != std::string::npos)
      r.tools.push_back(std::stoi(l.substr(open + 1)));
    if (l.find("PROGRAM_END()") != std::string::npos) r.program_end = true;
    if (!traverse && !feedmove) continue;
    Canonical c{traverse, {}};
    std::istringstream args(l.substr(open + 1, close - open - 1));
    std::string tok;
    for (int k = 0; k < 6; ++k) {
      REQUIRE(std::getline(args, tok, ','));
      const ParsedDouble p = parse_double(trim(tok));
      REQUIRE(p.status == NumberStatus::Ok);
      c.v[k] = p.value;
    }
    r.motions.push_back(c);
    r.feed_before.push_back(feed);
  }
  for (const char* f : {"prog.ngc", "tools.tbl", "canon.txt", "err.txt"})
    std::remove((d + "/" + f).c_str());
  rmdir(d.c_str());
  return r;
}

}  // namespace

TEST_CASE("rs274 runs the ac-table program, canonical moves match poses and CL points",
          "[gcode][rs274]") {
  const std::string exe = rs274_or_skip();
  if (exe.empty()) return;
  const Toolpath tp = test::sphere_toolpath(true);
  const std::vector<Move> moves = link_toolpath(tp);
  GcodeOptions o;
  o.kinematics = Kinematics::AcTable;
  o.ac.c_axis = Vec2(2, -1);
  o.ac.a_axis = Vec2(0.5, -30);
  const GcodeProgram prog = generate_gcode(tp, moves, o);
  const Rs274Run r = run_rs274(exe, prog.text);
  INFO(r.errors);
  REQUIRE(r.status == 0);
  CHECK(r.errors.empty());
  CHECK(r.program_end);
  CHECK(r.tools == std::vector<int>{1, 2});
  REQUIRE(r.motions.size() == prog.motions.size());
  for (std::size_t i = 0; i < r.motions.size(); ++i) {
    const Canonical& c = r.motions[i];
    const GcodeMotion& g = prog.motions[i];
    const Move& m = moves[g.move];
    INFO("motion " << i << ", move " << g.move << " (" << to_string(m.kind) << ")");
    CHECK(c.rapid == g.rapid);
    // Printed with 4 decimals: within 5e-5 of ours.
    const double ours[6] = {g.pose.x, g.pose.y, g.pose.z, g.pose.a, 0.0, g.pose.c};
    for (int k = 0; k < 6; ++k) CHECK(std::abs(c.v[k] - ours[k]) <= 6e-5);
    // Back through the kinematics to the part: 5e-5 deg over a lever of <= 60.
    const ClPoint back = ac_table_part_point(o.ac, {c.v[0], c.v[1], c.v[2], c.v[3], c.v[5]});
    if (!g.inserted) CHECK(g.cl.tip == m.tip);
    if (!g.inserted) CHECK(g.cl.axis == m.axis);
    CHECK((back.tip - g.cl.tip).norm() <= 2e-4);
    CHECK((back.axis - g.cl.axis).norm() <= 3e-6);
    // Inverse time: the interpreter turns F (1/min) into a rate over the machine move,
    // XYZ length (or, for a move of the rotary axes only, their length) times F.
    if (!g.rapid && i > 0) {
      const MachinePose& p = prog.motions[i - 1].pose;
      const double lin = std::sqrt(std::pow(g.pose.x - p.x, 2) + std::pow(g.pose.y - p.y, 2) +
                                   std::pow(g.pose.z - p.z, 2));
      const double rot = std::hypot(g.pose.a - p.a, g.pose.c - p.c);
      const double length = lin > 1e-6 ? lin : rot;
      CHECK(r.feed_before[i] == Approx(g.f * length).epsilon(1e-5).margin(1e-3));
    }
  }
}

TEST_CASE("rs274 runs the xyz program, in mm and in inches", "[gcode][rs274]") {
  const std::string exe = rs274_or_skip();
  if (exe.empty()) return;
  for (const char* units : {"mm", "inch"}) {
    Toolpath tp = test::sphere_toolpath(false);
    tp.units = units;
    const std::vector<Move> moves = link_toolpath(tp);
    const GcodeProgram prog = generate_gcode(tp, moves);
    const Rs274Run r = run_rs274(exe, prog.text);
    INFO(units << ": " << r.errors);
    REQUIRE(r.status == 0);
    CHECK(r.errors.empty());
    CHECK(r.tools == std::vector<int>{1, 2});
    REQUIRE(r.motions.size() == prog.motions.size());
    for (std::size_t i = 0; i < r.motions.size(); ++i) {
      const Canonical& c = r.motions[i];
      const Move& m = moves[prog.motions[i].move];
      CHECK(c.rapid == prog.motions[i].rapid);
      for (int k = 0; k < 3; ++k) CHECK(std::abs(c.v[k] - m.tip[k]) <= 6e-5);
      for (int k = 3; k < 6; ++k) CHECK(c.v[k] == 0);
      if (!c.rapid) CHECK(r.feed_before[i] == Approx(m.feed));
    }
  }
}
