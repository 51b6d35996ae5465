// The toolpath check's phases one at a time (detail/toolpath_check.h), on toolpaths made
// by hand over the plane z = 0 (no planner): the derived limits, the tool positions along
// moves (the flat disc's and the ball centre's path within the move error), the sample
// spacing, the scallop of parallel ball passes against the circle's formula, and the
// gouge depth of planted positions against their analytic depth.
#include <catch2/catch.hpp>

#include <cmath>

#include <regionmill/kernel/analytic_surfaces.h>
#include <regionmill/verify/detail/toolpath_check.h>

using namespace regionmill;
using regionmill::detail::ToolpathCheckPhases;
using regionmill::detail::ToolPosition;

namespace {

// The plane patch [0, 3]^2, z = 0, normal +z.
Model plane_model() {
  Model m;
  m.surfaces.push_back(ModelSurface{"plane", analytic::plane(), false, {}, ""});
  return m;
}

CheckPass straight(ToolKind tool, const Vec3& a, const Vec3& b, const Vec3& axis_a,
                   const Vec3& axis_b, double r) {
  CheckPass p;
  p.tool = tool;
  const double lift = tool == ToolKind::Ball ? r : 0;
  // Ball CL tips: centre - r * axis, the centre r above the CC point along +z.
  p.cl.push_back({a + lift * Vec3::UnitZ() - lift * axis_a, axis_a});
  p.cl.push_back({b + lift * Vec3::UnitZ() - lift * axis_b, axis_b});
  return p;
}

// Ball passes along x at y = 0, s, 2 s, ..., 3 on the plane (tips so that the balls
// touch z = 0), reaching rho beyond the patch's x range.
ToolpathDescription parallel_ball_passes(double rho, double s, double h) {
  ToolpathDescription tp;
  tp.has_ball = true;
  tp.ball = {ToolKind::Ball, rho, 2};
  tp.scallop = h;
  const int n = static_cast<int>(std::lround(3 / s));
  for (int k = 0; k <= n; ++k) {
    const double y = 3.0 * k / n;
    CheckPass p;
    p.tool = ToolKind::Ball;
    for (int i = 0; i <= 20; ++i)
      p.cl.push_back({Vec3(-rho + (3 + 2 * rho) * i / 20, y, 0), Vec3::UnitZ()});
    tp.passes.push_back(p);
  }
  return tp;
}

}  // namespace

TEST_CASE("Check phase check_inputs: the limits derived from h and the options",
          "[verify][phases]") {
  const Model m = plane_model();
  ToolpathDescription tp = parallel_ball_passes(0.5, 0.3, 0.05);
  ToolpathCheckOptions o;
  ToolpathCheckPhases ph(m, tp, o);
  ph.check_inputs();
  const ToolpathCheckResult& r = ph.result();
  CHECK(r.scallop_limit == 0.05);
  CHECK(r.gouge_tolerance == Approx(o.gouge_relative * 0.05));
  CHECK(r.search_radius == Approx(10 * 0.05));
  CHECK(r.move_error == Approx(o.subsample_error * 0.05));
  // A pass on a surface the model lacks is refused before anything is built.
  tp.passes[0].surface = 3;
  ToolpathCheckPhases bad(m, tp, o);
  CHECK_THROWS_AS(bad.check_inputs(), ArgumentError);
}

TEST_CASE(
    "Check phase build_tool_moves: flat discs and ball centres within the move error "
    "between positions",
    "[verify][phases]") {
  const Model m = plane_model();
  const double r = 0.4, h = 0.01;
  ToolpathDescription tp;
  tp.has_flat = tp.has_ball = true;
  tp.flat = {ToolKind::Flat, r, 1};
  tp.ball = {ToolKind::Ball, r, 2};
  tp.scallop = h;
  // Flat end straight along x with the axis fixed; ball along x with the axis turning
  // 40 degrees about y.
  const double a = 40 * M_PI / 180;
  const Vec3 tilted(std::sin(a), 0, std::cos(a));
  tp.passes.push_back(
      straight(ToolKind::Flat, Vec3(0, 1, 0), Vec3(3, 1, 0), Vec3::UnitZ(), Vec3::UnitZ(), r));
  tp.passes.push_back(
      straight(ToolKind::Ball, Vec3(0, 2, 0), Vec3(3, 2, 0), Vec3::UnitZ(), tilted, r));
  ToolpathCheckOptions o;
  ToolpathCheckPhases ph(m, tp, o);
  ph.check_inputs();
  const double e = ph.result().move_error;
  const std::vector<ToolPosition>& pos = ph.build_tool_moves();
  CHECK(ph.result().tool_positions == static_cast<long>(pos.size()));
  // The count estimate_check_work makes without building them.
  CHECK(estimate_check_work(tp, o).tool_positions == static_cast<double>(pos.size()));
  std::vector<ToolPosition> flat, ball;
  for (const ToolPosition& p : pos) (p.pass == 0 ? flat : ball).push_back(p);
  REQUIRE(flat.size() >= 3);
  REQUIRE(ball.size() >= 3);
  // Flat: from tip A to tip B on the line, the disc's gap between neighbours (the lens
  // r - sqrt(r^2 - s^2 / 4) left by two discs s apart) within e.
  CHECK((flat.front().tip - tp.passes[0].cl[0].tip).norm() == 0);
  CHECK((flat.back().tip - tp.passes[0].cl[1].tip).norm() == 0);
  for (std::size_t k = 0; k < flat.size(); ++k) {
    CHECK(flat[k].flat);
    CHECK(flat[k].radius == r);
    CHECK(std::abs(flat[k].tip.y() - 1) <= 1e-15);
    CHECK((flat[k].axis - Vec3::UnitZ()).norm() <= 1e-15);
    if (k == 0) continue;
    const double s = (flat[k].tip - flat[k - 1].tip).norm();
    CHECK(s > 0);
    CHECK(r - std::sqrt(r * r - s * s / 4) <= e * (1 + 1e-12));
  }
  // Ball: each position's capsule runs from its centre to the next position's centre,
  // and the true centre path (tip and axis interpolated) stays within e of the capsules.
  for (std::size_t k = 0; k + 1 < ball.size(); ++k) {
    const Vec3 c0 = ball[k].tip + r * ball[k].axis, c1 = ball[k + 1].tip + r * ball[k + 1].axis;
    CHECK((ball[k].c1 - c1).norm() <= 1e-12);
    CHECK(ball[k].axis.norm() == Approx(1).epsilon(1e-12));
    const ClPoint &A = tp.passes[1].cl[0], &B = tp.passes[1].cl[1];
    for (int j = 1; j < 8; ++j) {
      const double f = ball[k].fraction + (ball[k + 1].fraction - ball[k].fraction) * j / 8;
      if (!(ball[k + 1].fraction > ball[k].fraction)) break;
      const Vec3 axis = ((1 - f) * A.axis + f * B.axis).normalized();
      const Vec3 c = (1 - f) * A.tip + f * B.tip + r * axis;
      const Vec3 d = c1 - c0;
      const double t = std::clamp((c - c0).dot(d) / d.squaredNorm(), 0.0, 1.0);
      CHECK((c - (c0 + t * d)).norm() <= e);
    }
  }
}

TEST_CASE(
    "Check phase choose_sample_spacing: a sixth of the plane's ball step-over, coarsened "
    "to the budget",
    "[verify][phases]") {
  const Model m = plane_model();
  const double rho = 0.5, h = 0.02;
  const ToolpathDescription tp = parallel_ball_passes(rho, 0.3, h);
  ToolpathCheckOptions o;
  {
    ToolpathCheckPhases ph(m, tp, o);
    ph.check_inputs();
    ph.build_tool_moves();
    const double d = ph.choose_sample_spacing();
    CHECK(d == Approx(2 * std::sqrt(2 * rho * h - h * h) / o.samples_per_stepover));
    CHECK(ph.result().sample_spacing == d);
  }
  o.max_samples = 500;
  ToolpathCheckPhases ph(m, tp, o);
  ph.check_inputs();
  ph.build_tool_moves();
  const double d = ph.choose_sample_spacing();
  // The plane is 3 x 3: (ceil(3 / d) + 1)^2 samples, within the budget and near it.
  const double n = std::pow(std::ceil(3 / d) + 1, 2);
  CHECK(n <= 500);
  CHECK(n >= 0.7 * 500);
}

TEST_CASE("Check phase sample_scallop: parallel ball passes on a plane leave the circle's cusp",
          "[verify][phases]") {
  const Model m = plane_model();
  const double rho = 0.5, s = 0.3, h = 0.05;
  const ToolpathDescription tp = parallel_ball_passes(rho, s, h);
  ToolpathCheckPhases ph(m, tp, ToolpathCheckOptions{});
  ph.check_inputs();
  ph.build_tool_moves();
  const double d = ph.choose_sample_spacing();
  ph.sample_scallop();
  const ToolpathCheckResult& r = ph.result();
  const ToolpathCheckPhases::Sampled got = ph.sampled();
  // Two balls s apart on the plane: the cusp rho - sqrt(rho^2 - s^2 / 4) midway. A
  // sample within d / 2 of the cusp line sees it lowered by at most the ball's slope
  // there times d / 2.
  const double cusp = rho - std::sqrt(rho * rho - s * s / 4);
  const double slope = (s / 2) / std::sqrt(rho * rho - s * s / 4);
  CHECK(got.failing == 0);
  CHECK(got.max_within <= cusp + 1e-12);
  CHECK(got.max_within >= cusp - slope * d / 2);
  const long n = static_cast<long>(std::ceil(3 / d)) + 1;
  CHECK(r.samples == n * n);
  CHECK(got.within == static_cast<std::size_t>(n * n));
  CHECK(r.area == Approx(9).epsilon(1e-9));
  CHECK(r.area_ball == Approx(9).epsilon(1e-9));
  // The statistics once the (no) failing samples are decided.
  ph.build_gouge_mesh();
  ph.measure_gouge();
  ph.decide_failures();
  CHECK(r.max_scallop == got.max_within);
  CHECK(r.uncovered == 0);
  CHECK(r.over_limit == 0);
  CHECK(r.passed());
  CHECK(r.mean_scallop > 0);
  CHECK(r.mean_scallop < cusp);
}

TEST_CASE(
    "Check phase measure_gouge: a tilted flat end and a sunk ball go as deep as the "
    "geometry says",
    "[verify][phases]") {
  const Model m = plane_model();
  const double r = 0.4, a = 10 * M_PI / 180, sink = 0.003;
  ToolpathDescription tp;
  tp.has_flat = tp.has_ball = true;
  tp.flat = {ToolKind::Flat, r, 1};
  tp.ball = {ToolKind::Ball, r, 2};
  tp.scallop = 0.01;
  // The flat end's disc centred on the plane, its axis tilted by a about y. A plane
  // point (x, 0, 0), x > 0, lies x sin(a) above the disc and r - x cos(a) inside the side:
  // the deepest is where both are equal, r sin(a) / (sin(a) + cos(a)) (the rim itself
  // dips r sin(a) below the plane). The ball's centre at r - sink: it enters sink deep.
  const Vec3 tilted(std::sin(a), 0, std::cos(a));
  tp.passes.push_back(straight(ToolKind::Flat, Vec3(1, 1, 0), Vec3(2, 1, 0), tilted, tilted, r));
  tp.passes.push_back(straight(ToolKind::Ball, Vec3(1, 2, -sink), Vec3(2, 2, -sink), Vec3::UnitZ(),
                               Vec3::UnitZ(), r));
  ToolpathCheckOptions o;
  o.gouge_tolerance = 1e-4;
  ToolpathCheckPhases ph(m, tp, o);
  ph.check_inputs();
  ph.build_tool_moves();
  ph.choose_sample_spacing();
  ph.sample_scallop();
  const std::size_t triangles = ph.build_gouge_mesh();
  CHECK(triangles >= 2);
  CHECK(ph.result().mesh_triangles == static_cast<long>(triangles));
  ph.measure_gouge();
  const ToolpathCheckResult& res = ph.result();
  REQUIRE(res.gouging_passes.size() == 2);
  const PassGouge& flat = res.gouging_passes[0];
  const PassGouge& ball = res.gouging_passes[1];
  CHECK(flat.tool == ToolKind::Flat);
  const double flat_depth = r * std::sin(a) / (std::sin(a) + std::cos(a));
  CHECK(flat.max_depth == Approx(flat_depth).epsilon(1e-6));
  CHECK(ball.tool == ToolKind::Ball);
  CHECK(ball.max_depth == Approx(sink).epsilon(1e-9));
  CHECK(res.max_gouge == Approx(flat_depth).epsilon(1e-6));
  ph.decide_failures();
  CHECK(!ph.result().passed());
}
