#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include <regionmill/classification/sign_map.h>
#include "test_support.h"

using namespace regionmill;

namespace {

using E2 = Bernstein2<Exact>;

E2 S() {
  return E2(1, 0, {Exact(0), Exact(1)});
}
E2 T() {
  return E2(0, 1, {Exact(0), Exact(1)});
}
E2 K(const Exact& c) {
  return E2(0, 0, {c});
}

Bernstein2<Interval> enclose(const E2& e) {
  std::vector<Interval> c;
  for (const Exact& x : e.coefficients()) c.emplace_back(CGAL::to_interval(x));
  return Bernstein2<Interval>(e.degree_u(), e.degree_v(), std::move(c));
}

SignMap map_of(const E2& e, double tol) {
  return sign_map(
      enclose(e), [&e]() -> const E2& { return e; }, SignMapOptions{tol});
}

int exact_sign(const E2& e, double s, double t) {
  return CGAL::sign(e.evaluate(Exact(s), Exact(t)));
}

/// Every certified cell and strip side agrees with exact evaluation at random points;
/// returns the number of points checked.
int check_against_exact(const SignMap& m, const E2& e, std::mt19937_64& rng) {
  int n = 0;
  for (const SignCell& c : m.cells) {
    if (c.sign == SignClass::Undecided) continue;
    for (int k = 0; k < 3; ++k) {
      const double s = test::uniform(rng, c.box.s0, c.box.s1),
                   t = test::uniform(rng, c.box.t0, c.box.t1);
      const int x = exact_sign(e, s, t);
      ++n;
      if (c.sign == SignClass::Positive) CHECK(x > 0);
      if (c.sign == SignClass::Negative) CHECK(x < 0);
      if (c.sign == SignClass::Zero) CHECK(x == 0);
    }
  }
  for (const CurveStrip& st : m.strips) {
    for (int k = 0; k < 3; ++k) {
      const double a = test::uniform(rng, st.a0, st.a1);
      const double chord = st.g0 + (st.g1 - st.g0) * (a - st.a0) / (st.a1 - st.a0);
      const double lo = test::uniform(rng, st.lo, std::max(st.lo, chord - st.delta));
      const double hi = test::uniform(rng, std::min(st.hi, chord + st.delta), st.hi);
      auto at = [&](double dep) {
        return st.transposed ? exact_sign(e, dep, a) : exact_sign(e, a, dep);
      };
      if (lo < chord - st.delta) CHECK(at(lo) == static_cast<int>(st.below));
      if (hi > chord + st.delta) CHECK(at(hi) == static_cast<int>(st.above));
      // The band contains a sign change: the signs at its two edges differ (or vanish).
      const double b0 = std::max(st.lo, chord - st.delta), b1 = std::min(st.hi, chord + st.delta);
      CHECK(at(b0) * at(b1) <= 0);
      n += 3;
    }
  }
  return n;
}

}  // namespace

TEST_CASE("Sign map of t - s^2: one monotone graph, certified band", "[algorithms][signmap]") {
  const E2 f = T() - S() * S();
  std::mt19937_64 rng(61);
  for (double tol : {1e-3, 1e-5, 1e-7}) {
    const SignMap m = map_of(f, tol);
    CHECK(check_against_exact(m, f, rng) > 10);
    CHECK(!m.strips.empty());
    // Areas: t > s^2 on 2/3 of the square.
    const double und = m.area(SignClass::Undecided);
    CHECK(std::fabs(m.area(SignClass::Positive) - 2.0 / 3.0) <= und + 1e-12);
    CHECK(std::fabs(m.area(SignClass::Negative) - 1.0 / 3.0) <= und + 1e-12);
    CHECK(m.area(SignClass::Positive) + m.area(SignClass::Negative) + und ==
          Approx(1.0).epsilon(1e-12));
    CHECK(und < 3 * tol);
    // The true curve lies in the bands.
    for (const CurveStrip& st : m.strips)
      for (double a : {st.a0, 0.5 * (st.a0 + st.a1), st.a1}) {
        const double chord = st.g0 + (st.g1 - st.g0) * (a - st.a0) / (st.a1 - st.a0);
        const double g = st.transposed ? std::sqrt(a) : a * a;
        CHECK(std::fabs(g - chord) <= st.delta);
      }
  }
}

TEST_CASE("Sign map of a circle: closed curve, areas converge linearly", "[algorithms][signmap]") {
  const E2 f = (S() - K(Exact(1, 2))) * (S() - K(Exact(1, 2))) +
               (T() - K(Exact(1, 2))) * (T() - K(Exact(1, 2))) - K(Exact(1, 10));
  std::mt19937_64 rng(62);
  double prev = 0;
  for (double tol : {1e-3, 1e-4, 1e-5}) {
    const SignMap m = map_of(f, tol);
    CHECK(check_against_exact(m, f, rng) > 10);
    const double und = m.area(SignClass::Undecided);
    CHECK(std::fabs(m.area(SignClass::Negative) - M_PI * 0.1) <= und + 1e-12);
    if (prev > 0) CHECK(und < prev / 5);  // 10x finer -> at least 5x less undecided
    prev = und;
    CHECK(m.stats.cells_undecided == 0);  // no crossing: every piece is traced
  }
}

TEST_CASE("Sign map: zero edges are proved exactly and factored out",
          "[algorithms][signmap][exact]") {
  std::mt19937_64 rng(63);
  // s (t - 3/10): vanishes on the patch edge s = 0 and along t = 0.3.
  const E2 f = S() * (T() - K(Exact(3, 10)));
  const SignMap m = map_of(f, 1e-4);
  CHECK(check_against_exact(m, f, rng) >= 3);
  CHECK(m.strips.size() == 1);  // t = 0.3 is a straight graph: one chord, exact to rounding
  bool edge = false;
  for (const ZeroEdge& z : m.zero_edges) edge = edge || (z.s0 == 0 && z.s1 == 0);
  CHECK(edge);
  // (2s - 1)(t - s): a zero line on the quadtree line s = 1/2 crossing the diagonal.
  const E2 g = (K(Exact(2)) * S() - K(Exact(1))) * (T() - S());
  const SignMap mg = map_of(g, 1e-4);
  CHECK(check_against_exact(mg, g, rng) > 10);
  bool middle = false;
  for (const ZeroEdge& z : mg.zero_edges) middle = middle || (z.s0 == 0.5 && z.s1 == 0.5);
  CHECK(middle);
  // Only the crossing at (1/2, 1/2) is left undecided, in cells of the tolerance size.
  for (const SignCell& c : mg.cells)
    if (c.sign == SignClass::Undecided) {
      CHECK(c.box.s0 <= 0.5 + 1e-4);
      CHECK(c.box.s1 >= 0.5 - 1e-4);
      CHECK(c.box.t0 <= 0.5 + 1e-4);
      CHECK(c.box.t1 >= 0.5 - 1e-4);
    }
  CHECK(mg.area(SignClass::Undecided) < 1e-6);
  // Identically zero.
  const SignMap mz = map_of(S() - S(), 1e-3);
  CHECK(mz.area(SignClass::Zero) == Approx(1.0));
}

TEST_CASE("Sign map: cells the intervals cannot decide are decided exactly",
          "[algorithms][signmap][exact]") {
  // One coefficient is 10^-400: positive, but its double enclosure is [0, 2^-1074].
  Exact tiny(1);
  for (int k = 0; k < 400; ++k) tiny /= Exact(10);
  const E2 f(
      2, 2, {Exact(1), Exact(2), Exact(1), Exact(3), tiny, Exact(1), Exact(1), Exact(2), Exact(5)});
  const Bernstein2<Interval> fi = enclose(f);
  CHECK(fi.coefficient_sign() == CoefficientSign::Mixed);
  const SignMap m = sign_map(
      fi, [&f]() -> const E2& { return f; }, SignMapOptions{1e-3});
  CHECK(m.stats.cells_exact >= 1);
  CHECK(m.area(SignClass::Positive) == Approx(1.0));
  REQUIRE(!m.cells.empty());
  CHECK(m.cells.front().certificate == Certificate::Exact);
}

TEST_CASE("Sign map: random polynomials never contradict exact evaluation",
          "[algorithms][signmap][exact]") {
  std::mt19937_64 rng(64);
  for (int trial = 0; trial < 12; ++trial) {
    const int m = 1 + trial % 4, n = 1 + (trial / 4) % 3;
    std::vector<Exact> c;
    for (int k = 0; k < (m + 1) * (n + 1); ++k) c.push_back(Exact(test::dyadic(rng, -1, 1)));
    const E2 f(m, n, c);
    const SignMap map = map_of(f, 1e-4);
    CHECK(check_against_exact(map, f, rng) > 10);
    CHECK(map.area(SignClass::Undecided) < 1e-2);
  }
}

TEST_CASE("Sign map: cells outside the region are not mapped, the inside is mapped as before",
          "[algorithms][signmap]") {
  // The circle (s - 1/2)^2 + (t - 1/2)^2 = 1/10; the region wanted: s < 0.3.
  const E2 f = (S() - K(Exact(1, 2))) * (S() - K(Exact(1, 2))) +
               (T() - K(Exact(1, 2))) * (T() - K(Exact(1, 2))) - K(Exact(1, 10));
  SignMapOptions o{1e-3};
  o.region = [](const Box2& b) {
    return b.s1 <= 0.3 ? BoxSide::Inside : (b.s0 >= 0.3 ? BoxSide::Outside : BoxSide::Crossed);
  };
  const SignMap part = sign_map(
      enclose(f), [&f]() -> const E2& { return f; }, o);
  const SignMap whole = map_of(f, 1e-3);
  CHECK(part.stats.cells_outside > 0);
  CHECK(part.stats.nodes < whole.stats.nodes);
  // Nothing is mapped in a quadtree node the region called Outside: the root's right
  // half s > 1/2 is one (a traced crossed cell may reach past s = 0.3, not past 1/2).
  for (const SignCell& c : part.cells) CHECK(c.box.s0 < 0.5);
  for (const CurveStrip& st : part.strips)
    CHECK((st.transposed ? std::min(st.lo, st.hi) : std::min(st.a0, st.a1)) < 0.5);
  std::mt19937_64 rng(11);
  CHECK(check_against_exact(part, f, rng) > 100);
  // Every point of the region lies in a cell or a strip of the partial map.
  auto covered = [&](double s, double t) {
    for (const SignCell& c : part.cells)
      if (s >= c.box.s0 && s <= c.box.s1 && t >= c.box.t0 && t <= c.box.t1) return true;
    for (const CurveStrip& st : part.strips) {
      const double a = st.transposed ? t : s, d = st.transposed ? s : t;
      if (a >= st.a0 && a <= st.a1 && d >= st.lo && d <= st.hi) return true;
    }
    return false;
  };
  int missing = 0;
  for (int k = 0; k < 2000; ++k)
    if (!covered(test::uniform(rng, 0, 0.3), test::uniform(rng, 0, 1))) ++missing;
  CHECK(missing == 0);
}

TEST_CASE("Sign map: a budget spent where nothing can be decided leaves only that place undecided",
          "[algorithms][signmap]") {
  // (s - t)^2 > 0 but on the diagonal, a double root no cell on it can ever decide: the
  // quadtree follows it to the tolerance until the work budget (a few hundred nodes) is
  // spent. The cells off the diagonal must still be decided, not left as whole quadrants.
  const E2 d = S() - T();
  const E2 f = d * d;
  SignMapOptions o{1e-9};
  o.work_budget = 2e4;
  const SignMap m = sign_map(
      enclose(f), [&f]() -> const E2& { return f; }, o);
  CHECK(m.stats.nodes_skipped > 0);  // the budget was hit ...
  double largest = 0;
  for (const SignCell& c : m.cells) {
    CHECK(c.sign != SignClass::Negative);
    if (c.sign == SignClass::Undecided) largest = std::max(largest, c.box.s1 - c.box.s0);
  }
  // ... but only along the diagonal: the rest is decided positive.
  CHECK(largest <= 1.0 / 16);
  CHECK(m.area(SignClass::Undecided) < 0.1);
  CHECK(m.area(SignClass::Positive) > 0.9);
  std::mt19937_64 rng(3);
  CHECK(check_against_exact(m, f, rng) > 10);
}

TEST_CASE("Sign map: a zero curve that is a graph both ways is traced the way its slope is small",
          "[algorithms][signmap]") {
  // s = 1/2 - t/100 - 3 t^2 / 10: f = s - 1/2 + t/100 + 3 t^2 / 10 has f_s = 1 and
  // f_t = 1/100 + 3 t / 5, both of one sign, but only as s = g(t) is the curve flat.
  const E2 f = S() - K(Exact(1, 2)) + K(Exact(1, 100)) * T() + K(Exact(3, 10)) * T() * T();
  const double tol = 1e-4;
  const SignMap m = map_of(f, tol);
  CHECK(m.stats.nodes <= 5);
  CHECK(m.stats.cells_undecided == 0);
  // One band along a curve of length < 1.2, half as thick as the tolerance at most.
  CHECK(m.area(SignClass::Undecided) <= 1.2 * tol);
  std::mt19937_64 rng(8);
  CHECK(check_against_exact(m, f, rng) > 10);
}

TEST_CASE("Sign map: a curvature bound too large for any sample count splits the cell",
          "[algorithms][signmap]") {
  // f = (t - 1/2)(1e-30 + s^2): f_t > 0 but barely at s = 0, so the slope and curvature
  // bounds of the graph t = g(s) are ~1e30 and ~1e60 there (the graph is flat: t = 1/2).
  // The samples that would need overflow an int; the cell must be split, not traced with
  // one sample and a band wider than the cell.
  const E2 f = (T() - K(Exact(1, 2))) * (K(Exact(1e-30)) + S() * S());
  const double tol = 1e-4;
  const SignMap m = map_of(f, tol);
  for (const CurveStrip& st : m.strips) CHECK(st.delta <= tol);
  CHECK(m.area(SignClass::Undecided) < 1e-3);
  std::mt19937_64 rng(9);
  CHECK(check_against_exact(m, f, rng) > 10);
}
