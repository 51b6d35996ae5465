#include <catch2/catch.hpp>
#include <random>

#include <regionmill/kernel/bernstein2.h>
#include <regionmill/kernel/bernstein_roots.h>
#include <regionmill/kernel/error.h>
#include "test_support.h"

using namespace regionmill;

namespace {

template <class T>
Bernstein2<T> random_poly(std::mt19937_64& rng, int m, int n) {
  std::vector<T> c;
  for (int k = 0; k < (m + 1) * (n + 1); ++k) c.push_back(num<T>(test::dyadic(rng, -2, 2)));
  return Bernstein2<T>(m, n, std::move(c));
}

Exact ex(double x) {
  return Exact(x);
}

}  // namespace

TEST_CASE("Bernstein2 algebra is exact in rational arithmetic", "[kernel][bernstein][exact]") {
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 30; ++trial) {
    const int m1 = trial % 4, n1 = (trial / 4) % 3, m2 = 1 + trial % 3, n2 = trial % 5;
    const Bernstein2<Exact> f = random_poly<Exact>(rng, m1, n1),
                            g = random_poly<Exact>(rng, m2, n2);
    const Bernstein2<Exact> prod = f * g, sum = f + g, dif = f - g;
    CHECK(prod.degree_u() == m1 + m2);
    CHECK(prod.degree_v() == n1 + n2);
    const Bernstein2<Exact> fu = f.derivative_u(), fv = f.derivative_v();
    const Bernstein2<Exact> fe = f.elevate(m1 + 2, n1 + 1);
    for (int k = 0; k < 10; ++k) {
      const Exact s = ex(test::dyadic(rng, 0, 1)), t = ex(test::dyadic(rng, 0, 1));
      const Exact fs = f.evaluate(s, t), gs = g.evaluate(s, t);
      CHECK(prod.evaluate(s, t) == fs * gs);
      CHECK(sum.evaluate(s, t) == fs + gs);
      CHECK(dif.evaluate(s, t) == fs - gs);
      CHECK(fe.evaluate(s, t) == fs);
      // Derivative vs exact difference quotient of a polynomial: the symmetric quotient
      // has error h^2 f'''/6, so compare through the product rule instead: (f g)_u = f_u g + f g_u.
      CHECK((f * g).derivative_u().evaluate(s, t) ==
            fu.evaluate(s, t) * gs + fs * g.derivative_u().evaluate(s, t));
      CHECK((f * g).derivative_v().evaluate(s, t) ==
            fv.evaluate(s, t) * gs + fs * g.derivative_v().evaluate(s, t));
      // Split and restriction reparametrise exactly.
      const Exact a = ex(test::dyadic(rng, 0, 0.5)), b = ex(test::dyadic(rng, 0.5, 1));
      const auto su = f.split_u(a);
      CHECK(su.first.evaluate(s, t) == f.evaluate(a * s, t));
      CHECK(su.second.evaluate(s, t) == f.evaluate(a + (Exact(1) - a) * s, t));
      const Bernstein2<Exact> r = f.restrict(a, b, a, b);
      CHECK(r.evaluate(s, t) == f.evaluate(a + (b - a) * s, a + (b - a) * t));
      CHECK(f.at_u(s).evaluate(t) == fs);
      CHECK(f.at_v(t).evaluate(s) == fs);
    }
  }
}

TEST_CASE("Bernstein derivative vs finite differences in double", "[kernel][bernstein]") {
  std::mt19937_64 rng(12);
  const Bernstein2<double> f = random_poly<double>(rng, 5, 4);
  const Bernstein2<double> fu = f.derivative_u(), fv = f.derivative_v();
  for (int k = 0; k < 100; ++k) {
    const double s = test::uniform(rng, 0.01, 0.99), t = test::uniform(rng, 0.01, 0.99), h = 1e-6;
    CHECK((f.evaluate(s + h, t) - f.evaluate(s - h, t)) / (2 * h) ==
          Approx(fu.evaluate(s, t)).margin(1e-7));
    CHECK((f.evaluate(s, t + h) - f.evaluate(s, t - h)) / (2 * h) ==
          Approx(fv.evaluate(s, t)).margin(1e-7));
  }
}

TEST_CASE("Interval Bernstein operations enclose the exact ones", "[kernel][bernstein][interval]") {
  std::mt19937_64 rng(13);
  for (int trial = 0; trial < 10; ++trial) {
    std::vector<double> a, b;
    for (int k = 0; k < 16; ++k) a.push_back(test::uniform(rng, -1, 1));
    for (int k = 0; k < 12; ++k) b.push_back(test::uniform(rng, -1, 1));
    const Bernstein2<Interval> fi(3, 3, std::vector<Interval>(a.begin(), a.end()));
    const Bernstein2<Interval> gi(2, 3, std::vector<Interval>(b.begin(), b.end()));
    const Bernstein2<Exact> fe(3, 3, std::vector<Exact>(a.begin(), a.end()));
    const Bernstein2<Exact> ge(2, 3, std::vector<Exact>(b.begin(), b.end()));
    const Bernstein2<Interval> pi = (fi * gi - fi.elevate(5, 6)).derivative_u();
    const Bernstein2<Exact> pe = (fe * ge - fe.elevate(5, 6)).derivative_u();
    REQUIRE(pi.coefficients().size() == pe.coefficients().size());
    for (std::size_t k = 0; k < pe.coefficients().size(); ++k) {
      CHECK(Exact(pi.coefficients()[k].inf()) <= pe.coefficients()[k]);
      CHECK(pe.coefficients()[k] <= Exact(pi.coefficients()[k].sup()));
      CHECK(pi.coefficients()[k].sup() - pi.coefficients()[k].inf() < 1e-12);
    }
  }
}

TEST_CASE("Coefficient ranges bound the polynomial (convex hull property)", "[kernel][bernstein]") {
  std::mt19937_64 rng(14);
  for (int trial = 0; trial < 20; ++trial) {
    const Bernstein2<double> f = random_poly<double>(rng, 1 + trial % 5, 2 + trial % 3);
    const auto [lo, hi] = f.coefficient_range();
    CHECK(lo <= hi);
    double vmin = 1e300, vmax = -1e300;
    for (int k = 0; k < 200; ++k) {
      const double x = f.evaluate(test::uniform(rng, 0, 1), test::uniform(rng, 0, 1));
      vmin = std::min(vmin, x);
      vmax = std::max(vmax, x);
    }
    CHECK(vmin >= lo - 1e-12);
    CHECK(vmax <= hi + 1e-12);
    // The corner values are coefficients, so the range is attained there.
    CHECK((f.evaluate(0, 0) >= lo && f.evaluate(1, 1) <= hi));
    // Subdivision tightens the range.
    const auto [l2, h2] = f.split_u(0.5).first.split_v(0.5).first.coefficient_range();
    CHECK(l2 >= lo);
    CHECK(h2 <= hi);
  }
  const Bernstein<Interval> iv(
      std::vector<Interval>{Interval(1, 2), Interval(-3, 0.5), Interval(4, 5)});
  const auto r = iv.coefficient_range();
  CHECK(r.first.inf() == -3);
  CHECK(r.second.sup() == 5);
}

TEST_CASE("Coefficient signs certify polynomial signs (convex hull property)",
          "[kernel][bernstein]") {
  const Bernstein2<Exact> pos(1, 1, {Exact(1), Exact(2), Exact(3), Exact(1, 1000)});
  const Bernstein2<Exact> mixed(1, 1, {Exact(1), Exact(-2), Exact(3), Exact(1)});
  CHECK(pos.coefficient_sign() == CoefficientSign::Positive);
  CHECK((Exact(-1) * pos).coefficient_sign() == CoefficientSign::Negative);
  CHECK(mixed.coefficient_sign() == CoefficientSign::Mixed);
  CHECK((pos - pos).coefficient_sign() == CoefficientSign::Zero);
  // (1 - 2s)^2 >= 0 has a coefficient -1 in degree 2; elevating/subdividing certifies
  // positivity away from the root.
  const Bernstein<Exact> sq(std::vector<Exact>{Exact(1), Exact(-1), Exact(1)});
  CHECK(sq.coefficient_sign() == CoefficientSign::Mixed);
  CHECK(sq.restrict(Exact(0), Exact(1, 4)).coefficient_sign() == CoefficientSign::Positive);
  CHECK(sq.evaluate(Exact(1, 2)) == Exact(0));
  const Bernstein<Interval> iv(std::vector<Interval>{Interval(-1e-300, 1e-300)});
  CHECK(iv.coefficient_sign() == CoefficientSign::Mixed);
  CHECK_THROWS_AS(Bernstein2<double>(2, 2, std::vector<double>(8, 1.0)), regionmill::ArgumentError);
  CHECK_THROWS_AS(sq.elevate(1), regionmill::ArgumentError);
}

TEST_CASE("Exact evaluation equals the Bernstein sum at rational parameters",
          "[kernel][bernstein][exact]") {
  std::mt19937_64 rng(73);
  std::uniform_int_distribution<int> deg(0, 12), num(-1000, 1000), den(1, 999);
  for (int k = 0; k < 200; ++k) {
    const int n = deg(rng);
    std::vector<Exact> c;
    for (int i = 0; i <= n; ++i) c.push_back(Exact(num(rng)) / Exact(den(rng)));
    // Dyadic and general rationals in [0, 1], the ends included.
    const Exact t = k % 4 == 0   ? Exact(k % 8 == 0 ? 0 : 1)
                    : k % 4 == 1 ? Exact(std::ldexp(static_cast<double>(den(rng)), -10))
                                 : Exact(den(rng)) / Exact(1000);
    Exact sum = 0;
    for (int i = 0; i <= n; ++i) {
      Exact b = binomial<Exact>(n, i);
      for (int r = 0; r < i; ++r) b *= t;
      for (int r = 0; r < n - i; ++r) b *= Exact(1) - t;
      sum += c[static_cast<std::size_t>(i)] * b;
    }
    const Bernstein<Exact> f(c);
    REQUIRE(f.evaluate(t) == sum);
    // The value is the common end coefficient of the two de Casteljau pieces.
    if (t > 0 && t < 1) CHECK(f.split(t).first.coefficients().back() == sum);
  }
}

TEST_CASE("Splits at 1/2 equal the general de Casteljau pass bit for bit",
          "[kernel][bernstein][interval]") {
  // split(1/2) takes sums scaled by powers of two; restrict() runs the general pass.
  std::mt19937_64 rng(29);
  auto random_interval = [&](double scale) {
    const double a = scale * test::uniform(rng, -1, 1);
    const double w = test::uniform(rng, 0, 1) < 0.3 ? 0.0 : scale * 1e-9 * test::uniform(rng, 0, 1);
    return Interval(a, a + w);
  };
  for (int n : {1, 2, 5, 13, 44, 76, 120}) {
    CAPTURE(n);
    for (double scale : {1e-200, 1e-6, 1.0, 1e200}) {  // no subnormal sums
      std::vector<Interval> c;
      for (int k = 0; k <= n; ++k) c.push_back(random_interval(scale));
      const Bernstein<Interval> f(c);
      const auto halves = f.split(Interval(0.5));
      const Bernstein<Interval> left = f.restrict(Interval(0), Interval(0.5));
      const Bernstein<Interval> right = f.restrict(Interval(0.5), Interval(1));
      for (int k = 0; k <= n; ++k) {
        CHECK(halves.first[k].inf() == left[k].inf());
        CHECK(halves.first[k].sup() == left[k].sup());
        CHECK(halves.second[k].inf() == right[k].inf());
        CHECK(halves.second[k].sup() == right[k].sup());
      }
      // Doubles: the same identity.
      std::vector<double> d;
      for (const Interval& x : c) d.push_back(x.inf());
      const Bernstein<double> g(d);
      const auto gh = g.split(0.5);
      const Bernstein<double> gl = g.restrict(0, 0.5), gr = g.restrict(0.5, 1);
      for (int k = 0; k <= n; ++k) {
        CHECK(gh.first[k] == gl[k]);
        CHECK(gh.second[k] == gr[k]);
      }
    }
  }
  // Bivariate splits (column and row passes) against the univariate general pass.
  const Bernstein2<Interval> f = random_poly<Interval>(rng, 9, 30);
  const auto su = f.split_u(Interval(0.5));
  const auto sv = f.split_v(Interval(0.5));
  for (int j = 0; j <= 30; ++j) {
    std::vector<Interval> col;
    for (int i = 0; i <= 9; ++i) col.push_back(f(i, j));
    const Bernstein<Interval> l = Bernstein<Interval>(col).restrict(Interval(0), Interval(0.5));
    for (int i = 0; i <= 9; ++i) CHECK(su.first(i, j).sup() == l[i].sup());
  }
  for (int i = 0; i <= 9; ++i) {
    std::vector<Interval> row;
    for (int j = 0; j <= 30; ++j) row.push_back(f(i, j));
    const Bernstein<Interval> r = Bernstein<Interval>(row).restrict(Interval(0.5), Interval(1));
    for (int j = 0; j <= 30; ++j) CHECK(sv.second(i, j).inf() == r[j].inf());
  }
}

namespace {

/// restrict() by the definition: split along u at s0, keep the right half, split it at
/// (s1 - s0) / (1 - s0), keep the left half; then along v.
template <class T>
Bernstein2<T> restrict_by_splits(const Bernstein2<T>& f, const T& s0, const T& s1, const T& t0,
                                 const T& t1) {
  [[maybe_unused]] RoundingGuard<T> guard;
  const T one = num<T>(1.0);
  Bernstein2<T> g = f;
  if (!exactly_zero(s0)) g = g.split_u(s0).second;
  if (!exactly_zero(s1 - one)) g = g.split_u((s1 - s0) / (one - s0)).first;
  if (!exactly_zero(t0)) g = g.split_v(t0).second;
  if (!exactly_zero(t1 - one)) g = g.split_v((t1 - t0) / (one - t0)).first;
  return g;
}

}  // namespace

TEST_CASE("Bernstein2 restrict keeps the halves the splits give, bit for bit",
          "[kernel][bernstein][interval]") {
  // restrict() splits in place, keeping one half; its coefficients must be those of the
  // splits (the certified bounds of the planner's step-over and the sign maps read
  // them). Boxes on a 1/32 grid (cells starting at 1/2 take the halving pass) and
  // random ones; degrees 1 to 9.
  std::mt19937_64 rng(31);
  for (const auto& [m, n] : {std::pair{1, 1}, {3, 3}, {2, 5}, {9, 4}}) {
    const Bernstein2<Interval> fi = random_poly<Interval>(rng, m, n);
    const Bernstein2<double> fd = random_poly<double>(rng, m, n);
    const Bernstein2<Exact> fe = random_poly<Exact>(rng, m, n);
    for (int k = 0; k < 40; ++k) {
      double a = 0, b = 1, c = 0, d = 1;
      if (k < 20) {
        const int i = static_cast<int>(rng() % 32), j = static_cast<int>(rng() % 32);
        a = i / 32.0, b = (i + 1) / 32.0, c = j / 32.0, d = (j + 1) / 32.0;
        if (k % 5 == 0) a = 0.5, b = 0.75;
      } else {
        a = test::uniform(rng, 0, 0.5), b = test::uniform(rng, 0.5, 1);
        c = test::uniform(rng, 0, 0.5), d = k % 3 ? test::uniform(rng, 0.5, 1) : 1.0;
      }
      CAPTURE(m, n, a, b, c, d);
      const Bernstein2<Interval> ri =
          fi.restrict(Interval(a), Interval(b), Interval(c), Interval(d));
      const Bernstein2<Interval> si =
          restrict_by_splits(fi, Interval(a), Interval(b), Interval(c), Interval(d));
      const Bernstein2<double> rd = fd.restrict(a, b, c, d),
                               sd = restrict_by_splits(fd, a, b, c, d);
      for (int i = 0; i <= m; ++i)
        for (int j = 0; j <= n; ++j) {
          CHECK(ri(i, j).inf() == si(i, j).inf());
          CHECK(ri(i, j).sup() == si(i, j).sup());
          CHECK(rd(i, j) == sd(i, j));
        }
      if (k % 4 == 0) {
        const Bernstein2<Exact> re = fe.restrict(ex(a), ex(b), ex(c), ex(d));
        CHECK(re.coefficients() ==
              restrict_by_splits(fe, ex(a), ex(b), ex(c), ex(d)).coefficients());
      }
    }
  }
}

TEST_CASE("Interval values at a point enclose the exact value, within a few ulps per degree",
          "[kernel][bernstein][interval][exact]") {
  std::mt19937_64 rng(31);
  for (int n : {1, 2, 3, 10, 44, 76}) {
    CAPTURE(n);
    for (int trial = 0; trial < 20; ++trial) {
      std::vector<double> d;
      for (int k = 0; k <= n; ++k) d.push_back(test::uniform(rng, -1, 1));
      const Bernstein<Interval> fi(std::vector<Interval>(d.begin(), d.end()));
      const Bernstein<Exact> fe(std::vector<Exact>(d.begin(), d.end()));
      double mag = 0;
      for (double x : d) mag = std::max(mag, std::fabs(x));
      for (double t : {0.0, 1.0, 0.5, test::uniform(rng, 0, 0.5), test::uniform(rng, 0.5, 1)}) {
        CAPTURE(t);
        const Interval v = fi.evaluate(Interval(t));
        const Exact e = fe.evaluate(Exact(t));
        CHECK(Exact(v.inf()) <= e);
        CHECK(e <= Exact(v.sup()));
        CHECK(v.sup() - v.inf() <= 8.0 * (n + 2) * mag * 0x1p-52);
      }
      // The ends are the end coefficients themselves.
      CHECK(fi.evaluate(Interval(0)).inf() == d.front());
      CHECK(fi.evaluate(Interval(1)).sup() == d.back());
    }
  }
}

TEST_CASE("root isolation: brackets and widths are checked", "[kernel][roots]") {
  // 1 - 2t: one root at 1/2.
  const Bernstein<Interval> f(std::vector<Interval>{Interval(1), Interval(-1)});
  const RootIsolation r = isolate_roots(f);
  REQUIRE(r.roots.size() == 1);
  CHECK(r.roots[0].lo <= 0.5);
  CHECK(r.roots[0].hi >= 0.5);
  RootOptions o;
  o.width = 0;
  CHECK_THROWS_AS(isolate_roots(f, o), ArgumentError);
  const RootBracket b{0.0, 1.0, 1};
  CHECK_NOTHROW(refine_root(f, b, 1e-6));
  CHECK_THROWS_AS(refine_root(f, b, 0.0), ArgumentError);
  CHECK_THROWS_AS(solve_root(f, RootBracket{0.6, 0.4, 1}, 1e-6), ArgumentError);
  CHECK_THROWS_AS(solve_root(f, RootBracket{-0.1, 0.4, 1}, 1e-6), ArgumentError);
}
