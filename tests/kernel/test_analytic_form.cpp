// AnalyticForm (kernel/analytic_form.h) and the rigorous enclosures of ParameterMap:
// validation, the closed forms, the torus's parabolic circles against cos b = 0 and
// the sign of its K against the closed form K = cos b / (r (R + r cos b)).
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <random>

#include <regionmill/kernel/analytic_form.h>
#include <regionmill/kernel/error.h>
#include <regionmill/kernel/parameter_map.h>

using namespace regionmill;

namespace {

const double kPi = std::acos(-1.0);

/// An angle map with `spans` equal spans from a to b (GeomConvert's knots).
ParameterMap angle_map(double a, double b, int spans) {
  ParameterMap m;
  for (int i = 0; i <= spans; ++i) m.breaks.push_back(a + (b - a) * i / spans);
  m.breaks.back() = b;
  m.occt_lo = m.domain_lo = a;
  m.occt_hi = m.domain_hi = b;
  return m;
}

ParameterMap identity_map(double a, double b) {
  ParameterMap m;
  m.occt_lo = m.domain_lo = a;
  m.occt_hi = m.domain_hi = b;
  return m;
}

/// A right-handed frame, rotated about z by `t` and displaced.
Frame frame(double t, bool right_handed = true) {
  Frame f;
  f.origin = Vec3(1.5, -2, 0.25);
  f.x = Vec3(std::cos(t), std::sin(t), 0);
  f.y = Vec3(-std::sin(t), std::cos(t), 0);
  f.z = right_handed ? Vec3(0, 0, 1) : Vec3(0, 0, -1);
  return f;
}

}  // namespace

TEST_CASE("analytic form: construction validates the definition", "[kernel][analytic]") {
  const ParameterMap a = angle_map(0, 2 * kPi, 4), id = identity_map(0, 1);
  CHECK_NOTHROW(AnalyticForm::torus(frame(0.3), 10, 3, a, a));
  CHECK_THROWS_AS(AnalyticForm::torus(frame(0.3), 10, -3, a, a), ArgumentError);
  CHECK_THROWS_AS(AnalyticForm::torus(frame(0.3), 10, 3, a, id), ArgumentError);  // v is an angle
  CHECK_THROWS_AS(AnalyticForm::cylinder(frame(0), 0, a, id), ArgumentError);
  CHECK_THROWS_AS(AnalyticForm::cylinder(frame(0), 2, a, a), ArgumentError);  // v is a length
  CHECK_THROWS_AS(AnalyticForm::cone(frame(0), 2, 0, a, id), ArgumentError);
  CHECK_THROWS_AS(AnalyticForm::cone(frame(0), 2, kPi / 2, a, id), ArgumentError);
  CHECK_NOTHROW(AnalyticForm::cone(frame(0), 0, -0.4, a, id));
  CHECK_THROWS_AS(AnalyticForm::plane(frame(0), a, id), ArgumentError);
  Frame skew = frame(0);
  skew.y = Vec3(0.1, 1, 0).normalized();
  CHECK_THROWS_AS(AnalyticForm::plane(skew, id, id), ArgumentError);
  Frame longer = frame(0);
  longer.x *= 1.001;
  CHECK_THROWS_AS(AnalyticForm::sphere(longer, 1, a, angle_map(-kPi / 2, kPi / 2, 2)),
                  ArgumentError);
  ParameterMap unsorted = a;
  std::swap(unsorted.breaks[1], unsorted.breaks[2]);
  CHECK_THROWS_AS(AnalyticForm::sphere(frame(0), 1, unsorted, angle_map(-1, 1, 2)), ArgumentError);
  CHECK_THROWS_AS(AnalyticForm::sphere(frame(0), std::nan(""), a, angle_map(-1, 1, 2)),
                  ArgumentError);
  CHECK(AnalyticForm::plane(frame(0), id, id).outward());
  CHECK_FALSE(AnalyticForm::plane(frame(0, false), id, id).outward());
}

TEST_CASE("analytic form: the closed forms are the surfaces they name", "[kernel][analytic]") {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> ang(0, 2 * kPi), len(-3, 3);
  const ParameterMap a = angle_map(0, 2 * kPi, 4), id = identity_map(-3, 3);
  const Frame f = frame(0.7);
  const AnalyticForm torus = AnalyticForm::torus(f, 10, 3, a, a);
  const AnalyticForm sphere = AnalyticForm::sphere(f, 4, a, angle_map(-kPi / 2, kPi / 2, 2));
  const AnalyticForm cyl = AnalyticForm::cylinder(f, 2, a, id);
  const AnalyticForm cone = AnalyticForm::cone(f, 2, 0.3, a, id);
  for (int i = 0; i < 200; ++i) {
    const double s = ang(rng), t = ang(rng), h = len(rng);
    // Distances that define each surface.
    const Vec3 pt = torus.evaluate_source(s, t) - f.origin;
    const Vec3 core = 10 * Vec3(pt.x(), pt.y(), 0).normalized();
    CHECK(std::fabs((pt - core).norm() - 3) < 1e-12);
    CHECK(std::fabs((sphere.evaluate_source(s, t - kPi) - f.origin).norm() - 4) < 1e-12);
    const Vec3 pc = cyl.evaluate_source(s, h) - f.origin;
    CHECK(std::fabs(std::hypot(pc.x(), pc.y()) - 2) < 1e-12);
    CHECK(std::fabs(pc.z() - h) < 1e-12);
    const Vec3 pk = cone.evaluate_source(s, h) - f.origin;
    CHECK(std::fabs(std::hypot(pk.x(), pk.y()) - std::fabs(2 + h * std::sin(0.3))) < 1e-12);
    CHECK(std::fabs(pk.z() - h * std::cos(0.3)) < 1e-12);
    // The model's (u, v) is mapped to the source's.
    const double u = a.to_model(s), v = a.to_model(t);
    CHECK((torus.evaluate(u, v) - torus.evaluate_source(a.to_occt(u), a.to_occt(v))).norm() == 0);
  }
}

TEST_CASE("analytic form: to_model_enclosure encloses the map within ulps", "[kernel][analytic]") {
  std::mt19937_64 rng(11);
  for (int spans : {3, 4, 8}) {
    const ParameterMap m = angle_map(-1.25, -1.25 + 2 * kPi, spans);
    double last_hi = -INFINITY;
    for (int i = 0; i <= 1000; ++i) {
      const double t = m.breaks.front() + (m.breaks.back() - m.breaks.front()) * i / 1000.0;
      const Enclosure e = m.to_model_enclosure(t);
      const double d = m.to_model(t);
      INFO("spans " << spans << " t " << t);
      CHECK(e.lo <= e.hi);
      // The double map is within a few roundings of the exact value, the enclosure
      // within a few ulps of it.
      CHECK(std::fabs(d - 0.5 * (e.lo + e.hi)) <= 1e-14);
      CHECK(e.hi - e.lo <= 8 * std::numeric_limits<double>::epsilon() * (1 + std::fabs(d)));
      CHECK(e.hi >= last_hi - 1e-15);  // non-decreasing
      last_hi = e.hi;
    }
    // Exact at the knots.
    for (double b : m.breaks) CHECK(m.to_model_enclosure(b).lo == b);
  }
  // One span of 2 pi is no rational quadratic arc: the enclosure is the whole span.
  const ParameterMap one = angle_map(0, 2 * kPi, 1);
  CHECK(one.to_model_enclosure(1.0).lo == 0);
  CHECK(one.to_model_enclosure(1.0).hi == one.breaks.back());
  const ParameterMap id = identity_map(0, 1);
  CHECK(id.to_model_enclosure(0.375).lo == 0.375);
  CHECK(id.to_model_enclosure(0.375).hi == 0.375);
}

TEST_CASE("analytic form: a torus's parabolic circles are cos b = 0, K's sign is cos b's",
          "[kernel][analytic]") {
  std::mt19937_64 rng(3);
  // A whole torus in 4 spans, one starting off the axis of symmetry, and a part
  // that ends on a circle (b from 0 to pi/2, as on linkrods.step's faces).
  const ParameterMap whole = angle_map(0, 2 * kPi, 4), shifted = angle_map(-2.5, -2.5 + 2 * kPi, 3),
                     part = angle_map(0, kPi / 2, 1);
  for (const ParameterMap* v : {&whole, &shifted, &part}) {
    const AnalyticForm t = AnalyticForm::torus(frame(0.2), 10, 3, whole, *v);
    const double v0 = v->breaks.front(), v1 = v->breaks.back();
    const std::vector<Enclosure> lines = t.parabolic_lines(v0, v1);
    CHECK(lines.size() == (v == &part ? 1u : 2u));
    for (const Enclosure& e : lines) {
      CHECK(e.hi - e.lo <= 4 * std::numeric_limits<double>::epsilon() * std::fabs(e.hi));
      CHECK(std::fabs(std::cos(v->to_occt(0.5 * (e.lo + e.hi)))) <= 1e-15);
    }
    std::uniform_real_distribution<double> vv(v0, v1);
    int decided = 0;
    for (int i = 0; i < 2000; ++i) {
      const double x = vv(rng);
      const double c = std::cos(v->to_occt(x));
      const int s = t.gauss_sign(x, x);
      if (std::fabs(c) > 1e-12) {
        CHECK(s == (c > 0 ? 1 : -1));
        ++decided;
      }
    }
    CHECK(decided > 1900);
    // On the whole domain no sign; on the part below the first circle one sign.
    CHECK(t.gauss_sign(v0, v1) == (v == &part ? 1 : 2));
  }
  // R <= r: K's denominator vanishes on the surface; the closed form decides nothing.
  const AnalyticForm spindle = AnalyticForm::torus(frame(0), 2, 3, whole, whole);
  CHECK(spindle.gauss_sign(0.1, 0.2) == 2);
  CHECK(spindle.parabolic_lines(0, 2 * kPi).empty());
}

TEST_CASE("analytic form: sphere poles and cone apex are singular lines", "[kernel][analytic]") {
  const ParameterMap a = angle_map(0, 2 * kPi, 4), lat = angle_map(-kPi / 2, kPi / 2, 2);
  const AnalyticForm s = AnalyticForm::sphere(frame(0), 4, a, lat);
  CHECK(s.singular_lines(-kPi / 2, kPi / 2).size() == 2);
  CHECK(s.gauss_sign(-1, 1) == 1);
  CHECK(s.gauss_sign(lat.breaks.back(), lat.breaks.back()) == 2);  // the pole, within ulps
  // The apex b = -r / sin w = -4 of a cone of r = 2, w = -pi/6 at b = 4.
  const AnalyticForm c = AnalyticForm::cone(frame(0), 2, -kPi / 6, a, identity_map(0, 4));
  const std::vector<Enclosure> apex = c.singular_lines(0, 4);
  REQUIRE(apex.size() == 1);
  CHECK(apex[0].contains(4.0));
  CHECK(c.gauss_sign(0, 3.999) == 0);
  CHECK(c.gauss_sign(4, 4) == 2);
}

TEST_CASE("analytic form: to_model_enclosure of a range refuses lo > hi and NaN",
          "[kernel][analytic]") {
  const ParameterMap m = angle_map(0, 2 * kPi, 4);
  CHECK_NOTHROW(m.to_model_enclosure(1.0, 1.0));
  CHECK_THROWS_AS(m.to_model_enclosure(2.0, 1.0), ArgumentError);
  CHECK_THROWS_AS(m.to_model_enclosure(std::nan(""), 1.0), ArgumentError);
}
