// The tool side found from the geometry: a closed sphere of eight octants outward
// however each octant is parametrised, the teapot outward, two stacked open sheets by
// their reachable sides; and a whole plan made on an inward copy of a model equals the
// plan on the outward one.
#include <catch2/catch.hpp>

#include <regionmill/io/surface_reader.h>
#include <regionmill/kernel/analytic_surfaces.h>
#include <regionmill/toolpath/tool_side.h>
#include <regionmill/toolpath/toolpath_planner.h>

using namespace regionmill;

namespace {

// The eight octants of the sphere of radius r: the octant x, y, z >= 0 mirrored by the
// signs (sx, sy, sz). A mirror with an odd number of minus signs turns the normal
// inward; `outward` reverses u there so that every normal points out.
Model sphere(double r, bool outward) {
  Model m;
  for (int k = 0; k < 8; ++k) {
    const double sx = k & 1 ? -1 : 1, sy = k & 2 ? -1 : 1, sz = k & 4 ? -1 : 1;
    Mat3 a = Mat3::Zero();
    a(0, 0) = sx, a(1, 1) = sy, a(2, 2) = sz;
    NurbsSurface s = analytic::sphere_octant(r).transformed(a, Vec3::Zero());
    if (outward && sx * sy * sz < 0) s = s.reversed_u();
    m.surfaces.push_back(ModelSurface{"octant " + std::to_string(k), s, false, {}, ""});
  }
  return m;
}

ModelSurface plane_at(double z) {
  std::vector<Vec3> pts;
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j) pts.emplace_back(3.0 * i, 3.0 * j, z);
  return ModelSurface{
      "plane", NurbsSurface(1, 1, {0, 0, 1, 1}, {0, 0, 1, 1}, pts, {}), false, {}, ""};
}

}  // namespace

TEST_CASE("Tool side: a closed sphere is milled from outside, whatever its octants' normals",
          "[toolpath][tool_side]") {
  const Model out = sphere(2, true), mixed = sphere(2, false);
  for (const ToolSide& s : find_tool_sides(out, Orientation::Auto)) {
    CHECK_FALSE(s.flip);
    CHECK(s.basis == ToolSideBasis::Enclosed);
    CHECK(s.samples > 0);
  }
  const std::vector<ToolSide> sides = find_tool_sides(mixed, Orientation::Auto);
  for (int k = 0; k < 8; ++k) {
    INFO("octant " << k);
    const int minus = (k & 1) + ((k >> 1) & 1) + ((k >> 2) & 1);
    CHECK(sides[static_cast<std::size_t>(k)].flip == (minus % 2 == 1));
    CHECK(sides[static_cast<std::size_t>(k)].basis == ToolSideBasis::Enclosed);
  }
  // As-is and flip decide nothing.
  for (const ToolSide& s : find_tool_sides(mixed, Orientation::AsIs)) CHECK_FALSE(s.flip);
  for (const ToolSide& s : find_tool_sides(mixed, Orientation::Flip)) CHECK(s.flip);
}

TEST_CASE("Tool side: the teapot's patches point into the pot, auto turns them out",
          "[toolpath][tool_side]") {
  const Model teapot = read_model(std::string(REGIONMILL_SOURCE_DIR) + "/data/teapot.bpt");
  const std::vector<ToolSide> sides = find_tool_sides(teapot, Orientation::Auto);
  int flipped = 0, enclosed = 0;
  for (const ToolSide& s : sides) {
    flipped += s.flip;
    enclosed += s.basis == ToolSideBasis::Enclosed;
  }
  CHECK(flipped == static_cast<int>(sides.size()));
  CHECK(enclosed >= static_cast<int>(sides.size()) - 4);
}

TEST_CASE("Tool side: of two stacked open sheets each is milled from its free side",
          "[toolpath][tool_side]") {
  Model m;
  m.surfaces.push_back(plane_at(0));  // normal +z, towards the other sheet
  m.surfaces.push_back(plane_at(1));  // normal +z, free
  const std::vector<ToolSide> sides = find_tool_sides(m, Orientation::Auto);
  // The lower sheet's upper side faces the other sheet (most rays from between them
  // cross one of the two: "enclosed" or, where they disagree, not reachable).
  CHECK(sides[0].flip);
  CHECK((sides[0].basis == ToolSideBasis::Reachable || sides[0].basis == ToolSideBasis::Enclosed));
  CHECK_FALSE(sides[1].flip);
  CHECK(sides[1].basis == ToolSideBasis::Reachable);
  // One sheet alone: both sides free, nothing decides.
  Model one;
  one.surfaces.push_back(plane_at(0));
  const ToolSide s = find_tool_sides(one, Orientation::Auto).at(0);
  CHECK_FALSE(s.flip);
  CHECK(s.basis == ToolSideBasis::Undetermined);
  // A B-rep's orientation stands where the winding number cannot decide.
  one.oriented = true;
  CHECK(find_tool_sides(one, Orientation::Auto).at(0).basis == ToolSideBasis::BRep);
}

TEST_CASE("Tool side: the plan on an inward copy with auto sides is the outward plan",
          "[toolpath][tool_side]") {
  const Model outward = sphere(2, true);
  Model inward = outward;
  for (ModelSurface& s : inward.surfaces) s.flip_normal = true;
  const Model fixed = with_tool_sides(inward, find_tool_sides(inward, Orientation::Auto));
  MillOptions o;
  o.tool_radius = 0.3;
  o.scallop = 0.02;
  o.interference = false;
  const MillResult a = plan_toolpath(outward, o), b = plan_toolpath(fixed, o);
  REQUIRE(a.toolpath.passes.size() == b.toolpath.passes.size());
  CHECK(a.summary.flat_passes > 0);
  for (std::size_t k = 0; k < a.toolpath.passes.size(); ++k) {
    const Pass &p = a.toolpath.passes[k], &q = b.toolpath.passes[k];
    REQUIRE(p.cl.size() == q.cl.size());
    CHECK(p.tool == q.tool);
    for (std::size_t i = 0; i < p.cl.size(); ++i) {
      CHECK(p.cl[i].tip == q.cl[i].tip);
      CHECK(p.cl[i].axis == q.cl[i].axis);
    }
  }
  CHECK_THROWS_AS(with_tool_sides(outward, {}), ArgumentError);
}
