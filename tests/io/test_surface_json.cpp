#include <regionmill/io/surface_json.h>

#include <catch2/catch.hpp>
#include <cstring>
#include <functional>
#include <string>

#include <regionmill/io/input_error.h>
#include <regionmill/kernel/analytic_surfaces.h>

using namespace regionmill;

namespace {

bool same_bits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

/// All analytic surfaces, alternating flip_normal, some with awkward doubles.
Model analytic_model() {
  Model m;
  m.units = "inch";
  const std::vector<std::pair<std::string, NurbsSurface>> s = {
      {"sphere-octant", analytic::sphere_octant(1.0)},
      {"sphere r=0.1", analytic::sphere_octant(0.1)},  // 0.1 is not a short binary fraction
      {"torus", analytic::torus(2.0, 1.0)},
      {"torus thin", analytic::torus(3.0 / 7.0, 1.0 / 9.0)},
      {"cylinder", analytic::cylinder(1.0, 2.0)},
      {"saddle", analytic::saddle()},
      {"monkey \"saddle\"", analytic::monkey_saddle()},  // a name that needs escaping
      {"plane", analytic::plane()},
      {"extrusion", analytic::extrusion({0, 1e-300, 2, 3}, {-0.0, 1e300}, {0, 1.0 / 3.0, -1, 0})},
  };
  for (std::size_t k = 0; k < s.size(); ++k)
    m.surfaces.push_back({s[k].first, s[k].second, k % 2 == 1});
  return m;
}

void require_identical(const Model& a, const Model& b) {
  REQUIRE(a.units == b.units);
  REQUIRE(a.surfaces.size() == b.surfaces.size());
  for (std::size_t k = 0; k < a.surfaces.size(); ++k) {
    INFO("surface " << k);
    const ModelSurface& x = a.surfaces[k];
    const ModelSurface& y = b.surfaces[k];
    CHECK(x.name == y.name);
    CHECK(x.flip_normal == y.flip_normal);
    const NurbsSurface& s = x.surface;
    const NurbsSurface& t = y.surface;
    REQUIRE(s.degree_u() == t.degree_u());
    REQUIRE(s.degree_v() == t.degree_v());
    REQUIRE(s.knots_u().size() == t.knots_u().size());
    REQUIRE(s.knots_v().size() == t.knots_v().size());
    REQUIRE(s.points().size() == t.points().size());
    CHECK(s.rational() == t.rational());
    for (int i = 0; i < s.knots_u().size(); ++i) CHECK(same_bits(s.knots_u()[i], t.knots_u()[i]));
    for (int i = 0; i < s.knots_v().size(); ++i) CHECK(same_bits(s.knots_v()[i], t.knots_v()[i]));
    for (std::size_t i = 0; i < s.points().size(); ++i) {
      for (int c = 0; c < 3; ++c) CHECK(same_bits(s.points()[i][c], t.points()[i][c]));
      CHECK(same_bits(s.weights()[i], t.weights()[i]));
    }
  }
}

/// The InputError that parsing `text` throws (fails the test if none).
InputError parse_error(const std::string& text) {
  try {
    parse_surface_json(text, "t.json");
  } catch (const InputError& e) {
    return e;
  }
  FAIL("no InputError for: " << text);
  throw;  // unreachable
}

const std::string kHead = R"({"format": "regionmill-surfaces", "version": 1, "surfaces": [)";
const std::string kBilinear =
    R"({"name": "quad", "degree": [1, 1], "knots_u": [0, 0, 1, 1], "knots_v": [0, 0, 1, 1],
        "control_points": [[[0, 0, 0], [0, 1, 0]], [[1, 0, 0], [1, 1, 1]]]})";

std::string with_surface(const std::string& s) {
  return kHead + s + "]}";
}

/// kBilinear with `from` replaced by `to` (which must occur).
std::string bilinear_with(const std::string& from, const std::string& to) {
  std::string s = kBilinear;
  const std::size_t at = s.find(from);
  REQUIRE(at != std::string::npos);
  s.replace(at, from.size(), to);
  return with_surface(s);
}

}  // namespace

TEST_CASE("surface JSON: write then parse reproduces every double bit for bit", "[io][json]") {
  const Model m = analytic_model();
  const std::string text = write_surface_json(m);
  const Model back = parse_surface_json(text, "mem.json");
  require_identical(m, back);
  // Writing again gives the same text: the format is a fixed point.
  CHECK(write_surface_json(back) == text);
  // Rational surfaces carry weights; polynomial ones do not need them.
  CHECK(back.surfaces[0].surface.rational());
  CHECK_FALSE(back.surfaces[5].surface.rational());
  CHECK(back.surfaces[1].flip_normal);
  CHECK_FALSE(back.surfaces[0].flip_normal);
  CHECK(back.surfaces[6].name == "monkey \"saddle\"");
}

TEST_CASE("surface JSON: minimal input, defaults and extra keys", "[io][json]") {
  const Model m = parse_surface_json(
      R"({"format": "regionmill-surfaces", "version": 1, "comment": "extra keys are fine",
          "surfaces": [{"degree": [1, 1], "knots_u": [0, 0, 2, 2], "knots_v": [0, 0, 1, 1],
                        "control_points": [[[0, 0, 0], [0, 1, 0]], [[1, 0, 0], [1, 1, 1.5]]],
                        "vendor": {"anything": [1, 2]}}]})",
      "min.json");
  REQUIRE(m.surfaces.size() == 1);
  CHECK(m.units == "mm");
  CHECK(m.surfaces[0].name == "surface 0");
  CHECK_FALSE(m.surfaces[0].flip_normal);
  const NurbsSurface& s = m.surfaces[0].surface;
  CHECK(s.count_u() == 2);
  CHECK(s.count_v() == 2);
  CHECK(s.knots_u().back() == 2.0);
  CHECK(s.point(1, 1).z() == 1.5);
  CHECK_FALSE(s.rational());
  // control_points[i][j]: i along u.
  CHECK(s.point(1, 0).x() == 1.0);
  CHECK(s.point(0, 1).y() == 1.0);
}

TEST_CASE("surface JSON: syntax errors report line and column", "[io][json]") {
  SECTION("truncated") {
    const InputError e =
        parse_error("{\n  \"format\": \"regionmill-surfaces\",\n  \"surfaces\": [");
    CHECK(e.place() == "line 3, column 16");
    CHECK_THAT(e.detail(), Catch::Contains("unexpected end of input"));
    CHECK(e.file() == "t.json");
  }
  SECTION("NaN is not JSON") {
    const InputError e = parse_error(bilinear_with("[1, 1, 1]", "[1, 1, NaN]"));
    CHECK_THAT(e.place(), Catch::StartsWith("line 2, column "));
    CHECK_THAT(e.detail(), Catch::Contains("invalid literal"));
  }
  SECTION("1e999 overflows a double: reported at its first character") {
    const std::string text = "{\"format\":\n   1e999}";
    const InputError e = parse_error(text);
    CHECK(e.place() == "line 2, column 4");
    CHECK_THAT(e.detail(), Catch::Contains("1e999"));
  }
  SECTION("empty input") {
    CHECK(parse_error("").place() == "line 1, column 1");
  }
  SECTION("trailing garbage") {
    CHECK(parse_error("{} x").place() == "line 1, column 4");
  }
}

TEST_CASE("surface JSON: schema errors report the JSON path", "[io][json]") {
  struct Case {
    std::string text, place, detail;
  };
  const std::vector<Case> cases = {
      {"[]", "top level", "expected an object"},
      {R"({"version": 1, "surfaces": []})", "format", "required key is missing"},
      {R"({"format": "x", "version": 1, "surfaces": []})", "format",
       "expected \"regionmill-surfaces\""},
      {R"({"format": "regionmill-surfaces", "version": 2, "surfaces": []})", "version",
       "unsupported version 2"},
      {R"({"format": "regionmill-surfaces", "version": "1", "surfaces": []})", "version",
       "expected an integer"},
      {R"({"format": "regionmill-surfaces", "version": 1, "surfaces": []})", "surfaces",
       "at least one is required"},
      {R"({"format": "regionmill-surfaces", "version": 1, "units": 3, "surfaces": []})", "units",
       "expected a string"},
      {with_surface("7"), "surfaces[0]", "expected an object, found number"},
      {bilinear_with(R"("name": "quad")", R"("name": null)"), "surfaces[0].name",
       "expected a string"},
      {bilinear_with("[1, 1]", "[1]"), "surfaces[0].degree", "expected 2 elements"},
      {bilinear_with("[1, 1]", "[1, 1.0]"), "surfaces[0].degree[1]", "expected an integer"},
      {bilinear_with("[1, 1]", "[-1, 1]"), "surfaces[0].degree[0]", "in 1..64"},
      {bilinear_with("[1, 1]", "[65, 1]"), "surfaces[0].degree[0]", "in 1..64"},
      {bilinear_with(R"("knots_u": [0, 0, 1, 1])", R"("knots_u": [0, 0, 1, "1"])"),
       "surfaces[0].knots_u[3]", "expected a number, found string"},
      {bilinear_with(R"("knots_u": [0, 0, 1, 1])", R"("knots_u": [0, 0, 1, 0.5, 1])"),
       "surfaces[0].knots_u[3]", "knots decrease"},
      {bilinear_with(R"("knots_v": [0, 0, 1, 1])", R"("knots_v": [0, 0, 0, 1])"),
       "surfaces[0].knots_v", "knot multiplicity too high"},
      {bilinear_with(R"("knots_v": [0, 0, 1, 1])", R"("knots_v": [0, 1])"), "surfaces[0].knots_v",
       "count mismatch"},
      {bilinear_with(R"(, "knots_v": [0, 0, 1, 1])", ""), "surfaces[0].knots_v",
       "required key is missing"},
      {bilinear_with(R"("knots_u": [0, 0, 1, 1])", R"("knots_u": [0, 0, 0.5, 1, 1])"),
       "surfaces[0].control_points",
       "expected 3 elements (nu = len(knots_u) - p - 1 = 5 - 1 - 1), found 2"},
      {bilinear_with("[[0, 0, 0], [0, 1, 0]]", "[[0, 0, 0]]"), "surfaces[0].control_points[0]",
       "expected 2 elements"},
      {bilinear_with("[1, 1, 1]", "[1, 1]"), "surfaces[0].control_points[1][1]",
       "expected 3 elements"},
      {bilinear_with("[1, 1, 1]", "[1, 1, true]"), "surfaces[0].control_points[1][1][2]",
       "expected a number, found boolean"},
      {bilinear_with("]]]}", "]]], \"weights\": [[1, 1], [1, 0]]}"), "surfaces[0].weights[1][1]",
       "weight must be > 0, found 0"},
      {bilinear_with("]]]}", "]]], \"weights\": [[1, 1], [-0.5, 1]]}"), "surfaces[0].weights[1][0]",
       "weight must be > 0, found -0.5"},
      {bilinear_with("]]]}", "]]], \"weights\": [[1, 1]]}"), "surfaces[0].weights",
       "expected 2 elements"},
      {bilinear_with("]]]}", "]]], \"weights\": [[1, 1], [1, \"w\"]]}"),
       "surfaces[0].weights[1][1]", "expected a number"},
      {bilinear_with("]]]}", "]]], \"flip_normal\": 1}"), "surfaces[0].flip_normal",
       "expected true or false"},
      {kHead + kBilinear + ", " + bilinear_with("[1, 1]", "[1, 0]").substr(kHead.size()),
       "surfaces[1].degree[1]", "in 1..64"},
  };
  for (const Case& c : cases) {
    INFO(c.text);
    const InputError e = parse_error(c.text);
    CHECK(e.place() == c.place);
    CHECK_THAT(e.detail(), Catch::Contains(c.detail));
  }
}

TEST_CASE("surface JSON: read_surface_json names the file", "[io][json]") {
  try {
    read_surface_json("/nonexistent/dir/x.json");
    FAIL("no error");
  } catch (const InputError& e) {
    CHECK(e.file() == "/nonexistent/dir/x.json");
    CHECK(e.place().empty());
    CHECK_THAT(e.detail(), Catch::Contains("cannot open"));
  }
}
