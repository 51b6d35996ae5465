// `regionmill mesh --format`: each format lands in mesh.<ext> beside parabolic.obj and
// mesh.json (which names it); the PLY encodings describe the same mesh; bad use is exit 2.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli_runner.h"

using namespace regionmill::test;

TEST_CASE("cli: mesh --format writes ply or ply-binary or off or obj", "[apps][mesh][export]") {
  const std::string dir = scratch().file("mesh_formats");
  const std::string torus = REGIONMILL_SOURCE_DIR "/data/torus.json";
  std::string ascii_header;
  for (const std::string format : {"ply", "ply-binary", "off", "obj"}) {
    INFO(format);
    std::filesystem::remove_all(dir);
    const CliResult r =
        run_cli({"mesh", torus, "--chordal", "1e-2", "--format", format, "--out", dir});
    INFO(r.err);
    REQUIRE(r.status == 0);
    const std::string ext = format == "ply-binary" ? "ply" : format;
    const std::string file = dir + "/mesh." + ext;
    REQUIRE(std::filesystem::exists(file));
    CHECK(std::filesystem::exists(dir + "/parabolic.obj"));
    CHECK(r.err.find("mesh." + ext) != std::string::npos);
    std::ifstream in(dir + "/mesh.json");
    const nlohmann::json j = nlohmann::json::parse(in);
    CHECK(j["mesh_file"] == "mesh." + ext);
    CHECK(j["mesh_format"] == format);
    const std::string text = slurp(file);
    const long nv = j["vertices"].get<long>(), nf = j["faces"].get<long>();
    if (format == "ply" || format == "ply-binary") {
      const std::string header = text.substr(0, text.find("end_header\n"));
      CHECK(header.find("element vertex " + std::to_string(nv) + "\n") != std::string::npos);
      CHECK(header.find("element face " + std::to_string(nf) + "\n") != std::string::npos);
      if (format == "ply") {
        CHECK(text.rfind("ply\nformat ascii 1.0\n", 0) == 0);
        ascii_header = header;
      } else {
        CHECK(text.rfind("ply\nformat binary_little_endian 1.0\n", 0) == 0);
        std::string a = ascii_header;
        CHECK(header == a.replace(a.find("ascii"), 5, "binary_little_endian"));
      }
    } else if (format == "off") {
      // NOFF: vertex normals; then "V F 0"; faces carry their region colour.
      CHECK(text.rfind("NOFF\n", 0) == 0);
      CHECK(text.find(" 76 175 80\n") != std::string::npos);  // a convex face: #4caf50
      CHECK(text.find(std::to_string(nv) + " " + std::to_string(nf) + " 0") != std::string::npos);
    } else {
      long v = 0, f = 0;
      std::istringstream lines(text);
      for (std::string line; std::getline(lines, line);) {
        v += line.rfind("v ", 0) == 0;
        f += line.rfind("f ", 0) == 0;
      }
      CHECK(v == nv);
      CHECK(f == nf);
    }
  }
  std::filesystem::remove_all(dir);
  const CliResult bad = run_cli({"mesh", torus, "--format", "stl", "--out", dir});
  CHECK(bad.status == 2);
  CHECK(bad.err.find("ply, ply-binary, off, obj") != std::string::npos);
  CHECK_FALSE(std::filesystem::exists(dir));  // refused before anything is read or written
  CHECK(run_cli({"mesh", torus, "--format", "off"}).status == 2);  // --format needs --out
}
