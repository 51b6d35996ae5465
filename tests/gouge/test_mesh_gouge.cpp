// GougeClassifier: the AABB-gathered exact decision equals an exact scan over all
// primitives, including points at distance exactly r (which must be "not closer").
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include <regionmill/gouge/gouge_classifier.h>
#include "test_support.h"

using namespace regionmill;
using regionmill::test::dyadic;

namespace {

// Random segments with dyadic endpoints (6 fractional bits) in [0, 8]^3, short enough
// that the box query prunes.
std::vector<std::array<Vec3, 2>> random_segments(std::mt19937_64& rng, int n) {
  std::vector<std::array<Vec3, 2>> s;
  for (int i = 0; i < n; ++i) {
    const Vec3 a(dyadic(rng, 0, 8, 6), dyadic(rng, 0, 8, 6), dyadic(rng, 0, 8, 6));
    const Vec3 d(dyadic(rng, -0.5, 0.5, 6), dyadic(rng, -0.5, 0.5, 6), dyadic(rng, -0.5, 0.5, 6));
    s.push_back({a, a + d});  // exact: dyadic sums with few bits
  }
  return s;
}

// A point at distance exactly r from segment [a, b]: P = b + r e with e = +-axis such
// that e . (b - a) >= 0, so b is the closest point and |P - b| = r (all dyadic, exact).
Vec3 at_distance(const std::array<Vec3, 2>& s, double r) {
  const Vec3 d = s[1] - s[0];
  int k = 0;
  for (int i = 1; i < 3; ++i) {
    if (std::abs(d[i]) > std::abs(d[k])) k = i;
  }
  Vec3 p = s[1];
  p[k] += d[k] >= 0 ? r : -r;
  return p;
}

}  // namespace

TEST_CASE("Gouge: a point at distance exactly r is not closer, one ulp nearer is",
          "[algorithms][mesh][gouge]") {
  const std::array<Vec3, 2> s = {Vec3(0, 0, 0), Vec3(1, 0, 0)};
  const GougeClassifier g({s});
  CHECK_FALSE(g.closer_than(Vec3(0.5, 0.25, 0), 0.25));                 // foot inside, exactly r
  CHECK(g.closer_than(Vec3(0.5, std::nextafter(0.25, 0.0), 0), 0.25));  // one ulp nearer
  CHECK_FALSE(g.closer_than(Vec3(1.25, 0, 0), 0.25));                   // beyond the end, exactly r
  CHECK(g.closer_than(Vec3(std::nextafter(1.25, 0.0), 0, 0), 0.25));
  // r = 0.1: r^2 is not a double, yet (-0.1, 0, 0) and (0.5, 0.1, 0) are at distance exactly
  // (the double) 0.1, so the rounded r * r must not decide.
  CHECK_FALSE(g.closer_than(Vec3(-0.1, 0, 0), 0.1));
  CHECK(g.closer_than(Vec3(std::nextafter(-0.1, 0.0), 0, 0), 0.1));
  CHECK_FALSE(g.closer_than(Vec3(0.5, 0.1, 0), 0.1));
  CHECK_FALSE(g.brute_force_closer_than(Vec3(0.5, 0.1, 0), 0.1));
  CHECK(g.query(Vec3(0.5, 0.25, 0), 1.0, true).clearance == Approx(0.25));
  CHECK_THROWS_AS(g.closer_than(Vec3(0, 0, 0), -1.0), regionmill::ArgumentError);
  CHECK_THROWS_AS(g.closer_than(Vec3(NAN, 0, 0), 1.0), regionmill::ArgumentError);
}

TEST_CASE("Gouge: AABB exact queries agree with a brute-force exact scan on 1e5 points",
          "[algorithms][mesh][gouge]") {
  std::mt19937_64 rng(20261213);
  const auto segs = random_segments(rng, 400);
  const GougeClassifier g(segs);
  REQUIRE(g.segment_count() == 400);
  const double r = 0.25;  // r^2 exact
  std::vector<Vec3> pts;
  std::uniform_int_distribution<int> pick(0, 399);
  for (int i = 0; i < 100000; ++i) {
    if (i % 2 == 0) {
      pts.push_back(
          Vec3(dyadic(rng, -0.5, 8.5, 8), dyadic(rng, -0.5, 8.5, 8), dyadic(rng, -0.5, 8.5, 8)));
    } else {
      pts.push_back(at_distance(segs[static_cast<std::size_t>(pick(rng))], r));
    }
  }
  GougeClassifierOptions o;
  o.threads = 2;
  const std::vector<GougeQueryResult> batch = g.query_batch(pts, r, o);
  long disagreements = 0, closer = 0, exact_r_not_closer = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const bool brute = g.brute_force_closer_than(pts[i], r);
    if (brute != batch[i].closer || brute != g.closer_than(pts[i], r)) ++disagreements;
    closer += brute;
    if (i % 2 == 1 && !brute) ++exact_r_not_closer;
  }
  CHECK(disagreements == 0);
  // Both answers occur, and many exactly-r points were correctly "not closer".
  CHECK(closer > 1000);
  CHECK(closer < 99000);
  CHECK(exact_r_not_closer > 10000);

  // r = 0.3: r^2 is not a double; the decision must still match the exact scan.
  long d2 = 0;
  for (std::size_t i = 0; i < 20000; ++i) {
    if (g.closer_than(pts[i], 0.3) != g.brute_force_closer_than(pts[i], 0.3)) ++d2;
  }
  CHECK(d2 == 0);
}

TEST_CASE("Gouge: clearance is consistent with the exact answer, triangles in strict mode",
          "[algorithms][mesh][gouge]") {
  std::mt19937_64 rng(7);
  const auto segs = random_segments(rng, 100);
  std::vector<std::array<Vec3, 3>> tris = {{Vec3(0, 0, 10), Vec3(4, 0, 10), Vec3(0, 4, 10)}};
  const GougeClassifier g(segs, tris);
  // Above the triangle's interior at height exactly 0.5: not closer than 0.5, closer than 0.5 +
  // ulp.
  CHECK_FALSE(g.closer_than(Vec3(1, 1, 10.5), 0.5));
  CHECK(g.closer_than(Vec3(1, 1, 10.5), std::nextafter(0.5, 1.0)));
  for (int i = 0; i < 2000; ++i) {
    const Vec3 p(dyadic(rng, 0, 8, 8), dyadic(rng, 0, 8, 8), dyadic(rng, 0, 11, 8));
    const GougeQueryResult q = g.query(p, 0.5, true);
    REQUIRE(q.closer == g.brute_force_closer_than(p, 0.5));
    if (q.closer) {
      CHECK(q.clearance <= 0.5 * (1 + 1e-12));
    } else {
      CHECK(q.clearance >= 0.5 * (1 - 1e-12));
    }
  }
}
