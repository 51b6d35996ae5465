// Command-line contract: --version, --help, usage errors and exit codes.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cli_runner.h"

using namespace regionmill::test;

TEST_CASE("cli: --version", "[apps]") {
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"--version"}, {"info", "--version"}, {"--quiet", "--version"}}) {
    const CliResult r = run_cli(args);
    CHECK(r.status == 0);
    CHECK(r.out == "regionmill 0.1.0\n");
    CHECK(r.err.empty());
  }
}

TEST_CASE("cli: --help, general and per command", "[apps]") {
  const CliResult g = run_cli({"--help"});
  CHECK(g.status == 0);
  CHECK_THAT(g.out, Catch::Contains("Usage: regionmill COMMAND"));
  for (const char* c : {"info", "classify", "example", "--flip-normals", "--quiet"})
    CHECK_THAT(g.out, Catch::Contains(c));
  CHECK(run_cli({"-h"}).out == g.out);

  const CliResult c = run_cli({"classify", "--help"});
  CHECK(c.status == 0);
  CHECK_THAT(c.out, Catch::Contains("Usage: regionmill classify SURFACE"));
  CHECK_THAT(c.out, Catch::Contains("--points CSV"));
  CHECK_THAT(c.out, Catch::Contains("surface,u,v,x,y,z,K,label,certificate"));

  const CliResult e = run_cli({"example", "-h"});
  CHECK(e.status == 0);
  for (const char* n :
       {"sphere-octant", "torus", "cylinder", "saddle", "monkey-saddle", "plane", "extrusion"})
    CHECK_THAT(e.out, Catch::Contains(n));

  // --help wins over missing arguments.
  CHECK(run_cli({"info", "--help"}).status == 0);
}

TEST_CASE("cli: usage errors exit 2 and say what is wrong", "[apps]") {
  struct Case {
    std::vector<std::string> args;
    std::string message;
  };
  const std::string octant = REGIONMILL_SOURCE_DIR "/data/sphere_octant.json";
  const std::vector<Case> cases = {
      {{}, "regionmill: no command given"},
      {{"info", octant, "--frobnicate"}, "regionmill: unknown option '--frobnicate'"},
      {{"--frobnicate=3", "info", octant}, "unknown option '--frobnicate'"},
      {{"info", "-x", octant}, "unknown option '-x'"},
      {{"info", octant, "--points", "p.csv"}, "unknown option '--points'"},
      {{"polish", octant}, "unknown command 'polish'"},
      {{"info"}, "missing argument SURFACE"},
      {{"info", octant, "extra"}, "unexpected argument 'extra'"},
      {{"classify", octant, "--points"}, "option --points needs a value (CSV)"},
      {{"classify", octant, "--points", "a", "--points=b"}, "given more than once"},
      {{"info", octant, "--quiet=yes"}, "option --quiet takes no value"},
      {{"example", "teapot"}, "unknown example 'teapot' (choose one of: sphere-octant,"},
  };
  for (const Case& c : cases) {
    INFO(c.message);
    const CliResult r = run_cli(c.args);
    CHECK(r.status == 2);
    CHECK_THAT(r.err, Catch::Contains(c.message));
    CHECK(r.out.empty());
  }
}

TEST_CASE("cli: classify without --points computes the region map", "[apps][regions]") {
  const CliResult r =
      run_cli({"classify", REGIONMILL_SOURCE_DIR "/data/sphere_octant.json", "--quiet"});
  CHECK(r.status == 0);
  CHECK_THAT(r.out, Catch::Contains("convex      1.570796  (100.000 %)"));
  CHECK_THAT(r.out, Catch::Contains("parabolic curves: 0"));
  // --out writes the three files; the JSON carries the areas.
  const std::string dir = std::string(std::getenv("TMPDIR") ? std::getenv("TMPDIR") : "/tmp") +
                          "/regionmill_cli_regions";
  std::filesystem::remove_all(dir);
  const CliResult w = run_cli(
      {"classify", REGIONMILL_SOURCE_DIR "/data/torus.json", "--out", dir, "--tolerance", "1e-3"});
  CHECK(w.status == 0);
  for (const char* f : {"classification.json", "regions.svg", "parabolic.obj"})
    CHECK(std::filesystem::exists(dir + "/" + f));
  std::ifstream in(dir + "/classification.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  CHECK(j["regions"]["convex"]["fraction"].get<double>() ==
        Approx(0.5 + 1 / (2 * M_PI)).margin(1e-3));
  CHECK(j["parabolic_curves"].size() == 2);
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    CHECK(entry.path().filename().string().find(".tmp") ==
          std::string::npos);  // nothing half-written left
  std::filesystem::remove_all(dir);
  // Bad tolerances and mixing the two modes are usage errors.
  CHECK(
      run_cli({"classify", REGIONMILL_SOURCE_DIR "/data/torus.json", "--tolerance", "0"}).status ==
      2);
  CHECK(run_cli({"classify", REGIONMILL_SOURCE_DIR "/data/torus.json", "--tolerance", "abc"})
            .status == 2);
  const CliResult mix = run_cli(
      {"classify", REGIONMILL_SOURCE_DIR "/data/torus.json", "--points", "p.csv", "--out", dir});
  CHECK(mix.status == 2);
  CHECK(!std::filesystem::exists(dir));
}

TEST_CASE("cli: odd argument vectors never crash or report an internal error", "[apps]") {
  const std::string longarg(100000, 'a');
  const std::vector<std::vector<std::string>> odd = {
      {""},
      {"-"},
      {"--"},
      {"--", "info"},
      {"--="},
      {"-="},
      {"---"},
      {"info", ""},
      {"info", "--", "--help"},
      {"info", "-"},
      {longarg},
      {"info", longarg},
      {"--" + longarg},
      {"classify", "--points=", "x.json"},
      {"classify", "--points", "--points"},
      {"info", "\xff\xfe.json"},
      {"example", ""},
  };
  for (const std::vector<std::string>& args : odd) {
    INFO((args.empty() ? "" : args[0].substr(0, 40)));
    const CliResult r = run_cli(args);
    CHECK(r.status == 2);
    CHECK_THAT(r.err, Catch::StartsWith("regionmill: "));
    CHECK_THAT(r.err, !Catch::Contains("internal error"));
  }
}
