#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cli_runner.h"

using namespace regionmill::test;

TEST_CASE("cli: mesh writes a tagged mesh that agrees with the region map", "[apps][mesh]") {
  const std::string dir = std::string(std::getenv("TMPDIR") ? std::getenv("TMPDIR") : "/tmp") + "/regionmill_cli_mesh";
  std::filesystem::remove_all(dir);
  const CliResult r = run_cli({"mesh", REGIONMILL_SOURCE_DIR "/data/torus.json", "--out", dir, "--quiet"});
  REQUIRE(r.status == 0);
  for (const char* f : {"mesh.ply", "parabolic.obj", "mesh.json"}) CHECK(std::filesystem::exists(dir + "/" + f));
  std::ifstream in(dir + "/mesh.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  CHECK(j["cross_check"]["label_contradictions"].get<long>() == 0);
  CHECK(j["cross_check"]["vertices_in_certified_cells"].get<long>() > 1000);
  CHECK(j["parabolic_polylines"].get<long>() == 2);
  const double mesh = j["areas"]["mesh"]["convex"].get<double>(), sym = j["areas"]["symbolic"]["convex"].get<double>();
  CHECK(std::fabs(mesh - sym) < 1e-2 * sym);
  std::ifstream ply(dir + "/mesh.ply");
  std::string first;
  std::getline(ply, first);
  CHECK(first == "ply");
  std::filesystem::remove_all(dir);
  CHECK(run_cli({"mesh", REGIONMILL_SOURCE_DIR "/data/torus.json", "--chordal", "-1"}).status == 2);
  CHECK(run_cli({"mesh", REGIONMILL_SOURCE_DIR "/data/torus.json", "--chordal", "x"}).status == 2);
}
