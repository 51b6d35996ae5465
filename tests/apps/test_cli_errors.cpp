// Exit codes by the kind of the library's exception (kernel/error.h): the library's own
// validation of user values is exit 2 with its message, a failed write exit 4 naming the
// file, never "internal error".
#include <sys/resource.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <filesystem>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "cli_runner.h"

using namespace regionmill::test;

namespace {

// One bilinear patch whose control points all coincide: valid NURBS data, but a model
// of size 0, which the mesh's gouge cross-check refuses (its radius is a fraction of it).
std::string point_patch_json() {
  return R"({"format": "regionmill-surfaces", "version": 1, "units": "mm", "surfaces": [
    {"name": "point", "degree": [1, 1], "knots_u": [0, 0, 1, 1], "knots_v": [0, 0, 1, 1],
     "control_points": [[[0, 0, 0], [0, 0, 0]], [[0, 0, 0], [0, 0, 0]]]}]})";
}

}  // namespace

TEST_CASE("cli: the library's validation of the input is exit 2, not an internal error",
          "[apps][errors]") {
  const std::string f = scratch().write("point_patch.json", point_patch_json());
  const CliResult r = run_cli({"mesh", f, "--out", scratch().file("point-mesh"), "--quiet"});
  CHECK(r.status == 2);
  CHECK_THAT(r.err, !Catch::Contains("internal error"));
  CHECK_THAT(r.err, Catch::StartsWith("regionmill: "));
  CHECK_FALSE(std::filesystem::exists(scratch().file("point-mesh") + "/mesh.ply"));
}

TEST_CASE("cli: a G-code machine whose A travel cannot follow the toolpath is exit 2",
          "[apps][errors][mill]") {
  const std::string f = scratch().write("monge_errors.json", monge_json());
  const std::string dir = scratch().file("a-limits");
  // The flat end's axis follows the normal, up to ~70 degrees from +z here: an A travel
  // of one degree cannot reach it.
  const CliResult r = run_cli({"mill", f, "--tool-radius", "0.1", "--scallop", "0.01", "--a-limits",
                               "-1,1", "--out", dir, "--quiet"});
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Catch::Contains("cannot follow the toolpath"));
  CHECK_THAT(r.err, Catch::Contains("outside the A travel"));
  CHECK_THAT(r.err, !Catch::Contains("internal error"));
  for (const char* doc : {"toolpath.apt", "toolpath.ngc", "report.json", "toolpath.svg"})
    CHECK_FALSE(std::filesystem::exists(dir + "/" + doc));
}

TEST_CASE("cli: an output that cannot be written is exit 4 naming the file", "[apps][errors]") {
  // /proc/self exists as a folder, but no file can be created in it, not even by root.
  REQUIRE(std::filesystem::is_directory("/proc/self"));
  const std::string f = scratch().write("monge_env.json", monge_json());
  const CliResult r = run_cli({"classify", f, "--out", "/proc/self", "--quiet"});
  CHECK(r.status == 4);
  // Refused when the folder is opened, before any work.
  CHECK_THAT(r.err, Catch::Contains("cannot write in the output folder /proc/self"));
  CHECK_THAT(r.err, !Catch::Contains("internal error"));
}

TEST_CASE("cli: an input that is an endless stream or over REGIONMILL_MAX_INPUT_MB is exit 2",
          "[apps][limits]") {
  namespace fs = std::filesystem;
  for (const char* name : {"zero.json", "zero.bpt", "zero.step"}) {
    INFO(name);
    const std::string link = scratch().file(name);
    fs::remove(link);
    fs::create_symlink("/dev/zero", link);
    const CliResult r = run_cli({"info", link}, "REGIONMILL_MAX_INPUT_MB=4 ");
    CHECK(r.status == 2);
    CHECK_THAT(r.err, Catch::Contains(link));
    CHECK_THAT(r.err,
               Catch::Contains("input limit of 4 MiB") || Catch::Contains("not a regular file"));
    fs::remove(link);
  }
  // Under a memory limit below the input limit: out of memory, naming the file (exit 4).
  {
    const std::string link = scratch().file("zero_oom.json");
    fs::remove(link);
    fs::create_symlink("/dev/zero", link);
    const CliResult r = run_cli({"info", link}, "ulimit -v 400000; ");
    CHECK(r.status == 4);
    CHECK_THAT(r.err, Catch::Contains("out of memory in reading " + link));
    fs::remove(link);
  }
  // A real file over the limit, and a bad value of the variable.
  const std::string big = scratch().write("big.json", std::string((std::size_t{1} << 20) + 7, ' '));
  const CliResult over = run_cli({"info", big}, "REGIONMILL_MAX_INPUT_MB=1 ");
  CHECK(over.status == 2);
  CHECK_THAT(over.err, Catch::Contains("big.json") && Catch::Contains("input limit of 1 MiB"));
  const CliResult bad = run_cli({"info", big}, "REGIONMILL_MAX_INPUT_MB=0 ");
  CHECK(bad.status == 2);
  CHECK_THAT(bad.err, Catch::Contains("REGIONMILL_MAX_INPUT_MB must be"));
}

TEST_CASE("cli: every option is validated before the input is read", "[apps][errors]") {
  // The input does not exist: a message about the option, not about the file, shows that
  // the option was checked first.
  const std::string missing = scratch().file("no_such_part.json");
  const std::string out = scratch().file("early-validation");
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"classify", missing, "--tolerance", "0", "--out", out}, "--tolerance"},
      {{"classify", missing, "--faces", "0-x"}, "--faces"},
      {{"mesh", missing, "--tool-radius", "-1"}, "--tool-radius"},
      {{"mesh", missing, "--chordal", "5"}, "--chordal"},
      {{"mesh", missing, "--format", "xyz", "--out", out}, "--format"},
      {{"mill", missing, "--tool-radius", "1", "--scallop", "-1", "--out", out}, "--scallop"},
      {{"mill", missing, "--tool-radius", "1", "--scallop", "0.1", "--c-axis", "x", "--out", out},
       "--c-axis"},
      {{"mill", missing, "--tool-radius", "1", "--scallop", "0.1", "--a-limits", "5,1", "--out",
        out},
       "--a-limits"},
      {{"verify", missing, "--toolpath", missing, "--scallop", "-1"}, "--scallop"},
      {{"report", missing, "--tool-radius", "1", "--out", out}, "--scallop"},
      {{"report", missing, "--chordal", "7", "--out", out}, "--chordal"},
  };
  for (const auto& [argv, option] : cases) {
    INFO(argv[0] << " " << option);
    const CliResult r = run_cli(argv);
    CHECK(r.status == 2);
    CHECK_THAT(r.err, Catch::Contains(option));
    CHECK_THAT(r.err, !Catch::Contains("cannot open"));
  }
  CHECK_FALSE(std::filesystem::exists(out));
}

namespace {

// A bilinear patch with the given corner coordinates (x of the far corner, the rest
// scaled alike) and knots.
std::string patch_json(double scale, const std::string& knots_u = "[0, 0, 1, 1]") {
  std::ostringstream s;
  s.precision(17);
  s << R"({"format": "regionmill-surfaces", "version": 1, "units": "mm", "surfaces": [)"
    << R"({"name": "s", "degree": [1, 1], "knots_u": )" << knots_u
    << R"(, "knots_v": [0, 0, 1, 1], "control_points": [[[0, 0, 0], [0, )" << scale
    << R"(, 0]], [[)" << scale << ", 0, 0], [" << scale << ", " << scale << ", " << scale / 2
    << "]]]}]}";
  return s.str();
}

}  // namespace

TEST_CASE("cli: models beyond the supported size, or of no size, are exit 2 naming the file",
          "[apps][errors][limits]") {
  namespace fs = std::filesystem;
  // Size 0 and subnormal: every tolerance would be 0. 1e150 and 1e300: the curvature
  // numerators overflow (areas were null: "internal error"; mill ran without end).
  // Mixed: one coordinate 1e300 among unit ones. Knots +-1e308: NaN parameters.
  const std::vector<std::pair<std::string, std::string>> models = {
      {"size0.json", patch_json(0)},
      {"subnormal.json", patch_json(1e-310)},
      {"size1e-300.json", patch_json(1e-300)},
      {"size1e150.json", patch_json(1e150)},
      {"size1e300.json", patch_json(1e300)},
      {"mixed.json",
       R"({"format": "regionmill-surfaces", "version": 1, "surfaces": [{"degree": [1, 1],
          "knots_u": [0, 0, 1, 1], "knots_v": [0, 0, 1, 1], "control_points":
          [[[0, 0, 0], [0, 1, 0]], [[1e300, 0, 0], [1, 1, 1e-300]]]}]})"},
      {"knots1e308.json", patch_json(1, "[-1e308, -1e308, 1e308, 1e308]")},
  };
  for (const auto& [name, text] : models) {
    const std::string f = scratch().write(name, text);
    const std::string out = scratch().file("out-" + name);
    const std::vector<std::vector<std::string>> runs = {
        {"classify", f, "--out", out, "--report", "--quiet"},
        {"mesh", f, "--out", out, "--quiet"},
        {"mill", f, "--tool-radius", "0.01", "--scallop", "0.001", "--out", out, "--quiet"},
        {"report", f, "--out", out, "--quiet"}};
    for (const std::vector<std::string>& argv : runs) {
      INFO(name << ": " << argv[0]);
      const auto t0 = std::chrono::steady_clock::now();
      const CliResult r = run_cli(argv);
      CHECK(std::chrono::steady_clock::now() - t0 < std::chrono::seconds(5));
      CHECK(r.status == 2);
      CHECK_THAT(r.err, Catch::Contains(f));
      CHECK_THAT(r.err, !Catch::Contains("internal error"));
      CHECK_FALSE(fs::exists(out));
    }
  }
  // The supported extremes still work: a part 1e-12 and one 1e25 across.
  for (const double scale : {1e-12, 1e25}) {
    INFO(scale);
    const std::string f = scratch().write("extreme.json", patch_json(scale));
    const CliResult r = run_cli({"classify", f, "--out", scratch().file("extreme"), "--quiet"});
    CHECK(r.status == 0);
  }
}

TEST_CASE("cli: the region map of 10 000 patches takes memory and time linear in their number",
          "[apps][limits][regions]") {
  // Each patch job once sized an array to the surface count and all were kept: 5 000
  // patches took 1.4 GB and 10 000 31 s. A grid of 100 x 100 saddles z = x y, each one
  // unit wide, now needs a few tens of MB.
  std::ostringstream bpt;
  bpt << 10000 << "\n";
  for (int i = 0; i < 100; ++i)
    for (int j = 0; j < 100; ++j) {
      bpt << "1 1\n";
      for (int a = 0; a < 2; ++a)
        for (int b = 0; b < 2; ++b)
          bpt << i + a << " " << j + b << " " << (a - 0.5) * (b - 0.5) << "\n";
    }
  const std::string f = scratch().write("saddles10000.bpt", bpt.str());
  const std::string out = scratch().file("saddles10000");
  const auto t0 = std::chrono::steady_clock::now();
  const CliResult r = run_cli({"classify", f, "--out", out, "--quiet"});
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  REQUIRE(r.status == 0);
  // The largest child's peak memory: this test's only large one.
  rusage usage{};
  REQUIRE(getrusage(RUSAGE_CHILDREN, &usage) == 0);
  CHECK(usage.ru_maxrss < 400 * 1024);  // KiB
  CHECK(seconds < 40);
  const nlohmann::json j = nlohmann::json::parse(slurp(out + "/classification.json"));
  CHECK(double(j["regions"]["saddle"]["area"]) > 0.99 * 10000);
  CHECK(j["surfaces"].size() == 10000);
  CHECK_THAT(r.err, !Catch::Contains("region map"));  // --quiet: no progress
  // Without --quiet: progress lines, if the run outlasts their first second, end at the
  // total.
  const CliResult shown = run_cli({"classify", f, "--out", out});
  REQUIRE(shown.status == 0);
  const std::size_t last = shown.err.rfind("regionmill: region map ");
  if (last != std::string::npos)
    CHECK(shown.err.substr(last, shown.err.find('\n', last) - last) ==
          "regionmill: region map 10000/10000");
  std::filesystem::remove_all(out);
}
