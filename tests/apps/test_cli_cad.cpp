// The CLI on CAD files: info's per-face summary and --faces for every command.
#include <catch2/catch.hpp>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include <regionmill/io/surface_reader.h>
#include <regionmill/kernel/trim_loops.h>
#include "cli_runner.h"

using namespace regionmill;
using namespace regionmill::test;
using nlohmann::json;

namespace {

const std::string kLinkrods = REGIONMILL_OCCT_DATA "/step/linkrods.step";
const std::string kHammer = REGIONMILL_OCCT_DATA "/iges/hammer.iges";

}  // namespace

TEST_CASE("cli info: a STEP part lists every face with its type and trims", "[apps][info][cad]") {
  const CliResult r = run_cli({"info", kLinkrods});
  REQUIRE(r.status == 0);
  CHECK(r.err.empty());
  const json j = json::parse(r.out);
  CHECK(j["surface_count"] == 37);
  CHECK(j["units"] == "mm");
  CHECK_FALSE(j.contains("faces"));
  REQUIRE(j["surfaces"].size() == 37);
  const Model m = read_model(kLinkrods);
  std::map<std::string, int> types;
  for (std::size_t k = 0; k < 37; ++k) {
    const json& s = j["surfaces"][k];
    INFO(s.dump());
    CHECK(s["index"] == k);
    CHECK(s["name"] == "face " + std::to_string(k));
    CHECK_THAT(s["origin"].get<std::string>(),
               Catch::StartsWith("STEP face " + std::to_string(k) + " (#"));
    ++types[s["type"].get<std::string>()];
    CHECK(s["trimmed"] == true);
    CHECK(s["trim_loops"].get<std::size_t>() == m.surfaces[k].trims.size());
    // The trimmed area: positive, at most the parameter rectangle, and the reader's.
    const double area = s["uv_area"].get<double>();
    const json& dom = s["domain"];
    const double box = (dom[0][1].get<double>() - dom[0][0].get<double>()) *
                       (dom[1][1].get<double>() - dom[1][0].get<double>());
    CHECK(area > 0);
    CHECK(area <= box * (1 + 1e-12));
    CHECK(area == Approx(trimmed_uv_area(m.surfaces[k])).epsilon(1e-12));
    // B-spline faces keep OCCT's parameters; angles of analytic ones do not.
    const bool angular =
        s["type"] == "Geom_CylindricalSurface" || s["type"] == "Geom_ToroidalSurface";
    CHECK((s["parameters"] == "occt") == !angular);
    CHECK(s["converted"] == (s["type"] != "Geom_BSplineSurface"));
  }
  // SOURCES.md: 18 B-spline faces, 6 planes, 4 cylinders, 9 tori.
  CHECK(types == std::map<std::string, int>{{"Geom_BSplineSurface", 18},
                                            {"Geom_Plane", 6},
                                            {"Geom_CylindricalSurface", 4},
                                            {"Geom_ToroidalSurface", 9}});
  // The degrees of the B-spline faces (SOURCES.md): (3,1)x2, (6,3)x4, (6,8)x6, (6,10)x6.
  std::map<std::pair<int, int>, int> degrees;
  for (const json& s : j["surfaces"])
    if (s["type"] == "Geom_BSplineSurface")
      ++degrees[{s["degree"][0].get<int>(), s["degree"][1].get<int>()}];
  CHECK(degrees ==
        std::map<std::pair<int, int>, int>{{{3, 1}, 2}, {{6, 3}, 4}, {{6, 8}, 6}, {{6, 10}, 6}});
}

TEST_CASE("cli info --faces: the selected faces, with their file indices", "[apps][info][cad]") {
  const CliResult all = run_cli({"info", kLinkrods});
  const CliResult r = run_cli({"info", kLinkrods, "--faces", "9,0,3,5-8,7"});
  REQUIRE(r.status == 0);
  const json j = json::parse(r.out), a = json::parse(all.out);
  CHECK(j["faces"] == "9,0,3,5-8,7");
  CHECK(j["surface_count"] == 37);
  std::vector<int> idx;
  for (const json& s : j["surfaces"]) idx.push_back(s["index"].get<int>());
  // File order, each face once.
  CHECK(idx == std::vector<int>{0, 3, 5, 6, 7, 8, 9});
  for (const json& s : j["surfaces"]) CHECK(s == a["surfaces"][s["index"].get<std::size_t>()]);
  // The box is the selected faces'.
  for (int c = 0; c < 3; ++c) {
    double lo = 1e300;
    for (const json& s : j["surfaces"]) lo = std::min(lo, s["control_box"]["min"][c].get<double>());
    CHECK(j["control_box"]["min"][c] == lo);
  }
  // Native formats take it too.
  const json t =
      json::parse(run_cli({"info", REGIONMILL_SOURCE_DIR "/data/teapot.bpt", "--faces", "31"}).out);
  REQUIRE(t["surfaces"].size() == 1);
  CHECK(t["surfaces"][0]["index"] == 31);
  CHECK(t["surfaces"][0]["name"] == "patch 31");
  CHECK(t["surfaces"][0]["trimmed"] == false);
  CHECK(t["surfaces"][0]["uv_area"] == 1.0);
}

TEST_CASE("cli --faces: bad lists and missing faces exit 2", "[apps][cad][malformed]") {
  struct Case {
    std::string list, message;
  };
  const std::vector<Case> cases = {
      {"", "--faces needs a list"},
      {"1,,2", "--faces: empty item is not a face index"},
      {"a", "--faces: 'a' is not a face index or range"},
      {"-3", "'-3' is not a face index"},
      {"+3", "'+3' is not a face index"},
      {"1-", "'1-' is not a face index"},
      {"0-3-5", "'0-3-5' is not a face index"},
      {"9-5", "range '9-5' runs backwards"},
      {"99999999999", "is not a face index"},
      {"37", "face 37 does not exist (" + kLinkrods + " has 37 faces, indices 0..36)"},
      {"0-1000", "face 1000 does not exist"},
  };
  for (const Case& c : cases) {
    INFO(c.list);
    const CliResult r = run_cli({"info", kLinkrods, "--faces", c.list});
    CHECK(r.status == 2);
    CHECK(r.out.empty());
    CHECK_THAT(r.err, Catch::Contains(c.message));
    CHECK_THAT(r.err, Catch::Contains("regionmill info --help"));
  }
  CHECK(run_cli({"example", "torus", "--faces", "0"}).status == 2);  // no model there
}

TEST_CASE("cli classify: CAD faces by index, --faces restricts the rows", "[apps][classify][cad]") {
  const Model m = read_model(kHammer);
  // Three points per face at the middle of the face's trimmed domain's box.
  std::string csv = "surface,u,v\n";
  std::vector<Vec3> expect;
  for (int k : {0, 7, 44}) {
    const NurbsSurface& s = m.surfaces[static_cast<std::size_t>(k)].surface;
    for (double f : {0.3, 0.5, 0.7}) {
      const double u = s.knots_u().front() + f * (s.knots_u().back() - s.knots_u().front());
      const double v = s.knots_v().front() + f * (s.knots_v().back() - s.knots_v().front());
      char line[128];
      std::snprintf(line, sizeof line, "%d,%.17g,%.17g\n", k, u, v);
      csv += line;
      expect.push_back(s.evaluate(u, v));
    }
  }
  const std::string points = scratch().write("hammer_points.csv", csv);
  const CliResult r = run_cli({"classify", kHammer, "--points", points, "--quiet"});
  REQUIRE(r.status == 0);
  const Csv out(r.out);
  REQUIRE(out.size() == 9);
  for (std::size_t i = 0; i < 9; ++i) {
    CHECK(out.at(i, "surface") == std::to_string(i < 3 ? 0 : i < 6 ? 7 : 44));
    const Vec3 x(out.number(i, "x"), out.number(i, "y"), out.number(i, "z"));
    CHECK((x - expect[i]).norm() <= 1e-9 * m.control_box().diagonal());
  }
  // The same rows with --faces naming their faces: the same output.
  const CliResult sel =
      run_cli({"classify", kHammer, "--points", points, "--quiet", "--faces", "0,7,40-44"});
  REQUIRE(sel.status == 0);
  CHECK(sel.out == r.out);
  // A row on a face that is not selected is an error naming the row.
  const CliResult bad = run_cli({"classify", kHammer, "--points", points, "--faces", "0,44"});
  CHECK(bad.status == 2);
  CHECK(bad.out.empty());
  CHECK_THAT(bad.err,
             Catch::StartsWith("regionmill: " + points +
                               ": line 5: surface 7 is not among the faces --faces 0,44 selects"));
  // The list is checked against the file too.
  const CliResult missing = run_cli({"classify", kHammer, "--points", points, "--faces", "0-45"});
  CHECK(missing.status == 2);
  CHECK_THAT(missing.err, Catch::Contains("face 45 does not exist"));
}

TEST_CASE("cli: --help names the CAD formats and --faces", "[apps][cad]") {
  const CliResult g = run_cli({"--help"});
  CHECK_THAT(g.out, Catch::Contains(".step/.stp, .iges/.igs, .brep"));
  for (const char* c : {"info", "classify"}) {
    const CliResult h = run_cli({c, "--help"});
    CHECK(h.status == 0);
    CHECK_THAT(h.out, Catch::Contains("--faces LIST"));
  }
}

TEST_CASE(
    "cli: mill a freeform face of Ventilator.stp, verify finds no gouge and no scallop over h",
    "[apps][mill][cad][shared]") {
  const std::string part = REGIONMILL_SHARED_DATA "/Ventilator.stp";
  if (!std::ifstream(part)) {
    WARN("../shared/data not beside the source tree: Ventilator.stp not milled");
    return;
  }
  // Face 23 is a fan blade; its neighbours are the trimmed hub and blade faces. The
  // check meshes of those faces are clipped to their trims: whole grid cells reached
  // past a blade's root and showed gouges 0.4 deep that were not material.
  const std::string dir = scratch().file("ventilator-23");
  const CliResult r = run_cli({"mill", part, "--faces", "23", "--tool-radius", "0.4", "--scallop",
                               "0.02", "--out", dir, "--quiet"});
  INFO(r.err);
  REQUIRE(r.status == 0);
  const json rep = json::parse(slurp(dir + "/report.json"));
  REQUIRE(rep["passes"].size() > 3);
  for (const auto& p : rep["passes"]) CHECK(int(p["surface"]) == 23);
  const CliResult v =
      run_cli({"verify", part, "--toolpath", dir + "/report.json", "--json", "--quiet"});
  INFO(v.out << v.err);
  CHECK(v.status == 0);
  const json j = json::parse(v.out);
  CHECK(long(j["gouge"]["gouging_positions"]) == 0);
  CHECK(double(j["gouge"]["max_depth"]) <= double(j["gouge"]["tolerance"]));
  CHECK(long(j["gouge"]["tool_positions"]) > 100);
  CHECK(double(j["scallop"]["max"]) <= 0.02);
  CHECK(long(j["coverage"]["samples"]) > 5000);
}

TEST_CASE("cli: OpenCASCADE is loaded only to read a CAD file, without its module, exit 2",
          "[apps][cad]") {
  // The loader's own trace (LD_DEBUG=libs, on the program's stderr) names every shared
  // library it loads: none of OCCT's for a .bpt, OCCT's TKernel for a STEP file.
  struct Env {
    const char* name;
    Env(const char* n, const char* value) : name(n) { ::setenv(n, value, 1); }
    ~Env() { ::unsetenv(name); }
  };
  const std::string teapot = REGIONMILL_SOURCE_DIR "/data/teapot.bpt";
  {
    const Env trace("LD_DEBUG", "libs");
    const CliResult bpt = run_cli({"info", teapot});
    CHECK(bpt.status == 0);
    CHECK(bpt.err.find("libTKernel") == std::string::npos);
    CHECK(bpt.err.find("libregionmill_cad") == std::string::npos);
    const CliResult step = run_cli({"info", kLinkrods});
    CHECK(step.status == 0);
    CHECK(step.err.find("libregionmill_cad") != std::string::npos);
    CHECK(step.err.find("libTKernel") != std::string::npos);
  }
  // $REGIONMILL_CAD_MODULE names the module: a missing one is an error for the CAD file
  // (naming it and the module), not for the others.
  const Env missing("REGIONMILL_CAD_MODULE", "/nonexistent/libregionmill_cad.so");
  CHECK(run_cli({"info", teapot}).status == 0);
  const CliResult r = run_cli({"info", kLinkrods});
  CHECK(r.status == 2);
  CHECK(r.err.find(kLinkrods) != std::string::npos);
  CHECK(r.err.find("CAD module") != std::string::npos);
  CHECK(r.err.find("/nonexistent/libregionmill_cad.so") != std::string::npos);
}

TEST_CASE("cli: mill plans a face whose domain's end the affine map a + 1 (b - a) overshoots",
          "[apps][cad][mill]") {
  // hammer.iges face 12: u in [-6.589091811, 1.421085e-14], and -6.589091811 + 1 * (b - a)
  // rounds to 1.4210854715202004e-14 > b: sampling the last knot that way left the domain
  // (an internal error before). The planner samples by lerp_in, which ends exactly at b.
  const std::string dir = scratch().file("hammer-face12");
  const CliResult r = run_cli({"mill", kHammer, "--faces", "12", "--tool-radius", "4", "--scallop",
                               "0.5", "--out", dir, "--quiet"});
  INFO(r.err);
  REQUIRE(r.status == 0);
  const nlohmann::json rep = nlohmann::json::parse(slurp(dir + "/report.json"));
  CHECK(rep["passes"].size() > 10);
  for (const auto& p : rep["passes"]) CHECK(p["surface"] == 12);
}

TEST_CASE("cli cad: a BREP cut short makes OCCT's reader spin; the read time limit ends it, exit 2",
          "[apps][cad][limits]") {
  // BRepTools::Read does not return on Motor-c.brep cut at 95 % of its bytes.
  const std::string whole = slurp(REGIONMILL_OCCT_DATA "/occ/Motor-c.brep");
  REQUIRE(whole.size() > 1000);
  const std::string cut = scratch().write("cut95.brep", whole.substr(0, whole.size() * 95 / 100));
  const auto t0 = std::chrono::steady_clock::now();
  const CliResult r = run_cli({"info", cut}, "REGIONMILL_READ_TIMEOUT=1 ");
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Catch::Contains(cut) && Catch::Contains("did not finish within 1 s"));
  CHECK(seconds < 20);
  // A run with --out leaves the folder as it was: a new one is not left behind.
  const std::string out = scratch().file("cut95_out");
  const CliResult m = run_cli({"mill", cut, "--tool-radius", "1", "--scallop", "0.1", "--out", out},
                              "REGIONMILL_READ_TIMEOUT=1 ");
  CHECK(m.status == 2);
  CHECK(!std::filesystem::exists(out));
  // The limit's value is checked.
  const CliResult bad = run_cli({"info", cut}, "REGIONMILL_READ_TIMEOUT=-3 ");
  CHECK(bad.status == 2);
  CHECK_THAT(bad.err, Catch::Contains("REGIONMILL_READ_TIMEOUT must be"));
}

TEST_CASE("cli cad: a BREP cut at 99 % and a STEP coordinate 1.E400 or NAN end in exit 2",
          "[apps][cad][limits]") {
  // Each made OCCT spin (BRepTools::Read; shape fixing in the STEP transfer) or is
  // refused: either way exit 2 naming the file, within the read time limit.
  const std::string brep = slurp(REGIONMILL_OCCT_DATA "/occ/Motor-c.brep");
  const std::string step = slurp(REGIONMILL_OCCT_DATA "/step/screw.step");
  const std::string point = "#20 = CARTESIAN_POINT('',(-27.8196811084,";
  const std::size_t at = step.find(point);
  REQUIRE(at != std::string::npos);
  const std::size_t number = at + point.size() - std::string("-27.8196811084,").size();
  std::vector<std::pair<std::string, std::string>> files = {
      {"cut99.brep", brep.substr(0, brep.size() * 99 / 100)}};
  for (const char* value : {"1.E400", "NAN"}) {
    std::string t = step;
    t.replace(number, std::string("-27.8196811084").size(), value);
    files.emplace_back(std::string("coordinate_") + (value[0] == 'N' ? "nan" : "1e400") + ".step",
                       t);
  }
  for (const auto& [name, text] : files) {
    INFO(name);
    const std::string f = scratch().write(name, text);
    const auto t0 = std::chrono::steady_clock::now();
    const CliResult r = run_cli({"info", f}, "REGIONMILL_READ_TIMEOUT=2 ");
    CHECK(std::chrono::steady_clock::now() - t0 < std::chrono::seconds(20));
    CHECK(r.status == 2);
    CHECK_THAT(r.err, Catch::Contains(f));
    CHECK_THAT(r.err, !Catch::Contains("internal error"));
  }
}
