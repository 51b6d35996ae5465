#include <catch2/catch.hpp>
#include <cfenv>
#include <random>

#include <regionmill/kernel/certified_sign.h>
#include <regionmill/kernel/error.h>
#include <regionmill/kernel/number_types.h>
#include "test_support.h"

using namespace regionmill;

namespace {

// A cancellation-prone expression: det of a 3x3 matrix times a sum of products.
template <class T>
T expr(const double* x) {
  auto n = [&](int i) { return num<T>(x[i]); };
  const T det = n(0) * (n(4) * n(8) - n(5) * n(7)) - n(1) * (n(3) * n(8) - n(5) * n(6)) +
                n(2) * (n(3) * n(7) - n(4) * n(6));
  return det * (n(9) * n(10) - n(11) * n(12)) + diff<T>(x[13], x[14]) / diff<T>(x[15], x[16]);
}

}  // namespace

TEST_CASE("Bounded: the forward error bound holds and certified signs are right",
          "[kernel][filter]") {
  std::mt19937_64 rng(21);
  int certified = 0, uncertain = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    double x[17];
    for (double& v : x) v = test::uniform(rng, -1, 1);
    if (trial % 2 == 0) {
      // Make the determinant nearly singular: row 2 ~ row 0 + row 1.
      for (int c = 0; c < 3; ++c)
        x[6 + c] = x[c] + x[3 + c] + std::ldexp(test::uniform(rng, -1, 1), -(trial % 60));
      x[13] = x[14] * (1 + std::ldexp(1.0, -(trial % 53)));
    }
    if (x[15] == x[16]) continue;
    FpFlagGuard guard;
    const Bounded b = expr<Bounded>(x);
    const Exact e = expr<Exact>(x);
    double v = b.value(), m = b.magnitude();
    FpFlagGuard::touch(v, m);
    REQUIRE(!guard.tripped());
    const Exact err = CGAL::abs(Exact(b.value()) - e);
    CHECK(err <= Exact(b.error_bound()));
    if (b.sign_certain()) {
      ++certified;
      CHECK(sign_of_double(b.value()) == sign_of(e));
    } else {
      ++uncertain;
    }
  }
  // Both outcomes occur, so both branches were exercised.
  CHECK(certified > 1000);
  CHECK(uncertain > 100);
}

TEST_CASE("FpFlagGuard sees underflow and restores the caller's flags exactly",
          "[kernel][filter]") {
  volatile double tiny = 1e-300;
  std::feclearexcept(FE_ALL_EXCEPT);
  {
    FpFlagGuard outer;
    {
      FpFlagGuard g;
      volatile double r = tiny * tiny;  // underflows
      (void)r;
      CHECK(g.tripped());
    }
    CHECK(!outer.tripped());  // what the inner computation raised stays inside it
    {
      FpFlagGuard g;
      volatile double r = tiny * 2.0;
      (void)r;
      CHECK(!g.tripped());
    }
  }
  CHECK(std::fetestexcept(FE_UNDERFLOW) == 0);
  // A flag the caller had raised survives a guard (and does not trip it).
  volatile double r = tiny * tiny;
  (void)r;
  REQUIRE(std::fetestexcept(FE_UNDERFLOW) != 0);
  {
    FpFlagGuard g;
    CHECK(!g.tripped());
  }
  CHECK(std::fetestexcept(FE_UNDERFLOW) != 0);
  std::feclearexcept(FE_ALL_EXCEPT);
}

TEST_CASE("Bounded division requires an input or a single-rounding denominator",
          "[kernel][filter]") {
  const Bounded a(1.0), b(3.0);
  CHECK_NOTHROW(a / b);
  CHECK_NOTHROW(a / Bounded::difference(3.0, 1.0));
  CHECK_NOTHROW(a / (b + a));
  CHECK_THROWS_AS(a / (b - a), std::logic_error);      // cancellation: not b_exact (1 + delta)
  CHECK_THROWS_AS(a / (b * b + a), std::logic_error);  // two roundings deep
}

TEST_CASE("certified_sign of Bernstein polynomials at points", "[kernel][certified]") {
  // (s - 1/3)^2 style: f = (1 - 3s)^2 has a double root at s = 1/3, never exactly a double.
  const Bernstein<double> f(
      std::vector<double>{1, -2, 4});  // 1 - 6s + 9s^2 = (1-3s)^2 in Bernstein form
  const CertifiedSign far = certified_sign(f, 0.9);
  CHECK(far.sign == Sign::Positive);
  CHECK(far.certificate == Certificate::Interval);
  const CertifiedSign near = certified_sign(f, 1.0 / 3.0);
  CHECK(near.sign == Sign::Positive);  // 1/3 rounded is not the root
  CHECK(near.certificate == Certificate::Exact);
  // A polynomial with a dyadic root is decided exactly zero there.
  const Bernstein2<double> g(1, 1, {-1, -1, 1, 1});  // 2s - 1
  CHECK(certified_sign(g, 0.5, 0.3).sign == Sign::Zero);
  CHECK(certified_sign(g, 0.5 + 0x1p-52, 0.3).sign == Sign::Positive);
  CHECK(certified_sign(g, 0.5 - 0x1p-53, 0.3).sign == Sign::Negative);
  SignStats stats;
  certified_sign(f, 0.9, stats);
  certified_sign(f, 1.0 / 3.0, stats);
  certified_sign(g, 0.5, 0.3, stats);
  CHECK(stats.interval + stats.exact == 3);
  CHECK(stats.exact >= 1);
  CHECK(stats.total() == 3);
}

TEST_CASE("certified_sign: an enclosure of other degrees than the exact polynomial is refused",
          "[kernel][sign]") {
  const Bernstein2<Interval> f(1, 1, std::vector<Interval>(4, Interval(1)));
  const Bernstein2<Exact> e1(1, 1, std::vector<Exact>(4, Exact(1)));
  const Bernstein2<Exact> e2(2, 1, std::vector<Exact>(6, Exact(1)));
  CHECK(certified_sign(f, e1, 0.5, 0.5).sign == Sign::Positive);
  CHECK_THROWS_AS(certified_sign(f, e2, 0.5, 0.5), ArgumentError);
}
