// Exit codes by the kind of the library's exception (kernel/error.h): the library's own
// validation of user values is exit 2 with its message, a failed write exit 4 naming the
// file, never "internal error".
#include <catch2/catch.hpp>
#include <filesystem>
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
