// The planner on analytic surfaces: tool assignment against the analytic
// curvature, the flat end's distance to the analytic parabolic circles, CL geometry,
// strategies' lengths, symbolic vs AABB trimming, and the step-over formulas.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>

#include <regionmill/gouge/gouge_classifier.h>
#include <regionmill/gouge/parabolic_proximity.h>
#include <regionmill/kernel/analytic_surfaces.h>
#include <regionmill/kernel/iso_curve.h>
#include <regionmill/kernel/trim_loops.h>
#include <regionmill/toolpath/toolpath_planner.h>
#include <regionmill/verify/toolpath_check.h>

using namespace regionmill;

namespace {

Model model_of(NurbsSurface s, const char* name) {
  Model m;
  m.surfaces.push_back(ModelSurface{name, std::move(s), false, {}, ""});
  return m;
}

MillOptions options(double r, double h, MillStrategy s = MillStrategy::Adaptive) {
  MillOptions o;
  o.tool_radius = r;
  o.scallop = h;
  o.strategy = s;
  return o;
}

// Distance from p to the torus's parabolic circles (radius R in the planes z = +-r).
double to_parabolic_circles(const Vec3& p, double R, double r) {
  const double rho = std::hypot(p.x(), p.y());
  return std::min(std::hypot(rho - R, p.z() - r), std::hypot(rho - R, p.z() + r));
}

/// The planned toolpath as verify reads it, planned for scallop h.
ToolpathDescription description_of(const MillResult& res, double h) {
  ToolpathDescription tp;
  tp.flat = res.toolpath.flat;
  tp.ball = res.toolpath.ball;
  tp.scallop = h;
  for (const Pass& p : res.toolpath.passes) {
    (p.tool == ToolKind::Flat ? tp.has_flat : tp.has_ball) = true;
    tp.passes.push_back({p.surface, p.tool, p.cl});
  }
  return tp;
}

}  // namespace

TEST_CASE("Step-over: exact on a plane, reduced by convex curvature, flat end capped",
          "[toolpath]") {
  const double rho = 2, h = 0.01;
  // On a plane the scallop of a ball is rho - sqrt(rho^2 - s^2/4): invert it.
  const double s = ball_stepover(rho, h, 0);
  CHECK(rho - std::sqrt(rho * rho - s * s / 4) == Approx(h).epsilon(1e-12));
  CHECK(ball_stepover(rho, h, -5) == s);  // concave: conservative, the plane's
  CHECK(ball_stepover(rho, h, 1) < s);
  CHECK(ball_stepover(rho, h, INFINITY) == 0);
  // Flat end on a convex surface of curvature k: about h = k s^2 / 8, at most cap * 2 r.
  CHECK(flat_stepover(10, h, 0.5, 0.9) == Approx(std::sqrt(8 * h / 0.5)).epsilon(1e-2));
  CHECK(flat_stepover(0.1, h, 0.5, 0.9) == Approx(0.18));
  CHECK(flat_stepover(1, h, 0, 0.9) == Approx(1.8));
  // The flat end's step-over is wider than the ball's on every convex point.
  for (double k : {0.01, 0.1, 1.0, 10.0})
    CHECK(flat_stepover(5, 1e-3, k, 0.9) > ball_stepover(5, 1e-3, k));
}

TEST_CASE("Step-over on a circle: the cusp is h exactly, also where k h is not small",
          "[toolpath]") {
  // Passes at CC points a chord w apart on a circle of radius R = 1/k. Ball: centres on
  // the circle R + rho, the cusp where the two spheres meet on the bisector, at distance
  // D = (R + rho) cos(t) - sqrt(rho^2 - (R + rho)^2 sin(t)^2) from the centre, t half the
  // angle, sin(t) = w k / 2. Flat end: the disks tangent at the two points meet at
  // R / cos(t). Either cusp, minus R, is h; and the step-over shrinks as k grows.
  for (double rho : {0.25, 1.0, 5.0})
    for (double h : {1e-4, 1e-2, 0.08}) {
      if (h >= rho) continue;
      double prev_ball = INFINITY, prev_flat = INFINITY;
      for (double k : {1e-6, 1e-3, 0.1, 1.0, 5.0, 20.0}) {
        CAPTURE(rho, h, k);
        const double R = 1 / k;
        const double wb = ball_stepover(rho, h, k), wf = flat_stepover(1e9, h, k, 0.9);
        const double tb = std::asin(std::min(1.0, wb * k / 2)),
                     tf = std::asin(std::min(1.0, wf * k / 2));
        const double D =
            (R + rho) * std::cos(tb) - std::sqrt(rho * rho - std::pow((R + rho) * std::sin(tb), 2));
        if (wb < 2 * R) CHECK(D - R == Approx(h).epsilon(1e-6).margin(1e-12 * R));
        CHECK(R / std::cos(tf) - R == Approx(h).epsilon(1e-6).margin(1e-12 * R));
        CHECK(wb <= prev_ball);
        CHECK(wf <= prev_flat);
        prev_ball = wb, prev_flat = wf;
      }
      // The plane's formulas as k -> 0.
      CHECK(ball_stepover(rho, h, 1e-12) == Approx(2 * std::sqrt(2 * rho * h - h * h)));
      CHECK(flat_stepover(1e9, h, 1e-12, 0.9) == Approx(std::sqrt(8 * h / 1e-12)));
    }
}

TEST_CASE("Symbolic proximity: a straight iso curve against a segment, analytic interval",
          "[toolpath]") {
  // The plane's iso curve v = 1/2 is the line y = 1/2 (x = u); a segment parallel to it
  // at height d above gives near = [a - sqrt(r^2 - d^2), b + sqrt(r^2 - d^2)] clipped.
  const NurbsSurface plane = analytic::plane();
  const SurfaceBernstein sb(std::make_shared<const NurbsSurface>(plane));
  const Vec3 p = plane.evaluate(0.0, 0.5), q = plane.evaluate(1.0, 0.5);
  REQUIRE(std::abs(q.x() - p.x()) > 0);
  const HomogeneousCurve c = sb.iso_span(Direction::U, 0.5, 0);
  const double r = 0.125, d = 0.0625;
  // A segment over x in [0.375, 0.5] (relative to the line), lifted by d along z.
  const Vec3 dir = (q - p) / (q - p).norm();
  const Vec3 up = Vec3::UnitZ();
  const std::array<Vec3, 2> seg{p + 0.375 * (q - p) + d * up, p + 0.5 * (q - p) + d * up};
  const ProximityResult res = near_intervals(c, 0, 1, 0, 1, {seg}, r);
  REQUIRE(res.near.size() == 1);
  const double half = std::sqrt(r * r - d * d) / (q - p).norm();
  CHECK(res.near[0].lo == Approx(0.375 - half).margin(1e-9));
  CHECK(res.near[0].hi == Approx(0.5 + half).margin(1e-9));
  (void)dir;
  // Farther than r: nothing.
  const std::array<Vec3, 2> far{seg[0] + 0.2 * up, seg[1] + 0.2 * up};
  CHECK(near_intervals(c, 0, 1, 0, 1, {far}, r).near.empty());
}

TEST_CASE("Symbolic point query agrees with the exact squared distance on random points",
          "[toolpath]") {
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<int> k(-64, 64);
  const std::array<Vec3, 2> seg{Vec3(0, 0, 0), Vec3(1, 0, 0)};
  int decided = 0;
  for (int i = 0; i < 2000; ++i) {
    const Vec3 p(k(rng) / 32.0, k(rng) / 32.0, k(rng) / 32.0);
    const double r = 0.75;
    // Exact: dyadic inputs, so these doubles are exact.
    const double t = std::clamp(p.x(), 0.0, 1.0);
    const double d2 = (p - Vec3(t, 0, 0)).squaredNorm();
    const int got = symbolic_point_closer(p, r, seg);
    if (got == 0) continue;
    ++decided;
    CHECK((got > 0) == (d2 < r * r));
  }
  CHECK(decided > 1900);
}

TEST_CASE("Torus: flat end only on the convex side, at least r from the parabolic circles",
          "[toolpath]") {
  const double R = 2, rr = 1, r = 0.3, h = 0.01;
  const Model m = model_of(analytic::torus(R, rr), "torus");
  const MillResult res = plan_toolpath(m, options(r, h));
  REQUIRE(res.summary.flat_passes > 0);
  REQUIRE(res.summary.ball_passes > 0);
  long flat_points = 0, tilted = 0;
  for (const Pass& p : res.toolpath.passes) {
    REQUIRE(p.cc.size() == p.cl.size());
    REQUIRE(p.cc.size() >= 2);
    for (std::size_t k = 0; k < p.cc.size(); ++k) {
      const Vec3& s = p.cc[k];
      // The analytic outward normal of the torus at s.
      const double rho = std::hypot(s.x(), s.y());
      const Vec3 centre(R * s.x() / rho, R * s.y() / rho, 0);
      const Vec3 n = (s - centre).normalized();
      if (p.tool == ToolKind::Flat) {
        // The flat end is held along the analytic outward normal.
        CHECK((p.cl[k].axis - n).norm() < 1e-9);
        ++flat_points;
        CHECK(rho > R);  // convex side
        CHECK(to_parabolic_circles(s, R, rr) >= r * (1 - 1e-9));
        CHECK((p.cl[k].tip - s).norm() < 1e-12);
      } else {
        // Ball: centre S + rho n, tip = centre - rho axis. The axis is the normal unless
        // the holder along it would cross the torus (the inner side faces the hole):
        // then it is tilted within the cone, and never the other way round.
        const Vec3 c = s + res.toolpath.ball.radius * n;
        CHECK((c - res.toolpath.ball.radius * p.cl[k].axis - p.cl[k].tip).norm() < 1e-9);
        CHECK(std::abs(p.cl[k].axis.norm() - 1) < 1e-12);
        if ((p.cl[k].axis - n).norm() > 1e-9) {
          ++tilted;
          CHECK(rho < R);  // only the inner side needs it
          CHECK(p.cl[k].axis.dot(n) >= std::cos(MillOptions{}.max_tilt) - 1e-9);
        }
      }
    }
  }
  CHECK(flat_points > 100);
  // An unbounded holder along the normal of the inner side meets the far wall.
  CHECK(tilted > 0);
  CHECK(res.interference.tilted == tilted);
  CHECK(res.interference.inaccessible == 0);
  // Every flat piece's symbolic and AABB trimming intervals agree to 1e-8.
  CHECK(res.cross_check.symbolic_only == 0);
  CHECK(res.cross_check.aabb_only == 0);
  CHECK(res.cross_check.max_boundary_difference <= 1e-8);
  CHECK(res.cross_check.matched > 0);
  CHECK(res.cross_check.agree);
}

TEST_CASE("Torus: adaptive is shorter than paper, which equals ball-only, times follow",
          "[toolpath]") {
  const Model m = model_of(analytic::torus(2, 1), "torus");
  MillOptions o = options(0.3, 0.01, MillStrategy::Paper);
  o.direction = DirectionChoice::U;
  o.feed_flat = 2000;
  o.feed_ball = 1000;
  const MillResult paper = plan_toolpath(m, o);
  o.strategy = MillStrategy::BallOnly;
  const MillResult ball = plan_toolpath(m, o);
  o.strategy = MillStrategy::Adaptive;
  const MillResult adaptive = plan_toolpath(m, o);
  const double lp = paper.summary.total_length(), lb = ball.summary.total_length(),
               la = adaptive.summary.total_length();
  CHECK(lp == Approx(lb).epsilon(1e-6));
  // The ball-only comparison length is the planned one (before the interference check,
  // whose tilted axes move the tips).
  const double lb_planned = ball.summary.planned_flat_length + ball.summary.planned_ball_length;
  CHECK(paper.summary.ball_only_length == Approx(lb_planned).epsilon(1e-6));
  CHECK(adaptive.summary.ball_only_length == Approx(lb_planned).epsilon(1e-6));
  CHECK(la < 0.95 * lp);
  CHECK(ball.summary.flat_passes == 0);
  const double ta = adaptive.summary.flat_time + adaptive.summary.ball_time;
  const double tp = paper.summary.flat_time + paper.summary.ball_time;
  CHECK(ta < tp);
  CHECK(tp < ball.summary.ball_time);
}

TEST_CASE("Sphere: all flat, saddle z = x^2 - y^2: all ball", "[toolpath]") {
  const MillResult sphere =
      plan_toolpath(model_of(analytic::sphere_octant(5), "sphere"), options(0.5, 0.01));
  CHECK(sphere.summary.ball_passes == 0);
  CHECK(sphere.summary.flat_passes > 0);
  for (const Pass& p : sphere.toolpath.passes)
    for (std::size_t k = 0; k < p.cc.size(); ++k)
      if (p.cc[k].norm() > 0) CHECK((p.cl[k].axis - p.cc[k] / 5).norm() < 1e-9);
  const MillResult saddle =
      plan_toolpath(model_of(analytic::saddle(), "saddle"), options(0.2, 0.005));
  CHECK(saddle.summary.flat_passes == 0);
  CHECK(saddle.summary.ball_passes > 0);
  for (const Pass& p : saddle.toolpath.passes) CHECK(p.reason == PassReason::Saddle);
}

TEST_CASE("Planner options are validated", "[toolpath]") {
  const Model m = model_of(analytic::plane(), "plane");
  CHECK_THROWS_AS(plan_toolpath(m, options(0, 0.01)), regionmill::ArgumentError);
  CHECK_THROWS_AS(plan_toolpath(m, options(1, 0)), regionmill::ArgumentError);
  CHECK_THROWS_AS(plan_toolpath(m, options(1, 2)), regionmill::ArgumentError);  // h >= rho
  CHECK_THROWS_AS(plan_toolpath(Model{}, options(1, 0.01)), regionmill::ArgumentError);
  MillOptions bad = options(1, 0.01);
  bad.max_check_positions = -1;
  CHECK_THROWS_AS(plan_toolpath(m, bad), regionmill::ArgumentError);
}

TEST_CASE("A bound on the interference check's work: refused before it starts", "[toolpath]") {
  // Sphere octant of radius 5, r 0.5, h 0.01: the check tests a few thousand positions.
  const Model m = model_of(analytic::sphere_octant(5), "sphere");
  MillOptions o = options(0.5, 0.01);
  const MillResult ok = plan_toolpath(m, o);
  const long tested = ok.interference.positions_checked;
  REQUIRE(tested > 100);
  // The estimate counts CL points and sub-positions along the planned passes; the check
  // itself tests those and, where the state changes, bisection points: the estimate is
  // the right size (within 2x of what was tested).
  o.max_check_positions = tested * 2;
  CHECK_NOTHROW(plan_toolpath(m, o));
  o.max_check_positions = tested / 3;
  try {
    plan_toolpath(m, o);
    FAIL("no ToolpathLimitError");
  } catch (const ToolpathLimitError& e) {
    CHECK_THAT(e.what(), Catch::Contains("tool positions (limit " + std::to_string(tested / 3)));
  }
  // Without the check there is nothing to bound.
  o.interference = false;
  CHECK_NOTHROW(plan_toolpath(m, o));
}

TEST_CASE("Trimmed faces: iso curves cover the face up to slanted trims, verify passes",
          "[toolpath][trims]") {
  // A sphere octant (all flat end) and the saddle (all ball end), each trimmed to a
  // triangle and a star whose edges run slant to the iso curves. Curves clipped to the
  // face itself leave the corners between a curve's end, its neighbour's and the trim
  // edge uncovered: scallops above h next to the trims.
  struct Case {
    const char* name;
    NurbsSurface s;
    double r, h;
  };
  long cut_back_over = 0;
  for (Case cs : {Case{"sphere", analytic::sphere_octant(5), 0.5, 0.01},
                  Case{"saddle", analytic::saddle(), 0.2, 0.004}}) {
    for (int shape = 0; shape < 2; ++shape) {
      CAPTURE(cs.name, shape);
      Model m = model_of(cs.s, cs.name);
      const NurbsSurface& s = m.surfaces[0].surface;
      const double u0 = s.knots_u().front(), u1 = s.knots_u().back();
      const double v0 = s.knots_v().front(), v1 = s.knots_v().back();
      auto at = [&](double a, double b) { return Vec2(u0 + a * (u1 - u0), v0 + b * (v1 - v0)); };
      TrimLoop loop;
      if (shape == 0) {
        loop.uv = {at(0.1, 0.15), at(0.9, 0.3), at(0.35, 0.92)};
      } else {
        for (int k = 0; k < 90; ++k) {
          const double t = 2 * 3.14159265358979323846 * k / 90;
          const double rr = 0.33 + 0.1 * std::cos(5 * t);
          loop.uv.push_back(at(0.5 + rr * std::cos(t), 0.5 + rr * std::sin(t)));
        }
      }
      m.surfaces[0].trims = {loop};
      MillOptions o = options(cs.r, cs.h);
      const MillResult res = plan_toolpath(m, o);
      REQUIRE_FALSE(res.toolpath.passes.empty());
      // Every CC point lies in the face or within one strip of it: no farther from the face
      // (sampled on a fine grid) than the widest step-over of the pass's tool.
      const double widest_flat = o.flat_stepover_cap * 2 * cs.r,
                   widest_ball = ball_stepover(cs.r, cs.h, 0.0);
      std::vector<Vec3> face;
      for (int i = 0; i <= 300; ++i)
        for (int j = 0; j <= 300; ++j) {
          const Vec2 q = at(i / 300.0, j / 300.0);
          if (inside_trims(m.surfaces[0], q)) face.push_back(s.evaluate(q.x(), q.y()));
        }
      long outside = 0, total = 0, far = 0;
      double farthest = 0;
      for (const Pass& p : res.toolpath.passes)
        for (std::size_t k = 0; k < p.uv.size(); ++k) {
          const double widest = p.tool == ToolKind::Flat ? widest_flat : widest_ball;
          ++total;
          if (inside_trims(m.surfaces[0], p.uv[k])) continue;
          ++outside;
          double d = 1e300;
          for (const Vec3& x : face) d = std::min(d, (x - p.cc[k]).squaredNorm());
          farthest = std::max(farthest, std::sqrt(d));
          far += std::sqrt(d) > widest;
        }
      INFO("farthest CC point outside the face: " << farthest);
      CHECK(far == 0);
      CHECK(outside > 0);  // slanted trims: curves run past them
      CHECK(outside < total / 3);
      ToolpathDescription tp = description_of(res, cs.h);
      ToolpathCheckOptions co;
      co.exempt_inaccessible = false;
      const ToolpathCheckResult v = check_toolpath(m, tp, co);
      INFO("max scallop " << v.max_scallop << ", above h " << v.over_limit << ", uncovered "
                          << v.uncovered);
      CHECK(v.skipped_trimmed > 0);  // the samples outside the trims are not the face
      CHECK(v.max_scallop <= cs.h);
      CHECK(v.uncovered == 0);
      CHECK(v.max_gouge <= v.gouge_tolerance);
      // The same passes cut back to the face itself (runs of CC points inside the trims).
      ToolpathDescription cut = tp;
      cut.passes.clear();
      for (const Pass& p : res.toolpath.passes) {
        CheckPass run{p.surface, p.tool, {}};
        for (std::size_t k = 0; k <= p.uv.size(); ++k) {
          if (k < p.uv.size() && inside_trims(m.surfaces[0], p.uv[k])) {
            run.cl.push_back(p.cl[k]);
            continue;
          }
          if (!run.cl.empty()) cut.passes.push_back(run);
          run.cl.clear();
        }
      }
      const ToolpathCheckResult vc = check_toolpath(m, cut, co);
      INFO("cut back: max scallop " << vc.max_scallop << ", above h " << vc.over_limit);
      cut_back_over += vc.over_limit;
    }
  }
  // What the extension is for: cut back to the face, the saddle's passes leave scallops
  // above h next to its trims (the sphere's flat end, wider, happens to cover them).
  CHECK(cut_back_over > 0);
}

TEST_CASE("Far-from-R test on curve pieces never admits a piece within r (brute force)",
          "[toolpath]") {
  // Iso-curve pieces of a torus (rational: weights != 1) against random segments: a piece
  // curve_piece_far() admits has every point at least r from every segment, checked by
  // the exact scan on dense samples and independently by Bernstein subdivision of
  // Q(u, w) (near_intervals); and the test is not vacuous.
  const NurbsSurface torus = analytic::torus(2, 1);
  const SurfaceBernstein sb(std::make_shared<const NurbsSurface>(torus));
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> U(0, 1), X(-3.2, 3.2), Z(-1.2, 1.2), L(-0.3, 0.3);
  std::vector<std::array<Vec3, 2>> segs;
  for (int k = 0; k < 60; ++k) {
    const Vec3 a(X(rng), X(rng), Z(rng));
    segs.push_back({a, a + Vec3(L(rng), L(rng), L(rng))});
  }
  segs.push_back({Vec3(1, 1, 0.5), Vec3(1, 1, 0.5)});  // a point
  const GougeClassifier tree(segs);
  const double r = 0.3;
  long admitted = 0, refused = 0, refused_far = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const Direction d = trial % 2 ? Direction::U : Direction::V;
    const Direction other = opposite(d);
    const std::vector<double>& ob = sb.breaks(other);
    const std::vector<double>& rb = sb.breaks(d);
    const double iso = ob.front() + U(rng) * (ob.back() - ob.front());
    const int j = std::min(sb.spans(d) - 1, static_cast<int>(U(rng) * sb.spans(d)));
    double lo = U(rng), hi = U(rng);
    if (lo > hi) std::swap(lo, hi);
    if (trial % 3 == 0) hi = std::min(1.0, lo + 0.02);  // short pieces as in the recursion
    if (!(hi > lo)) continue;
    const HomogeneousCurve full = sb.iso_span(d, iso, j);
    HomogeneousCurve piece;
    {
      [[maybe_unused]] RoundingGuard<Interval> guard;
      for (std::size_t q = 0; q < 4; ++q) piece[q] = full[q].restrict(Interval(lo), Interval(hi));
    }
    const bool far = curve_piece_far(piece, tree, r);
    const double g0 = rb[static_cast<std::size_t>(j)], g1 = rb[static_cast<std::size_t>(j + 1)];
    bool near_sample = false;
    for (int k = 0; k <= 200 && !near_sample; ++k) {
      const double t = g0 + (lo + (hi - lo) * k / 200.0) * (g1 - g0);
      const Vec3 p = d == Direction::U ? torus.evaluate(t, iso) : torus.evaluate(iso, t);
      near_sample = tree.brute_force_closer_than(p, r);
    }
    if (far) {
      ++admitted;
      CHECK_FALSE(near_sample);
      const ProximityResult pr =
          near_intervals(full, g0, g1, g0 + lo * (g1 - g0), g0 + hi * (g1 - g0), segs, r);
      CHECK(pr.near.empty());
    } else {
      ++refused;
      refused_far += !near_sample;
    }
  }
  CHECK(admitted > 50);
  CHECK(refused > 50);
  INFO("refused although no sample is near: " << refused_far);
  CHECK(refused_far < refused);
}

TEST_CASE("Auto direction: fewer passes, the ball-only comparison is its own", "[toolpath]") {
  // On the torus u and v give different pass counts and lengths.
  const Model m = model_of(analytic::torus(2, 1), "torus");
  MillOptions o = options(0.3, 0.01);
  o.interference = false;
  auto planned = [](const MillResult& x) {
    return x.summary.planned_flat_length + x.summary.planned_ball_length;
  };
  for (MillStrategy st : {MillStrategy::Adaptive, MillStrategy::BallOnly}) {
    o.strategy = st;
    o.direction = DirectionChoice::U;
    const MillResult ru = plan_toolpath(m, o);
    o.direction = DirectionChoice::V;
    const MillResult rv = plan_toolpath(m, o);
    o.direction = DirectionChoice::Auto;
    const MillResult a = plan_toolpath(m, o);
    const long nu = ru.summary.iso_curves, nv = rv.summary.iso_curves;
    CAPTURE(to_string(st), nu, nv, planned(ru), planned(rv));
    REQUIRE(nu != nv);  // otherwise the length breaks the tie and this tests less
    const MillResult& fewer = nv < nu ? rv : ru;
    CHECK(a.summary.iso_curves == std::min(nu, nv));
    CHECK(planned(a) == Approx(planned(fewer)).epsilon(1e-9));
    if (st == MillStrategy::BallOnly) {
      // The adaptive run's ball-only length is what the ball-only strategy plans.
      o.strategy = MillStrategy::Adaptive;
      // (Within 1e-5: the ball-only strategy's passes are split at the roots of kappa,
      // whose ends add CL points.)
      CHECK(plan_toolpath(m, o).summary.ball_only_length == Approx(planned(a)).epsilon(1e-5));
    }
  }
}

TEST_CASE("Torus, adaptive: the flat step-over next to the parabolic circles holds (verify)",
          "[toolpath]") {
  // Flat strips reach up to their bounding passes' distance r from R: the scallop
  // between every pair of neighbouring passes stays below h, no gouge.
  const Model m = model_of(analytic::torus(2, 1), "torus");
  const double h = 0.01;
  MillOptions o = options(0.3, h);
  const MillResult res = plan_toolpath(m, o);
  REQUIRE(res.summary.flat_passes > 0);
  ToolpathDescription tp = description_of(res, h);
  ToolpathCheckOptions co;
  co.exempt_inaccessible = false;
  const ToolpathCheckResult v = check_toolpath(m, tp, co);
  INFO("max scallop " << v.max_scallop << ", above h " << v.over_limit);
  CHECK(v.max_scallop <= h);
  CHECK(v.uncovered == 0);
  CHECK(v.max_gouge <= v.gouge_tolerance);
}

TEST_CASE(
    "Curvature across the passes: bounds the normal section's curvature, tight on small boxes",
    "[toolpath]") {
  // box_bounds().bend_away_across[0] bounds the bend-away normal curvature in the tangent
  // direction perpendicular to S_u (passes running along u), [1] perpendicular to S_v.
  // Checked against the curvature of those normal sections sampled in double on random
  // boxes (rational torus, Monge patches z = x^3 - 3 x y^2 and z = x^2 - y^2); never above
  // the principal bound; on a cylinder 1 / r across the straight rulings and 0 across the
  // circles.
  auto across = [](const SurfaceDerivatives& d, int q) {
    const Vec3 n = d.normal().normalized();
    const double E = d.su.dot(d.su), F = d.su.dot(d.sv), G = d.sv.dot(d.sv);
    const double L = d.suu.dot(n), M = d.suv.dot(n), N = d.svv.dot(n);
    // w = -F S_u + E S_v (perpendicular to S_u) or G S_u - F S_v (to S_v).
    const double a = q == 0 ? -F : G, b = q == 0 ? E : -F;
    return -(L * a * a + 2 * M * a * b + N * b * b) / (E * a * a + 2 * F * a * b + G * b * b);
  };
  const NurbsSurface torus = analytic::torus(2, 1), monkey = analytic::monkey_saddle(),
                     saddle = analytic::saddle();
  for (const NurbsSurface* s : {&torus, &monkey, &saddle}) {
    const SurfaceBernstein sb(std::make_shared<const NurbsSurface>(*s));
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> U(0, 1);
    long boxes = 0, below = 0;
    for (int trial = 0; trial < 300; ++trial) {
      const int a =
          std::min(sb.spans(Direction::U) - 1, static_cast<int>(U(rng) * sb.spans(Direction::U)));
      const int b =
          std::min(sb.spans(Direction::V) - 1, static_cast<int>(U(rng) * sb.spans(Direction::V)));
      const double w = trial % 2 ? 1.0 / 64 : 1.0 / 8;
      const double s0 = U(rng) * (1 - w), t0 = U(rng) * (1 - w);
      const BoxBounds bb = sb.box_bounds(a, b, s0, s0 + w, t0, t0 + w, false);
      if (!std::isfinite(bb.bend_away_max)) continue;
      ++boxes;
      const std::vector<double>& bu = sb.breaks(Direction::U);
      const std::vector<double>& bv = sb.breaks(Direction::V);
      for (int q = 0; q < 2; ++q) {
        CHECK(bb.bend_away_across[q] <= bb.bend_away_max);
        for (int i = 0; i <= 6; ++i)
          for (int j = 0; j <= 6; ++j) {
            const double u = bu[a] + (s0 + w * i / 6) * (bu[a + 1] - bu[a]);
            const double v = bv[b] + (t0 + w * j / 6) * (bv[b + 1] - bv[b]);
            const double k = across(s->derivatives(u, v), q);
            CHECK(k <= bb.bend_away_across[q] + 1e-9 * (1 + std::fabs(k)));
          }
        below += bb.bend_away_across[q] < bb.bend_away_max - 0.05 * std::fabs(bb.bend_away_max);
      }
    }
    CHECK(boxes > 200);
    // Useful: in one of the two directions at least, well below the principal bound.
    CHECK(below >= boxes / 2);
  }
  // Cylinder of radius 1: across straight rulings the circle's 1, across circles 0.
  const NurbsSurface cyl = analytic::cylinder(1.0, 2.0);
  const SurfaceBernstein sb(std::make_shared<const NurbsSurface>(cyl));
  // u around the circle, v along the rulings; the normal points outward (bends away).
  const BoxBounds bb = sb.box_bounds(0, 0, 0.25, 0.26, 0.5, 0.51, false);
  CHECK(std::fabs(bb.bend_away_across[0]) < 1e-3);           // passes along the circles
  CHECK(bb.bend_away_across[1] == Approx(1).epsilon(0.15));  // passes along the rulings
  CHECK(bb.bend_away_across[1] >= 1);
}

TEST_CASE("All-ball plan with an unreachable band: ratio 1 to ball-only over the area reached",
          "[toolpath]") {
  // The saddle z = x^2 - y^2 (all ball end) under a plate at z = 0.3 over |x| < 0.6 (an
  // obstacle only, not milled): the band under the plate's middle is unreachable. The
  // ball-only toolpath is the same one, so over the area the toolpath reaches (less the
  // unreachable pieces) it has ratio 1; against the whole ball-only length it would not.
  const Model milled = model_of(analytic::saddle(), "saddle");
  Model part = milled;
  NurbsSurface plate(
      1, 1, {0, 0, 1, 1}, {0, 0, 1, 1},
      {Vec3(-0.6, -1.2, 0.3), Vec3(-0.6, 1.2, 0.3), Vec3(0.6, -1.2, 0.3), Vec3(0.6, 1.2, 0.3)});
  part.surfaces.push_back(ModelSurface{"plate", std::move(plate), true, {}, ""});
  const MillResult res = plan_toolpath(milled, options(0.1, 0.004), {}, &part);
  const MillSummary& s = res.summary;
  REQUIRE(s.flat_passes == 0);
  REQUIRE(s.unreachable_passes > 0);
  INFO("CC lengths: emitted " << s.cc_length << ", ball-only " << s.ball_only_cc_length
                              << ", unreachable " << s.unreachable_cc_length);
  double cc = 0;
  for (const Pass& p : res.toolpath.passes) cc += p.cc_length();
  CHECK(s.cc_length == Approx(cc).epsilon(1e-12));
  // Normal axes along the surface normal: the ball-only tip path is its CC path.
  CHECK(s.ball_only_cc_length == Approx(s.ball_only_length).epsilon(1e-12));
  CHECK(s.unreachable_cc_length > 0.05 * s.ball_only_cc_length);
  CHECK(s.cc_length / s.ball_only_cc_length < 0.95);
  CHECK(s.ratio_to_ball_only() == Approx(1).epsilon(0.02));
  // The unreachable area is the band under the plate, about where |x| < 0.6 - 0.3 tan 60°.
  const ToolAreaTotals& a = res.areas.totals;
  CHECK(a.unreachable > 0);
  CHECK(a.flat == 0);
  CHECK(a.ball + a.unreachable == Approx(a.total).epsilon(1e-9));
}

TEST_CASE("Planes and convex cylinders get the flat end's step-over, and verify passes",
          "[toolpath]") {
  // A plane (K = 0, L = M = N = 0) and the cylinder of radius 2 seen from outside (K = 0,
  // bending away across its rulings) take the flat end, like convex regions, and its
  // step-over: on the plane 1.8 r (the disks overlap), on the cylinder sqrt(8 h' k^-1)
  // across the circles, wider than the ball's 2 sqrt(2 rho' h'). The concave side of the
  // cylinder stays the ball end's.
  struct Case {
    const char* name;
    NurbsSurface s;
    bool flip;
    ToolKind tool;
    double h;
    bool fewer;  ///< fewer iso curves than ball-only (not where knot lines suffice for both)
    DirectionChoice direction = DirectionChoice::Auto;
  };
  const double r = 0.25;
  // The small cylinder (radius 0.2, h = 0.08: k h = 0.4) is where the small-angle rule
  // sqrt(8 h / k) is 5 % too wide (the exact rule is tested on circles above).
  for (const Case& cs :
       {Case{"plane", analytic::plane(), false, ToolKind::Flat, 0.004, true},
        Case{"cylinder", analytic::cylinder(2, 3), false, ToolKind::Flat, 0.004, true},
        Case{"small cylinder", analytic::cylinder(0.2, 1), false, ToolKind::Flat, 0.08, false,
             DirectionChoice::V},  // passes along the axis, a quarter circle per knot span
        Case{"cylinder inside", analytic::cylinder(2, 3), true, ToolKind::Ball, 0.004, false}}) {
    CAPTURE(cs.name);
    const double h = cs.h;
    Model m = model_of(cs.s, cs.name);
    m.surfaces[0].flip_normal = cs.flip;
    MillOptions o = options(r, h);
    o.interference = false;
    o.direction = cs.direction;
    const MillResult res = plan_toolpath(m, o);
    const MillSummary& s = res.summary;
    for (const Pass& p : res.toolpath.passes) CHECK(p.tool == cs.tool);
    INFO("iso curves " << s.iso_curves << ", ball-only " << s.ball_only_iso_curves << ", ratio "
                       << s.ratio_to_ball_only());
    if (cs.fewer) {
      CHECK(s.iso_curves * 2 < s.ball_only_iso_curves);
      CHECK(s.ratio_to_ball_only() < 0.6);
    } else {
      CHECK(s.iso_curves <= s.ball_only_iso_curves);
    }
    const ToolpathDescription tp = description_of(res, h);
    ToolpathCheckOptions co;
    co.exempt_inaccessible = false;
    co.tool_length = 1;  // inside the cylinder a longer holder would meet the far wall
    const ToolpathCheckResult v = check_toolpath(m, tp, co);
    INFO("max scallop " << v.max_scallop << ", uncovered " << v.uncovered << ", gouge "
                        << v.max_gouge);
    CHECK(v.max_scallop <= h);
    CHECK(v.uncovered == 0);
    CHECK(v.max_gouge <= v.gouge_tolerance);
  }
}

TEST_CASE("A surface closed by one span: its seam curves are one curve, the rest is cut too",
          "[toolpath]") {
  // A closed degree-4 Bezier loop (first and last control points equal) extruded along z:
  // one span around. Passes along the extrusion (iso curves around the loop): the only
  // strip's two boundary curves are the seam twice, at distance 0, which once passed for
  // a covered strip, and the face was cut along its seam alone (MODERN_Sink_1.brep).
  const std::vector<std::array<double, 2>> loop = {{0, 0}, {3, -3}, {6, 0}, {3, 3}, {0, 0}};
  std::vector<Vec3> pts;
  for (const auto& q : loop)
    for (double z : {0.0, 1.0}) pts.emplace_back(q[0], q[1], z);
  Model m = model_of(NurbsSurface(4, 1, {0, 0, 0, 0, 0, 1, 1, 1, 1, 1}, {0, 0, 1, 1}, pts),
                     "closed loop");
  MillOptions o = options(0.25, 0.005);
  o.interference = false;
  o.direction = DirectionChoice::V;  // passes along z, iso curves around the loop
  for (bool flip : {false, true}) {
    CAPTURE(flip);
    m.surfaces[0].flip_normal = flip;
    const MillResult res = plan_toolpath(m, o);
    INFO("iso curves " << res.summary.iso_curves);
    CHECK(res.summary.iso_curves > 10);
    ToolpathDescription tp = description_of(res, o.scallop);
    ToolpathCheckOptions co;
    co.gouge_all_faces = false;
    co.tool_length = 0.5;  // inside the loop a longer holder meets the far wall
    // (Inside, the seam is a corner no ball reaches into: those samples are exempt.)
    const ToolpathCheckResult v = check_toolpath(m, tp, co);
    INFO("max scallop " << v.max_scallop << ", uncovered " << v.uncovered);
    CHECK(v.uncovered == 0);
    CHECK(v.max_scallop <= o.scallop);
  }
}
