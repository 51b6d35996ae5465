#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include <regionmill/classification/curvature_numerators.h>
#include <regionmill/classification/point_curvature.h>
#include <regionmill/kernel/analytic_surfaces.h>
#include "test_support.h"

using namespace regionmill;

namespace {

std::vector<NurbsSurface> all_surfaces(std::mt19937_64& rng) {
  std::vector<NurbsSurface> s = {analytic::sphere_octant(2.0), analytic::torus(2.0, 1.0),
                                 analytic::cylinder(),         analytic::saddle(),
                                 analytic::monkey_saddle(),    analytic::plane()};
  s.push_back(test::random_surface(rng, 3, 3, 2, 2, false));
  s.push_back(test::random_surface(rng, 3, 2, 2, 1, true));
  s.push_back(test::random_surface(rng, 2, 4, 1, 2, false, 2));
  s.push_back(test::random_surface(rng, 1, 3, 2, 1, true));
  return s;
}

Exact pow4(const Exact& x) {
  return (x * x) * (x * x);
}

}  // namespace

TEST_CASE("Symbolic patch numerators equal the pointwise ones exactly (scaled to the patch)",
          "[algorithms][numerators][exact]") {
  std::mt19937_64 rng(31);
  for (const NurbsSurface& s : all_surfaces(rng)) {
    const int na = s.knots_u().span_count(), nb = s.knots_v().span_count();
    for (int a = 0; a < na; ++a)
      for (int b = 0; b < nb; ++b) {
        const PatchCurvature pc(s, a, b);
        const CurvatureNumerators<Exact>& e = pc.exact();
        const ScaledCurvatureNumerators::Factors& f = pc.exact_scaled().factor;
        if (s.degree_u() < 2 || s.degree_v() < 2) {
          // A zero second derivative keeps degree 0 instead of -1: degrees are only upper bounds
          // here.
        } else if (!s.rational()) {
          CHECK(e.kappa.degree_u() == 6 * s.degree_u() - 4);
          CHECK(e.kappa.degree_v() == 6 * s.degree_v() - 4);
        } else {
          CHECK(e.kappa.degree_u() == 8 * s.degree_u() - 4);
          CHECK(e.kappa.degree_v() == 8 * s.degree_v() - 4);
        }
        const Exact du = Exact(pc.u1()) - Exact(pc.u0()), dv = Exact(pc.v1()) - Exact(pc.v0());
        for (int k = 0; k < 3; ++k) {
          const double u = test::uniform(rng, pc.u0(), pc.u1()),
                       v = test::uniform(rng, pc.v0(), pc.v1());
          const Exact ls = (Exact(u) - Exact(pc.u0())) / du, lt = (Exact(v) - Exact(pc.v0())) / dv;
          const PointNumerators<Exact> pn = point_numerators<Exact>(s, u, v);
          // Chain rule: d/ds = du d/du, so n scales by du dv, L by du^3 dv, M by du^2 dv^2,
          // N by du dv^3 and kappa by (du dv)^4.
          // exact() holds each polynomial times its positive factor.
          for (int c = 0; c < 3; ++c) CHECK(e.n[c].evaluate(ls, lt) == f.n[c] * du * dv * pn.n[c]);
          CHECK(e.L.evaluate(ls, lt) == f.L * du * du * du * dv * pn.L);
          CHECK(e.M.evaluate(ls, lt) == f.M * du * du * dv * dv * pn.M);
          CHECK(e.N.evaluate(ls, lt) == f.N * du * dv * dv * dv * pn.N);
          CHECK(e.kappa.evaluate(ls, lt) == f.kappa * pow4(du * dv) * pn.kappa);
          CHECK(f.kappa > 0);
          CHECK(f.L > 0);
          // The interval enclosure contains the exact value.
          [[maybe_unused]] RoundingGuard<Interval> guard;
          const Interval ki = pc.enclosure().kappa.evaluate(Interval(CGAL::to_interval(ls)),
                                                            Interval(CGAL::to_interval(lt)));
          const Exact kappa = e.kappa.evaluate(ls, lt) / f.kappa;
          CHECK(Exact(ki.inf()) <= kappa);
          CHECK(kappa <= Exact(ki.sup()));
        }
      }
  }
}

TEST_CASE("Homogeneous numerators are w^4 times the Cartesian second fundamental form",
          "[algorithms][numerators]") {
  std::mt19937_64 rng(32);
  for (const NurbsSurface& s : all_surfaces(rng)) {
    for (int k = 0; k < 200; ++k) {
      const double u = test::uniform(rng, s.knots_u().front(), s.knots_u().back());
      const double v = test::uniform(rng, s.knots_v().front(), s.knots_v().back());
      const SurfaceDerivatives d = s.derivatives(u, v);
      const Vec3 n = d.normal();
      if (n.norm() < 1e-6) continue;
      const PointNumerators<double> pn = point_numerators<double>(s, u, v);
      const double w = pn.w, w3 = w * w * w, w4 = w3 * w;
      const double scale = n.norm() * (d.suu.norm() + d.suv.norm() + d.svv.norm() + 1);
      CHECK((Vec3(pn.n[0], pn.n[1], pn.n[2]) / w3 - n).norm() < 1e-12 * (1 + n.norm()));
      CHECK(std::fabs(pn.L / w4 - d.suu.dot(n)) < 1e-11 * scale);
      CHECK(std::fabs(pn.M / w4 - d.suv.dot(n)) < 1e-11 * scale);
      CHECK(std::fabs(pn.N / w4 - d.svv.dot(n)) < 1e-11 * scale);
    }
  }
}

TEST_CASE("Gaussian curvature of sphere, cylinder and torus matches the analytic values",
          "[algorithms][numerators]") {
  std::mt19937_64 rng(33);
  const double R = 2.0, r = 1.0;
  const NurbsSurface sphere = analytic::sphere_octant(3.0), torus = analytic::torus(R, r),
                     cyl = analytic::cylinder(1.5, 1);
  for (int k = 0; k < 2000; ++k) {
    const double a = test::uniform(rng, 0, 0.98), b = test::uniform(rng, 0, 1);
    CHECK(gaussian_curvature(point_numerators<double>(sphere, b, a)) ==
          Approx(1.0 / 9.0).epsilon(1e-12));
    CHECK(std::fabs(gaussian_curvature(point_numerators<double>(cyl, 4 * a, b))) < 1e-14);
    const double u = 4 * test::uniform(rng, 0, 1), v = 4 * test::uniform(rng, 0, 1);
    const Vec3 p = torus.evaluate(u, v);
    const double cos_t = (std::hypot(p.x(), p.y()) - R) / r;
    CHECK(gaussian_curvature(point_numerators<double>(torus, u, v)) ==
          Approx(cos_t / (r * (R + r * cos_t))).margin(1e-12));
    // The same K from the symbolic patch polynomials (double evaluation of the enclosure
    // midpoints).
  }
  // Symbolic K on a torus patch: kappa w^4 / |n|^4 with local (s, t).
  const PatchCurvature pc(torus, 1, 2);
  for (int k = 0; k < 50; ++k) {
    const double s = test::uniform(rng, 0, 1), t = test::uniform(rng, 0, 1);
    const double u = pc.u0() + s * (pc.u1() - pc.u0()), v = pc.v0() + t * (pc.v1() - pc.v0());
    const PointNumerators<double> pn = point_numerators<double>(torus, u, v);
    const Vec3 p = torus.evaluate(u, v);
    const double cos_t = (std::hypot(p.x(), p.y()) - R) / r;
    const auto& e = pc.enclosure();
    const double kap = CGAL::to_double(e.kappa.evaluate(Interval(s), Interval(t)));
    double nn = 0;
    for (int c = 0; c < 3; ++c)
      nn += std::pow(CGAL::to_double(e.n[c].evaluate(Interval(s), Interval(t))), 2);
    const double K = kap * std::pow(pn.w, 4) / (nn * nn);
    CHECK(K == Approx(cos_t / (r * (R + r * cos_t))).margin(1e-10));
  }
}

TEST_CASE("Exactly developable and flat patches are recognised exactly",
          "[algorithms][numerators][exact]") {
  std::mt19937_64 rng(34);
  for (int t = 0; t < 10; ++t) {
    std::vector<double> a, b, c;
    for (int i = 0; i < 4; ++i) {
      a.push_back(i + test::dyadic(rng, -0.4, 0.4));
      c.push_back(test::dyadic(rng, -1, 1));
    }
    for (int j = 0; j < 3 + t % 3; ++j) b.push_back(j + test::dyadic(rng, -0.4, 0.4));
    const NurbsSurface e = analytic::extrusion(a, b, c);
    CHECK(PatchCurvature(e, 0, 0).shape() == PatchShape::Developable);
  }
  CHECK(PatchCurvature(analytic::plane(), 0, 0).shape() == PatchShape::Flat);
  CHECK(PatchCurvature(analytic::cylinder(), 2, 0).shape() == PatchShape::Developable);
  CHECK(PatchCurvature(analytic::saddle(), 0, 0).shape() == PatchShape::Generic);
  CHECK(PatchCurvature(analytic::torus(), 0, 0).shape() == PatchShape::Generic);
  // An epsilon-perturbed extrusion is not developable.
  NurbsSurface e = analytic::extrusion({0, 1, 2, 3}, {0, 1, 2}, {0, 1, -1, 0.5});
  std::vector<Vec3> p = e.points();
  p[5].z() += std::ldexp(1.0, -40);
  const NurbsSurface ep(3, 2, e.knots_u().knots(), e.knots_v().knots(), p);
  CHECK(PatchCurvature(ep, 0, 0).shape() == PatchShape::Generic);
}
