// The independent toolpath check (algorithms/verify/toolpath_check.h) on synthetic toolpaths
// whose scallops and gouges are known in closed form.
#include <catch2/catch.hpp>
#include <cmath>

#include <regionmill/kernel/analytic_surfaces.h>
#include <regionmill/verify/toolpath_check.h>

using namespace regionmill;

namespace {

constexpr double kPi = 3.14159265358979323846;

Model one_surface(NurbsSurface s, bool flip = false) {
  Model m;
  ModelSurface ms{"s", std::move(s), flip, {}, ""};
  m.surfaces.push_back(std::move(ms));
  return m;
}

/// Ball passes along x over the plane z = 0 on [0, 3]^2, at y = 0, s, 2s, ... 3,
/// tip z = `dip` (0: touching), axis +z; CL points every 0.05.
ToolpathDescription plane_ball_passes(double rho, double s, double h, double dip = 0,
                                      int skip = -1) {
  ToolpathDescription tp;
  tp.has_ball = true;
  tp.ball = {ToolKind::Ball, rho, 2};
  tp.scallop = h;
  const int n = static_cast<int>(std::lround(3.0 / s));
  for (int k = 0; k <= n; ++k) {
    if (k == skip) continue;
    CheckPass p;
    p.surface = 0;
    p.tool = ToolKind::Ball;
    const double y = 3.0 * k / n;
    for (int i = 0; i <= 60; ++i) {
      const double x = (k % 2 ? 60 - i : i) * 0.05;  // zig-zag
      p.cl.push_back({Vec3(x, y, -dip), Vec3::UnitZ()});
    }
    tp.passes.push_back(std::move(p));
  }
  return tp;
}

}  // namespace

TEST_CASE("verify: ball passes on a plane leave rho - sqrt(rho^2 - s^2/4), no gouge", "[verify]") {
  const double rho = 0.5, s = 0.2, h = 0.012;
  const Model m = one_surface(analytic::plane());
  const ToolpathDescription tp = plane_ball_passes(rho, s, h);
  ToolpathCheckOptions o;
  o.samples_per_stepover = 30;
  const ToolpathCheckResult r = check_toolpath(m, tp, o);
  const double exact = rho - std::sqrt(rho * rho - s * s / 4);
  // The capsules are exact for a constant axis: the samples can only miss the crest,
  // by at most the slope there (s/2)/sqrt(rho^2 - s^2/4) times half the spacing.
  const double slope = (s / 2) / std::sqrt(rho * rho - s * s / 4);
  INFO("max " << r.max_scallop << " exact " << exact << " spacing " << r.sample_spacing);
  CHECK(r.max_scallop <= exact + 1e-12);
  CHECK(r.max_scallop >= exact - slope * r.sample_spacing / 2 - 1e-12);
  CHECK(r.p99_scallop <= r.max_scallop);
  CHECK(r.p99_scallop > 0.5 * exact);
  CHECK(r.uncovered == 0);
  CHECK(r.samples > 1000);
  CHECK(r.boundary_samples > 0);
  CHECK(r.max_gouge < 1e-12);
  CHECK(r.gouging_positions == 0);
  CHECK(r.passed());
  // The crest lies midway between two passes.
  const double y = r.max_scallop_at.point.y();
  CHECK(std::fabs(std::remainder(y - s / 2, s)) < 2 * r.sample_spacing);

  // With a tighter limit, the same toolpath fails on the scallop only.
  o.scallop = 0.5 * exact;
  const ToolpathCheckResult tight = check_toolpath(m, tp, o);
  CHECK_FALSE(tight.scallop_ok());
  CHECK(tight.over_limit > 0);
}

TEST_CASE("verify: flat end along the normal on a sphere leaves about s^2 / (8 R)", "[verify]") {
  // Latitude passes on the octant of a sphere of radius R, flat end of radius r held
  // along the outward normal, touching at the contact point. Between latitudes phi and
  // phi + dphi the ray from the middle latitude meets the disk's plane after
  // R (1 / cos(dphi / 2) - 1) = s^2 / (8 R) + O(s^4), s = R dphi.
  const double R = 2, r = 0.25, h = 0.007;
  const int bands = 11;
  const double dphi = kPi / 2 / bands, s = R * dphi;
  const Model m = one_surface(analytic::sphere_octant(R));
  ToolpathDescription tp;
  tp.has_flat = true;
  tp.flat = {ToolKind::Flat, r, 1};
  tp.scallop = h;
  for (int k = 0; k <= bands; ++k) {
    const double phi = k * dphi;
    CheckPass p;
    p.surface = 0;
    p.tool = ToolKind::Flat;
    const int n = k == bands ? 0 : 80;
    for (int i = 0; i <= n; ++i) {
      const double theta = n ? kPi / 2 * i / n : 0.0;
      const Vec3 dir(std::cos(phi) * std::cos(theta), std::cos(phi) * std::sin(theta),
                     std::sin(phi));
      p.cl.push_back({R * dir, dir});
    }
    tp.passes.push_back(std::move(p));
  }
  ToolpathCheckOptions o;
  o.samples_per_stepover = 20;
  const ToolpathCheckResult r0 = check_toolpath(m, tp, o);
  const double exact = R * (1 / std::cos(dphi / 2) - 1);
  CHECK(exact == Approx(s * s / (8 * R)).epsilon(0.01));
  INFO("max " << r0.max_scallop << " exact " << exact << " spacing " << r0.sample_spacing << " p99 "
              << r0.p99_scallop);
  // Slope of the scallop at the crest ~ (s/2) / R; the rational parametrisation makes the
  // 3-D spacing up to 1.3 times the nominal one; the moves' model adds <= move_error.
  const double slack = (s / 2) / R * 1.3 * r0.sample_spacing / 2;
  CHECK(r0.max_scallop <= exact + r0.move_error + 1e-9);
  CHECK(r0.max_scallop >= exact - slack - r0.move_error);
  CHECK(r0.uncovered == 0);
  // The pole takes the limit normal and is covered by the one-point pass there.
  CHECK(r0.skipped_degenerate == 0);
  // Convex: the disk stays above the surface; the tips on the chords between CL points
  // dip by at most R (1 - cos(dtheta / 2)) (here ~ 1.2e-4).
  CHECK(r0.max_gouge < 2e-4);
  CHECK(r0.passed());
}

TEST_CASE("verify: samples on a collapsed edge take the normal from inside the face", "[verify]") {
  // The triangle (0, 0), (0, 3), (3, 3) on z = 0 as a bilinear patch whose edge v = 0 is
  // collapsed to the apex (0, 0, 0). A copy of the apex that is off by 1e-18 (rounding of
  // a converted model) makes S_u there a speck pointing backwards and S_u x S_v = -z:
  // the rays of that row must still go up (+z, the limit from inside), into the tools.
  const std::vector<Vec3> pts{Vec3(0, 0, 0), Vec3(0, 3, 0), Vec3(-1e-18, 0, 0), Vec3(3, 3, 0)};
  const Model m = one_surface(NurbsSurface(1, 1, {0, 0, 1, 1}, {0, 0, 1, 1}, pts));
  const SurfaceDerivatives at_apex = m.surfaces[0].surface.derivatives(0.5, 0);
  REQUIRE(at_apex.normal().z() < 0);  // the premise: the raw normal points down
  REQUIRE(m.surfaces[0].surface.derivatives(0.5, 0.5).normal().z() > 0);
  ToolpathDescription tp;
  tp.has_flat = true;
  tp.flat = {ToolKind::Flat, 0.5, 1};
  tp.scallop = 0.01;
  for (int k = 0; k <= 15; ++k) {
    CheckPass p;
    p.surface = 0;
    p.tool = ToolKind::Flat;
    // 1e-3 above the face (within h): a ray cast down from the face misses them.
    for (int i = 0; i <= 40; ++i)
      p.cl.push_back({Vec3(-0.5 + 0.1 * i, 0.2 * k, 1e-3), Vec3::UnitZ()});
    tp.passes.push_back(std::move(p));
  }
  const ToolpathCheckResult r = check_toolpath(m, tp, {});
  INFO("uncovered " << r.uncovered << " degenerate " << r.skipped_degenerate);
  CHECK(r.uncovered == 0);
  CHECK(r.skipped_degenerate == 0);
  CHECK(r.max_scallop == Approx(1e-3).epsilon(1e-9));
  CHECK(r.passed());
}

TEST_CASE("verify: a flat end on a concave surface gouges by about the sagitta", "[verify]") {
  // Inside of a sphere (flipped normals): the disk tangent at the contact point has the
  // surface rising into it by the sagitta R - sqrt(R^2 - q^2) at radius q. The depth is
  // measured to the tool's boundary, min(axial, r - q), whose maximum is where the two
  // meet: R - sqrt(R^2 - q^2) = r - q, a little below the sagitta r^2 / (2R) at the rim.
  const double R = 2, r = 0.5, h = 0.01;
  const Model m = one_surface(analytic::sphere_octant(R), /*flip=*/true);
  const Vec3 n0 = Vec3(1, 1, 1).normalized();
  ToolpathDescription tp;
  tp.has_flat = true;
  tp.flat = {ToolKind::Flat, r, 1};
  tp.scallop = h;
  CheckPass p;
  p.surface = 0;
  p.tool = ToolKind::Flat;
  p.cl.push_back({R * n0, -n0});
  tp.passes.push_back(p);
  const ToolpathCheckResult res = check_toolpath(m, tp, {});
  double lo = 0, hi = r;  // bisection for the crossing q
  for (int i = 0; i < 100; ++i) {
    const double q = 0.5 * (lo + hi);
    (R - std::sqrt(R * R - q * q) < r - q ? lo : hi) = q;
  }
  const double exact = r - lo;
  INFO("depth " << res.max_gouge << " exact " << exact << " sagitta " << r * r / (2 * R));
  CHECK(std::fabs(res.max_gouge - exact) <= res.mesh_chordal + 1e-6);
  CHECK(exact == Approx(r * r / (2 * R)).epsilon(0.25));
  CHECK_FALSE(res.gouge_ok());
  CHECK(res.gouging_positions == 1);
  CHECK(res.max_gouge_at.pass == 0);
  CHECK(res.max_gouge_at.point == 0);

  // The same disk from outside (convex) does not gouge.
  const Model convex = one_surface(analytic::sphere_octant(R));
  tp.passes[0].cl[0].axis = n0;
  const ToolpathCheckResult out = check_toolpath(convex, tp, {});
  CHECK(out.max_gouge < 1e-12);
}

TEST_CASE("verify: a ball moved 0.1 toward the surface gouges by 0.1", "[verify]") {
  const double rho = 0.5, s = 0.2, h = 0.012;
  const Model m = one_surface(analytic::plane());
  const ToolpathCheckResult ok = check_toolpath(m, plane_ball_passes(rho, s, h), {});
  CHECK(ok.max_gouge < 1e-12);
  ToolpathDescription tp = plane_ball_passes(rho, s, h);
  // Only pass 3, points 10..12 dip.
  for (int i = 10; i <= 12; ++i) tp.passes[3].cl[static_cast<std::size_t>(i)].tip.z() -= 0.1;
  const ToolpathCheckResult r = check_toolpath(m, tp, {});
  CHECK(r.max_gouge == Approx(0.1).margin(1e-9));
  CHECK_FALSE(r.gouge_ok());
  CHECK_FALSE(r.passed());
  CHECK(r.max_gouge_at.pass == 3);
  CHECK(r.max_gouge_at.point >= 9);
  CHECK(r.max_gouge_at.point <= 12);
  CHECK(r.gouging_positions > 0);
  // The whole toolpath 0.1 down: every position gouges by 0.1.
  const ToolpathCheckResult all = check_toolpath(m, plane_ball_passes(rho, s, h, 0.1), {});
  CHECK(all.max_gouge == Approx(0.1).margin(1e-9));
  CHECK(all.gouging_positions == all.tool_positions);
}

TEST_CASE("verify: a gouge within the tolerance is measured, not reported as 0", "[verify]") {
  const double rho = 0.5, s = 0.2, h = 0.012;
  const Model m = one_surface(analytic::plane());
  ToolpathDescription tp = plane_ball_passes(rho, s, h);
  // Pass 5, points 20..22: 0.002 down, below the tolerance h / 2 = 0.006.
  for (int i = 20; i <= 22; ++i) tp.passes[5].cl[static_cast<std::size_t>(i)].tip.z() -= 0.002;
  const ToolpathCheckResult r = check_toolpath(m, tp, {});
  CHECK(r.gouge_tolerance == Approx(0.006));
  CHECK(r.max_gouge == Approx(0.002).margin(1e-9));
  CHECK(r.max_gouge_at.pass == 5);
  CHECK(r.max_gouge_at.point >= 19);
  CHECK(r.max_gouge_at.point <= 22);
  // Within the tolerance: no position counts as a gouge and the check passes.
  CHECK(r.gouging_positions == 0);
  CHECK(r.gouging_passes.empty());
  CHECK(r.gouge_ok());
}

TEST_CASE("verify: a missing pass leaves samples uncovered or above h", "[verify]") {
  const double rho = 0.5, s = 0.2, h = 0.012;
  const Model m = one_surface(analytic::plane());
  const ToolpathCheckResult r = check_toolpath(m, plane_ball_passes(rho, s, h, 0, 7), {});
  // Without pass 7 the strip y in (1.2, 1.6) has a crest of rho - sqrt(rho^2 - s^2) > h.
  CHECK(r.max_scallop > h);
  CHECK(r.max_scallop <= rho - std::sqrt(rho * rho - s * s) + 1e-12);
  CHECK_FALSE(r.scallop_ok());
  CHECK(r.max_scallop_at.point.y() == Approx(1.4).margin(2 * r.sample_spacing));
  CHECK(r.gouge_ok());
  // No tool at all near the samples: all uncovered.
  ToolpathDescription none = plane_ball_passes(rho, s, h);
  for (CheckPass& p : none.passes)
    for (ClPoint& c : p.cl) c.tip.z() += 1;
  const ToolpathCheckResult u = check_toolpath(m, none, {});
  CHECK(u.uncovered == u.samples);
  CHECK(u.uncovered_fraction == 1.0);
  CHECK(u.first_uncovered_at.surface == 0);
  CHECK_FALSE(u.passed());
}

TEST_CASE("verify: reversed normals cast the rays away from the tools", "[verify]") {
  const Model m = one_surface(analytic::plane());
  ToolpathDescription tp = plane_ball_passes(0.5, 0.2, 0.012);
  tp.flip_normals = true;
  const ToolpathCheckResult r = check_toolpath(m, tp, {});
  CHECK(r.uncovered_fraction > 0.9);
}

TEST_CASE("verify: bad arguments are rejected", "[verify]") {
  const Model m = one_surface(analytic::plane());
  ToolpathDescription tp = plane_ball_passes(0.5, 0.2, 0.012);
  CHECK_THROWS_AS(check_toolpath(Model{}, tp, {}), regionmill::ArgumentError);
  ToolpathDescription bad = tp;
  bad.passes[0].surface = 1;
  CHECK_THROWS_AS(check_toolpath(m, bad, {}), regionmill::ArgumentError);
  bad = tp;
  bad.scallop = 0;
  CHECK_THROWS_AS(check_toolpath(m, bad, {}), regionmill::ArgumentError);
  bad = tp;
  bad.passes[0].tool = ToolKind::Flat;
  CHECK_THROWS_AS(check_toolpath(m, bad, {}), regionmill::ArgumentError);
  bad = tp;
  bad.passes[0].cl[3].axis = Vec3(0, 0, 2);
  CHECK_THROWS_AS(check_toolpath(m, bad, {}), regionmill::ArgumentError);
  bad = tp;
  bad.passes[1].cl[0].tip.x() = std::nan("");
  CHECK_THROWS_AS(check_toolpath(m, bad, {}), regionmill::ArgumentError);
}

TEST_CASE("verify: the work is counted before it is done and bounded by max_positions",
          "[verify]") {
  const Model m = one_surface(analytic::plane());
  ToolpathDescription tp = plane_ball_passes(0.5, 0.2, 0.012);
  // A flat end and a turning ball axis too (capsules split by the bend), and one-point
  // passes of both tools.
  tp.has_flat = true;
  tp.flat = {ToolKind::Flat, 0.25, 1};
  CheckPass flat, turning, dot_ball, dot_flat;
  flat.tool = ToolKind::Flat;
  turning.tool = dot_ball.tool = ToolKind::Ball;
  dot_flat.tool = ToolKind::Flat;
  for (int i = 0; i <= 20; ++i) {
    flat.cl.push_back({Vec3(0.15 * i, 1.5, 0.3), Vec3::UnitZ()});
    const double a = 2.0 * i / 20;  // 0.1 per move: two capsules each
    turning.cl.push_back({Vec3(0.15 * i, 2.5, 0.3), Vec3(std::sin(a), 0, std::cos(a))});
  }
  dot_ball.cl.push_back({Vec3(1, 1, 0.3), Vec3::UnitZ()});
  dot_flat.cl.push_back({Vec3(2, 1, 0.3), Vec3::UnitZ()});
  for (CheckPass* p : {&flat, &turning, &dot_ball, &dot_flat}) tp.passes.push_back(*p);

  const ToolpathCheckWork w = estimate_check_work(tp);
  const ToolpathCheckResult r = check_toolpath(m, tp, {});
  CHECK(w.tool_positions == static_cast<double>(r.tool_positions));
  CHECK(w.swept_pieces == static_cast<double>(r.primitives));
  CHECK(w.total() > 1000);

  ToolpathCheckOptions o;
  o.max_positions = static_cast<long>(w.total());
  CHECK_NOTHROW(check_toolpath(m, tp, o));
  o.max_positions -= 1;
  CHECK_THROWS_AS(check_toolpath(m, tp, o), regionmill::LimitError);
  o.max_positions = 0;
  CHECK_THROWS_AS(check_toolpath(m, tp, o), regionmill::ArgumentError);

  // h = 1e-12: far beyond the default bound, counted (as doubles) and refused before
  // anything is built.
  tp.scallop = 1e-12;
  const ToolpathCheckWork tiny = estimate_check_work(tp);
  CHECK(tiny.total() > 1e8);
  CHECK_THROWS_WITH(check_toolpath(m, tp, {}), Catch::Contains("max_positions"));
  // The caller's h wins over the toolpath's.
  ToolpathCheckOptions given;
  given.scallop = 0.012;
  CHECK(estimate_check_work(tp, given).total() == w.total());
  tp.scallop = 0;
  CHECK_THROWS_AS(estimate_check_work(tp), regionmill::ArgumentError);
}

TEST_CASE("verify: the holder gouges a face above the part unless the tool ends below it",
          "[verify]") {
  // Plane z = 0 milled; a second face z = 1 above it (not milled) crosses every holder.
  Model m = one_surface(analytic::plane());
  m.surfaces.push_back(
      {"lid", analytic::plane().transformed(Mat3::Identity(), Vec3(0, 0, 1)), false, {}, ""});
  ToolpathDescription tp = plane_ball_passes(0.5, 0.2, 0.012);
  tp.faces = {0};
  const ToolpathCheckResult through = check_toolpath(m, tp, {});
  CHECK(through.max_gouge == Approx(0.5));  // the face crosses the axis: a whole radius
  CHECK(through.max_gouge_at.surface == 1);
  CHECK(through.gouging_positions == through.tool_positions);
  CHECK(through.uncovered == 0);  // the scallop is measured on face 0 only
  ToolpathCheckOptions o;
  o.tool_length = 0.9;  // tip to top; the face is at height 1
  const ToolpathCheckResult short_tool = check_toolpath(m, tp, o);
  CHECK(short_tool.max_gouge < 1e-12);
  o = {};
  o.gouge_all_faces = false;
  CHECK(check_toolpath(m, tp, o).max_gouge < 1e-12);
}

TEST_CASE("verify: the gouge mesh of a trimmed face is the face, not its cells", "[verify]") {
  // The plane [0, 3]^2 with a round hole of radius 0.6 at (1.5, 1.5) ((u, v) radius 0.2).
  Model m = one_surface(analytic::plane());
  TrimLoop outer, hole;
  outer.uv = {Vec2(0, 0), Vec2(1, 0), Vec2(1, 1), Vec2(0, 1)};
  hole.outer = false;
  for (int k = 0; k < 128; ++k) {
    const double t = -2 * kPi * k / 128;
    hole.uv.push_back(Vec2(0.5, 0.5) + 0.2 * Vec2(std::cos(t), std::sin(t)));
  }
  m.surfaces[0].trims = {outer, hole};
  const double rho = 0.25, h = 0.012;
  auto one_ball = [&](const Vec3& tip) {
    ToolpathDescription tp;
    tp.has_ball = true;
    tp.ball = {ToolKind::Ball, rho, 2};
    tp.scallop = h;
    CheckPass p;
    p.surface = 0;
    p.tool = ToolKind::Ball;
    p.cl.push_back({tip, Vec3::UnitZ()});
    p.cl.push_back({tip + Vec3(0, 0.01, 0), Vec3::UnitZ()});
    tp.passes.push_back(p);
    return tp;
  };
  ToolpathCheckOptions o;
  o.exempt_inaccessible = false;
  // In the hole, 0.3 from its edge, 0.1 below the face: nothing to gouge.
  const ToolpathCheckResult in_hole = check_toolpath(m, one_ball(Vec3(1.8, 1.5, -0.1)), o);
  CHECK(in_hole.max_gouge < 1e-12);
  CHECK(in_hole.gouging_positions == 0);
  // 0.1 beyond the edge, over material: the ball dips 0.1 into it.
  const ToolpathCheckResult in_material = check_toolpath(m, one_ball(Vec3(2.2, 1.5, -0.1)), o);
  CHECK(in_material.max_gouge == Approx(0.1).margin(1e-6));
  // Straddling the edge (ball centre over the hole, 0.05 from its edge, 0.15 above the
  // face): the nearest material is the edge point, sqrt(0.05^2 + 0.15^2) from the centre.
  // The hole's 128-gon lies inside the circle by at most 0.6 (1 - cos(pi / 128)).
  const ToolpathCheckResult straddle = check_toolpath(m, one_ball(Vec3(2.05, 1.5, -0.1)), o);
  CHECK(straddle.max_gouge == Approx(rho - std::sqrt(0.025)).margin(2e-4));
}

TEST_CASE("verify: the samples under a roof are inaccessible, the same on any number of threads",
          "[verify]") {
  // The floor z = 0 on [0, 3]^2 and a roof z = 1.2 over y > 1.5 (wide enough that no
  // axis escapes sideways). A ball of radius 0.5 fits under it; its holder must pass the
  // roof's edge (y = 1.5, z = 1.2). The best escape is the cone's steepest axis towards
  // -y, tilted 60 degrees: from the centre (y, 0.5) the edge lies at distance
  // 0.5 (1.5 - y) + 0.7 sin 60 from it, so every axis meets the roof deeper than the
  // access tolerance t (the gouge mesh's chordal error, h / 8) once
  // y > y* = 1.5 + (0.7 sin 60 - (0.5 - t)) / cos 60. No passes: every sample is
  // uncovered; those beyond y* are exempt.
  Model m = one_surface(analytic::plane());
  Mat3 stretch = Mat3::Identity();
  stretch(0, 0) = 3;
  stretch(1, 1) = 1.5;
  m.surfaces.push_back(
      {"roof", analytic::plane().transformed(stretch, Vec3(-3, 1.5, 1.2)), false, {}, ""});
  ToolpathDescription tp;
  tp.has_ball = true;
  tp.ball = {ToolKind::Ball, 0.5, 2};
  tp.scallop = 0.01;
  tp.faces = {0};
  tp.max_tilt = kPi / 3;
  ToolpathCheckOptions o;
  o.samples_per_stepover = 4;
  o.threads = 1;
  const ToolpathCheckResult one = check_toolpath(m, tp, o);
  const double t = one.access_tolerance;
  CHECK(t == one.mesh_chordal);
  CHECK(t < one.gouge_tolerance);
  const double y_star = 1.5 + (0.7 * std::sin(kPi / 3) - (0.5 - t)) / std::cos(kPi / 3);
  INFO("inaccessible area " << one.area_inaccessible << " of " << one.area << ", expected "
                            << 3 * (3 - y_star) << ", sample spacing " << one.sample_spacing);
  CHECK(one.area == Approx(9).epsilon(1e-9));
  // The grid's rows find y* to within a spacing or two (trapezoidal weights).
  CHECK(std::fabs(one.area_inaccessible - 3 * (3 - y_star)) <= 3 * 2 * one.sample_spacing);
  CHECK(one.inaccessible > 0);
  CHECK(one.uncovered + one.inaccessible == one.samples);
  // The accessibility search keeps each worker's blocking triangles from sample to
  // sample: another split of the samples gives other hints, never other answers.
  for (unsigned threads : {2u, 3u}) {
    o.threads = threads;
    const ToolpathCheckResult r = check_toolpath(m, tp, o);
    CHECK(r.inaccessible == one.inaccessible);
    CHECK(r.uncovered == one.uncovered);
    CHECK(r.area_inaccessible == one.area_inaccessible);
    CHECK(r.area_failing == one.area_failing);
  }
}

TEST_CASE("verify: the scallop statistics do not depend on the threads", "[verify]") {
  // Ball passes over the plane: many rows, summed in row order whatever the workers.
  const Model plane = one_surface(analytic::plane());
  const ToolpathDescription passes = plane_ball_passes(0.5, 0.2, 0.012);
  ToolpathCheckOptions o;
  o.samples_per_stepover = 20;
  o.threads = 1;
  const ToolpathCheckResult one = check_toolpath(plane, passes, o);
  for (unsigned threads : {2u, 3u}) {
    o.threads = threads;
    const ToolpathCheckResult r = check_toolpath(plane, passes, o);
    CHECK(r.mean_scallop == one.mean_scallop);
    CHECK(r.p99_scallop == one.p99_scallop);
    CHECK(r.max_scallop == one.max_scallop);
    CHECK(r.area == one.area);
    CHECK(r.area_ball == one.area_ball);
  }
}

namespace {

/// A ball of radius 0.2 resting on the floor z = 0 at the origin while its axis turns
/// from 30 degrees towards -y to 30 degrees towards +y (the centre stays put), and a
/// small plate across y = -4.42 at the height where the axis 26.25 degrees towards -y
/// passes, 10 above the tip: the holders at the move's ends and at its sub-positions
/// pass it by more than a radius; the holder in between sweeps through it. `plate_shift`
/// moves the plate along x (3: beside the whole sweep).
struct SwungHolder {
  Model model;
  ToolpathDescription tp;
};

SwungHolder swung_holder(double plate_shift) {
  SwungHolder s;
  Mat3 floor_box = Mat3::Identity();
  floor_box(0, 0) = floor_box(1, 1) = 4.0 / 3;  // plane() spans [0, 3]^2
  s.model.surfaces.push_back(
      {"floor", analytic::plane().transformed(floor_box, Vec3(-2, -2, 0)), false, {}, ""});
  const double a = 26.25 * kPi / 180, y = -10 * std::sin(a), z = 10 * std::cos(a);
  const double x0 = plate_shift - 0.1, x1 = plate_shift + 0.1;
  s.model.surfaces.push_back({"plate",
                              NurbsSurface(1, 1, {0, 0, 1, 1}, {0, 0, 1, 1},
                                           {Vec3(x0, y, z - 0.05), Vec3(x0, y, z + 0.05),
                                            Vec3(x1, y, z - 0.05), Vec3(x1, y, z + 0.05)}),
                              false,
                              {},
                              ""});
  s.tp.has_ball = true;
  s.tp.ball = {ToolKind::Ball, 0.2, 2};
  s.tp.scallop = 0.01;
  s.tp.faces = {0};
  CheckPass p;
  p.surface = 0;
  p.tool = ToolKind::Ball;
  const Vec3 centre(0, 0, 0.2);
  for (double deg : {-30.0, 30.0}) {
    const double t = deg * kPi / 180;
    const Vec3 axis(0, std::sin(t), std::cos(t));
    p.cl.push_back({centre - 0.2 * axis, axis});
  }
  s.tp.passes.push_back(p);
  return s;
}

}  // namespace

TEST_CASE("verify: a holder swung through a thin plate between two positions gouges it",
          "[verify]") {
  const SwungHolder hit = swung_holder(0);
  const ToolpathCheckResult r = check_toolpath(hit.model, hit.tp, {});
  INFO("sweep positions " << r.sweep_positions << ", max gouge " << r.max_gouge);
  CHECK(r.sweep_positions > 0);
  CHECK(r.gouging_positions > 0);
  CHECK(r.max_gouge_at.surface == 1);
  // The move's own sub-positions miss the plate: without the sweep's positions there
  // would be no gouge. The plate moved 3 beside the sweep: none.
  CHECK(r.max_gouge > 0.1);
  CHECK(std::fmod(r.max_gouge_at.fraction * 8, 1.0) != 0);  // not one of the 8 capsules
  const SwungHolder miss = swung_holder(3);
  const ToolpathCheckResult m = check_toolpath(miss.model, miss.tp, {});
  CHECK(m.gouging_positions == 0);
  CHECK(m.max_gouge < 1e-9);
}
