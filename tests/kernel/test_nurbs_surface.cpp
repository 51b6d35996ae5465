#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <random>

#include <regionmill/kernel/analytic_surfaces.h>
#include <regionmill/kernel/error.h>
#include <regionmill/kernel/iso_curve.h>
#include <regionmill/kernel/knot_insertion.h>
#include <regionmill/kernel/model.h>
#include <regionmill/kernel/nurbs_error.h>
#include <regionmill/kernel/nurbs_surface.h>
#include "test_support.h"

using namespace regionmill;

namespace {

double max_deviation(const NurbsSurface& a, const NurbsSurface& b, std::mt19937_64& rng,
                     int n = 400) {
  double dev = 0;
  for (int k = 0; k < n; ++k) {
    const double u = test::uniform(rng, a.knots_u().front(), a.knots_u().back());
    const double v = test::uniform(rng, a.knots_v().front(), a.knots_v().back());
    dev = std::max(dev, (a.evaluate(u, v) - b.evaluate(u, v)).norm());
  }
  return dev;
}

NurbsRule rule_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const NurbsError& e) {
    return e.rule();
  }
  FAIL("no NurbsError thrown");
  return NurbsRule::Parameter;
}

}  // namespace

TEST_CASE("NurbsSurface validates counts, finiteness and weights", "[kernel][surface]") {
  const std::vector<double> k = {0, 0, 1, 1};
  const std::vector<Vec3> pts = {{0, 0, 0}, {0, 1, 0}, {1, 0, 0}, {1, 1, 1}};
  const double nan = std::numeric_limits<double>::quiet_NaN();
  CHECK_NOTHROW(NurbsSurface(1, 1, k, k, pts));
  CHECK(rule_of([&] {
          NurbsSurface(1, 1, k, k, {{0, 0, 0}, {0, 1, 0}, {1, 0, 0}});
        }) == NurbsRule::Count);
  CHECK(rule_of([&] { NurbsSurface(1, 1, k, k, pts, {1, 1, 1}); }) == NurbsRule::Count);
  CHECK(rule_of([&] {
          NurbsSurface(1, 1, k, k, {{0, 0, 0}, {0, nan, 0}, {1, 0, 0}, {1, 1, 1}});
        }) == NurbsRule::NonFinite);
  CHECK(rule_of([&] { NurbsSurface(1, 1, k, k, pts, {1, 1, 0, 1}); }) == NurbsRule::Weight);
  // Any finite coordinate: point labels are certified at any scale (the toolpath stages
  // bound the model's size: model_size_problem).
  CHECK_NOTHROW(
      NurbsSurface(1, 1, k, k, {{0, 0, 0}, {0, 1e300, 0}, {1e300, 0, 0}, {1, 1, -1e300}}));
  CHECK(rule_of([&] { NurbsSurface(1, 1, k, k, pts, {1, -2, 1, 1}); }) == NurbsRule::Weight);
  CHECK(rule_of([&] { NurbsSurface(1, 1, k, k, pts, {1, nan, 1, 1}); }) == NurbsRule::NonFinite);
  CHECK(rule_of([&] { NurbsSurface(1, 1, k, {0, 0, 2, 1}, pts); }) == NurbsRule::KnotOrder);
  const NurbsSurface s(1, 1, k, k, pts);
  CHECK(rule_of([&] { s.evaluate(1.5, 0.5); }) == NurbsRule::Parameter);
  CHECK(rule_of([&] { s.evaluate(nan, 0.5); }) == NurbsRule::Parameter);
  CHECK(rule_of([&] { s.insert_knot_u(0.0); }) == NurbsRule::Parameter);
  CHECK(rule_of([&] { s.insert_knot_u(0.5, 2); }) == NurbsRule::KnotMultiplicity);
  CHECK(rule_of([&] { s.bezier_patch(1, 0); }) == NurbsRule::Parameter);
  CHECK(!s.rational());
  CHECK(NurbsSurface(1, 1, k, k, pts, {1, 2, 1, 1}).rational());
}

TEST_CASE("Rational sphere, torus and cylinder lie on the analytic shapes",
          "[kernel][surface][analytic]") {
  std::mt19937_64 rng(3);
  const NurbsSurface sphere = analytic::sphere_octant(2.0);
  const NurbsSurface torus = analytic::torus(2.0, 1.0);
  const NurbsSurface cyl = analytic::cylinder(1.5, 2.0);
  for (int k = 0; k < 2000; ++k) {
    const double a = test::uniform(rng, 0, 1), b = test::uniform(rng, 0, 1);
    const Vec3 ps = sphere.evaluate(a, b);
    CHECK(ps.norm() == Approx(2.0).epsilon(1e-14));
    CHECK(ps.minCoeff() >= -1e-15);
    const Vec3 pt = torus.evaluate(4 * a, 4 * b);
    const double rho = std::hypot(pt.x(), pt.y());
    CHECK(std::hypot(rho - 2.0, pt.z()) == Approx(1.0).epsilon(1e-14));
    const Vec3 pc = cyl.evaluate(4 * a, b);
    CHECK(std::hypot(pc.x(), pc.y()) == Approx(1.5).epsilon(1e-14));
    // Outward normals.
    const Vec3 ns = sphere.derivatives(a, b).normal();
    if (b < 0.999) CHECK(ns.dot(ps) > 0);
    const Vec3 nt = torus.derivatives(4 * a, 4 * b).normal();
    CHECK(nt.dot(pt - 2.0 * Vec3(pt.x(), pt.y(), 0).normalized()) > 0);
    CHECK(cyl.derivatives(4 * a, b).normal().dot(Vec3(pc.x(), pc.y(), 0)) > 0);
  }
}

TEST_CASE("Surface derivatives match finite differences (rational quotient rule)",
          "[kernel][surface]") {
  std::mt19937_64 rng(4);
  std::vector<NurbsSurface> surfaces = {analytic::torus(), analytic::sphere_octant(),
                                        analytic::cylinder()};
  for (int t = 0; t < 6; ++t)
    surfaces.push_back(test::random_surface(rng, 1 + t % 4, 2 + t % 3, 3, 2, t % 2 == 1));
  for (const NurbsSurface& s : surfaces) {
    const KnotVector& ku = s.knots_u();
    const KnotVector& kv = s.knots_v();
    for (int k = 0; k < 100; ++k) {
      const double u = test::uniform(rng, ku.front(), ku.back()),
                   v = test::uniform(rng, kv.front(), kv.back());
      const int su = ku.find_span(u), sv = kv.find_span(v);
      const double h = 1e-5 * std::min(ku[su + 1] - ku[su], kv[sv + 1] - kv[sv]);
      if (!(u - h > ku[su] && u + h < ku[su + 1] && v - h > kv[sv] && v + h < kv[sv + 1])) continue;
      const SurfaceDerivatives d = s.derivatives(u, v);
      const SurfaceDerivatives du_p = s.derivatives(u + h, v), du_m = s.derivatives(u - h, v);
      const SurfaceDerivatives dv_p = s.derivatives(u, v + h), dv_m = s.derivatives(u, v - h);
      const double scale =
          1 + d.su.norm() + d.sv.norm() + d.suu.norm() + d.svv.norm() + d.suv.norm();
      CHECK(((du_p.s - du_m.s) / (2 * h) - d.su).norm() < 1e-6 * scale);
      CHECK(((dv_p.s - dv_m.s) / (2 * h) - d.sv).norm() < 1e-6 * scale);
      CHECK(((du_p.su - du_m.su) / (2 * h) - d.suu).norm() < 1e-5 * scale);
      CHECK(((dv_p.sv - dv_m.sv) / (2 * h) - d.svv).norm() < 1e-5 * scale);
      CHECK(((dv_p.su - dv_m.su) / (2 * h) - d.suv).norm() < 1e-5 * scale);
      CHECK(((du_p.sv - du_m.sv) / (2 * h) - d.suv).norm() < 1e-5 * scale);
    }
  }
}

TEST_CASE("Knot insertion and Bezier extraction leave the surface unchanged", "[kernel][surface]") {
  std::mt19937_64 rng(5);
  std::vector<NurbsSurface> surfaces = {analytic::torus(), analytic::sphere_octant()};
  for (int t = 0; t < 6; ++t)
    surfaces.push_back(test::random_surface(rng, 2 + t % 3, 1 + t % 4, 3, 3, t % 2 == 0, 2));
  for (const NurbsSurface& s : surfaces) {
    const double size = s.control_box().diagonal();
    const double u = test::uniform(rng, 0.05, 0.95) * (s.knots_u().back() - s.knots_u().front()) +
                     s.knots_u().front();
    const double v = test::uniform(rng, 0.05, 0.95) * (s.knots_v().back() - s.knots_v().front()) +
                     s.knots_v().front();
    const NurbsSurface su = s.insert_knot_u(u, 1);
    CHECK(su.count_u() == s.count_u() + 1);
    CHECK(max_deviation(s, su, rng) < 1e-12 * size);
    const NurbsSurface sv = s.insert_knot_v(v, s.degree_v());
    CHECK(sv.count_v() == s.count_v() + s.degree_v());
    CHECK(max_deviation(s, sv, rng) < 1e-12 * size);
    // Every Bezier patch reproduces the surface on its box.
    const std::vector<NurbsSurface> patches = s.bezier_patches();
    CHECK(static_cast<int>(patches.size()) == s.patch_count());
    double dev = 0;
    for (const NurbsSurface& b : patches) {
      CHECK(b.count_u() == b.degree_u() + 1);
      CHECK(b.count_v() == b.degree_v() + 1);
      for (int k = 0; k < 50; ++k) {
        const double a = test::uniform(rng, b.knots_u().front(), b.knots_u().back());
        const double c = test::uniform(rng, b.knots_v().front(), b.knots_v().back());
        dev = std::max(dev, (b.evaluate(a, c) - s.evaluate(a, c)).norm());
        const SurfaceDerivatives db = b.derivatives(a, c), ds = s.derivatives(a, c);
        CHECK((db.suu - ds.suu).norm() < 1e-9 * (1 + ds.suu.norm()));
      }
    }
    CHECK(dev < 1e-12 * size);
  }
}

TEST_CASE("Iso curves are exact curves of the surface", "[kernel][surface][curve]") {
  std::mt19937_64 rng(6);
  std::vector<NurbsSurface> surfaces = {analytic::torus(), analytic::sphere_octant()};
  for (int t = 0; t < 4; ++t) surfaces.push_back(test::random_surface(rng, 3, 2, 2, 3, t % 2 == 0));
  for (const NurbsSurface& s : surfaces) {
    const double size = s.control_box().diagonal();
    for (int k = 0; k < 10; ++k) {
      const double u = test::uniform(rng, s.knots_u().front(), s.knots_u().back());
      const double v = test::uniform(rng, s.knots_v().front(), s.knots_v().back());
      const NurbsCurve cu = s.iso_curve_at_u(u), cv = s.iso_curve_at_v(v);
      CHECK(cu.degree() == s.degree_v());
      CHECK(cv.degree() == s.degree_u());
      for (int j = 0; j < 20; ++j) {
        const double t = test::uniform(rng, s.knots_v().front(), s.knots_v().back());
        CHECK((cu.evaluate(t) - s.evaluate(u, t)).norm() < 1e-13 * size);
        CHECK((cu.derivatives(t).ct - s.derivatives(u, t).sv).norm() <
              1e-10 * (1 + s.derivatives(u, t).sv.norm()));
        const double r = test::uniform(rng, s.knots_u().front(), s.knots_u().back());
        CHECK((cv.evaluate(r) - s.evaluate(r, v)).norm() < 1e-13 * size);
      }
    }
  }
}

TEST_CASE("Transforms and reversal", "[kernel][surface]") {
  std::mt19937_64 rng(7);
  const NurbsSurface s = test::random_surface(rng, 3, 3, 2, 2, true);
  Mat3 a;
  a << 0, -1, 0, 1, 0, 0, 0, 0, 1;
  const Vec3 b(3, -2, 0.5);
  const NurbsSurface t = s.transformed(a, b);
  const NurbsSurface r = s.reversed_u();
  for (int k = 0; k < 100; ++k) {
    const double u = test::uniform(rng, 0, 1), v = test::uniform(rng, 0, 1);
    CHECK((t.evaluate(u, v) - (a * s.evaluate(u, v) + b)).norm() < 1e-13);
    CHECK((r.evaluate(1 - u, v) - s.evaluate(u, v)).norm() < 1e-13);
    CHECK(r.derivatives(1 - u, v).normal().dot(s.derivatives(u, v).normal()) < 0);
  }
}

TEST_CASE("NurbsCurve: circle, validation, insertion, Bezier segments", "[kernel][curve]") {
  const std::vector<Vec3> pts = {{1, 0, 0},   {1, 1, 0},  {0, 1, 0},  {-1, 1, 0}, {-1, 0, 0},
                                 {-1, -1, 0}, {0, -1, 0}, {1, -1, 0}, {1, 0, 0}};
  const std::vector<double> w = {1, 1, 2, 1, 1, 1, 2, 1, 1};
  const NurbsCurve c(2, {0, 0, 0, 1, 1, 2, 2, 3, 3, 4, 4, 4}, pts, w);
  std::mt19937_64 rng(8);
  for (int k = 0; k < 1000; ++k) {
    const double t = test::uniform(rng, 0, 4);
    const CurveDerivatives d = c.derivatives(t);
    CHECK(d.c.norm() == Approx(1.0).epsilon(1e-15));
    CHECK(std::fabs(d.c.dot(d.ct)) < 1e-13 * d.ct.norm());  // tangent orthogonal to radius
    CHECK(d.ct.x() * d.c.y() - d.ct.y() * d.c.x() < 0);     // counter-clockwise
  }
  const NurbsCurve ci = c.insert_knot(1.5, 2);
  for (const NurbsCurve& seg : ci.bezier_segments())
    for (int k = 0; k < 20; ++k) {
      const double t = test::uniform(rng, seg.front(), seg.back());
      CHECK((seg.evaluate(t) - c.evaluate(t)).norm() < 1e-14);
    }
  CHECK(ci.bezier_segments().size() == 5);
  CHECK_THROWS_AS(NurbsCurve(2, {0, 0, 0, 1, 1, 1}, {{0, 0, 0}, {1, 0, 0}}), NurbsError);
  CHECK_THROWS_AS(NurbsCurve(2, {0, 0, 0, 1, 1, 1}, {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}}, {1, 0, 1}),
                  NurbsError);
  CHECK_THROWS_AS(c.evaluate(4.5), NurbsError);
  CHECK_THROWS_AS(c.insert_knot(1.0, 1), NurbsError);  // multiplicity 2 + 1 > degree 2
}

TEST_CASE("NurbsSurface::check_parameter: the domain, finite values only", "[kernel][nurbs]") {
  const NurbsSurface s = analytic::torus(2.0, 1.0);
  CHECK_NOTHROW(s.check_parameter(s.knots_u().front(), s.knots_v().back()));
  CHECK_THROWS_AS(s.check_parameter(s.knots_u().back() + 1e-9, 0.5), NurbsError);
  CHECK_THROWS_AS(s.check_parameter(0.5, std::nan("")), NurbsError);
}

TEST_CASE("knot insertion and Bezier extraction refuse what they cannot do", "[kernel][nurbs]") {
  const KnotVector kv(2, {0, 0, 0, 0.5, 1, 1, 1});  // 4 basis functions, spans 2 and 3
  const std::vector<Arr4<double>> pts(4, Arr4<double>{1, 2, 3, 1});
  CHECK(insert_knot_once(kv, pts, 0.25).size() == 5);
  CHECK_THROWS_AS(insert_knot_once(kv, pts, 0.0), ArgumentError);  // not inside
  CHECK_THROWS_AS(insert_knot_once(kv, pts, 1.5), ArgumentError);
  const KnotVector twice(2, {0, 0, 0, 0.5, 0.5, 1, 1, 1});
  const std::vector<Arr4<double>> five(5, Arr4<double>{1, 2, 3, 1});
  CHECK_THROWS_AS(insert_knot_once(twice, five, 0.5), ArgumentError);  // multiplicity 2
  CHECK_THROWS_AS(insert_knot_once(kv, five, 0.25), ArgumentError);    // 5 points for 4
  const std::vector<Arr4<double>> three(3, Arr4<double>{1, 2, 3, 1});
  CHECK(bezier_span_points(kv, 2, three).size() == 3);
  CHECK_THROWS_AS(bezier_span_points(kv, 1, three), ArgumentError);  // an empty span
  CHECK_THROWS_AS(bezier_span_points(kv, 4, three), ArgumentError);  // past the last
  CHECK_THROWS_AS(bezier_span_points(kv, 2, pts), ArgumentError);    // 4 points, degree 2
}

TEST_CASE("Model::control_box of an empty model is an ArgumentError", "[kernel][model]") {
  Model m;
  CHECK_THROWS_AS(m.control_box(), ArgumentError);
  m.surfaces.push_back(ModelSurface{"s", analytic::plane(), false, {}, ""});
  CHECK_NOTHROW(m.control_box());
}

TEST_CASE("SurfaceBernstein: iso_span and box_bounds check their parameters", "[kernel][iso]") {
  const SurfaceBernstein sb(std::make_shared<const NurbsSurface>(analytic::torus(2.0, 1.0)));
  const double v0 = sb.breaks(Direction::V).front(), v1 = sb.breaks(Direction::V).back();
  CHECK_NOTHROW(sb.iso_span(Direction::U, v1, 0));
  CHECK_THROWS_AS(sb.iso_span(Direction::U, v1 + 1e-9, 0), ArgumentError);
  CHECK_THROWS_AS(sb.iso_span(Direction::U, std::nan(""), 0), ArgumentError);
  CHECK_THROWS_AS(sb.iso_span(Direction::U, v0, sb.spans(Direction::U)), ArgumentError);
  CHECK_NOTHROW(sb.box_bounds(0, 0, 0, 1, 0, 0.5, false));
  CHECK_THROWS_AS(sb.box_bounds(0, 0, 0.5, 0.5, 0, 1, false), ArgumentError);
  CHECK_THROWS_AS(sb.box_bounds(0, 0, 0, 1.5, 0, 1, false), ArgumentError);
  CHECK_THROWS_AS(sb.box_bounds(sb.spans(Direction::U), 0, 0, 1, 0, 1, false), ArgumentError);
}

TEST_CASE(
    "SurfaceBernstein: box_bounds of a rational patch do not widen with its distance from the "
    "origin",
    "[kernel][iso]") {
  // A torus (R = 2, r = 1: |k| <= 1 everywhere) at the origin and moved 3e4 away: the
  // curvature bounds over 16 x 16 boxes of every patch stay finite and as tight (before
  // the boxes were moved to a corner, the far copy's bounds were infinite), and the
  // position bounds hold the surface's points.
  const NurbsSurface at_origin = analytic::torus(2.0, 1.0);
  const Vec3 shift(3e4, -2e4, 1e4);
  std::vector<Vec3> moved = at_origin.points();
  for (Vec3& q : moved) q += shift;
  const NurbsSurface far(at_origin.knots_u(), at_origin.knots_v(), moved, at_origin.weights());
  const SurfaceBernstein a(std::make_shared<const NurbsSurface>(at_origin));
  const SurfaceBernstein b(std::make_shared<const NurbsSurface>(far));
  const std::vector<double>&bu = a.breaks(Direction::U), &bv = a.breaks(Direction::V);
  double worst_a = 0, worst_b = 0;
  for (int i = 0; i < a.spans(Direction::U); ++i)
    for (int j = 0; j < a.spans(Direction::V); ++j)
      for (int p = 0; p < 16; ++p)
        for (int q = 0; q < 16; ++q)
          for (bool flip : {false, true}) {
            // Depth 0: the numerators where the quotient rule is loose, no splitting.
            const BoxBounds x = a.refined_box_bounds(i, j, p / 16.0, (p + 1) / 16.0, q / 16.0,
                                                     (q + 1) / 16.0, flip, 0.1, 0);
            const BoxBounds y = b.refined_box_bounds(i, j, p / 16.0, (p + 1) / 16.0, q / 16.0,
                                                     (q + 1) / 16.0, flip, 0.1, 0);
            REQUIRE(std::isfinite(y.bend_away_max));
            worst_a = std::max(worst_a, x.bend_away_max);
            worst_b = std::max(worst_b, y.bend_away_max);
            CHECK(y.bend_away_max <= x.bend_away_max + 0.25 * std::abs(x.bend_away_max) + 1e-9);
            const double u = bu[i] + (bu[i + 1] - bu[i]) * (p + 0.5) / 16;
            const double v = bv[j] + (bv[j + 1] - bv[j]) * (q + 0.5) / 16;
            const Vec3 s = far.evaluate(u, v);
            for (int c = 0; c < 3; ++c) {
              CHECK(y.position[c].inf() <= s[c]);
              CHECK(y.position[c].sup() >= s[c]);
            }
          }
  INFO("worst bound at the origin " << worst_a << ", moved " << worst_b);
  CHECK(worst_a >= 1.0);  // bounds, so at least the tube's curvature
  CHECK(worst_b <= 1.25 * worst_a);
  CHECK(worst_a <= 5.0);  // the quotient rule's bounds here reached 23.6
}

TEST_CASE("SurfaceBernstein: refined_box_bounds split loose boxes and still bound the curvature",
          "[kernel][iso]") {
  // A thin torus tube (R = 50, r = 0.4: |k| <= 2.5): over 1/32 boxes (the planner's
  // cells) the quotient rule's bounds are infinite near the ends of a quarter-circle
  // span; from the numerators, split where still loose, they are finite and near 2.5,
  // only tighter, and they still bound the curvatures sampled in the box.
  const NurbsSurface torus = analytic::torus(50.0, 0.4);
  const SurfaceBernstein sb(std::make_shared<const NurbsSurface>(torus));
  const std::vector<double>&bu = sb.breaks(Direction::U), &bv = sb.breaks(Direction::V);
  double worst_plain = 0, worst_refined = 0;
  for (int i = 0; i < sb.spans(Direction::U); ++i)
    for (int j = 0; j < sb.spans(Direction::V); ++j)
      for (int p = 0; p < 32; ++p)
        for (int q = 0; q < 32; ++q) {
          const double s0 = p / 32.0, s1 = (p + 1) / 32.0, t0 = q / 32.0, t1 = (q + 1) / 32.0;
          const BoxBounds plain = sb.box_bounds(i, j, s0, s1, t0, t1, false);
          const BoxBounds fine = sb.refined_box_bounds(i, j, s0, s1, t0, t1, false, 0.1, 3);
          REQUIRE(std::isfinite(fine.bend_away_max));
          CHECK(fine.bend_away_max <= plain.bend_away_max);
          worst_plain = std::max(worst_plain, plain.bend_away_max);
          worst_refined = std::max(worst_refined, fine.bend_away_max);
          // Rigour: every sampled principal curvature in the box is below the bound.
          for (int x = 0; x <= 2; ++x)
            for (int y = 0; y <= 2; ++y) {
              const double u = bu[i] + (bu[i + 1] - bu[i]) * (s0 + (s1 - s0) * x / 2);
              const double v = bv[j] + (bv[j + 1] - bv[j]) * (t0 + (t1 - t0) * y / 2);
              const SurfaceDerivatives d = torus.derivatives(u, v);
              const Vec3 n = d.su.cross(d.sv).normalized();
              const double E = d.su.squaredNorm(), F = d.su.dot(d.sv), G = d.sv.squaredNorm();
              const double L = d.suu.dot(n), M = d.suv.dot(n), N = d.svv.dot(n);
              const double K = (L * N - M * M) / (E * G - F * F);
              const double H = (L * G - 2 * M * F + N * E) / (2 * (E * G - F * F));
              const double k = -H + std::sqrt(std::max(0.0, H * H - K));
              CHECK(k <= fine.bend_away_max + 1e-9);
            }
        }
  INFO("worst plain " << worst_plain << ", refined " << worst_refined);
  CHECK_FALSE(std::isfinite(worst_plain));  // the quotient rule's
  CHECK(worst_refined <= 2 * 2.5);
  CHECK_THROWS_AS(sb.refined_box_bounds(0, 0, 0, 1, 0, 1, false, -1, 3), ArgumentError);
  CHECK_THROWS_AS(sb.refined_box_bounds(0, 0, 0, 1, 0, 1, false, 0.1, 9), ArgumentError);
}

TEST_CASE("Weights scaled uniformly give the same surface: normalised on construction",
          "[kernel][surface]") {
  const NurbsSurface t = analytic::torus(3, 1);
  auto scaled = [&](double f) {
    std::vector<double> w = t.weights();
    for (double& x : w) x *= f;
    return NurbsSurface(t.knots_u(), t.knots_v(), t.points(), w);
  };
  // Ordinary weights stay as given (a circle's 1, 2 and 4).
  CHECK(scaled(1).weights() == t.weights());
  CHECK(scaled(8).weights() == scaled(8).weights());
  CHECK(scaled(8).weights()[0] == 8 * t.weights()[0]);
  // Far from 1 by a power of two: one stored form for all of them (the largest weight 1),
  // and the unscaled surface's points and derivatives bit for bit (a power of two
  // scales numerator and denominator exactly).
  const std::vector<double> far = scaled(std::ldexp(1.0, 80)).weights();
  CHECK(*std::max_element(far.begin(), far.end()) == 1);
  for (int e : {80, 200, 900, -80, -200, -900}) {
    CAPTURE(e);
    const NurbsSurface s = scaled(std::ldexp(1.0, e));
    CHECK(s.weights() == far);
    for (double u : {0.0, 0.13, 0.5, 0.77})
      for (double v : {0.0, 0.31, 0.6}) {
        CHECK(s.evaluate(u, v) == t.evaluate(u, v));
        CHECK(s.derivatives(u, v).suv == t.derivatives(u, v).suv);
      }
  }
  // By any factor far from 1: the same points to rounding, derivatives finite.
  for (double f : {1e30, 1e77, 1e150, 1e300, 1e-30, 1e-300}) {
    CAPTURE(f);
    const NurbsSurface s = scaled(f);
    double wmax = 0;
    for (double w : s.weights()) wmax = std::max(wmax, w);
    CHECK(wmax < 8);
    for (double u : {0.0, 0.13, 0.5, 0.77})
      for (double v : {0.0, 0.31, 0.6}) {
        CHECK((s.evaluate(u, v) - t.evaluate(u, v)).norm() <= 1e-14 * 4);
        const SurfaceDerivatives d = s.derivatives(u, v), e = t.derivatives(u, v);
        CHECK((d.suu - e.suu).norm() <= 1e-12 * (1 + e.suu.norm()));
      }
  }
  // Weights all equal: the polynomial surface.
  const NurbsSurface p = analytic::plane();
  const NurbsSurface q(p.knots_u(), p.knots_v(), p.points(),
                       std::vector<double>(p.points().size(), 1e200));
  CHECK(!q.rational());
  CHECK(q.weights() == p.weights());
}

TEST_CASE("model_size_problem: the toolpath stages' range of model sizes", "[kernel][model]") {
  auto model = [](double s, double offset = 0) {
    Model m;
    const std::vector<double> k = {0, 0, 1, 1};
    m.surfaces.push_back(ModelSurface{
        "s",
        NurbsSurface(1, 1, k, k,
                     {{offset, 0, 0}, {offset, s, 0}, {offset + s, 0, 0}, {offset + s, s, s}}),
        false,
        {},
        ""});
    return m;
  };
  for (const double s : {1e-29, 1e-6, 1.0, 1e6, 1e29}) {
    INFO(s);
    CHECK_FALSE(model_size_problem(model(s)));
  }
  CHECK_THAT(*model_size_problem(model(0)), Catch::Contains("0 model units across"));
  CHECK_THAT(*model_size_problem(model(1e-31)), Catch::Contains("below the 1e-30"));
  CHECK_THAT(*model_size_problem(model(2e30)), Catch::Contains("magnitude 2e+30"));
  // A small part far from the origin: its coordinates decide.
  CHECK_THAT(*model_size_problem(model(1, 5e30)), Catch::Contains("beyond the 1e+30"));
}
