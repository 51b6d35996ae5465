// How a model's area divides among the tools (tool_areas.h), on surfaces whose areas
// are known in closed form: a plane, a sphere octant, and Archimedes' caps.
#include <catch2/catch.hpp>

#include <cmath>

#include <regionmill/classification/region_map.h>
#include <regionmill/gouge/gouge_classifier.h>
#include <regionmill/kernel/analytic_surfaces.h>
#include <regionmill/kernel/error.h>
#include <regionmill/toolpath/tool_areas.h>

using namespace regionmill;

namespace {

constexpr double kPi = 3.14159265358979323846;

Model one(NurbsSurface s, std::vector<TrimLoop> trims = {}) {
  Model m;
  m.surfaces.push_back(ModelSurface{"s", std::move(s), false, std::move(trims), ""});
  return m;
}

/// A pass along u at v = iso over [lo, hi] (only the fields the measure reads).
Pass pass(double iso, double lo, double hi, ToolKind tool) {
  Pass p;
  p.surface = 0;
  p.direction = Direction::U;
  p.iso = iso;
  p.t0 = lo;
  p.t1 = hi;
  p.tool = tool;
  return p;
}

/// The plane z = 0 on [0, 3]^2 scaled by `s` (control points times s).
NurbsSurface scaled_plane(double s) {
  const NurbsSurface p = analytic::plane();
  std::vector<Vec3> pts = p.points();
  for (Vec3& q : pts) q *= s;
  return NurbsSurface(p.knots_u(), p.knots_v(), pts);
}

}  // namespace

TEST_CASE("Tool areas: a plane divides halfway between a flat and a ball pass",
          "[toolpath][areas]") {
  // Passes along u at v = 1/4 (flat) and 3/4 (ball) over the whole u range: the strip
  // between them splits at v = 1/2, so each tool has half of the 9 unit^2; an unreachable
  // piece at v = 0.9 over u in [0, 1/2] takes the area nearest to it.
  for (double s : {1e-6, 1.0, 1e6}) {
    const Model m = one(scaled_plane(s));
    const RegionMap map = compute_region_map(m);
    const std::vector<Pass> passes{pass(0.25, 0, 1, ToolKind::Flat),
                                   pass(0.75, 0, 1, ToolKind::Ball)};
    const std::vector<Pass> gone{pass(0.9, 0, 0.5, ToolKind::Ball)};
    const ToolAreas a = measure_tool_areas(m, {}, {Direction::U}, passes, gone, map, nullptr, 0);
    const double A = 9 * s * s;
    INFO("scale " << s);
    CHECK(a.totals.total == Approx(A).epsilon(1e-9));
    // The strip splits at v = 1/2 to within a row of samples (about 1/450 of the side).
    CHECK(a.totals.flat == Approx(A / 2).epsilon(3e-3));
    // Unreachable: u < 1/2 and v > (0.75 + 0.9) / 2.
    CHECK(a.totals.unreachable == Approx(A * 0.5 * (1 - 0.825)).epsilon(2e-2));
    CHECK(a.totals.ball + a.totals.unreachable == Approx(A / 2).epsilon(3e-3));
    CHECK(a.totals.unassigned == 0);
    CHECK(a.totals.convex == 0);  // a plane is flat, not convex
    REQUIRE(a.surfaces.size() == 1);
    CHECK(a.surfaces[0].areas.total == a.totals.total);
    CHECK(a.share(a.totals.flat) == Approx(0.5).epsilon(3e-3));
    CHECK(a.samples >= 100'000);
  }
}

TEST_CASE("Tool areas: no pass on either side is unassigned, trims are left out",
          "[toolpath][areas]") {
  // A trimmed plane: the square [0.25, 0.75]^2 of the domain (a quarter of the area);
  // one pass on it over u in [0.25, 0.5] only.
  TrimLoop loop;
  loop.uv = {Vec2(0.25, 0.25), Vec2(0.75, 0.25), Vec2(0.75, 0.75), Vec2(0.25, 0.75)};
  const Model m = one(analytic::plane(), {loop});
  const RegionMap map = compute_region_map(m);
  const ToolAreas a = measure_tool_areas(
      m, {}, {Direction::U}, {pass(0.5, 0.25, 0.5, ToolKind::Flat)}, {}, map, nullptr, 0);
  CHECK(a.totals.total == Approx(9.0 / 4).epsilon(1e-2));
  CHECK(a.totals.flat == Approx(9.0 / 8).epsilon(2e-2));
  CHECK(a.totals.unassigned == Approx(9.0 / 8).epsilon(2e-2));
  CHECK(a.totals.ball == 0);
}

TEST_CASE("Tool areas: the sphere octant is convex, Archimedes' cap around a parabolic point",
          "[toolpath][areas]") {
  // Octant area 4 pi R^2 / 8. The band within d of a point on a sphere is a cap of area
  // pi d^2 (Archimedes); around the pole, where the octant has a right angle, a quarter.
  const double R = 2, d = 0.5;
  const Model m = one(analytic::sphere_octant(R));
  const RegionMap map = compute_region_map(m);
  const Vec3 pole(0, 0, R);
  const GougeClassifier tree({{pole, pole}});
  const ToolAreas a = measure_tool_areas(m, {}, {Direction::U}, {pass(0.5, 0, 1, ToolKind::Flat)},
                                         {}, map, &tree, d);
  const double A = 4 * kPi * R * R / 8;
  CHECK(a.totals.total == Approx(A).epsilon(1e-3));
  CHECK(a.totals.convex == Approx(A).epsilon(1e-3));
  CHECK(a.totals.convex_certified == Approx(map.totals.convex).epsilon(1e-12));
  CHECK(a.totals.convex_certified == Approx(A).epsilon(1e-3));
  CHECK(a.totals.convex_near_parabolic == Approx(kPi * d * d / 4).epsilon(3e-2));
  CHECK(a.totals.flat_eligible() == Approx(A - kPi * d * d / 4).epsilon(1e-3));
  CHECK(a.totals.flat == Approx(A).epsilon(1e-3));
  CHECK(a.totals.eligible_ball == 0);
}

TEST_CASE("Tool areas: file indices map passes to surfaces; bad sizes are refused",
          "[toolpath][areas]") {
  Model m = one(analytic::plane());
  m.surfaces.push_back(m.surfaces[0]);
  const RegionMap map = compute_region_map(m);
  // Surfaces 7 and 3 of a file: a flat pass on file surface 3 (model surface 1).
  const ToolAreas a = measure_tool_areas(m, {7, 3}, {Direction::U, Direction::V}, {[] {
                                           Pass p = pass(0.5, 0, 1, ToolKind::Flat);
                                           p.surface = 3;
                                           return p;
                                         }()},
                                         {}, map, nullptr, 0);
  REQUIRE(a.surfaces.size() == 2);
  CHECK(a.surfaces[0].surface == 7);
  CHECK(a.surfaces[1].surface == 3);
  CHECK(a.surfaces[0].areas.unassigned == Approx(9).epsilon(1e-9));
  CHECK(a.surfaces[1].areas.flat == Approx(9).epsilon(1e-9));
  CHECK_THROWS_AS(measure_tool_areas(m, {}, {Direction::U}, {}, {}, map, nullptr, 0),
                  ArgumentError);
  CHECK_THROWS_AS(measure_tool_areas(m, {1}, {Direction::U, Direction::U}, {}, {}, map, nullptr, 0),
                  ArgumentError);
}
