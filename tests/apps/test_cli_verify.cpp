// `regionmill verify` through the program: exit 0 / 3 / 2, the summary and --json.
#include <algorithm>
#include <catch2/catch.hpp>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli_runner.h"

using namespace regionmill::test;

namespace {

/// report.json of ball passes along x over `regionmill example plane` (z = 0 on [0, 3]^2),
/// radius rho, step-over 3 / n; pass `skip` left out.
std::string plane_report(double rho, int n, double h, int skip = -1) {
  nlohmann::json passes = nlohmann::json::array();
  for (int k = 0; k <= n; ++k) {
    if (k == skip) continue;
    nlohmann::json cl = nlohmann::json::array();
    for (int i = 0; i <= 30; ++i) cl.push_back({0.1 * i, 3.0 * k / n, 0.0, 0.0, 0.0, 1.0});
    passes.push_back({{"surface", 0},
                      {"tool", "ball"},
                      {"reason", "flat"},
                      {"direction", "u"},
                      {"iso", 3.0 * k / n},
                      {"cl", cl}});
  }
  const nlohmann::json j = {
      {"format", "regionmill-toolpath"},
      {"version", 1},
      {"surface_file", "plane.json"},
      {"units", "mm"},
      {"flip_normals", false},
      {"faces", {0}},
      {"tools", {{"ball", {{"type", "ball"}, {"radius", rho}, {"number", 2}}}}},
      {"parameters", {{"scallop", h}, {"strategy", "ball-only"}}},
      {"passes", passes}};
  return j.dump(1);
}

/// `mill` of the Monge patch (ball only) into dir; its report.json.
std::string mill_monge(const std::string& surface, const std::string& dir, bool flip) {
  std::vector<std::string> args = {"mill",      surface, "--tool-radius", "0.1",
                                   "--scallop", "0.002", "--strategy",    "ball-only",
                                   "--out",     dir,     "--quiet"};
  if (flip) args.push_back("--flip-normals");
  const CliResult r = run_cli(args);
  INFO(r.err);
  REQUIRE(r.status == 0);
  return dir + "/report.json";
}

std::vector<std::string> files_in(const std::string& dir) {
  std::vector<std::string> v;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    v.push_back(e.path().filename().string());
  std::sort(v.begin(), v.end());
  return v;
}

}  // namespace

TEST_CASE("cli: verify passes a complete toolpath and fails one with a pass missing",
          "[apps][verify]") {
  const CliResult ex = run_cli({"example", "plane"});
  REQUIRE(ex.status == 0);
  const std::string surface = scratch().write("verify_plane.json", ex.out);
  const double rho = 0.5, h = 0.012;  // step-over 0.2: crest rho - sqrt(rho^2 - 0.01) = 0.0101
  const std::string good = scratch().write("verify_good.json", plane_report(rho, 15, h));

  const CliResult ok = run_cli({"verify", surface, "--toolpath", good, "--quiet"});
  INFO(ok.out << ok.err);
  CHECK(ok.status == 0);
  CHECK(ok.out.rfind("PASS", 0) == 0);
  CHECK(ok.out.find("scallop: max") != std::string::npos);
  CHECK(ok.err.empty());

  const CliResult js = run_cli({"verify", surface, "--toolpath", good, "--json", "--quiet"});
  REQUIRE(js.status == 0);
  const nlohmann::json j = nlohmann::json::parse(js.out);
  CHECK(j["passed"].get<bool>());
  const double exact = rho - std::sqrt(rho * rho - 0.01);
  CHECK(j["scallop"]["max"].get<double>() <= exact + 1e-12);
  CHECK(j["scallop"]["max"].get<double>() > 0.8 * exact);
  CHECK(j["scallop"]["limit"].get<double>() == h);
  CHECK(j["coverage"]["uncovered"].get<long>() == 0);
  CHECK(j["gouge"]["max_depth"].get<double>() < 1e-12);
  CHECK(j["gouge"]["tolerance"].get<double>() == Approx(h / 2));

  // --scallop below the crest: exit 3.
  CHECK(run_cli({"verify", surface, "--toolpath", good, "--scallop", "0.005", "--quiet"}).status ==
        3);
  // --samples sets the sample count.
  const CliResult few =
      run_cli({"verify", surface, "--toolpath", good, "--samples", "2000", "--json", "--quiet"});
  REQUIRE(few.status == 0);
  const long n = nlohmann::json::parse(few.out)["coverage"]["samples"].get<long>();
  CHECK(n > 1000);
  CHECK(n < 4000);

  // A missing pass: the strip is twice as wide, its crest above h: exit 3.
  const std::string gap = scratch().write("verify_gap.json", plane_report(rho, 15, h, 7));
  const CliResult bad = run_cli({"verify", surface, "--toolpath", gap, "--quiet"});
  CHECK(bad.status == 3);
  CHECK(bad.out.rfind("FAIL", 0) == 0);
  // A toolpath lifted away from the part: everything uncovered, exit 3.
  std::string lifted = plane_report(rho, 15, h);
  nlohmann::json l = nlohmann::json::parse(lifted);
  for (auto& p : l["passes"])
    for (auto& c : p["cl"]) c[2] = 2.0;
  const CliResult up = run_cli({"verify", surface, "--toolpath",
                                scratch().write("verify_up.json", l.dump()), "--json", "--quiet"});
  CHECK(up.status == 3);
  CHECK(nlohmann::json::parse(up.out)["coverage"]["uncovered_fraction"].get<double>() == 1.0);
}

TEST_CASE("cli: verify prints its limits and where they came from", "[apps][verify][limits]") {
  const CliResult ex = run_cli({"example", "plane"});
  REQUIRE(ex.status == 0);
  const std::string surface = scratch().write("verify_limits_plane.json", ex.out);
  // Planned for h = 0.012; its crest is 0.0101.
  const std::string good = scratch().write("verify_limits.json", plane_report(0.5, 15, 0.012));
  auto json_of = [&](std::vector<std::string> extra) {
    std::vector<std::string> a = {"verify", surface, "--toolpath", good, "--json", "--quiet"};
    a.insert(a.end(), extra.begin(), extra.end());
    const CliResult r = run_cli(a);
    INFO(r.err);
    REQUIRE((r.status == 0 || r.status == 3));
    nlohmann::json j = nlohmann::json::parse(r.out);
    j["status"] = r.status;
    return j;
  };

  // Neither given: the report's h and h / 2.
  const CliResult text = run_cli({"verify", surface, "--toolpath", good, "--quiet"});
  CHECK(text.status == 0);
  CHECK_THAT(text.out, Catch::Contains("limits: scallop h 0.012 (from the report), gouge "
                                       "tolerance 0.006 (from the report: h / 2)\n"));
  nlohmann::json j = json_of({});
  CHECK(j["limits"]["scallop"]["value"].get<double>() == 0.012);
  CHECK(j["limits"]["scallop"]["source"] == "from the report");
  CHECK(j["limits"]["gouge_tolerance"]["value"].get<double>() == Approx(0.006));
  CHECK(j["limits"]["gouge_tolerance"]["source"] == "from the report: h / 2");
  CHECK(j["limits"]["report_looser"].empty());
  CHECK(j["limits"]["ok"].get<bool>());

  // A larger --scallop than the report's: used, and the tolerance derives from it.
  j = json_of({"--scallop", "0.02"});
  CHECK(j["status"] == 0);
  CHECK(j["limits"]["scallop"]["source"] == "given");
  CHECK(j["scallop"]["limit"].get<double>() == 0.02);
  CHECK(j["limits"]["gouge_tolerance"]["source"] == "from --scallop: h / 2");
  CHECK(j["gouge"]["tolerance"].get<double>() == Approx(0.01));
  CHECK(j["limits"]["report"]["scallop"].get<double>() == 0.012);

  // Between the crest and the report's h: the samples pass, the report's limit does not.
  const CliResult tight = run_cli({"verify", surface, "--toolpath", good, "--scallop", "0.0115"});
  CHECK(tight.status == 3);
  CHECK(tight.out.rfind("FAIL", 0) == 0);
  CHECK_THAT(tight.out, Catch::Contains("limits: scallop h 0.0115 (given), gouge tolerance "
                                        "0.00575 (from --scallop: h / 2)"));
  CHECK_THAT(tight.out, Catch::Contains("limits: the report's parameters.scallop 0.012 is looser "
                                        "than --scallop 0.0115"));
  j = json_of({"--scallop", "0.0115"});
  CHECK(j["status"] == 3);
  CHECK_FALSE(j["passed"].get<bool>());
  CHECK(j["scallop"]["ok"].get<bool>());
  CHECK(j["gouge"]["ok"].get<bool>());
  CHECK_FALSE(j["limits"]["ok"].get<bool>());
  CHECK(j["limits"]["report_looser"].size() == 1);

  // --gouge-tolerance: the report's h / 2 = 0.006 may equal it, not exceed it.
  j = json_of({"--gouge-tolerance", "0.006"});
  CHECK(j["status"] == 0);
  CHECK(j["limits"]["gouge_tolerance"]["source"] == "given");
  CHECK(j["limits"]["scallop"]["source"] == "from the report");
  const CliResult tol =
      run_cli({"verify", surface, "--toolpath", good, "--gouge-tolerance", "0.005", "--quiet"});
  CHECK(tol.status == 3);
  CHECK_THAT(tol.out, Catch::Contains("limits: the report's gouge tolerance 0.006 (h / 2 of its "
                                      "parameters.scallop) is looser than --gouge-tolerance "
                                      "0.005"));
}

TEST_CASE("cli: a report with a raised parameters.scallop hides no gouge from a stated limit",
          "[apps][verify][limits]") {
  const CliResult ex = run_cli({"example", "plane"});
  REQUIRE(ex.status == 0);
  const std::string surface = scratch().write("verify_tamper_plane.json", ex.out);
  // Planned for h = 0.012 (gouge tolerance 0.006), but pass 7 dips 0.008 into the plane.
  nlohmann::json j = nlohmann::json::parse(plane_report(0.5, 15, 0.012));
  for (int i = 10; i <= 12; ++i) j["passes"][7]["cl"][i][2] = -0.008;
  const std::string honest = scratch().write("verify_dip.json", j.dump());
  CHECK(run_cli({"verify", surface, "--toolpath", honest, "--quiet"}).status == 3);
  // The same toolpath with parameters.scallop raised to 0.02: h / 2 = 0.01 hides it.
  j["parameters"]["scallop"] = 0.02;
  const std::string tampered = scratch().write("verify_tampered.json", j.dump());
  CHECK(run_cli({"verify", surface, "--toolpath", tampered, "--quiet"}).status == 0);

  // The user's limit: the tolerance derives from it and the gouge is found.
  const CliResult a = run_cli(
      {"verify", surface, "--toolpath", tampered, "--scallop", "0.012", "--json", "--quiet"});
  CHECK(a.status == 3);
  nlohmann::json r = nlohmann::json::parse(a.out);
  CHECK(r["gouge"]["tolerance"].get<double>() == Approx(0.006));
  CHECK(r["gouge"]["max_depth"].get<double>() == Approx(0.008).margin(1e-9));
  CHECK_FALSE(r["gouge"]["ok"].get<bool>());
  CHECK(r["gouge"]["passes"][0]["pass"] == 7);
  CHECK_FALSE(r["limits"]["ok"].get<bool>());
  // Or the user's tolerance alone.
  const CliResult b =
      run_cli({"verify", surface, "--toolpath", tampered, "--gouge-tolerance", "0.006", "--quiet"});
  CHECK(b.status == 3);
  CHECK_THAT(b.out, Catch::Contains("gouge tolerance 0.006 (given)"));
  CHECK_THAT(b.out, Catch::Contains("the report's gouge tolerance 0.01"));
  CHECK_THAT(b.out, Catch::Contains("gouge: max depth 0.008 (tolerance 0.006"));
}

TEST_CASE("cli: verify prints the gouge depth it measured, also within the tolerance",
          "[apps][verify]") {
  const CliResult ex = run_cli({"example", "plane"});
  REQUIRE(ex.status == 0);
  const std::string surface = scratch().write("verify_shallow_plane.json", ex.out);
  nlohmann::json j = nlohmann::json::parse(plane_report(0.5, 15, 0.012));
  for (int i = 10; i <= 12; ++i) j["passes"][7]["cl"][i][2] = -0.002;  // tolerance 0.006
  const std::string shallow = scratch().write("verify_shallow.json", j.dump());
  const CliResult t = run_cli({"verify", surface, "--toolpath", shallow, "--quiet"});
  INFO(t.out << t.err);
  CHECK(t.status == 0);
  CHECK_THAT(t.out, Catch::Contains("gouge: max depth 0.002 (tolerance 0.006") &&
                        Catch::Contains("0 of ") && Catch::Contains("deepest at pass 7 point"));
  const CliResult js = run_cli({"verify", surface, "--toolpath", shallow, "--json", "--quiet"});
  REQUIRE(js.status == 0);
  const nlohmann::json r = nlohmann::json::parse(js.out);
  CHECK(r["gouge"]["max_depth"].get<double>() == Approx(0.002).margin(1e-9));
  CHECK(r["gouge"]["max_at"]["pass"] == 7);
  CHECK(r["gouge"]["gouging_positions"] == 0);
  CHECK(r["gouge"]["ok"].get<bool>());
}

TEST_CASE("cli: verify reports bad input with exit 2 and the file named", "[apps][verify]") {
  const CliResult ex = run_cli({"example", "plane"});
  REQUIRE(ex.status == 0);
  const std::string surface = scratch().write("verify_plane2.json", ex.out);
  const std::string broken = scratch().write(
      "verify_broken.json", "{\"format\": \"regionmill-toolpath\",\n \"version\": 1,,}");
  const CliResult a = run_cli({"verify", surface, "--toolpath", broken});
  CHECK(a.status == 2);
  CHECK(a.err.find("verify_broken.json") != std::string::npos);
  CHECK(a.err.find("line 2") != std::string::npos);

  // Content errors name the JSON path.
  nlohmann::json j = nlohmann::json::parse(plane_report(0.5, 3, 0.01));
  j["passes"][1]["cl"][2] = {1, 2, 3};
  const std::string shortrow = scratch().write("verify_row.json", j.dump());
  const CliResult b = run_cli({"verify", surface, "--toolpath", shortrow});
  CHECK(b.status == 2);
  CHECK(b.err.find("verify_row.json") != std::string::npos);
  CHECK(b.err.find("passes[1].cl[2]") != std::string::npos);

  j = nlohmann::json::parse(plane_report(0.5, 3, 0.01));
  j["passes"][0]["surface"] = 4;  // the plane file has one surface
  const CliResult c =
      run_cli({"verify", surface, "--toolpath", scratch().write("verify_surf.json", j.dump())});
  CHECK(c.status == 2);
  CHECK(c.err.find("passes[0].surface") != std::string::npos);

  j = nlohmann::json::parse(plane_report(0.5, 3, 0.01));
  j["format"] = "something-else";
  CHECK(run_cli({"verify", surface, "--toolpath", scratch().write("verify_fmt.json", j.dump())})
            .status == 2);
  j = nlohmann::json::parse(plane_report(0.5, 3, 0.01));
  j["parameters"].erase("scallop");
  const CliResult d =
      run_cli({"verify", surface, "--toolpath", scratch().write("verify_h.json", j.dump())});
  CHECK(d.status == 2);
  CHECK(d.err.find("scallop") != std::string::npos);

  // A tool axis that is not a unit vector is refused, not normalised (report.json writes
  // unit axes: only their rounding is taken).
  j = nlohmann::json::parse(plane_report(0.5, 3, 0.01));
  j["passes"][2]["cl"][4] = {0.4, 2.0, 0.0, 0.0, 0.0, 2.0};
  const CliResult e =
      run_cli({"verify", surface, "--toolpath", scratch().write("verify_axis.json", j.dump())});
  CHECK(e.status == 2);
  CHECK_THAT(e.err, Catch::Contains("passes[2].cl[4]") && Catch::Contains("has length 2, not 1"));
  // cc, where given, has a point per CL point; a pass has CL points.
  j = nlohmann::json::parse(plane_report(0.5, 3, 0.01));
  j["passes"][1]["cc"] = nlohmann::json::array({{0, 1, 0}, {0.1, 1, 0}});
  const CliResult f =
      run_cli({"verify", surface, "--toolpath", scratch().write("verify_cc.json", j.dump())});
  CHECK(f.status == 2);
  CHECK_THAT(f.err, Catch::Contains("passes[1].cc: has 2 points, \"cl\" has 31"));
  j = nlohmann::json::parse(plane_report(0.5, 3, 0.01));
  j["passes"][0]["cl"] = nlohmann::json::array();
  const CliResult g =
      run_cli({"verify", surface, "--toolpath", scratch().write("verify_empty.json", j.dump())});
  CHECK(g.status == 2);
  CHECK_THAT(g.err, Catch::Contains("passes[0].cl: expected at least one CL point"));

  CHECK(run_cli({"verify", surface, "--toolpath", scratch().file("does_not_exist.json")}).status ==
        2);
  CHECK(run_cli({"verify", surface}).status == 2);  // --toolpath is required
  const std::string good = scratch().write("verify_ok.json", plane_report(0.5, 15, 0.012));
  CHECK(run_cli({"verify", surface, "--toolpath", good, "--scallop", "-1"}).status == 2);
  CHECK(run_cli({"verify", surface, "--toolpath", good, "--samples", "many"}).status == 2);
  const CliResult help = run_cli({"verify", "--help"});
  CHECK(help.status == 0);
  CHECK(help.out.find("3 when the check fails") != std::string::npos);
}

TEST_CASE("cli: verify refuses points far outside the model and numbers beyond a double",
          "[apps][verify]") {
  const CliResult ex = run_cli({"example", "plane"});
  REQUIRE(ex.status == 0);
  const std::string surface = scratch().write("verify_far_plane.json", ex.out);
  // The plane's box is [0, 3]^2 x {0}: diagonal sqrt(18) = 4.24, so 42.4 is the reach.
  nlohmann::json j = nlohmann::json::parse(plane_report(0.5, 15, 0.012));
  j["passes"][3]["cl"][4][0] = 3 + 45.0;
  const CliResult far =
      run_cli({"verify", surface, "--toolpath", scratch().write("verify_far.json", j.dump())});
  CHECK(far.status == 2);
  CHECK(far.out.empty());
  CHECK_THAT(far.err, Catch::Contains("verify_far.json: passes[3].cl[4]: the tool tip (48, 0.6, 0) "
                                      "is 45 from the box of " +
                                      surface + ", more than 10 times its diagonal"));
  // Within the reach the check runs (the move out along the plane and back cuts nothing).
  j["passes"][3]["cl"][4][0] = 3 + 40.0;
  const CliResult near = run_cli(
      {"verify", surface, "--toolpath", scratch().write("verify_near.json", j.dump()), "--quiet"});
  CHECK(near.status == 0);
  CHECK(near.out.rfind("PASS", 0) == 0);
  // Contact points too.
  j = nlohmann::json::parse(plane_report(0.5, 15, 0.012));
  nlohmann::json cc = nlohmann::json::array();
  for (const auto& c : j["passes"][5]["cl"]) cc.push_back({c[0], c[1], c[2]});
  cc[6][2] = -1e6;
  j["passes"][5]["cc"] = cc;
  const CliResult farcc =
      run_cli({"verify", surface, "--toolpath", scratch().write("verify_farcc.json", j.dump())});
  CHECK(farcc.status == 2);
  CHECK_THAT(farcc.err, Catch::Contains("passes[5].cc[6]: the contact point"));
  // 1e308 is a double: refused as far, and its distance is that far, not inf.
  j = nlohmann::json::parse(plane_report(0.5, 15, 0.012));
  j["passes"][2]["cl"][1][1] = 1e308;
  const CliResult huge =
      run_cli({"verify", surface, "--toolpath", scratch().write("verify_1e308.json", j.dump())});
  CHECK(huge.status == 2);
  CHECK_THAT(huge.err, Catch::Contains("passes[2].cl[1]: the tool tip") &&
                           Catch::Contains("is 9.999999999999998e+307 from the box"));

  // 1e999 is out of the range of a double: refused at its line and column.
  std::string text = plane_report(0.5, 15, 0.012);
  const std::size_t at = text.find("0.1", text.find("\"cl\""));
  REQUIRE(at != std::string::npos);
  text.replace(at, 3, "1e999");
  const CliResult inf =
      run_cli({"verify", surface, "--toolpath", scratch().write("verify_inf.json", text)});
  CHECK(inf.status == 2);
  CHECK_THAT(inf.err, Catch::Contains("verify_inf.json: line ") &&
                          Catch::Contains("number is out of the range of a double: '1e999'"));
}

TEST_CASE("cli: verify refuses at once a report whose scallop would need unbounded work",
          "[apps][verify][teapot]") {
  const std::string teapot = REGIONMILL_SOURCE_DIR "/data/teapot.bpt";
  const std::string dir = scratch().file("verify-teapot-work");
  const CliResult m = run_cli({"mill", teapot, "--flip-normals", "--tool-radius", "0.16",
                               "--scallop", "0.008", "--out", dir, "--quiet"});
  INFO(m.err);
  REQUIRE(m.status == 0);
  const std::string planned = dir + "/report.json";
  nlohmann::json j = nlohmann::json::parse(slurp(planned));
  j["parameters"]["scallop"] = 1e-12;
  const std::string tampered = scratch().write("verify_teapot_tiny_h.json", j.dump());
  // The moves would be split into ~2e9 pieces (hundreds of gigabytes): refused before the
  // model is read (about 0.2 s; the bound leaves room for a busy machine).
  const auto t0 = std::chrono::steady_clock::now();
  const CliResult r = run_cli({"verify", teapot, "--toolpath", tampered});
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  INFO(r.out << r.err);
  CHECK(r.status == 2);
  CHECK(r.out.empty());
  CHECK(seconds < 5);
  CHECK_THAT(r.err, Catch::Contains("verify would split the moves into about 2.") &&
                        Catch::Contains("e+09 tool positions and swept pieces, more than the "
                                        "limit 20000000 (--max-positions N raises it)") &&
                        Catch::Contains("h 1e-12 (from the report)"));
  // The same for a tiny --scallop given.
  const CliResult given =
      run_cli({"verify", teapot, "--toolpath", planned, "--scallop", "1e-12", "--quiet"});
  CHECK(given.status == 2);
  CHECK_THAT(given.err, Catch::Contains("h 1e-12 (given)"));
  // The bound is --max-positions: the planned report needs about 9e4.
  const CliResult low =
      run_cli({"verify", teapot, "--toolpath", planned, "--max-positions", "50000", "--quiet"});
  CHECK(low.status == 2);
  CHECK_THAT(low.err, Catch::Contains("more than the limit 50000"));
  CHECK(run_cli({"verify", teapot, "--toolpath", planned, "--max-positions", "0"}).status == 2);
}

TEST_CASE("cli: verify takes the normals from the report, --flip-normals may only agree",
          "[apps][verify][flip]") {
  const std::string surface = scratch().write("verify_monge.json", monge_json());
  // Planned with --flip-normals (the tool on the other side of the patch): the flag is
  // redundant for verify, which gives the same result with or without it.
  const std::string flipped = mill_monge(surface, scratch().file("verify-flip"), true);
  REQUIRE(nlohmann::json::parse(slurp(flipped))["flip_normals"] == true);
  const CliResult plain = run_cli({"verify", surface, "--toolpath", flipped, "--json", "--quiet"});
  const CliResult flag =
      run_cli({"verify", surface, "--toolpath", flipped, "--flip-normals", "--json", "--quiet"});
  INFO(plain.err << flag.err);
  CHECK(plain.status == 0);
  CHECK(flag.status == plain.status);
  nlohmann::json a = nlohmann::json::parse(plain.out), b = nlohmann::json::parse(flag.out);
  CHECK(a["passed"].get<bool>());
  CHECK(a["gouge"]["max_depth"].get<double>() <= a["gouge"]["tolerance"].get<double>());
  CHECK(a["coverage"]["samples"].get<long>() > 1000);
  // The same numbers; the mean is a sum in a thread-dependent order (last digits).
  CHECK(b["scallop"]["mean"].get<double>() ==
        Approx(a["scallop"]["mean"].get<double>()).epsilon(1e-12));
  for (nlohmann::json* j : {&a, &b}) {
    j->erase("seconds");
    (*j)["scallop"].erase("mean");
  }
  CHECK(a == b);

  // Planned without it: the flag contradicts the report, exit 2 with one line naming
  // the report, and nothing written.
  const std::string dir = scratch().file("verify-noflip");
  const std::string upright = mill_monge(surface, dir, false);
  const std::vector<std::string> before = files_in(dir),
                                 scratch_before = files_in(scratch().file(""));
  const CliResult bad = run_cli({"verify", surface, "--toolpath", upright, "--flip-normals"});
  CHECK(bad.status == 2);
  CHECK(bad.out.empty());
  CHECK(std::count(bad.err.begin(), bad.err.end(), '\n') == 1);
  CHECK(bad.err.find(upright) != std::string::npos);
  CHECK(bad.err.find("flip_normals") != std::string::npos);
  CHECK(bad.err.find("--flip-normals") != std::string::npos);
  CHECK(bad.err.find("re-plan") != std::string::npos);
  CHECK(files_in(dir) == before);
  CHECK(files_in(scratch().file("")) == scratch_before);
  // Without the flag the same toolpath verifies.
  CHECK(run_cli({"verify", surface, "--toolpath", upright, "--quiet"}).status == 0);
}
