#include <regionmill/io/bpt_reader.h>

#include <catch2/catch.hpp>

#include <regionmill/io/input_error.h>
#include <regionmill/io/surface_reader.h>

using namespace regionmill;

namespace {

InputError bpt_error(const std::string& text) {
  try {
    parse_bpt(text, "t.bpt");
  } catch (const InputError& e) {
    return e;
  }
  FAIL("no InputError for: " << text);
  throw;
}

}  // namespace

TEST_CASE("bpt: the Utah teapot is 32 bicubic Bezier patches", "[io][bpt]") {
  const std::string path = REGIONMILL_SOURCE_DIR "/data/teapot.bpt";  // the shipped copy
  const Model m = read_bpt(path);
  REQUIRE(m.surfaces.size() == 32);
  for (std::size_t k = 0; k < m.surfaces.size(); ++k) {
    const ModelSurface& ms = m.surfaces[k];
    CHECK(ms.name == "patch " + std::to_string(k));
    CHECK_FALSE(ms.flip_normal);
    CHECK(ms.surface.degree_u() == 3);
    CHECK(ms.surface.degree_v() == 3);
    CHECK(ms.surface.patch_count() == 1);
    CHECK_FALSE(ms.surface.rational());
    CHECK(ms.surface.knots_u().knots() == std::vector<double>{0, 0, 0, 0, 1, 1, 1, 1});
    CHECK(ms.surface.knots_v().knots() == std::vector<double>{0, 0, 0, 0, 1, 1, 1, 1});
  }
  const NurbsSurface& p0 = m.surfaces[0].surface;
  CHECK(p0.point(0, 0) == Vec3(1.4, 0.0, 2.4));
  // Row i = u index: the second line of points is P(0, 1), the fifth P(1, 0).
  CHECK(p0.point(0, 1) == Vec3(1.4, -0.784, 2.4));
  CHECK(p0.point(1, 0) == Vec3(1.3375, 0.0, 2.53125));
  CHECK(p0.point(3, 3) == Vec3(0.0, -1.5, 2.4));
  // A Bezier patch interpolates its corners.
  CHECK(p0.evaluate(0.0, 0.0) == Vec3(1.4, 0.0, 2.4));
  CHECK(p0.evaluate(1.0, 1.0) == Vec3(0.0, -1.5, 2.4));
  // The shipped copy is the same model.
  CHECK(read_model(REGIONMILL_SOURCE_DIR "/data/teapot.bpt").surfaces.size() == 32);
}

TEST_CASE("bpt: mixed degrees and free layout of blanks", "[io][bpt]") {
  const Model m = parse_bpt(
      "2\n1 2\n0 0 0  0 1 0  0 2 0\n1 0 0 1 1 1 +1 2 0\n\n2 1\n"
      "0 0 0\t0 1 0\r\n1 0 1 1 1 1\n2 0 0 2 1 -3.5e0\n",
      "mem.bpt");
  REQUIRE(m.surfaces.size() == 2);
  CHECK(m.surfaces[0].surface.degree_u() == 1);
  CHECK(m.surfaces[0].surface.degree_v() == 2);
  CHECK(m.surfaces[0].surface.count_u() == 2);
  CHECK(m.surfaces[0].surface.count_v() == 3);
  CHECK(m.surfaces[0].surface.point(1, 1) == Vec3(1, 1, 1));
  CHECK(m.surfaces[1].surface.degree_u() == 2);
  CHECK(m.surfaces[1].surface.point(2, 1) == Vec3(2, 1, -3.5));
  CHECK(m.surfaces[1].name == "patch 1");
}

TEST_CASE("bpt: errors name the line", "[io][bpt]") {
  struct Case {
    std::string text, place, detail;
  };
  const std::string quad = "1\n1 1\n0 0 0\n0 1 0\n1 0 0\n1 1 0\n";
  const std::vector<Case> cases = {
      {"", "line 1", "expected the patch count"},
      {"\n\n", "line 1", "unexpected end of file"},
      {"x\n", "line 1", "(an integer), found 'x'"},
      {"2.0\n", "line 1", "(an integer), found '2.0'"},
      {"0\n", "line 1", "patch count must be in 1..1000000"},
      {"-1\n", "line 1", "patch count must be in"},
      {"99999999999999999999999\n", "line 1", "patch count must be in"},
      {"1\n3\n", "line 2", "unexpected end of file: expected the v degree of patch 0"},
      {"1\n0 3\n", "line 2", "u degree of patch 0 must be in 1..64"},
      {"1\n3 -1\n", "line 2", "v degree of patch 0 must be in 1..64"},
      {"1\n3 65\n", "line 2", "v degree of patch 0 must be in 1..64"},
      {"1\n1 1\n0 0 0\n0 1 0\n1 0 0\n", "line 5",
       "expected the x coordinate of point 3 of patch 0"},
      {"1\n1 1\n0 0 0\n0 1 0\n1 0 0\n1 1\n\n\n", "line 6", "expected the z coordinate of point 3"},
      {"1\n1 1\n0 0 0\n0 1,5 0\n1 0 0\n1 1 0\n", "line 4", "found '1,5'"},
      {"1\n1 1\n0 0 0\n0 1 0\n1 0 0\n1 1 NaN\n", "line 6", "is not finite: 'NaN'"},
      {"1\n1 1\n0 0 0\n0 1 0\n1 0 0\n1 1 -inf\n", "line 6", "is not finite"},
      {"1\n1 1\n0 0 0\n0 1 0\n1 0 0\n1e999 1 0\n", "line 6", "is not finite"},
      {quad + "\n# comment\n", "line 8", "unexpected '#' after the last patch"},
      {quad + "3 3\n", "line 7", "after the last patch (the file declares 1 patch)"},
      {"2\n" + quad.substr(2), "line 6",
       "unexpected end of file: expected the u degree of patch 1"},
  };
  for (const Case& c : cases) {
    INFO(c.text);
    const InputError e = bpt_error(c.text);
    CHECK(e.file() == "t.bpt");
    CHECK(e.place() == c.place);
    CHECK_THAT(e.detail(), Catch::Contains(c.detail));
  }
}
