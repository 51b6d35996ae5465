#include <catch2/catch.hpp>
#include <cmath>
#include <map>
#include <random>

#include <regionmill/classification/point_classifier.h>
#include <regionmill/classification/point_curvature.h>
#include <regionmill/kernel/analytic_surfaces.h>
#include <regionmill/kernel/nurbs_error.h>
#include "test_support.h"

using namespace regionmill;

namespace {

/// Ground truth computed directly in exact rational arithmetic (no filter stages).
SurfaceLabel exact_truth(PointClassifier& shapes, const NurbsSurface& s, double u, double v,
                         bool flip) {
  const PointNumerators<Exact> pn = point_numerators<Exact>(s, u, v);
  if (CGAL::sign(pn.n[0]) == 0 && CGAL::sign(pn.n[1]) == 0 && CGAL::sign(pn.n[2]) == 0)
    return SurfaceLabel::Degenerate;
  const int k = CGAL::sign(pn.kappa);
  if (k < 0) return SurfaceLabel::Saddle;
  if (k > 0) return ((CGAL::sign(pn.L) < 0) != flip) ? SurfaceLabel::Convex : SurfaceLabel::Concave;
  int a = 0, b = 0;
  const auto bu = s.knots_u().breakpoints(), bv = s.knots_v().breakpoints();
  const double us = s.knots_u()[s.knots_u().find_span(u)],
               vs = s.knots_v()[s.knots_v().find_span(v)];
  a = static_cast<int>(std::find(bu.begin(), bu.end(), us) - bu.begin());
  b = static_cast<int>(std::find(bv.begin(), bv.end(), vs) - bv.begin());
  switch (shapes.patch_shape(a, b)) {
    case PatchShape::Developable:
      return SurfaceLabel::Developable;
    case PatchShape::Flat:
      return SurfaceLabel::Flat;
    case PatchShape::Generic:
      break;
  }
  return SurfaceLabel::Parabolic;
}

struct Sample {
  double u, v;
};

/// Points near the parabolic set of s: bisect the sign of double kappa along u
/// between grid points of opposite sign, then step a few ulps around the root.
std::vector<Sample> near_parabolic(const NurbsSurface& s, std::mt19937_64& rng, int want) {
  std::vector<Sample> out;
  const double u0 = s.knots_u().front(), u1 = s.knots_u().back();
  for (int tries = 0; tries < 400 && static_cast<int>(out.size()) < want; ++tries) {
    const double v = test::uniform(rng, s.knots_v().front(), s.knots_v().back());
    const int n = 32;
    double prev_u = u0, prev_k = point_numerators<double>(s, u0, v).kappa;
    for (int i = 1; i <= n; ++i) {
      const double u = u0 + (u1 - u0) * i / n;
      const double k = point_numerators<double>(s, u, v).kappa;
      if ((k > 0) != (prev_k > 0) && k != 0 && prev_k != 0) {
        double lo = prev_u, hi = u, klo = prev_k;
        for (int it = 0; it < 200 && lo < hi; ++it) {
          const double mid = 0.5 * (lo + hi);
          if (mid == lo || mid == hi) break;
          const double km = point_numerators<double>(s, mid, v).kappa;
          if ((km > 0) == (klo > 0))
            lo = mid, klo = km;
          else
            hi = mid;
        }
        double x = lo;
        for (int d = 0; d < 4; ++d) x = std::nextafter(x, u0);
        for (int d = 0; d < 9; ++d, x = std::nextafter(x, u1)) out.push_back({x, v});
        const double off[] = {1e-12, -1e-12, 1e-14, -1e-14};
        for (double o : off)
          if (lo + o > u0 && lo + o < u1) out.push_back({lo + o, v});
      }
      prev_u = u;
      prev_k = k;
    }
  }
  return out;
}

struct Tally {
  int points = 0, mismatches = 0;
  std::map<SurfaceLabel, int> labels;
};

/// The options of the classifiers under test and what they counted.
struct Run {
  PointClassifierOptions options;
  SignStats stats;
  PointClassifierStats cache;
  PointClassifierStats kappa;  ///< of the kappa_sign classifiers
};

Sign kappa_sign_of(SurfaceLabel l) {
  switch (l) {
    case SurfaceLabel::Convex:
    case SurfaceLabel::Concave:
      return Sign::Positive;
    case SurfaceLabel::Saddle:
      return Sign::Negative;
    default:
      return Sign::Zero;
  }
}

void check_surface(const NurbsSurface& s, const std::vector<Sample>& pts, bool flip, Tally& tally,
                   Run& run) {
  PointClassifier c(s, flip, run.options);
  PointClassifier k(s, flip, run.options);     // kappa_sign alone: its own tree state
  PointClassifier bare(s, flip, run.options);  // label() alone (no K evaluated)
  PointClassifier shapes(s, flip);
  for (const Sample& p : pts) {
    const PointLabel l = c.classify(p.u, p.v);
    const Sign ks = k.kappa_sign(p.u, p.v).sign;
    const CertifiedLabel bl = bare.label(p.u, p.v);
    const SurfaceLabel t = exact_truth(shapes, s, p.u, p.v, flip);
    ++tally.points;
    ++tally.labels[t];
    // The same queries in the same order: label() takes classify()'s path, certificate too.
    if (l.label != t || ks != kappa_sign_of(t) || bl.label != t ||
        bl.certificate != l.certificate) {
      ++tally.mismatches;
      UNSCOPED_INFO("u=" << p.u << " v=" << p.v << " got " << to_string(l.label) << " truth "
                         << to_string(t));
    }
  }
  run.stats += c.stats();
  const PointClassifierStats& cs = c.cache_stats();
  run.cache.tree_cells += cs.tree_cells;
  run.cache.zero_patches += cs.zero_patches;
  run.cache.pointwise += cs.pointwise;
  run.cache.trees += cs.trees;
  const PointClassifierStats& ks = k.cache_stats();
  run.kappa.pointwise_tight += ks.pointwise_tight;
  run.kappa.pointwise_exact += ks.pointwise_exact;
  run.kappa.patch_exact_proofs += ks.patch_exact_proofs;
}

std::vector<Sample> random_points(const NurbsSurface& s, std::mt19937_64& rng, int n) {
  std::vector<Sample> out;
  for (int k = 0; k < n; ++k)
    out.push_back({test::uniform(rng, s.knots_u().front(), s.knots_u().back()),
                   test::uniform(rng, s.knots_v().front(), s.knots_v().back())});
  return out;
}

/// Classifies >= 1e4 points on random, analytic and developable surfaces, including points
/// a few ulps from their parabolic sets, and compares with the exact truth.
void ground_truth_run(Tally& tally, Run& stats) {
  std::mt19937_64 rng(41);
  // Random polynomial and rational surfaces: random points plus points near their parabolic sets.
  for (int t = 0; t < 12; ++t) {
    const NurbsSurface s = test::random_surface(rng, 2 + t % 3, 2 + (t / 3) % 3, 1 + t % 2,
                                                1 + t % 3, t % 3 == 2, 1 + t % 2);
    check_surface(s, random_points(s, rng, 500), false, tally, stats);
    check_surface(s, near_parabolic(s, rng, 150), t % 2 == 1, tally, stats);
    // Points on dyadic lines of the parameter domain: on the sign trees' cell boundaries,
    // where a point's enclosure meets two cells.
    std::vector<Sample> dyadic;
    const double u0 = s.knots_u().front(), u1 = s.knots_u().back(), v0 = s.knots_v().front(),
                 v1 = s.knots_v().back();
    for (int i = 0; i <= 16; ++i)
      for (int j = 0; j <= 16; ++j)
        dyadic.push_back({u0 + (u1 - u0) * i / 16, v0 + (v1 - v0) * j / 16});
    check_surface(s, dyadic, false, tally, stats);
  }
  // Torus: parabolic circles on the v knots 1 and 3 (kappa = 0 exactly there) and just beside them.
  const NurbsSurface torus = analytic::torus();
  std::vector<Sample> tp = random_points(torus, rng, 1000);
  for (int k = 0; k < 200; ++k) {
    const double u = test::uniform(rng, 0, 4);
    const double offs[] = {0.0, 1e-12, -1e-12, 0x1p-52, -0x1p-52, 1e-15, -1e-15};
    for (double o : offs) {
      tp.push_back({u, 1.0 + o});
      tp.push_back({u, 3.0 + o});
    }
  }
  check_surface(torus, tp, false, tally, stats);
  // Sphere with its collapsed pole edge u = 1 (n = 0 exactly), cylinder (developable), plane
  // (flat).
  const NurbsSurface sphere = analytic::sphere_octant(2.0);
  std::vector<Sample> sp = random_points(sphere, rng, 500);
  for (int k = 0; k < 50; ++k) sp.push_back({test::uniform(rng, 0, 1), 1.0});
  check_surface(sphere, sp, false, tally, stats);
  check_surface(analytic::cylinder(), random_points(analytic::cylinder(), rng, 300), false, tally,
                stats);
  check_surface(analytic::plane(), random_points(analytic::plane(), rng, 300), false, tally, stats);
  // Exactly developable extrusions (kappa == 0 identically) of several degrees.
  for (int t = 0; t < 5; ++t) {
    std::vector<double> a, b, c;
    for (int i = 0; i <= 2 + t % 3; ++i) {
      a.push_back(i + test::dyadic(rng, -0.3, 0.3));
      c.push_back(test::dyadic(rng, -1, 1));
    }
    for (int j = 0; j <= 1 + t % 2; ++j) b.push_back(j + test::dyadic(rng, -0.3, 0.3));
    const NurbsSurface e = analytic::extrusion(a, b, c);
    check_surface(e, random_points(e, rng, 300), false, tally, stats);
  }
  // Monge patch z = x^3 + y^2 on [-1,1]^2 (K has the sign of x): the line x = 0 is parabolic.
  {
    const double x[4] = {-1, -1.0 / 3, 1.0 / 3,
                         1};  // not dyadic: the patch is what the doubles say
    const double x3[4] = {-1, 1, -1, 1}, y2[4] = {1, -1.0 / 3, -1.0 / 3, 1};
    std::vector<Vec3> pts;
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) pts.emplace_back(x[i], x[j], x3[i] + y2[j]);
    const NurbsSurface m(3, 3, {0, 0, 0, 0, 1, 1, 1, 1}, {0, 0, 0, 0, 1, 1, 1, 1}, pts);
    std::vector<Sample> mp = random_points(m, rng, 300);
    for (int k = 0; k < 100; ++k) {
      const double v = test::uniform(rng, 0, 1);
      for (double o : {0.0, 1e-12, -1e-12, 0x1p-53, -0x1p-53}) mp.push_back({0.5 + o, v});
    }
    check_surface(m, mp, false, tally, stats);
  }
}

}  // namespace

TEST_CASE(
    "Certified labels equal the exact-rational ground truth (>= 1e4 points, incl. near-parabolic)",
    "[algorithms][classify][exact]") {
  Tally tally;
  Run run;
  SECTION("pointwise stages only") {
    run.options.tree_after = -1;
    ground_truth_run(tally, run);
    const SignStats& stats = run.stats;
    INFO("points " << tally.points << " mismatches " << tally.mismatches << " static "
                   << stats.static_filter << " interval " << stats.interval << " exact "
                   << stats.exact);
    CHECK(tally.points >= 10000);
    CHECK(tally.mismatches == 0);
    // Every stage and every label occurred, so none of the paths went untested.
    CHECK(stats.static_filter > 5000);
    CHECK(stats.interval > 0);
    CHECK(stats.exact > 100);
    CHECK(run.cache.tree_cells + run.cache.zero_patches == 0);
  }
  SECTION("sign trees from the first query") {
    run.options.tree_after = 0;
    ground_truth_run(tally, run);
    INFO("points " << tally.points << " mismatches " << tally.mismatches << " tree cells "
                   << run.cache.tree_cells << " zero patches " << run.cache.zero_patches
                   << " pointwise " << run.cache.pointwise << " kappa_sign: tight "
                   << run.kappa.pointwise_tight << " exact " << run.kappa.pointwise_exact
                   << " exact patches " << run.kappa.patch_exact_proofs);
    CHECK(tally.points >= 10000);
    CHECK(tally.mismatches == 0);
    // Most points are answered by a tree cell, the near-parabolic ones pointwise.
    CHECK(run.cache.tree_cells > 5000);
    CHECK(run.cache.zero_patches > 500);
    CHECK(run.cache.pointwise > 500);
    // Points next to K = 0 the tree left open: some decided by the patch's exact
    // coefficients in intervals (tight trees), the nearest by exact arithmetic.
    CHECK(run.kappa.pointwise_tight > 100);
    CHECK(run.kappa.pointwise_exact > 100);
  }
  SECTION("shallow trees after a few queries") {
    run.options.tree_after = 5;
    run.options.tree_depth = 2;
    ground_truth_run(tally, run);
    CHECK(tally.mismatches == 0);
    CHECK(run.cache.tree_cells > 1000);
  }
  for (SurfaceLabel l :
       {SurfaceLabel::Convex, SurfaceLabel::Concave, SurfaceLabel::Saddle, SurfaceLabel::Parabolic,
        SurfaceLabel::Developable, SurfaceLabel::Flat, SurfaceLabel::Degenerate})
    CHECK(tally.labels[l] > 0);
}

TEST_CASE(
    "Analytic labels: sphere convex, flipped concave, saddle, developable, flat, monkey saddle",
    "[algorithms][classify]") {
  std::mt19937_64 rng(42);
  PointClassifier sphere(analytic::sphere_octant(1.0)), inner(analytic::sphere_octant(1.0), true);
  PointClassifier saddle(analytic::saddle()), cyl(analytic::cylinder()), plane(analytic::plane());
  PointClassifier torus(analytic::torus(2.0, 1.0)), monkey(analytic::monkey_saddle());
  for (int k = 0; k < 500; ++k) {
    const double a = test::uniform(rng, 0, 1), b = test::uniform(rng, 0, 0.999);
    const PointLabel ls = sphere.classify(a, b);
    CHECK(ls.label == SurfaceLabel::Convex);
    // K from double numerators: relative error grows like 1/|n|^4 toward the collapsed pole.
    CHECK(ls.K == Approx(1.0).epsilon(b < 0.9 ? 1e-12 : 1e-9));
    CHECK(inner.classify(a, b).label == SurfaceLabel::Concave);
    CHECK(saddle.classify(a, b).label == SurfaceLabel::Saddle);
    CHECK(cyl.classify(4 * a, b).label == SurfaceLabel::Developable);
    CHECK(plane.classify(a, b).label == SurfaceLabel::Flat);
    // Torus: outer half (tube angle in (-90, 90) deg, v in (3, 4) or (0, 1)) convex, inner half
    // saddle.
    const double v = 4 * b;
    const SurfaceLabel lt = torus.classify(4 * a, v).label;
    if ((v > 0 && v < 1) || (v > 3 && v < 4)) CHECK(lt == SurfaceLabel::Convex);
    if (v > 1 && v < 3) CHECK(lt == SurfaceLabel::Saddle);
  }
  CHECK(sphere.classify(0.3, 1.0).label == SurfaceLabel::Degenerate);
  CHECK(torus.classify(0.7, 1.0).label == SurfaceLabel::Parabolic);
  CHECK(torus.classify(0.7, 1.0).certificate == Certificate::Exact);
  CHECK(monkey.classify(0.5, 0.5).label == SurfaceLabel::Parabolic);  // the isolated flat point
  CHECK(monkey.classify(0.5, 0.7).label == SurfaceLabel::Saddle);
  CHECK_THROWS_AS(sphere.classify(1.5, 0.5), NurbsError);
  CHECK_THROWS_AS(sphere.classify(std::nan(""), 0.5), NurbsError);
}

TEST_CASE("Labels are invariant under exact translations, signed permutations and 2^k scalings",
          "[algorithms][classify][invariance]") {
  std::mt19937_64 rng(43);
  for (int t = 0; t < 6; ++t) {
    const NurbsSurface s = test::random_surface(rng, 3, 3 - t % 2, 2, 2, t % 2 == 1);
    std::vector<Sample> pts = random_points(s, rng, 300);
    const std::vector<Sample> near = near_parabolic(s, rng, 60);
    pts.insert(pts.end(), near.begin(), near.end());
    PointClassifier base(s);
    std::vector<SurfaceLabel> ref;
    for (const Sample& p : pts) ref.push_back(base.classify(p.u, p.v).label);
    std::vector<NurbsSurface> variants;
    variants.push_back(s.transformed(Mat3::Identity(), Vec3(3, -5, 7)));  // dyadic data: exact
    Mat3 perm;
    perm << 0, 0, -1, 1, 0, 0, 0, -1, 0;  // det +1: a rotation, exact on any data
    variants.push_back(s.transformed(perm, Vec3::Zero()));
    for (int e : {-20, -7, 9, 20})
      variants.push_back(s.transformed(std::ldexp(1.0, e) * Mat3::Identity(), Vec3::Zero()));
    for (const NurbsSurface& v : variants) {
      PointClassifier c(v);
      int mismatches = 0;
      for (std::size_t k = 0; k < pts.size(); ++k)
        mismatches += c.classify(pts[k].u, pts[k].v).label != ref[k];
      CHECK(mismatches == 0);
    }
    // flip_normal swaps convex and concave and nothing else.
    PointClassifier flipped(s, true);
    for (std::size_t k = 0; k < pts.size(); ++k) {
      const SurfaceLabel f = flipped.classify(pts[k].u, pts[k].v).label;
      const SurfaceLabel expect = ref[k] == SurfaceLabel::Convex    ? SurfaceLabel::Concave
                                  : ref[k] == SurfaceLabel::Concave ? SurfaceLabel::Convex
                                                                    : ref[k];
      CHECK(f == expect);
    }
  }
}

TEST_CASE("A rounded rotation keeps every label whose K is not tiny",
          "[algorithms][classify][invariance]") {
  std::mt19937_64 rng(44);
  Mat3 rot;  // rotation by atan(4/3) about z, entries rounded
  rot << 0.6, -0.8, 0, 0.8, 0.6, 0, 0, 0, 1;
  for (int t = 0; t < 4; ++t) {
    const NurbsSurface s = test::random_surface(rng, 3, 3, 2, 1, t % 2 == 0);
    const NurbsSurface r = s.transformed(rot, Vec3(0.1, 0.2, 0.3));
    PointClassifier a(s), b(r);
    const double L = s.control_box().diagonal();
    int compared = 0;
    for (const Sample& p : random_points(s, rng, 500)) {
      const PointLabel la = a.classify(p.u, p.v);
      if (!(std::fabs(la.K) * L * L > 1e-6)) continue;
      ++compared;
      CHECK(b.classify(p.u, p.v).label == la.label);
    }
    CHECK(compared > 400);
  }
}
