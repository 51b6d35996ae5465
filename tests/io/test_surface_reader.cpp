#include <regionmill/io/surface_reader.h>

#include <unistd.h>
#include <catch2/catch.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <vector>

#include <regionmill/io/input_error.h>
#include <regionmill/io/surface_json.h>
#include <regionmill/kernel/analytic_surfaces.h>

using namespace regionmill;

namespace {

InputError read_error(const std::string& path) {
  try {
    read_model(path);
  } catch (const InputError& e) {
    return e;
  }
  FAIL("no InputError for " << path);
  throw;
}

}  // namespace

TEST_CASE("read_model dispatches on the extension", "[io][reader]") {
  CHECK(read_model(REGIONMILL_SOURCE_DIR "/data/teapot.bpt").surfaces.size() == 32);
  const Model octant = read_model(REGIONMILL_SOURCE_DIR "/data/sphere_octant.json");
  REQUIRE(octant.surfaces.size() == 1);
  CHECK(octant.surfaces[0].surface.rational());

  // Upper-case extensions are the same formats.
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("regionmill_reader_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string upper = (dir / "SADDLE.JSON").string();
  {
    Model m;
    m.surfaces.push_back({"saddle", analytic::saddle(), false});
    std::ofstream(upper) << write_surface_json(m);
  }
  CHECK(read_model(upper).surfaces[0].name == "saddle");

  // The CAD formats, any case: STEP, IGES, BREP through OpenCASCADE; surface k is face k.
  const std::string occt = REGIONMILL_OCCT_DATA;
  const std::vector<std::pair<std::string, std::string>> cad = {
      {occt + "/step/screw.step", "SCREW.STP"},
      {occt + "/step/screw.step", "screw.Step"},
      {occt + "/iges/hammer.iges", "HAMMER.IGS"},
      {occt + "/iges/hammer.iges", "hammer.IGES"},
      {occt + "/occ/hammer.brep", "HAMMER.BREP"}};
  for (const auto& [from, name] : cad) {
    INFO(name);
    const std::string to = (dir / name).string();
    std::filesystem::copy_file(from, to, std::filesystem::copy_options::overwrite_existing);
    const Model m = read_model(to);
    REQUIRE(!m.surfaces.empty());
    CHECK(m.surfaces[0].name == "face 0");
    CHECK_THAT(m.surfaces[0].origin, Catch::Contains("face 0"));
    CHECK(m.units == "mm");
  }
  CHECK(read_model(occt + "/iges/hammer.iges").surfaces.size() == 45);
  std::filesystem::remove_all(dir);
}

TEST_CASE("read_model: unsupported, missing and unreadable files", "[io][reader]") {
  const InputError ext = read_error("/some/where/part.stl");
  CHECK(ext.place().empty());
  CHECK_THAT(ext.detail(), Catch::Contains("'.stl'"));
  CHECK_THAT(ext.detail(), Catch::Contains(".json, .bpt, .step, .stp, .iges, .igs, .brep"));
  CHECK(std::string(supported_surface_extensions()) ==
        ".json, .bpt, .step, .stp, .iges, .igs, .brep");

  const InputError none = read_error("no_extension");
  CHECK_THAT(none.detail(), Catch::Contains("no extension"));

  const InputError missing = read_error("/nonexistent/teapot.bpt");
  CHECK(missing.file() == "/nonexistent/teapot.bpt");
  CHECK(missing.place().empty());
  CHECK_THAT(missing.detail(), Catch::Contains("No such file"));

  const std::filesystem::path d = std::filesystem::temp_directory_path() /
                                  ("regionmill_dir_" + std::to_string(::getpid()) + ".bpt");
  std::filesystem::create_directories(d);
  const InputError isdir = read_error(d.string());
  CHECK_THAT(isdir.detail(), Catch::Contains("is a directory"));
  std::filesystem::remove_all(d);
}
