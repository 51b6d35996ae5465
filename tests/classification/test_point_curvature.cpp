#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include <regionmill/classification/analytic_label.h>
#include <regionmill/classification/point_curvature.h>
#include <regionmill/classification/surface_area.h>
#include <regionmill/kernel/analytic_surfaces.h>
#include <regionmill/kernel/nurbs_error.h>
#include "test_support.h"

using namespace regionmill;

namespace {

void check_bound(const Bounded& b, const Exact& e, int& checked) {
  const Exact err = CGAL::abs(Exact(b.value()) - e);
  CHECK(err <= Exact(b.error_bound()));
  ++checked;
}

}  // namespace

TEST_CASE("Static filter numerators: every error bound holds against exact arithmetic",
          "[algorithms][filter][exact]") {
  std::mt19937_64 rng(51);
  std::vector<NurbsSurface> surfaces = {analytic::torus(), analytic::sphere_octant(3.0),
                                        analytic::monkey_saddle()};
  for (int t = 0; t < 16; ++t)
    surfaces.push_back(
        test::random_surface(rng, 1 + t % 4, 1 + (t / 4) % 4, 1 + t % 3, 1 + t % 2, t % 2 == 0, 2));
  // Large translations make the magnitudes (and the bounds) large relative to the values.
  surfaces.push_back(surfaces.back().transformed(Mat3::Identity(), Vec3(1024, -2048, 4096)));
  int checked = 0;
  for (const NurbsSurface& s : surfaces) {
    for (int k = 0; k < 60; ++k) {
      const double u = test::uniform(rng, s.knots_u().front(), s.knots_u().back());
      const double v = test::uniform(rng, s.knots_v().front(), s.knots_v().back());
      FpFlagGuard guard;
      const PointNumerators<Bounded> fast = point_numerators<Bounded>(s, u, v);
      // The generic Bounded code (per-operation tracking) must hold too.
      const HomogeneousDerivatives<Bounded> gen =
          detail::homogeneous_derivatives_impl<Bounded, -1, -1>(s, u, v);
      double kv = fast.kappa.value(), km = fast.kappa.magnitude();
      FpFlagGuard::touch(kv, km);
      REQUIRE(!guard.tripped());
      const PointNumerators<Exact> e = point_numerators<Exact>(s, u, v);
      const HomogeneousDerivatives<Exact> he = homogeneous_derivatives<Exact>(s, u, v);
      for (int c = 0; c < 3; ++c) check_bound(fast.n[c], e.n[c], checked);
      check_bound(fast.L, e.L, checked);
      check_bound(fast.M, e.M, checked);
      check_bound(fast.N, e.N, checked);
      check_bound(fast.kappa, e.kappa, checked);
      for (int d = 0; d < 6; ++d)
        for (int c = 0; c < 4; ++c) check_bound(gen.h[d][c], he.h[d][c], checked);
      // The fast double path agrees with the generic double code.
      const HomogeneousDerivatives<double> hd = homogeneous_derivatives<double>(s, u, v);
      const HomogeneousDerivatives<double> hg =
          detail::homogeneous_derivatives_impl<double, -1, -1>(s, u, v);
      for (int d = 0; d < 6; ++d)
        for (int c = 0; c < 4; ++c)
          CHECK(std::fabs(hd.h[d][c] - hg.h[d][c]) <= 1e-12 * (1 + std::fabs(hg.h[d][c])) * 1e3);
    }
  }
  CHECK(checked > 30000);
}

TEST_CASE("point_numerators, quad_area and analytic_point_label check their arguments",
          "[classification][arguments]") {
  const NurbsSurface s = analytic::torus(2.0, 1.0);
  const double u1 = s.knots_u().back();
  CHECK_NOTHROW(point_numerators<double>(s, u1, 0.5));
  CHECK_THROWS_AS(point_numerators<double>(s, u1 + 1e-9, 0.5), NurbsError);
  CHECK_THROWS_AS(point_numerators<Interval>(s, 0.5, std::nan("")), NurbsError);
  const std::array<Vec2, 4> q = {Vec2(0, 0), Vec2(0.5, 0), Vec2(0.5, 0.5), Vec2(0, 0.5)};
  CHECK(quad_area(s, q) > 0);
  CHECK_THROWS_AS(quad_area(s, q, 0), ArgumentError);
  CHECK_THROWS_AS(quad_area(s, q, 9), ArgumentError);
  CHECK_THROWS_AS(quad_area(s, q, 4, 0), ArgumentError);
  std::array<Vec2, 4> bad = q;
  bad[2].x() = INFINITY;
  CHECK_THROWS_AS(quad_area(s, bad), ArgumentError);
  ParameterMap id;
  const AnalyticForm plane = AnalyticForm::plane(Frame{}, id, id);
  CHECK(analytic_point_label(plane, false, 0.5, 0.5).has_value());
  CHECK_THROWS_AS(analytic_point_label(plane, false, std::nan(""), 0.5), ArgumentError);
}
