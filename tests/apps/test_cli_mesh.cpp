#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cli_runner.h"

using namespace regionmill::test;

TEST_CASE("cli: mesh writes a tagged mesh that agrees with the region map", "[apps][mesh]") {
  const std::string dir =
      std::string(std::getenv("TMPDIR") ? std::getenv("TMPDIR") : "/tmp") + "/regionmill_cli_mesh";
  std::filesystem::remove_all(dir);
  const CliResult r =
      run_cli({"mesh", REGIONMILL_SOURCE_DIR "/data/torus.json", "--out", dir, "--quiet"});
  REQUIRE(r.status == 0);
  for (const char* f : {"mesh.ply", "parabolic.obj", "mesh.json"})
    CHECK(std::filesystem::exists(dir + "/" + f));
  std::ifstream in(dir + "/mesh.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  CHECK(j["cross_check"]["label_contradictions"].get<long>() == 0);
  CHECK(j["cross_check"]["vertices_in_certified_cells"].get<long>() > 1000);
  CHECK(j["parabolic_polylines"].get<long>() == 2);
  const double mesh = j["areas"]["mesh"]["convex"].get<double>(),
               sym = j["areas"]["symbolic"]["convex"].get<double>();
  CHECK(std::fabs(mesh - sym) < 1e-2 * sym);
  std::ifstream ply(dir + "/mesh.ply");
  std::string first;
  std::getline(ply, first);
  CHECK(first == "ply");
  std::filesystem::remove_all(dir);
  CHECK(run_cli({"mesh", REGIONMILL_SOURCE_DIR "/data/torus.json", "--chordal", "-1"}).status == 2);
  CHECK(run_cli({"mesh", REGIONMILL_SOURCE_DIR "/data/torus.json", "--chordal", "x"}).status == 2);
}

TEST_CASE("cli: mesh --faces meshes the selected CAD faces, indices are the file's",
          "[apps][mesh][cad][trims]") {
  const std::string dir = std::string(std::getenv("TMPDIR") ? std::getenv("TMPDIR") : "/tmp") +
                          "/regionmill_cli_mesh_faces";
  std::filesystem::remove_all(dir);
  const std::string linkrods = REGIONMILL_OCCT_DATA "/step/linkrods.step";
  // Face 2: a plane with a hole (two loops); face 12: a B-spline trimmed to a quarter of
  // its rectangle.
  const CliResult r = run_cli({"mesh", linkrods, "--faces", "12,2", "--out", dir, "--quiet"});
  INFO(r.err);
  REQUIRE(r.status == 0);
  std::ifstream in(dir + "/mesh.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  CHECK(j["faces"] == "12,2");
  CHECK(j["surface_count"].get<long>() == 37);
  CHECK(j["trimmed_surfaces"].get<long>() == 2);
  REQUIRE(j["surfaces"].size() == 2);
  CHECK(j["surfaces"][0]["index"].get<long>() == 2);  // file order, file indices
  CHECK(j["surfaces"][1]["index"].get<long>() == 12);
  double mesh_total = 0;
  for (const nlohmann::json& s : j["surfaces"]) {
    CHECK(s["trimmed"].get<bool>());
    const double m = s["areas"]["mesh"]["total"].get<double>();
    const double y = s["areas"]["symbolic"]["total"].get<double>();
    INFO("face " << s["index"] << ": mesh " << m << ", region map " << y);
    CHECK(m > 0);
    CHECK(std::fabs(m - y) <= 4e-3 * y);
    mesh_total += m;
  }
  CHECK(mesh_total == Approx(j["areas"]["mesh"]["total"].get<double>()).epsilon(1e-12));
  // The plane: the mesh is its trimmed polygon exactly.
  const nlohmann::json& plane = j["surfaces"][0]["areas"];
  CHECK(plane["mesh"]["flat"].get<double>() ==
        Approx(plane["symbolic"]["flat"].get<double>()).epsilon(1e-9));
  CHECK(j["cross_check"]["label_contradictions"].get<long>() == 0);
  std::filesystem::remove_all(dir);
  // The summary names the selection; an index the file does not have is a usage error.
  const CliResult s = run_cli({"mesh", linkrods, "--faces", "2"});
  REQUIRE(s.status == 0);
  CHECK(s.out.find("(faces 2 of 37)") != std::string::npos);
  CHECK(s.out.find("1 trimmed") != std::string::npos);
  CHECK(run_cli({"mesh", linkrods, "--faces", "37"}).status == 2);
  CHECK(run_cli({"mesh", linkrods, "--faces", "x"}).status == 2);
}
