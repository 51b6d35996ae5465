#include <catch2/catch.hpp>
#include <random>

#include <regionmill/classification/curvature_numerators.h>
#include <regionmill/classification/point_curvature.h>
#include <regionmill/kernel/analytic_surfaces.h>
#include "test_support.h"

using namespace regionmill;

namespace {

/// Random NURBS of degrees (p, q) with full-precision double points, weights and one
/// interior knot per direction: the Bezier patches have non-dyadic rational control
/// points, as CAD faces do.
NurbsSurface random_double_surface(std::mt19937_64& rng, int p, int q, bool rational) {
  auto knots = [&](int deg) {
    std::vector<double> k(static_cast<std::size_t>(deg + 1), 0.0);
    k.push_back(test::uniform(rng, 0.3, 0.7));
    k.insert(k.end(), static_cast<std::size_t>(deg + 1), 1.0);
    return k;
  };
  std::vector<double> ku = knots(p), kv = knots(q);
  std::vector<Vec3> pts;
  std::vector<double> w;
  for (int i = 0; i <= p + 1; ++i)
    for (int j = 0; j <= q + 1; ++j) {
      pts.emplace_back(i + test::uniform(rng, -0.3, 0.3), j + test::uniform(rng, -0.3, 0.3),
                       test::uniform(rng, -1, 1));
      w.push_back(rational ? test::uniform(rng, 0.5, 2) : 1.0);
    }
  return NurbsSurface(p, q, std::move(ku), std::move(kv), std::move(pts),
                      rational ? std::move(w) : std::vector<double>{});
}

void check_proportional(const Bernstein2<Exact>& scaled, const Bernstein2<Exact>& exact,
                        const Exact& factor) {
  REQUIRE(scaled.degree_u() == exact.degree_u());
  REQUIRE(scaled.degree_v() == exact.degree_v());
  for (std::size_t k = 0; k < exact.coefficients().size(); ++k)
    REQUIRE(scaled.coefficients()[k] == factor * exact.coefficients()[k]);
}

/// A generalised cylinder C(u) + f(v) d or a cone A + f(v) (C(u) - A), C and f rational
/// of degrees p and q (weights a_i b_j): developable, of any degree. Dyadic data of few
/// bits, so that the control points are exactly on the cylinder or cone.
NurbsSurface ruled_developable(std::mt19937_64& rng, int p, int q, bool cone) {
  std::vector<double> ku(static_cast<std::size_t>(p + 1), 0.0),
      kv(static_cast<std::size_t>(q + 1), 0.0);
  ku.insert(ku.end(), static_cast<std::size_t>(p + 1), 1.0);
  kv.insert(kv.end(), static_cast<std::size_t>(q + 1), 1.0);
  const Vec3 dir(test::dyadic(rng, -1, 1), test::dyadic(rng, -1, 1), 1.0);
  const Vec3 apex(test::dyadic(rng, -1, 1), test::dyadic(rng, -1, 1), -3.0);
  std::vector<Vec3> c;
  std::vector<double> a, b, f;
  for (int i = 0; i <= p; ++i) {
    c.emplace_back(i + test::dyadic(rng, -0.25, 0.25), test::dyadic(rng, -1, 1),
                   test::dyadic(rng, -0.25, 0.25));
    a.push_back(test::dyadic(rng, 0.5, 2, 6));
  }
  for (int j = 0; j <= q; ++j) {
    f.push_back((j + 1) / 16.0 + test::dyadic(rng, 0, 1.0 / 32));
    b.push_back(test::dyadic(rng, 0.5, 2, 6));
  }
  std::vector<Vec3> pts;
  std::vector<double> w;
  for (int i = 0; i <= p; ++i)
    for (int j = 0; j <= q; ++j) {
      const double fj = f[static_cast<std::size_t>(j)];
      pts.push_back(cone ? Vec3(apex + fj * (c[static_cast<std::size_t>(i)] - apex))
                         : Vec3(c[static_cast<std::size_t>(i)] + fj * dir));
      w.push_back(a[static_cast<std::size_t>(i)] * b[static_cast<std::size_t>(j)]);
    }
  return NurbsSurface(p, q, std::move(ku), std::move(kv), std::move(pts), std::move(w));
}

}  // namespace

TEST_CASE("Integer numerators are the rational ones times one positive factor each",
          "[algorithms][numerators][exact]") {
  std::mt19937_64 rng(81);
  struct Degrees {
    int p, q;
    bool rational;
  };
  for (const Degrees d :
       {Degrees{1, 1, false}, Degrees{2, 3, false}, Degrees{3, 3, false}, Degrees{1, 2, true},
        Degrees{2, 2, true}, Degrees{3, 2, true}, Degrees{4, 3, true}}) {
    const NurbsSurface s = random_double_surface(rng, d.p, d.q, d.rational);
    for (int a = 0; a < 2; ++a)
      for (int b = 0; b < 2; ++b) {
        const BezierPatch<Exact> patch = extract_bezier_patch<Exact>(s, a, b);
        const CurvatureNumerators<Exact> old = curvature_numerators(patch);
        const ScaledCurvatureNumerators e = scaled_curvature_numerators(patch);
        for (int c = 0; c < 3; ++c) {
          CHECK(e.factor.n[c] > 0);
          check_proportional(e.poly.n[c], old.n[c], e.factor.n[c]);
        }
        CHECK(e.factor.L > 0);
        CHECK(e.factor.M > 0);
        CHECK(e.factor.N > 0);
        CHECK(e.factor.kappa > 0);
        check_proportional(e.poly.L, old.L, e.factor.L);
        check_proportional(e.poly.M, old.M, e.factor.M);
        check_proportional(e.poly.N, old.N, e.factor.N);
        check_proportional(e.poly.kappa, old.kappa, e.factor.kappa);
        // Signs coefficient by coefficient, and every coefficient below 2 in magnitude.
        for (std::size_t k = 0; k < old.kappa.coefficients().size(); ++k) {
          CHECK(CGAL::sign(e.poly.kappa.coefficients()[k]) ==
                CGAL::sign(old.kappa.coefficients()[k]));
          CHECK(CGAL::abs(e.poly.kappa.coefficients()[k]) < 2);
        }
      }
  }
}

TEST_CASE(
    "Integer numerators of degree (6, 10) rational patches equal the pointwise exact "
    "numerators times their factors",
    "[algorithms][numerators][exact]") {
  // The rational path costs seconds here; the pointwise numerators are the independent truth.
  std::mt19937_64 rng(82);
  for (const auto& [p, q] : {std::pair{6, 10}, std::pair{6, 3}, std::pair{6, 8}}) {
    const NurbsSurface s = random_double_surface(rng, p, q, true);
    const PatchCurvature pc(s, 1, 0);
    const ScaledCurvatureNumerators& e = pc.exact_scaled();
    CHECK(e.poly.kappa.degree_u() == 8 * p - 4);
    CHECK(e.poly.kappa.degree_v() == 8 * q - 4);
    const Exact du = Exact(pc.u1()) - Exact(pc.u0()), dv = Exact(pc.v1()) - Exact(pc.v0());
    for (int k = 0; k < 3; ++k) {
      const double u = test::uniform(rng, pc.u0(), pc.u1()),
                   v = test::uniform(rng, pc.v0(), pc.v1());
      const Exact ls = (Exact(u) - Exact(pc.u0())) / du, lt = (Exact(v) - Exact(pc.v0())) / dv;
      const PointNumerators<Exact> pn = point_numerators<Exact>(s, u, v);
      const Exact dudv = du * dv;
      CHECK(e.poly.L.evaluate(ls, lt) == e.factor.L * du * du * dudv * pn.L);
      CHECK(e.poly.M.evaluate(ls, lt) == e.factor.M * dudv * dudv * pn.M);
      CHECK(e.poly.kappa.evaluate(ls, lt) ==
            e.factor.kappa * (dudv * dudv) * (dudv * dudv) * pn.kappa);
    }
  }
}

TEST_CASE("Developable patches of high degree have kappa identically zero in integers",
          "[algorithms][numerators][exact]") {
  std::mt19937_64 rng(83);
  for (const bool cone : {false, true})
    for (const auto& [p, q] : {std::pair{2, 1}, std::pair{3, 4}, std::pair{6, 10}}) {
      const NurbsSurface s = ruled_developable(rng, p, q, cone);
      const PatchCurvature pc(s, 0, 0);
      CHECK(pc.exact().kappa.coefficient_sign() == CoefficientSign::Zero);
      CHECK(pc.exact().L.coefficient_sign() != CoefficientSign::Zero);
      CHECK(pc.shape() == PatchShape::Developable);
      // The same surface with one control point moved off the ruling is not developable.
      std::vector<Vec3> pts = s.points();
      pts[static_cast<std::size_t>(q + 2)].z() += 1.0 / 64;
      const NurbsSurface bent(p, q, s.knots_u().knots(), s.knots_v().knots(), pts, s.weights());
      CHECK(PatchCurvature(bent, 0, 0).shape() == PatchShape::Generic);
    }
  CHECK(PatchCurvature(analytic::cylinder(1.5, 2.0), 1, 0).exact().kappa.coefficient_sign() ==
        CoefficientSign::Zero);
  CHECK(PatchCurvature(analytic::extrusion({0, 1, 2, 3}, {0, 1, 2}, {0, 1, -1, 0.5}), 0, 0)
            .exact()
            .kappa.coefficient_sign() == CoefficientSign::Zero);
  CHECK(PatchCurvature(analytic::plane(), 0, 0).shape() == PatchShape::Flat);
}
