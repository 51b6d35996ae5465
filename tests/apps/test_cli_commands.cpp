// The commands, run as a user would: info, classify, example, and the malformed corpus.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include <regionmill/io/surface_json.h>
#include <regionmill/kernel/analytic_surfaces.h>
#include "../io/malformed_corpus.h"
#include "cli_runner.h"

using namespace regionmill;
using namespace regionmill::test;
using nlohmann::json;

namespace {

const std::string kOctant = REGIONMILL_SOURCE_DIR "/data/sphere_octant.json";

/// A model file in the scratch directory.
std::string model_file(const std::string& name, const NurbsSurface& s, bool flip = false) {
  Model m;
  m.surfaces.push_back({name, s, flip});
  return scratch().write(name + ".json", write_surface_json(m));
}

}  // namespace

TEST_CASE("cli info: the teapot is 32 bicubic patches", "[apps][info]") {
  const std::string path = REGIONMILL_SOURCE_DIR "/data/teapot.bpt";
  const CliResult r = run_cli({"info", path});
  REQUIRE(r.status == 0);
  CHECK(r.err.empty());
  const json j = json::parse(r.out);
  CHECK(j["file"] == path);
  CHECK(j["units"] == "mm");
  CHECK(j["surface_count"] == 32);
  REQUIRE(j["surfaces"].size() == 32);
  for (std::size_t k = 0; k < 32; ++k) {
    const json& s = j["surfaces"][k];
    CHECK(s["index"] == k);
    CHECK(s["name"] == "patch " + std::to_string(k));
    CHECK(s["degree"] == json::array({3, 3}));
    CHECK(s["control_points"] == json::array({4, 4}));
    CHECK(s["knots"] == json::array({8, 8}));
    CHECK(s["bezier_patches"] == json::array({1, 1}));
    CHECK(s["rational"] == false);
    CHECK(s["flip_normal"] == false);
  }
  CHECK(j["surfaces"][0]["control_box"]["min"] == json::array({0.0, -1.5, 2.4}));
  CHECK(j["surfaces"][0]["control_box"]["max"] == json::array({1.5, 0.0, 2.53125}));
  // The control points span x in [-3, 3.525] (handle to spout tip) and z in [0, 3.15].
  CHECK(j["control_box"]["min"][0] == -3.0);
  CHECK(j["control_box"]["max"][0] == 3.525);
  CHECK(j["control_box"]["min"][2] == 0.0);
  CHECK(j["control_box"]["max"][2] == 3.15);
  // The model's box is the union of the surfaces' boxes.
  for (int c = 0; c < 3; ++c) {
    double lo = 1e300, hi = -1e300;
    for (const json& s : j["surfaces"]) {
      lo = std::min(lo, s["control_box"]["min"][c].get<double>());
      hi = std::max(hi, s["control_box"]["max"][c].get<double>());
    }
    CHECK(j["control_box"]["min"][c] == lo);
    CHECK(j["control_box"]["max"][c] == hi);
  }
}

TEST_CASE("cli info: rational multi-patch surface and --flip-normals", "[apps][info]") {
  const std::string torus = model_file("torus_flipped", analytic::torus(), true);
  const json j = json::parse(run_cli({"info", torus}).out);
  const json& s = j["surfaces"][0];
  CHECK(s["rational"] == true);
  CHECK(s["degree"] == json::array({2, 2}));
  CHECK(s["control_points"] == json::array({9, 9}));
  CHECK(s["knots"] == json::array({12, 12}));
  CHECK(s["bezier_patches"] == json::array({4, 4}));
  CHECK(s["flip_normal"] == true);
  // --flip-normals is XORed with the file's flag.
  CHECK(json::parse(run_cli({"info", torus, "--flip-normals"}).out)["surfaces"][0]["flip_normal"] ==
        false);
}

TEST_CASE("cli classify: sphere octant of radius 2 is convex with K = 1/4", "[apps][classify]") {
  const double R = 2.0;
  const std::string sphere = model_file("sphere_r2", analytic::sphere_octant(R));
  const std::string points = scratch().write("sphere_points.csv",
                                             "# interior points; columns in a different order\n"
                                             "v,u,note,surface\n"
                                             "0.5,0.5,centre,0\n"
                                             "0.1,0.2,,0\n"
                                             "0.9,0.7,x,0\n"
                                             "0.5,0.999,near pole,0\n");
  const CliResult r = run_cli({"classify", sphere, "--points", points});
  REQUIRE(r.status == 0);
  const Csv csv(r.out);
  CHECK(csv.header() ==
        std::vector<std::string>{"surface", "u", "v", "x", "y", "z", "K", "label", "certificate"});
  REQUIRE(csv.size() == 4);
  for (std::size_t k = 0; k < csv.size(); ++k) {
    INFO("row " << k);
    CHECK(csv.at(k, "label") == "convex");
    CHECK((csv.at(k, "certificate") == "interval" || csv.at(k, "certificate") == "exact"));
    CHECK(csv.number(k, "K") == Approx(1.0 / (R * R)).epsilon(1e-9));
    const double x = csv.number(k, "x"), y = csv.number(k, "y"), z = csv.number(k, "z");
    CHECK(std::sqrt(x * x + y * y + z * z) == Approx(R).epsilon(1e-12));
    CHECK(csv.at(k, "surface") == "0");
  }
  // Rows keep the input order and echo u, v.
  CHECK(csv.number(1, "u") == 0.2);
  CHECK(csv.number(1, "v") == 0.1);
  // At u = 0, v = 0 the octant starts on the x axis: (R, 0, 0).
  const std::string corner = scratch().write("corner.csv", "surface,u,v\n0,0,0\n");
  const Csv c(run_cli({"classify", sphere, "--points", corner, "--quiet"}).out);
  CHECK(c.number(0, "x") == R);
  CHECK(c.number(0, "y") == 0.0);
  CHECK(c.number(0, "z") == 0.0);
}

TEST_CASE("cli classify: --flip-normals turns convex into concave (XOR with the file)",
          "[apps][classify]") {
  const std::string points =
      scratch().write("flip_points.csv", "surface,u,v\n0,0.5,0.5\n0,0.25,0.75\n");
  auto labels = [&](const std::string& model, bool flip) {
    std::vector<std::string> args = {"classify", model, "--points", points};
    if (flip) args.push_back("--flip-normals");
    const CliResult r = run_cli(args);
    REQUIRE(r.status == 0);
    const Csv csv(r.out);
    std::vector<std::string> l;
    for (std::size_t k = 0; k < csv.size(); ++k) l.push_back(csv.at(k, "label"));
    return l;
  };
  using V = std::vector<std::string>;
  CHECK(labels(kOctant, false) == V{"convex", "convex"});
  CHECK(labels(kOctant, true) == V{"concave", "concave"});
  const std::string flipped = model_file("octant_flipped", analytic::sphere_octant(), true);
  CHECK(labels(flipped, false) == V{"concave", "concave"});
  CHECK(labels(flipped, true) == V{"convex", "convex"});
}

TEST_CASE("cli classify: other labels and surfaces by index", "[apps][classify]") {
  // The teapot file, several surfaces; saddle / flat / developable examples.
  const std::string saddle = REGIONMILL_SOURCE_DIR "/data/saddle.json";
  const std::string pts = scratch().write("one.csv", "surface,u,v\n0,0.5,0.5\n");
  const Csv s(run_cli({"classify", saddle, "--points", pts}).out);
  CHECK(s.at(0, "label") == "saddle");
  CHECK(s.number(0, "K") == Approx(-4.0));  // z = x^2 - y^2 at the origin

  const std::string plane = model_file("plane", analytic::plane());
  CHECK(Csv(run_cli({"classify", plane, "--points", pts}).out).at(0, "label") == "flat");
  const std::string cyl = REGIONMILL_SOURCE_DIR "/data/cylinder.json";
  const Csv cy(run_cli({"classify", cyl, "--points", pts}).out);
  CHECK(cy.at(0, "label") == "developable");
  CHECK(cy.at(0, "certificate") == "exact");

  const std::string teapot_pts =
      scratch().write("teapot.csv", "surface,u,v\n31,0.5,0.5\n0,0.5,0.25\n");
  const CliResult t =
      run_cli({"classify", REGIONMILL_SOURCE_DIR "/data/teapot.bpt", "--points", teapot_pts});
  REQUIRE(t.status == 0);
  const Csv tc(t.out);
  REQUIRE(tc.size() == 2);
  CHECK(tc.at(0, "surface") == "31");
  CHECK(tc.at(1, "surface") == "0");

  // A header alone: just the header.
  const std::string empty = scratch().write("empty.csv", "surface,u,v\n");
  CHECK(run_cli({"classify", kOctant, "--points", empty}).out ==
        "surface,u,v,x,y,z,K,label,certificate\n");
}

TEST_CASE("cli classify: --quiet silences the note on stderr", "[apps][classify]") {
  const std::string pts = scratch().write("q.csv", "surface,u,v\n0,0.5,0.5\n");
  const CliResult loud = run_cli({"classify", kOctant, "--points", pts});
  CHECK_THAT(loud.err, Catch::Contains("classified 1 point"));
  const CliResult quiet = run_cli({"classify", kOctant, "--points", pts, "--quiet"});
  CHECK(quiet.status == 0);
  CHECK(quiet.err.empty());
  CHECK(quiet.out == loud.out);
}

TEST_CASE("cli: every malformed input exits 2 naming the file and the place", "[apps][malformed]") {
  for (const MalformedCase& c : malformed_corpus()) {
    INFO(c.file);
    const CliResult r = c.kind == "model" ? run_cli({"info", c.file})
                                          : run_cli({"classify", kOctant, "--points", c.file});
    CHECK(r.status == 2);
    CHECK(r.out.empty());
    CHECK_THAT(r.err, Catch::StartsWith("regionmill: " + c.file + ": " + c.place + ": "));
    CHECK_THAT(r.err, Catch::Contains(c.detail));
  }
  // The same model errors stop classify before it reads the points.
  const CliResult r = run_cli({"classify", malformed_dir() + "/zero_weight.json", "--points",
                               malformed_dir() + "/bad_row.csv"});
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Catch::Contains("zero_weight.json: surfaces[0].weights[2][0]: "));
}

TEST_CASE("cli: missing and unsupported files exit 2", "[apps][malformed]") {
  const CliResult missing = run_cli({"info", "/nonexistent/model.json"});
  CHECK(missing.status == 2);
  CHECK(missing.err ==
        "regionmill: /nonexistent/model.json: cannot open: No such file or directory\n");
  const std::string mesh = scratch().write("part.obj", "v 0 0 0\n");
  const CliResult obj = run_cli({"info", mesh});
  CHECK(obj.status == 2);
  CHECK_THAT(obj.err, Catch::Contains("unsupported file type '.obj'"));
  CHECK_THAT(obj.err,
             Catch::Contains("supported extensions: .json, .bpt, .step, .stp, .iges, .igs, .brep"));
  const CliResult csv = run_cli({"classify", kOctant, "--points", "/nonexistent/p.csv"});
  CHECK(csv.status == 2);
  CHECK_THAT(csv.err, Catch::StartsWith("regionmill: /nonexistent/p.csv: cannot open"));
}

TEST_CASE("cli example: every name is valid surface JSON that reads back", "[apps][example]") {
  for (const char* name :
       {"sphere-octant", "torus", "cylinder", "saddle", "monkey-saddle", "plane", "extrusion"}) {
    INFO(name);
    const CliResult r = run_cli({"example", name});
    REQUIRE(r.status == 0);
    const Model m = parse_surface_json(r.out, name);
    REQUIRE(m.surfaces.size() == 1);
    CHECK(m.surfaces[0].name == name);
    CHECK_FALSE(m.surfaces[0].flip_normal);
    CHECK(run_cli({"example", name, "--flip-normals"}).out.find("\"flip_normal\": true") !=
          std::string::npos);
  }
  // The output is the analytic surface itself, not an approximation.
  const Model torus = parse_surface_json(run_cli({"example", "torus"}).out, "torus");
  CHECK(torus.surfaces[0].surface.points() == analytic::torus().points());
  CHECK(torus.surfaces[0].surface.weights() == analytic::torus().weights());
}

TEST_CASE("shipped data: reproducible from the project's code", "[apps][data]") {
  const std::vector<std::pair<std::string, std::string>> files = {
      {"sphere-octant", "sphere_octant.json"},
      {"torus", "torus.json"},
      {"cylinder", "cylinder.json"},
      {"saddle", "saddle.json"},
  };
  for (const auto& [name, file] : files) {
    INFO(file);
    const CliResult r = run_cli({"example", name});
    REQUIRE(r.status == 0);
    CHECK(slurp(REGIONMILL_SOURCE_DIR "/data/" + file) == r.out);
  }
  // The teapot is Newell's data, byte for byte.
  const std::string shipped = slurp(REGIONMILL_SOURCE_DIR "/data/teapot.bpt");
  CHECK(shipped.size() == 7568);
  CHECK(shipped.rfind("32\n3 3\n1.4 0.0 2.4\n", 0) == 0);
  // Byte for byte the provenance copy, where it sits beside the clone (as in CI).
  if (std::filesystem::exists(REGIONMILL_SHARED_DATA "/teapot.bpt")) {
    CHECK(shipped == slurp(REGIONMILL_SHARED_DATA "/teapot.bpt"));
  } else {
    WARN("../shared/data not beside the source tree: teapot provenance not compared");
  }
}
