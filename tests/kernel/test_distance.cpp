// nearest_segment_parameter and point_segment_distance against the closed form and dense
// sampling; lerp_in at the ends.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include <regionmill/kernel/distance.h>
#include <regionmill/kernel/parameter_interval.h>
#include <regionmill/kernel/vec.h>

using namespace regionmill;

TEST_CASE("point_segment_distance: interior projection, clamped ends, a point segment",
          "[kernel][distance]") {
  const Vec3 a(0, 0, 0), b(2, 0, 0);
  CHECK(point_segment_distance(Vec3(1, 3, 4), a, b) == 5.0);   // foot inside: |(0,3,4)|
  CHECK(point_segment_distance(Vec3(-3, 4, 0), a, b) == 5.0);  // before a: |p - a|
  CHECK(point_segment_distance(Vec3(5, 0, 4), a, b) == 5.0);   // past b: |p - b|
  CHECK(point_segment_distance(Vec3(3, 4, 0), a, a) == 5.0);   // a == b
  CHECK(point_segment_distance(Vec2(1, -2), Vec2(0, 0), Vec2(2, 0)) == 2.0);
}

TEST_CASE("nearest_segment_parameter: the foot point's parameter, clamped to [0, 1]",
          "[kernel][distance]") {
  const Vec3 a(0, 0, 0), b(2, 0, 0);
  CHECK(nearest_segment_parameter(Vec3(0.5, 3, 4), a, b) == 0.25);
  CHECK(nearest_segment_parameter(Vec3(-3, 4, 0), a, b) == 0.0);
  CHECK(nearest_segment_parameter(Vec3(5, 0, 4), a, b) == 1.0);
  CHECK(nearest_segment_parameter(Vec3(3, 4, 0), a, a) == 0.0);
  CHECK(nearest_segment_parameter(Vec2(1.5, -2), Vec2(0, 0), Vec2(2, 0)) == 0.75);
}

TEST_CASE("point_segment_distance: never above, and within sampling of, the sampled minimum",
          "[kernel][distance]") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-10, 10);
  for (int trial = 0; trial < 200; ++trial) {
    const Vec3 p(U(rng), U(rng), U(rng)), a(U(rng), U(rng), U(rng)), b(U(rng), U(rng), U(rng));
    const double d = point_segment_distance(p, a, b);
    double sampled = std::numeric_limits<double>::infinity();
    const int n = 20000;
    for (int k = 0; k <= n; ++k)
      sampled = std::min(sampled, (p - (a + (b - a) * (k / double(n)))).norm());
    // The sampled points lie on the segment: none is closer than the distance; the
    // nearest sample is at most half a step from the foot point.
    CHECK(d <= sampled + 1e-12);
    CHECK(sampled - d <= 0.5 * (b - a).norm() / n + 1e-12);
  }
}

TEST_CASE("lerp_in: the ends exactly, never outside, a + x (b - a) inside", "[kernel][lerp_in]") {
  const double a = -6.589091811, b = 1.421085e-14;
  REQUIRE(a + 1.0 * (b - a) > b);  // the rounding this guards against
  CHECK(lerp_in(a, b, 1.0) == b);
  CHECK(lerp_in(a, b, 0.0) == a);
  CHECK(lerp_in(a, b, 0.25) == a + 0.25 * (b - a));
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(-1e3, 1e3), X(0, 1);
  for (int k = 0; k < 10000; ++k) {
    double lo = U(rng), hi = U(rng);
    if (lo > hi) std::swap(lo, hi);
    const double t = lerp_in(lo, hi, X(rng));
    CHECK((t >= lo && t <= hi));
    CHECK(lerp_in(lo, hi, 1.0) == hi);
  }
}
