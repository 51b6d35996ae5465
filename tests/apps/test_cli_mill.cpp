// `regionmill mill` end to end on the Monge patch z = -x^3 - y^2 on [-1, 1]^2 (upward
// normal: convex for x > 0, saddle for x < 0, parabolic line x = 0): every output is
// written, `verify` (independent of the planner) passes for the paper and adaptive
// strategies, adaptive is shorter than paper = ball-only, the flat end stays r away from
// x = 0, and LinuxCNC's rs274 runs the G-code.
#include <catch2/catch.hpp>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include <regionmill/io/loaded_model.h>
#include <regionmill/io/mill_job.h>
#include <regionmill/io/surface_reader.h>

#include "cli_runner.h"

using namespace regionmill::test;

namespace {

nlohmann::json mill(const std::string& surface, const std::string& dir,
                    const std::string& strategy) {
  const CliResult r =
      run_cli({"mill", surface, "--tool-radius", "0.1", "--scallop", "0.002", "--strategy",
               strategy, "--feed-flat", "2000", "--feed-ball", "1000", "--out", dir, "--quiet"});
  INFO(r.err);
  REQUIRE(r.status == 0);
  for (const char* f : {"report.json", "toolpath.apt", "toolpath.ngc", "toolpath.svg"})
    CHECK(std::filesystem::exists(dir + "/" + f));
  return nlohmann::json::parse(slurp(dir + "/report.json"));
}

}  // namespace

TEST_CASE("cli: mill + verify on a convex/saddle Monge patch, adaptive < paper = ball-only",
          "[apps][mill]") {
  const std::string surface = scratch().write("monge.json", monge_json());
  const nlohmann::json paper = mill(surface, scratch().file("mill-paper"), "paper");
  const nlohmann::json adaptive = mill(surface, scratch().file("mill-adaptive"), "adaptive");
  const nlohmann::json ball = mill(surface, scratch().file("mill-ball"), "ball-only");
  const double lp = paper["summary"]["length"]["total"],
               la = adaptive["summary"]["length"]["total"], lb = ball["summary"]["length"]["total"];
  // The same curves; the splits at kappa roots and trims add CL vertices (chords ~ arcs).
  CHECK(lp == Approx(lb).epsilon(1e-5));
  CHECK(la < lp);
  CHECK(double(adaptive["summary"]["time"]["total"]) < double(paper["summary"]["time"]["total"]));
  CHECK(double(paper["summary"]["time"]["total"]) < double(ball["summary"]["time"]["total"]));
  CHECK(bool(adaptive["cross_check"]["agree"]));
  // Flat end: convex side only (x > 0), at least r = 0.1 from the parabolic line x = 0.
  long flat = 0;
  for (const auto& p : adaptive["passes"]) {
    if (p["tool"] != "flat") continue;
    for (const auto& c : p["cc"]) {
      ++flat;
      CHECK(double(c[0]) >= 0.1 * (1 - 1e-9));
    }
  }
  CHECK(flat > 100);
  for (const char* s : {"mill-paper", "mill-adaptive"}) {
    const CliResult v =
        run_cli({"verify", surface, "--toolpath", scratch().file(s) + "/report.json", "--quiet"});
    INFO(v.out << v.err);
    CHECK(v.status == 0);
  }
}

TEST_CASE("cli: mill's G-code runs through LinuxCNC rs274", "[apps][mill][rs274]") {
  const char* env = std::getenv("REGIONMILL_RS274");
  std::string rs274 = env ? env : "";
  if (rs274.empty())
    for (const char* d : {"/usr/bin/rs274", "/usr/local/bin/rs274"})
      if (std::filesystem::exists(d)) rs274 = d;
  if (rs274.empty()) {
    REQUIRE(std::getenv("CI") == nullptr);  // CI installs linuxcnc-uspace
    WARN("SKIPPED: rs274 not found (install linuxcnc-uspace)");
    return;
  }
  const std::string surface = scratch().write("monge-rs.json", monge_json());
  mill(surface, scratch().file("mill-rs"), "adaptive");
  const std::string tools = scratch().write("tools.tbl", "T1 P1 Z0 D0.2\nT2 P2 Z0 D0.2\n");
  const std::string canon = scratch().file("canon.txt"), errs = scratch().file("rs274.err");
  const int status = std::system((shell_quote(rs274) + " -t " + shell_quote(tools) + " -g " +
                                  shell_quote(scratch().file("mill-rs") + "/toolpath.ngc") + " " +
                                  shell_quote(canon) + " 2> " + shell_quote(errs))
                                     .c_str());
  INFO(slurp(errs));
  CHECK(status == 0);
  CHECK(slurp(canon).find("STRAIGHT_FEED") != std::string::npos);
}

TEST_CASE("cli: mill --ball-axis z writes 3-axis G-code and vertical axes", "[apps][mill]") {
  const std::string surface = scratch().write("monge-z.json", monge_json());
  const std::string dir = scratch().file("mill-z");
  const CliResult r =
      run_cli({"mill", surface, "--tool-radius", "0.1", "--scallop", "0.002", "--strategy",
               "ball-only", "--ball-axis", "z", "--out", dir, "--quiet"});
  INFO(r.err);
  REQUIRE(r.status == 0);
  const nlohmann::json j = nlohmann::json::parse(slurp(dir + "/report.json"));
  long points = 0;
  for (const auto& p : j["passes"])
    for (const auto& c : p["cl"]) {
      ++points;
      CHECK(double(c[5]) == 1.0);
    }
  CHECK(points > 100);
  const std::string ngc = slurp(dir + "/toolpath.ngc");
  CHECK(ngc.find(" A") == std::string::npos);  // 3-axis: no rotary words
  const CliResult v = run_cli({"verify", surface, "--toolpath", dir + "/report.json", "--quiet"});
  INFO(v.out << v.err);
  CHECK(v.status == 0);
}

TEST_CASE("cli: teapot mill + verify pass for paper and adaptive (global interference)",
          "[apps][mill][teapot]") {
  // r = rho = 2 % and h = 1e-3 of the teapot's size, as scripts/demo runs it. The spout
  // and handle enter the body and the lid sits in the rim: without the interference
  // check verify finds full-radius gouges there.
  const std::string teapot = REGIONMILL_SOURCE_DIR "/data/teapot.bpt";
  double planned[2] = {0, 0};
  int k = 0;
  for (const char* strategy : {"paper", "adaptive"}) {
    const std::string dir = scratch().file(std::string("teapot-") + strategy);
    const CliResult r =
        run_cli({"mill", teapot, "--flip-normals", "--tool-radius", "0.16", "--scallop", "0.008",
                 "--strategy", strategy, "--out", dir, "--quiet"});
    INFO(r.err);
    REQUIRE(r.status == 0);
    const nlohmann::json rep = nlohmann::json::parse(slurp(dir + "/report.json"));
    const auto& x = rep["interference"];
    CHECK(bool(x["enabled"]));
    CHECK(long(x["flat_to_ball"]) > 0);  // the flat end under the spout, in the rim
    CHECK(long(x["tilted"]) > 0);        // ball holders past the spout and handle
    CHECK(long(x["inaccessible"]) > 0);  // concave corners narrower than the ball
    for (const auto& u : rep["unreachable"]) CHECK(u["reason"] == "inaccessible");
    planned[k++] = rep["summary"]["planned_length"]["total"];
    const CliResult v =
        run_cli({"verify", teapot, "--toolpath", dir + "/report.json", "--json", "--quiet"});
    INFO(strategy << ": " << v.out << v.err);
    CHECK(v.status == 0);
    const nlohmann::json j = nlohmann::json::parse(v.out);
    CHECK(bool(j["passed"]));
    CHECK(double(j["gouge"]["max_depth"]) <= double(j["gouge"]["tolerance"]));
    CHECK(long(j["coverage"]["uncovered"]) == 0);
    CHECK(long(j["scallop"]["over_limit"]) == 0);
    CHECK(double(j["scallop"]["max"]) <= 0.008);
    // The exempt samples are a minority, and `--no-exemption` fails them.
    CHECK(double(j["coverage"]["inaccessible"]) < 0.15 * double(j["coverage"]["samples"]));
    if (k == 2)
      CHECK(run_cli(
                {"verify", teapot, "--toolpath", dir + "/report.json", "--no-exemption", "--quiet"})
                .status == 3);
  }
  CHECK(planned[1] < planned[0]);  // adaptive < paper, as planned (like for like)
}

TEST_CASE("cli: teapot mill + verify pass with the passes along u and along v",
          "[apps][mill][teapot]") {
  // Either fixed direction: inaccessible positions of the ball passes the check adds
  // inside strips handed to the ball end are moved across their iso curve too (towards
  // the strip's curves); before, --direction v left scallops of 0.0085 > h next to the
  // rim seam, where only such a pass ran.
  const std::string teapot = REGIONMILL_SOURCE_DIR "/data/teapot.bpt";
  for (const char* d : {"u", "v"}) {
    const std::string dir = scratch().file(std::string("teapot-dir-") + d);
    const CliResult r = run_cli({"mill", teapot, "--flip-normals", "--tool-radius", "0.16",
                                 "--scallop", "0.008", "--direction", d, "--out", dir, "--quiet"});
    INFO(d << ": " << r.err);
    REQUIRE(r.status == 0);
    const nlohmann::json rep = nlohmann::json::parse(slurp(dir + "/report.json"));
    CHECK(long(rep["interference"]["intermediate_passes"]) > 0);
    CHECK(long(rep["interference"]["shifted"]) > 0);
    const CliResult v =
        run_cli({"verify", teapot, "--toolpath", dir + "/report.json", "--json", "--quiet"});
    INFO(v.out << v.err);
    CHECK(v.status == 0);
    const nlohmann::json j = nlohmann::json::parse(v.out);
    CHECK(long(j["scallop"]["over_limit"]) == 0);
    CHECK(double(j["scallop"]["max"]) <= 0.008);
    CHECK(double(j["gouge"]["max_depth"]) <= double(j["gouge"]["tolerance"]));
    CHECK(long(j["coverage"]["uncovered"]) == 0);
  }
}

TEST_CASE("cli: mill --faces keeps the tool clear of the faces it does not mill",
          "[apps][mill][teapot]") {
  // The teapot's upper body (faces 4-7) alone has nothing in the way; the spout and the
  // handle enter it. Milling only those faces must still keep every tool position off
  // the rest of the part, which verify (it checks against every face of the file) sees.
  const std::string teapot = REGIONMILL_SOURCE_DIR "/data/teapot.bpt";
  const std::string dir = scratch().file("teapot-faces");
  const CliResult r = run_cli({"mill", teapot, "--flip-normals", "--faces", "4-7", "--tool-radius",
                               "0.16", "--scallop", "0.008", "--out", dir, "--quiet"});
  INFO(r.err);
  REQUIRE(r.status == 0);
  const nlohmann::json rep = nlohmann::json::parse(slurp(dir + "/report.json"));
  for (const auto& p : rep["passes"]) CHECK((int(p["surface"]) >= 4 && int(p["surface"]) <= 7));
  CHECK(long(rep["interference"]["tilted"]) > 0);  // holders past the spout and the handle
  const CliResult v =
      run_cli({"verify", teapot, "--toolpath", dir + "/report.json", "--json", "--quiet"});
  INFO(v.out << v.err);
  REQUIRE(v.status != 2);
  // What this test is about: no tool position gouges the faces left unmilled. (The
  // scallop of this subset run is not the point here: 20 of 74 108 samples near v = 0 of
  // face 4 exceed h by up to 7 %, where passes were cut as inaccessible.)
  const nlohmann::json j = nlohmann::json::parse(v.out);
  CHECK(long(j["gouge"]["gouging_positions"]) == 0);
  CHECK(double(j["gouge"]["max_depth"]) <= double(j["gouge"]["tolerance"]));
  CHECK(long(j["gouge"]["tool_positions"]) > 1000);
}

TEST_CASE("cli: mill refuses a toolpath over --max-check-positions, writing nothing",
          "[apps][mill][malformed]") {
  const std::string teapot = REGIONMILL_SOURCE_DIR "/data/teapot.bpt";
  const std::string dir = scratch().file("teapot-limit");
  const CliResult r =
      run_cli({"mill", teapot, "--flip-normals", "--tool-radius", "0.16", "--scallop", "0.008",
               "--max-check-positions", "1000", "--out", dir, "--quiet"});
  // 1000: below the bound from the area alone (about 3.7e3), refused before planning.
  CHECK(r.status == 2);
  CHECK_THAT(r.err,
             Catch::StartsWith("regionmill: the interference check would test at least about "));
  CHECK_THAT(r.err, Catch::Contains("(limit 1000;"));
  CHECK_THAT(r.err, Catch::Contains("--max-check-positions"));
  CHECK_FALSE(std::filesystem::exists(dir + "/report.json"));
  CHECK_FALSE(std::filesystem::exists(dir + "/toolpath.apt"));
  // 10 000: above that bound, below what the planned passes need: refused after planning.
  const CliResult later =
      run_cli({"mill", teapot, "--flip-normals", "--tool-radius", "0.16", "--scallop", "0.008",
               "--max-check-positions", "10000", "--out", dir, "--quiet"});
  CHECK(later.status == 2);
  CHECK_THAT(later.err, Catch::StartsWith("regionmill: the interference check would test about "));
  CHECK_THAT(later.err, Catch::Contains("(limit 10000)"));
  CHECK_FALSE(std::filesystem::exists(dir + "/report.json"));
  for (const char* bad : {"-1", "1.5", "x"}) {
    const CliResult b = run_cli({"mill", teapot, "--tool-radius", "0.16", "--scallop", "0.008",
                                 "--max-check-positions", bad});
    CHECK(b.status == 2);
    CHECK_THAT(b.err, Catch::Contains("--max-check-positions must be a whole number"));
  }
}

TEST_CASE("cli: mill without the interference check is bounded by --max-cl-points",
          "[apps][mill][malformed]") {
  // The teapot at h = 1e-7: at least about 1e8 CL points; no check positions to bound.
  const std::string teapot = REGIONMILL_SOURCE_DIR "/data/teapot.bpt";
  const std::string dir = scratch().file("teapot-cl-limit");
  const auto t0 = std::chrono::steady_clock::now();
  const CliResult r = run_cli({"mill", teapot, "--tool-radius", "0.16", "--scallop", "1e-7",
                               "--interference", "off", "--out", dir, "--quiet"});
  CHECK(std::chrono::steady_clock::now() - t0 < std::chrono::seconds(2));
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Catch::StartsWith("regionmill: the toolpath would have at least about "));
  CHECK_THAT(r.err, Catch::Contains("CL points (limit 5000000;"));
  CHECK_THAT(r.err, Catch::Contains("(or raise --max-cl-points)"));
  CHECK_FALSE(std::filesystem::exists(dir));
  // 0: no bound (not run here: it would plan for hours); a bad value is a usage error.
  for (const char* bad : {"-1", "1.5", "x"}) {
    const CliResult b = run_cli(
        {"mill", teapot, "--tool-radius", "0.16", "--scallop", "0.008", "--max-cl-points", bad});
    CHECK(b.status == 2);
    CHECK_THAT(b.err, Catch::Contains("--max-cl-points must be a whole number"));
  }
}

namespace {

// report.json without what depends on the clock.
nlohmann::json without_timing(nlohmann::json j) {
  if (j.is_object()) {
    nlohmann::json out = nlohmann::json::object();
    for (auto it = j.begin(); it != j.end(); ++it) {
      const std::string& k = it.key();
      if (k.find("second") != std::string::npos || k.find("time") != std::string::npos) continue;
      out[k] = without_timing(it.value());
    }
    return out;
  }
  if (j.is_array())
    for (auto& x : j) x = without_timing(x);
  return j;
}

}  // namespace

TEST_CASE("library: run_mill_job + write_mill_documents write what `mill` writes",
          "[apps][mill][library]") {
  const std::string surface = scratch().write("monge-lib.json", monge_json());
  const std::string cli_dir = scratch().file("mill-cli"), lib_dir = scratch().file("mill-lib");
  const CliResult r = run_cli({"mill", surface, "--tool-radius", "0.1", "--scallop", "0.002",
                               "--feed-flat", "2000", "--out", cli_dir, "--quiet"});
  INFO(r.err);
  REQUIRE(r.status == 0);

  regionmill::MillJobOptions o;
  o.plan.tool_radius = 0.1;
  o.plan.scallop = 0.002;
  o.plan.chordal = 0.1 * o.plan.scallop;  // as the CLI's default
  o.plan.feed_flat = 2000;
  o.source = surface;
  const regionmill::LoadedModel m =
      regionmill::take_all_surfaces(regionmill::read_surface_file(surface));
  const regionmill::MillJob job = regionmill::run_mill_job(m, o);
  CHECK(job.result.summary.flat_passes > 0);
  CHECK(job.documents.report_html.empty());
  regionmill::write_mill_documents(job.documents, lib_dir);
  for (const char* f : {"toolpath.apt", "toolpath.ngc", "toolpath.svg"}) {
    INFO(f);
    CHECK(slurp(lib_dir + "/" + f) == slurp(cli_dir + "/" + f));
  }
  CHECK(!std::filesystem::exists(lib_dir + "/report.html"));
  CHECK(without_timing(nlohmann::json::parse(slurp(lib_dir + "/report.json"))) ==
        without_timing(nlohmann::json::parse(slurp(cli_dir + "/report.json"))));

  // A machine that cannot follow the plan is refused by kind, before anything is written.
  regionmill::MillJobOptions xyz = o;
  xyz.machine = regionmill::Kinematics::Xyz;
  try {
    (void)regionmill::run_mill_job(m, xyz);
    FAIL("an xyz machine was accepted for a 5-axis toolpath");
  } catch (const regionmill::MachineError& e) {
    CHECK(e.problem() == regionmill::MachineError::Problem::AxisNotVertical);
  }
  // The planner's option checks are the library's: a scallop above the ball radius.
  regionmill::MillOptions bad = o.plan;
  bad.scallop = 0.2;
  CHECK_THROWS_AS(regionmill::check_mill_options(bad), regionmill::ArgumentError);
}

TEST_CASE("cli: mill finds the teapot's tool side (auto = --flip-normals), verify follows it",
          "[apps][mill][orientation]") {
  const std::string teapot = REGIONMILL_SOURCE_DIR "/data/teapot.bpt";
  const std::string a = scratch().file("side-auto"), f = scratch().file("side-flip");
  const std::vector<std::string> common = {"--tool-radius", "0.3", "--scallop", "0.02", "--quiet"};
  auto mill_to = [&](const std::string& dir, std::vector<std::string> extra) {
    std::vector<std::string> args = {"mill", teapot, "--out", dir};
    args.insert(args.end(), common.begin(), common.end());
    args.insert(args.end(), extra.begin(), extra.end());
    return run_cli(args);
  };
  const CliResult ra = mill_to(a, {}), rf = mill_to(f, {"--flip-normals"});
  INFO(ra.err << rf.err);
  REQUIRE(ra.status == 0);
  REQUIRE(rf.status == 0);
  CHECK_THAT(ra.out, Catch::Contains("tool side (auto): 32 of 32 surface(s)"));
  // The same toolpath: auto turns every patch (Newell's point into the pot) out.
  CHECK(slurp(a + "/toolpath.apt") == slurp(f + "/toolpath.apt"));
  const nlohmann::json ja = nlohmann::json::parse(slurp(a + "/report.json"));
  const nlohmann::json jf = nlohmann::json::parse(slurp(f + "/report.json"));
  CHECK(ja["orientation"] == "auto");
  CHECK(ja["flip_normals"] == false);
  REQUIRE(ja["tool_sides"].size() == 32);
  for (const auto& s : ja["tool_sides"]) CHECK(s["flipped"] == true);
  CHECK(jf["orientation"] == "flip");
  CHECK(jf["flip_normals"] == true);
  for (const auto& s : jf["tool_sides"]) CHECK(s["flipped"] == false);
  // verify takes each surface's side from the report: both pass.
  for (const std::string& dir : {a, f}) {
    const CliResult v = run_cli({"verify", teapot, "--toolpath", dir + "/report.json", "--quiet"});
    INFO(v.out << v.err);
    CHECK(v.status == 0);
  }
  // A report whose tool side is dropped is checked from the wrong side: verify fails.
  nlohmann::json wrong = ja;
  wrong.erase("tool_sides");
  const std::string w = scratch().write("side-wrong.json", wrong.dump());
  CHECK(run_cli({"verify", teapot, "--toolpath", w, "--no-exemption", "--quiet"}).status == 3);
  // Contradicting options are refused.
  const CliResult bad =
      mill_to(scratch().file("side-bad"), {"--flip-normals", "--orientation", "as-is"});
  CHECK(bad.status == 2);
  CHECK_THAT(bad.err, Catch::Contains("--orientation"));
}

TEST_CASE("cli: a mostly unreachable plan warns and gives no ratio", "[apps][mill][orientation]") {
  // The teapot as-is (its normals point into the pot) with a vertical ball axis: most
  // passes point down, away from the tool.
  const std::string teapot = REGIONMILL_SOURCE_DIR "/data/teapot.bpt";
  const std::string dir = scratch().file("unreachable");
  const CliResult r = run_cli({"mill", teapot, "--tool-radius", "0.3", "--scallop", "0.02",
                               "--orientation", "as-is", "--ball-axis", "z", "--strategy",
                               "ball-only", "--interference", "off", "--out", dir, "--quiet"});
  INFO(r.out << r.err);
  REQUIRE(r.status == 0);
  CHECK_THAT(r.out, Catch::Contains("ratio not given (most planned passes are unreachable)"));
  CHECK_THAT(r.err, Catch::Contains("mill: warning:"));
  CHECK_THAT(r.err, Catch::Contains("--orientation auto"));
  const nlohmann::json j = nlohmann::json::parse(slurp(dir + "/report.json"));
  CHECK(j["summary"]["ratio_to_ball_only"].is_null());
  CHECK(double(j["summary"]["unreachable_share"]) > 0.5);
}

namespace {

/// One rational biquadratic surface in the JSON format: control_points[i][j], i along u.
nlohmann::json json_surface(const std::string& name, const std::vector<double>& ku,
                            const std::vector<double>& kv,
                            const std::vector<std::vector<std::array<double, 3>>>& points,
                            const std::vector<std::vector<double>>& weights) {
  return {{"name", name},        {"degree", {2, 2}},         {"knots_u", ku},
          {"knots_v", kv},       {"control_points", points}, {"weights", weights},
          {"flip_normal", false}};
}

nlohmann::json json_model(const nlohmann::json& surfaces) {
  return {
      {"format", "regionmill-surfaces"}, {"version", 1}, {"units", "mm"}, {"surfaces", surfaces}};
}

/// An egg: a surface of revolution (a full circle in u, a profile from pole to pole in
/// v), its upper half stretched 1.35 in z and its middle rows perturbed by up to 3 %: not
/// a revolution any more, still convex. Equator radius about 1 at z = 0.
nlohmann::json egg_surface() {
  const double w = std::sqrt(0.5);
  const std::vector<std::array<double, 3>> circle = {{1, 0, 1},  {1, 1, w},  {0, 1, 1},
                                                     {-1, 1, w}, {-1, 0, 1}, {-1, -1, w},
                                                     {0, -1, 1}, {1, -1, w}, {1, 0, 1}};
  const std::vector<std::array<double, 3>> profile = {
      {0, -1, 1}, {1, -1, w}, {1, 0, 1}, {1, 1.35, w}, {0, 1.35, 1}};
  std::vector<std::vector<std::array<double, 3>>> points;
  std::vector<std::vector<double>> weights;
  for (std::size_t i = 0; i < circle.size(); ++i) {
    points.emplace_back();
    weights.emplace_back();
    for (std::size_t k = 0; k < profile.size(); ++k) {
      const bool inner = k >= 1 && k <= 3 && i != 0 && i + 1 != circle.size();
      const double f = inner ? 1 + 0.03 * std::sin(1.7 * static_cast<double>(i) + k) : 1.0;
      const double r = profile[k][0] * f;
      points.back().push_back({r * circle[i][0], r * circle[i][1], profile[k][1]});
      weights.back().push_back(circle[i][2] * profile[k][2]);
    }
  }
  return json_surface("egg", {0, 0, 0, .25, .25, .5, .5, .75, .75, 1, 1, 1},
                      {0, 0, 0, .5, .5, 1, 1, 1}, points, weights);
}

/// verify --json of a toolpath: passes, and the share of the area it finds cut by the flat
/// end (the tool whose solid each sample's normal ray enters first) agrees with the
/// planner's (the nearest pass) within `within`.
void verify_flat_share(const std::string& model, const std::string& report, double within) {
  const CliResult v = run_cli({"verify", model, "--toolpath", report, "--json", "--quiet"});
  INFO(v.out << v.err);
  REQUIRE(v.status == 0);
  const nlohmann::json a = nlohmann::json::parse(v.out)["area"];
  const nlohmann::json p = nlohmann::json::parse(slurp(report))["summary"]["area"];
  const double verified = a["flat"].get<double>() / a["total"].get<double>();
  INFO("flat end's share of the area: planner " << p["flat_share"] << ", verify " << verified);
  CHECK(a["total"].get<double>() == Approx(p["total"].get<double>()).epsilon(1e-2));
  CHECK(std::abs(verified - p["flat_share"].get<double>()) <= within);
}

/// mill (r = 0.1, h = 0.005, orientation auto) + verify of a closed convex body: both
/// pass, no step-over floor is hit, the flat end cuts at least 90 % of the length and of
/// the area (as the planner and as verify measure it), and the plan is at most half the
/// ball-only one.
void mill_convex_body(const std::string& model, const std::string& tag) {
  const std::string dir = scratch().file(tag);
  const CliResult m = run_cli(
      {"mill", model, "--tool-radius", "0.1", "--scallop", "0.005", "--out", dir, "--quiet"});
  INFO(m.out << m.err);
  REQUIRE(m.status == 0);
  const nlohmann::json j = nlohmann::json::parse(slurp(dir + "/report.json"));
  const nlohmann::json& s = j["summary"];
  const double flat = s["length"]["flat"].get<double>(), total = s["length"]["total"].get<double>();
  INFO("flat " << flat << " of " << total << ", ratio " << s["ratio_to_ball_only"]);
  CHECK(s["passes"]["unreachable"] == 0);
  CHECK(s["iso_gap_floor_hits"] == 0);
  CHECK(flat >= 0.9 * total);
  CHECK(s["area"]["flat_share"].get<double>() >= 0.9);
  CHECK(s["area"]["convex"].get<double>() >= 0.99 * s["area"]["total"].get<double>());
  CHECK(s["ratio_to_ball_only"].get<double>() <= 0.5);
  // The tool side is outward on every surface, found from the enclosed volume.
  for (const auto& side : j["tool_sides"]) CHECK(side["basis"] == "enclosed");
  verify_flat_share(model, dir + "/report.json", 0.03);
}

}  // namespace

TEST_CASE("cli: a B-spline sphere of eight octants: mill + verify pass, all flat end",
          "[apps][mill][bodies]") {
  // The octant of data/sphere_octant.json mirrored into all eight: half of them come with
  // inward normals, and each has a collapsed edge at its pole.
  const nlohmann::json octant =
      nlohmann::json::parse(slurp(REGIONMILL_SOURCE_DIR "/data/sphere_octant.json"))["surfaces"][0];
  nlohmann::json surfaces = nlohmann::json::array();
  for (int sx : {1, -1})
    for (int sy : {1, -1})
      for (int sz : {1, -1}) {
        nlohmann::json s = octant;
        for (auto& row : s["control_points"])
          for (auto& p : row)
            p = {sx * p[0].get<double>(), sy * p[1].get<double>(), sz * p[2].get<double>()};
        surfaces.push_back(s);
      }
  mill_convex_body(scratch().write("sphere8.json", json_model(surfaces).dump()), "sphere8");
}

TEST_CASE(
    "cli: an egg, one surface periodic in u with collapsed poles: mill + verify pass, flat end",
    "[apps][mill][bodies]") {
  const nlohmann::json egg = egg_surface();
  mill_convex_body(scratch().write("egg.json", json_model(nlohmann::json::array({egg})).dump()),
                   "egg");
}

TEST_CASE("cli: a torus (closed, periodic both ways): mill + verify pass, flat end outside",
          "[apps][mill][bodies]") {
  // data/torus.json (R = 2, r = 1): K > 0 on the outer 66 % of the area, where the flat end
  // cuts except within r of the parabolic circles; the inner saddle is the ball end's.
  const std::string torus = REGIONMILL_SOURCE_DIR "/data/torus.json";
  const std::string dir = scratch().file("torus-body");
  const CliResult m = run_cli(
      {"mill", torus, "--tool-radius", "0.1", "--scallop", "0.005", "--out", dir, "--quiet"});
  INFO(m.out << m.err);
  REQUIRE(m.status == 0);
  const nlohmann::json j = nlohmann::json::parse(slurp(dir + "/report.json"));
  const nlohmann::json& s = j["summary"];
  CHECK(s["passes"]["unreachable"] == 0);
  CHECK(s["passes"]["flat"].get<int>() > 0);
  CHECK(s["passes"]["ball"].get<int>() > 0);
  const double flat = s["length"]["flat"].get<double>(), total = s["length"]["total"].get<double>();
  CHECK(flat >= 0.3 * total);
  CHECK(s["ratio_to_ball_only"].get<double>() <= 0.7);
  for (const auto& side : j["tool_sides"]) CHECK(side["basis"] == "enclosed");
  // Areas in closed form: the torus 4 pi^2 R r; K > 0 where cos v > 0, (pi R + 2 r) / (2 pi R)
  // of it; within 0.1 of the parabolic circles on that side, the angles phi < 2 asin(0.05)
  // from them: 2 x 2 pi r (R phi + r (1 - cos phi)). The flat end takes the convex area
  // beyond that band, but for the strips' halves next to the ball passes.
  const double pi = 3.14159265358979323846, R = 2, r = 1, phi = 2 * std::asin(0.05);
  const nlohmann::json& a = s["area"];
  const double A = a["total"].get<double>();
  CHECK(A == Approx(4 * pi * pi * R * r).epsilon(1e-3));
  CHECK(a["convex"].get<double>() == Approx(A * (pi * R + 2 * r) / (2 * pi * R)).epsilon(2e-3));
  CHECK(a["convex_near_parabolic"].get<double>() ==
        Approx(4 * pi * r * (R * phi + r * (1 - std::cos(phi)))).epsilon(0.06));
  CHECK(a["flat_share"].get<double>() >= a["flat_eligible_share"].get<double>() - 0.01);
  verify_flat_share(torus, dir + "/report.json", 0.02);
}

TEST_CASE("cli: an egg with two thin saddle-shaped sheets attached: mill + verify pass",
          "[apps][mill][bodies]") {
  // The egg above with two fins at its equator, each one biquadratic surface (a sheet of
  // no thickness) z = 0.08 (s^2 - t^2) reaching from just inside the egg (radius 0.9) to
  // 1.7, one along +x, one along -y: the tool must keep clear of the fins when it mills the
  // egg next to them, and mill each fin from the side it can reach.
  nlohmann::json surfaces = nlohmann::json::array({egg_surface()});
  const std::vector<double> c = {1, -1, 1};  // Bezier coefficients of s^2 on [-1, 1]
  for (int fin = 0; fin < 2; ++fin) {
    std::vector<std::vector<std::array<double, 3>>> points(3);
    std::vector<std::vector<double>> weights(3, std::vector<double>(3, 1.0));
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        const double radial = 0.9 + 0.4 * i, across = 0.35 * (j - 1);
        const double z = 0.08 * (c[static_cast<std::size_t>(i)] - c[static_cast<std::size_t>(j)]);
        points[static_cast<std::size_t>(i)].push_back(
            fin == 0 ? std::array<double, 3>{radial, across, z}
                     : std::array<double, 3>{across, -radial, z});
      }
    surfaces.push_back(json_surface(fin == 0 ? "fin +x" : "fin -y", {0, 0, 0, 1, 1, 1},
                                    {0, 0, 0, 1, 1, 1}, points, weights));
  }
  const std::string model = scratch().write("egg-fins.json", json_model(surfaces).dump());
  const std::string dir = scratch().file("egg-fins");
  const CliResult m = run_cli(
      {"mill", model, "--tool-radius", "0.1", "--scallop", "0.005", "--out", dir, "--quiet"});
  INFO(m.out << m.err);
  REQUIRE(m.status == 0);
  const nlohmann::json j = nlohmann::json::parse(slurp(dir + "/report.json"));
  const nlohmann::json& s = j["summary"];
  // The egg (surface 0) is still cut mostly by the flat end; what it loses lies next to
  // the fins (the fins' own saddles are the ball end's).
  const nlohmann::json& egg = j["surface_areas"][0];
  INFO("egg: flat " << egg["flat"] << " of " << egg["total"] << ", unreachable "
                    << egg["unreachable"] << "; ratio " << s["ratio_to_ball_only"]);
  CHECK(egg["flat"].get<double>() >= 0.9 * egg["total"].get<double>());
  // The fins are saddles: the ball end's, and cut over most of their area.
  for (int fin : {1, 2}) {
    const nlohmann::json& a = j["surface_areas"][fin];
    CHECK(a["flat"].get<double>() == 0);
    CHECK(a["ball"].get<double>() >= 0.8 * a["total"].get<double>());
  }
  CHECK(s["passes"]["ball"].get<int>() > 0);
  CHECK(s["ratio_to_ball_only"].get<double>() < 0.7);
  verify_flat_share(model, dir + "/report.json", 0.05);
}

TEST_CASE("cli: a torus with its weights scaled by 1e-300 to 1e300 mills as the plain one",
          "[apps][mill][limits]") {
  // The same surface: weights are normalised on construction (kernel/nurbs_surface.h).
  // Scaling by a power of two is exact; by 1e10 or 1e300 it rounds the weights, so the
  // outputs agree to rounding, not bit for bit.
  const CliResult ex = run_cli({"example", "torus"});
  REQUIRE(ex.status == 0);
  const nlohmann::json plain = nlohmann::json::parse(ex.out);
  auto mill = [&](double scale, const std::string& name) {
    nlohmann::json j = plain;
    for (auto& s : j["surfaces"])
      for (auto& row : s["weights"])
        for (auto& w : row) w = double(w) * scale;
    const std::string f = scratch().write(name + ".json", j.dump());
    const std::string dir = scratch().file(name);
    const auto t0 = std::chrono::steady_clock::now();
    const CliResult r =
        run_cli({"mill", f, "--tool-radius", "0.3", "--scallop", "0.02", "--out", dir, "--quiet"});
    CHECK(std::chrono::steady_clock::now() - t0 < std::chrono::seconds(20));
    REQUIRE(r.status == 0);
    return nlohmann::json::parse(slurp(dir + "/report.json"))["summary"];
  };
  const nlohmann::json base = mill(1, "torus-w1");
  for (const double scale : {0x1p100, 1e10, 1e300, 1e-300}) {
    INFO(scale);
    const nlohmann::json s = mill(scale, "torus-w" + std::to_string(std::log10(scale)));
    CHECK(s["passes"] == base["passes"]);
    for (const char* k : {"total", "flat", "convex"}) {
      INFO(k);
      REQUIRE(s["area"][k].is_number());
      CHECK(double(s["area"][k]) == Approx(double(base["area"][k])).epsilon(1e-9));
    }
    CHECK(double(s["length"]["total"]) == Approx(double(base["length"]["total"])).epsilon(1e-9));
  }
}

TEST_CASE("cli: mill and verify give the same toolpath, scaled, for parts 1e-20 to 1e25 across",
          "[apps][mill][verify][limits]") {
  // A biquadratic saddle scaled by s, tool and scallop with it. A fixed length (1 model
  // unit) once grew the holder of a 1e-12 part to 1e12 times its size (10 s of checking),
  // and verify dropped the cylinders of capsules shorter than 1e-15 (FAIL below 1e-13).
  auto part = [](double s) {
    nlohmann::json pts = nlohmann::json::array();
    for (int x = 0; x < 3; ++x) {
      nlohmann::json row = nlohmann::json::array();
      for (int y = 0; y < 3; ++y)
        row.push_back(
            {x * s / 2, y * s / 2, ((x - 1) * (x - 1) - (y - 1) * (y - 1) + 0.5 * x * y) * s / 4});
      pts.push_back(row);
    }
    return nlohmann::json{{"format", "regionmill-surfaces"},
                          {"version", 1},
                          {"surfaces",
                           {{{"degree", {2, 2}},
                             {"knots_u", {0, 0, 0, 1, 1, 1}},
                             {"knots_v", {0, 0, 0, 1, 1, 1}},
                             {"control_points", pts}}}}}
        .dump();
  };
  std::size_t cl_points = 0;
  for (const double s : {1.0, 1e-20, 1e-12, 1e25}) {
    INFO(s);
    const std::string f = scratch().write("scaled_saddle.json", part(s));
    const std::string dir = scratch().file("scaled_saddle");
    std::ostringstream r, h;
    r.precision(17);
    h.precision(17);
    r << 0.015 * s;
    h << 7.5e-4 * s;
    const auto t0 = std::chrono::steady_clock::now();
    const CliResult m = run_cli(
        {"mill", f, "--tool-radius", r.str(), "--scallop", h.str(), "--out", dir, "--quiet"});
    CHECK(std::chrono::steady_clock::now() - t0 < std::chrono::seconds(10));
    REQUIRE(m.status == 0);
    const nlohmann::json j = nlohmann::json::parse(slurp(dir + "/report.json"));
    std::size_t n = 0;
    for (const auto& p : j["passes"]) n += p["cl"].size();
    if (s == 1.0) cl_points = n;
    CHECK(n == cl_points);
    const CliResult v = run_cli({"verify", f, "--toolpath", dir + "/report.json", "--quiet"});
    CHECK(v.status == 0);
    CHECK_THAT(v.out, Catch::StartsWith("PASS"));
  }
}
