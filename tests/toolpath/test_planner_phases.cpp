// The planner's phases one at a time (detail/planner.h), each against the analytic
// answer on a surface where it is known: the parabolic set of a Monge patch, iso-curve
// spacing on a cylinder, the split at the parabolic line, the trimming at distance r from
// it, the sampled pass's chord error and cutter locations, the cut ranges of a trimmed face.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

#include <regionmill/kernel/analytic_surfaces.h>
#include <regionmill/kernel/trimmed_domain.h>
#include <regionmill/toolpath/detail/planner.h>
#include "test_support.h"

using namespace regionmill;
using regionmill::detail::IsoPiece;
using regionmill::detail::Planner;
using regionmill::detail::ToolPiece;

namespace {

Model model_of(NurbsSurface s) {
  Model m;
  m.surfaces.push_back(ModelSurface{"s", std::move(s), false, {}, ""});
  return m;
}

MillOptions options(double r, double h) {
  MillOptions o;
  o.tool_radius = r;
  o.scallop = h;
  return o;
}

// The height of test::monge_dome_saddle at (X, Y).
double z_of(double X, double Y) {
  return -(X * X * X / 300 + Y * Y / 20);
}

// Distance from p to the parabolic curve C over Y in [-10, 10] (fine sampling, then a
// local refinement: C is smooth and the nearest point is unique near p).
double to_parabolic(const Vec3& p) {
  auto d = [&](double Y) { return (p - Vec3(0, Y, z_of(0, Y))).norm(); };
  double best = std::numeric_limits<double>::infinity(), at = 0;
  for (int k = 0; k <= 2000; ++k) {
    const double Y = -10 + 20.0 * k / 2000;
    if (d(Y) < best) best = d(Y), at = Y;
  }
  double lo = std::max(-10.0, at - 0.01), hi = std::min(10.0, at + 0.01);
  for (int it = 0; it < 100; ++it) {
    const double a = lo + (hi - lo) / 3, b = hi - (hi - lo) / 3;
    (d(a) < d(b) ? hi : lo) = d(a) < d(b) ? b : a;
  }
  return std::min(best, d(0.5 * (lo + hi)));
}

double point_segment(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double l2 = ab.squaredNorm();
  const double t = l2 > 0 ? std::clamp((p - a).dot(ab) / l2, 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm();
}

// The planner after its first two phases (inputs checked, parabolic set found).
struct Planned {
  Model model;
  MillOptions o;
  std::vector<std::size_t> index;
  Planner planner;
  MillResult res;
  Planned(NurbsSurface s, const MillOptions& opt)
      : model(model_of(std::move(s))), o(opt), planner(model, o, index, nullptr) {
    planner.check_inputs();
    res = planner.empty_result();
    planner.find_parabolic_set(res);
  }
};

}  // namespace

TEST_CASE(
    "Planner phase find_parabolic_set: the segments are the parabolic line of a Monge "
    "patch, within the distance the flat end keeps",
    "[toolpath][phases]") {
  const double r = 1.5;
  Planned p(test::monge_dome_saddle(), options(r, 0.01));
  const auto& segs = p.planner.parabolic_segments();
  REQUIRE(!segs.empty());
  // Every segment point lies within gouge_distance() - r of C (what the distance adds is
  // how far R may lie from its polylines) ...
  const double slack = p.planner.gouge_distance() - r;
  CHECK(slack >= 0);
  CHECK(slack < 0.05);
  for (const auto& s : segs)
    for (double f : {0.0, 0.5, 1.0}) CHECK(to_parabolic((1 - f) * s[0] + f * s[1]) <= slack);
  // ... and C is covered: each of its points has a segment within that distance.
  for (int k = 0; k <= 200; ++k) {
    const double Y = -10 + 20.0 * k / 200;
    const Vec3 c(0, Y, z_of(0, Y));
    double best = std::numeric_limits<double>::infinity();
    for (const auto& s : segs) best = std::min(best, point_segment(c, s[0], s[1]));
    CAPTURE(Y);
    CHECK(best <= slack);
  }
}

TEST_CASE("Planner phase iso_curves: neighbours on a cylinder are one step-over apart",
          "[toolpath][phases]") {
  // Radius 10, curves along the axis (running v) at u = iso: neighbouring CC lines are a
  // chord of the circle apart. The ball's (adaptive off) and the flat end's step-overs
  // on a circle of curvature 1/10 bound the chord. The curves are spaced evenly in u
  // within a strip while the rational quarter circle's speed varies 2:1 along it, so
  // some gaps are under half the bound: the count is held to 2.5 times the fewest.
  const double R = 10, rho = 2, h = 0.05;
  Planned p(analytic::cylinder(R, 20), options(rho, h));
  detail::SurfaceContextPtr c = p.planner.context(0);
  const double cusp = p.planner.cusp_limit();
  CHECK(cusp == Approx(h - p.planner.chordal()));
  for (bool adaptive : {false, true}) {
    CAPTURE(adaptive);
    long floor_hits = 0;
    const std::vector<IsoPiece> curves =
        p.planner.iso_curves(*c, Direction::V, adaptive, floor_hits);
    REQUIRE(curves.size() > 3);
    CHECK(floor_hits == 0);
    const double bound = adaptive ? flat_stepover(rho, cusp, 1 / R, p.o.flat_stepover_cap)
                                  : ball_stepover(rho, cusp, 1 / R);
    const NurbsSurface& S = p.model.surfaces[0].surface;
    for (std::size_t k = 0; k + 1 < curves.size(); ++k) {
      CHECK(curves[k].iso < curves[k + 1].iso);
      REQUIRE(!curves[k].ranges.empty());
      CHECK(curves[k].ranges.front().lo == 0);
      CHECK(curves[k].ranges.back().hi == 1);
      const double chord =
          (S.evaluate(curves[k].iso, 0.5) - S.evaluate(curves[k + 1].iso, 0.5)).norm();
      CAPTURE(k, chord, bound);
      CHECK(chord <= bound * (1 + 1e-9));
    }
    CHECK(curves.size() <= 2.5 * std::ceil(2 * M_PI * R / bound));
    // Around the whole circle: the closing gap (last curve back to the first) too.
    const double closing =
        (S.evaluate(curves.back().iso, 0.5) - S.evaluate(curves.front().iso, 0.5)).norm();
    CHECK(closing <= bound * (1 + 1e-9));
  }
}

TEST_CASE(
    "Planner phase split_piece: flat end where K > 0, ball where K < 0, split at the "
    "parabolic line",
    "[toolpath][phases]") {
  Planned p(test::monge_dome_saddle(), options(1.5, 0.01));
  detail::SurfaceContextPtr c = p.planner.context(0);
  for (double v : {0.1, 0.37, 0.5, 0.8}) {
    CAPTURE(v);
    long undecided = 0;
    const std::vector<ToolPiece> pieces =
        p.planner.split_piece(*c, Direction::U, v, 0, 1, undecided);
    REQUIRE(!pieces.empty());
    CHECK(undecided == 0);
    // The pieces tile [0, 1] in order.
    CHECK(pieces.front().lo == 0);
    CHECK(pieces.back().hi == 1);
    for (std::size_t k = 0; k + 1 < pieces.size(); ++k) CHECK(pieces[k].hi == pieces[k + 1].lo);
    // u = 1/2 is X = 0: saddle (ball) before it, convex (flat) after it, anything in
    // between no wider than 1e-6.
    for (const ToolPiece& tp : pieces) {
      CAPTURE(tp.lo, tp.hi);
      const bool before = tp.lo<0.5 - 1e-6, after = tp.hi> 0.5 + 1e-6;
      CHECK(!(before && after));
      if (before) {
        CHECK(tp.tool == ToolKind::Ball);
        CHECK(tp.reason == PassReason::Saddle);
      } else if (after) {
        CHECK(tp.tool == ToolKind::Flat);
        CHECK(tp.reason == PassReason::Convex);
      } else {
        CHECK(tp.tool == ToolKind::Ball);  // at the line itself: never the flat end
      }
    }
    CHECK(pieces.front().tool == ToolKind::Ball);
    CHECK(pieces.back().tool == ToolKind::Flat);
  }
}

TEST_CASE(
    "Planner phase trim_near_parabolic: the flat end keeps r from the parabolic line "
    "and loses no more than needed",
    "[toolpath][phases]") {
  const double r = 1.5;
  Planned p(test::monge_dome_saddle(), options(r, 0.01));
  detail::SurfaceContextPtr c = p.planner.context(0);
  const NurbsSurface& S = p.model.surfaces[0].surface;
  for (double v : {0.2, 0.5, 0.9}) {
    CAPTURE(v);
    const ToolPiece flat{0.5, 1, ToolKind::Flat, PassReason::Convex};
    std::vector<ToolPiece> out;
    p.planner.trim_near_parabolic(*c, Direction::U, v, flat, 0, p.res, out);
    REQUIRE(!out.empty());
    CHECK(out.front().lo == 0.5);
    CHECK(out.back().hi == 1);
    for (std::size_t k = 0; k + 1 < out.size(); ++k) CHECK(out[k].hi == out[k + 1].lo);
    double flat_from = 2;
    for (const ToolPiece& tp : out) {
      CAPTURE(tp.lo, tp.hi);
      if (tp.tool == ToolKind::Flat) {
        flat_from = std::min(flat_from, tp.lo);
        // Every CC point of a flat piece is at least r from C.
        for (int k = 0; k <= 50; ++k) {
          const double u = tp.lo + (tp.hi - tp.lo) * k / 50;
          CHECK(to_parabolic(S.evaluate(u, v)) >= r);
        }
      } else {
        CHECK(tp.reason == PassReason::NearParabolic);
      }
    }
    // The flat end starts where the distance to C reaches about r: not far beyond.
    REQUIRE(flat_from < 1);
    CHECK(to_parabolic(S.evaluate(flat_from, v)) <= p.planner.gouge_distance() + 0.02);
  }
}

TEST_CASE(
    "Planner phase sample: CC points on the surface within the chord error, CL points "
    "for each tool",
    "[toolpath][phases]") {
  MillOptions o = options(1.5, 0.01);
  Planned p(test::monge_dome_saddle(), o);
  detail::SurfaceContextPtr c = p.planner.context(0);
  const NurbsSurface& S = p.model.surfaces[0].surface;
  const double rho = p.planner.ball_radius(), e = p.planner.chordal();
  CHECK(rho == 1.5);
  CHECK(e == Approx(0.1 * o.scallop));
  for (ToolKind tool : {ToolKind::Flat, ToolKind::Ball}) {
    const ToolPiece tp{0.6, 0.95, tool, PassReason::Convex};
    const double v = 0.3;
    const Pass pass = p.planner.sample(*c, Direction::U, v, tp, 7);
    CHECK(pass.surface == 7);
    CHECK(pass.tool == tool);
    CHECK(pass.direction == Direction::U);
    CHECK(pass.iso == v);
    REQUIRE(pass.cc.size() >= 2);
    REQUIRE(pass.uv.size() == pass.cc.size());
    REQUIRE(pass.cl.size() == pass.cc.size());
    CHECK(pass.uv.front().x() == 0.6);
    CHECK(pass.uv.back().x() == 0.95);
    for (std::size_t k = 0; k < pass.cc.size(); ++k) {
      const Vec2 uv = pass.uv[k];
      CHECK(uv.y() == v);
      if (k > 0) CHECK(uv.x() > pass.uv[k - 1].x());
      const Vec3 s = S.evaluate(uv.x(), uv.y());
      CHECK((pass.cc[k] - s).norm() <= 1e-12 * 20);
      const SurfaceDerivatives d = S.derivatives(uv.x(), uv.y());
      const Vec3 n = d.normal().normalized();
      const ClPoint& cl = pass.cl[k];
      CHECK(cl.axis.norm() == Approx(1).epsilon(1e-12));
      CHECK((cl.axis - n).norm() <= 1e-9);  // 5-axis: the tool axis is the normal
      // Flat end: the tip is the CC point. Ball: the centre is rho along the normal.
      const Vec3 tip = tool == ToolKind::Flat ? s : s + rho * n - rho * cl.axis;
      CHECK((cl.tip - tip).norm() <= 1e-9);
    }
    // Chord error: the iso curve between neighbouring CC points stays within e of
    // their chord (checked at 8 points of every chord).
    double worst = 0;
    for (std::size_t k = 0; k + 1 < pass.cc.size(); ++k)
      for (int j = 1; j < 8; ++j) {
        const double u = pass.uv[k].x() + (pass.uv[k + 1].x() - pass.uv[k].x()) * j / 8;
        worst = std::max(worst, point_segment(S.evaluate(u, v), pass.cc[k], pass.cc[k + 1]));
      }
    CHECK(worst <= e);
  }
}

TEST_CASE("Planner phase merge_pieces joins neighbours of one tool and reason",
          "[toolpath][phases]") {
  const std::vector<ToolPiece> in = {{0, 0.2, ToolKind::Ball, PassReason::Saddle},
                                     {0.2, 0.3, ToolKind::Ball, PassReason::Saddle},
                                     {0.3, 0.5, ToolKind::Ball, PassReason::NearParabolic},
                                     {0.5, 0.9, ToolKind::Flat, PassReason::Convex},
                                     {0.9, 1.0, ToolKind::Flat, PassReason::Convex}};
  const std::vector<ToolPiece> out = Planner::merge_pieces(in);
  REQUIRE(out.size() == 3);
  CHECK((out[0].lo == 0 && out[0].hi == 0.3 && out[0].reason == PassReason::Saddle));
  CHECK((out[1].lo == 0.3 && out[1].hi == 0.5 && out[1].reason == PassReason::NearParabolic));
  CHECK((out[2].lo == 0.5 && out[2].hi == 1.0 && out[2].tool == ToolKind::Flat));
}

TEST_CASE(
    "Planner phase cut_ranges: each iso curve runs over its own line's part of the face "
    "and no further than its band's",
    "[toolpath][phases]") {
  // A plane patch [0, 3]^2 with a disc hole: along v = iso the face is the line minus the
  // hole's chord; the cut ranges may reach into the hole only as far as the band
  // between the neighbouring curves keeps face under them.
  ModelSurface ms{"holed", analytic::plane(), false, {}, ""};
  TrimLoop outer, hole;
  outer.uv = {{0, 0}, {1, 0}, {1, 1}, {0, 1}, {0, 0}};
  hole.outer = false;
  for (int k = 0; k <= 64; ++k) {
    const double a = -2 * M_PI * k / 64;  // clockwise: a hole
    hole.uv.emplace_back(0.5 + 0.25 * std::cos(a), 0.5 + 0.25 * std::sin(a));
  }
  ms.trims = {outer, hole};
  const TrimmedDomain dom(ms);
  std::vector<IsoPiece> curves;
  for (int k = 0; k <= 20; ++k) curves.push_back({k / 20.0, {{0, 1}}});
  const auto cut = detail::cut_ranges(dom, Direction::U, curves, 0, 1);
  REQUIRE(cut.size() == curves.size());
  for (std::size_t k = 0; k < curves.size(); ++k) {
    CAPTURE(k);
    const double iso = curves[k].iso;
    auto covered = [&](double t) {
      for (const ParamInterval& x : cut[k])
        if (x.lo <= t && t <= x.hi) return true;
      return false;
    };
    const double w0 = k > 0 ? curves[k - 1].iso : 0,
                 w1 = k + 1 < curves.size() ? curves[k + 1].iso : 1;
    for (int j = 1; j < 400; ++j) {
      const double t = j / 400.0;
      // Face on its own line: cut.
      if (dom.contains(Vec2(t, iso))) CHECK(covered(t));
      // Cut where no line of the band [w0, w1] meets the face at t: never.
      bool band_has_face = false;
      for (int q = 0; q <= 200 && !band_has_face; ++q)
        band_has_face = dom.contains(Vec2(t, w0 + (w1 - w0) * q / 200));
      if (!band_has_face && std::abs(std::hypot(t - 0.5, 0.5 * (w0 + w1) - 0.5) - 0.25) > 0.01)
        CHECK(!covered(t));
    }
  }
}

TEST_CASE(
    "Planner phase check_work_estimate: a scallop tiny against the part is refused before "
    "any planning, a usual one is not",
    "[toolpath][phases]") {
  // Sphere octant of radius 1: area pi / 2, curvature 1 bending away everywhere, so no
  // pass strip is wider than the flat end's sqrt(8 h) (h << r): the passes are at least
  // (pi / 2) / sqrt(8 h) long, with a position every sqrt(8 (h / 4) r).
  const double r = 0.05;
  for (double h : {1e-7, 1e-8}) {
    CAPTURE(h);
    const MillOptions o = options(r, h);
    const Model m = model_of(analytic::sphere_octant(1));
    std::vector<std::size_t> index;
    Planner planner(m, o, index, nullptr);
    planner.check_inputs();
    const double cusp = planner.cusp_limit();
    const double bound =
        (M_PI / 2) / flat_stepover(r, cusp, 1, o.flat_stepover_cap) / std::sqrt(8 * (h / 4) * r);
    REQUIRE(bound > 2.0 * o.max_check_positions);
    CHECK_THROWS_WITH(planner.check_work_estimate(), Catch::Contains("at least about"));
    CHECK_THROWS_AS(plan_toolpath(m, o), ToolpathLimitError);
  }
  // At h = 1e-3 the bound is far below the limit: planning goes on.
  Planned usual(analytic::sphere_octant(1), options(r, 1e-3));
  CHECK_NOTHROW(usual.planner.check_work_estimate());
}

TEST_CASE(
    "Planner phase check_work_estimate: without the interference check, a toolpath of too "
    "many CL points is refused by its own bound",
    "[toolpath][phases]") {
  // The sphere octant again: the chord error of a pass of curvature >= 1 needs a CL point
  // every sqrt(8 chordal) at least, chordal = h / 10.
  const double r = 0.05, h = 1e-8;
  MillOptions o = options(r, h);
  o.interference = false;
  const Model m = model_of(analytic::sphere_octant(1));
  std::vector<std::size_t> index;
  Planner planner(m, o, index, nullptr);
  planner.check_inputs();
  const double bound = (M_PI / 2) / flat_stepover(r, planner.cusp_limit(), 1, o.flat_stepover_cap) /
                       std::sqrt(8 * (h / 10));
  REQUIRE(bound > 2.0 * o.max_cl_points);
  try {
    planner.check_work_estimate();
    FAIL("not refused");
  } catch (const ToolpathLimitError& e) {
    CHECK(e.bound() == ToolpathLimitError::Bound::ClPoints);
    CHECK_THAT(e.what(), Catch::Contains("CL points"));
  }
  // No bound: nothing refused before planning.
  o.max_cl_points = 0;
  Planner unbounded(m, o, index, nullptr);
  unbounded.check_inputs();
  CHECK_NOTHROW(unbounded.check_work_estimate());
}
