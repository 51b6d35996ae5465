// IntegerBernstein2: a positive multiple of an exact Bernstein polynomial in integers.
// Every operation is checked against the rational one (Bernstein2<Exact>): the results
// must be positive multiples of each other, coefficient for coefficient with one ratio.
#include <catch2/catch.hpp>
#include <random>

#include <regionmill/kernel/error.h>
#include <regionmill/kernel/integer_bernstein2.h>
#include "test_support.h"

using namespace regionmill;

namespace {

Bernstein2<Exact> random_exact(std::mt19937_64& rng, int m, int n) {
  std::vector<Exact> c;
  for (int k = 0; k < (m + 1) * (n + 1); ++k)
    c.push_back(Exact(test::dyadic(rng, -3, 3)) / Exact(1 + static_cast<int>(rng() % 7)));
  return Bernstein2<Exact>(m, n, std::move(c));
}

/// Whether g = c f for one c > 0 (same degrees).
bool positive_multiple(const IntegerBernstein2& g, const Bernstein2<Exact>& f) {
  if (g.degree_u() != f.degree_u() || g.degree_v() != f.degree_v()) return false;
  Exact ratio(0);
  for (int i = 0; i <= f.degree_u(); ++i)
    for (int j = 0; j <= f.degree_v(); ++j) {
      const Exact gi(g(i, j).get_mpz_t());
      if (CGAL::sign(gi) != CGAL::sign(f(i, j))) return false;
      if (CGAL::sign(f(i, j)) == 0) continue;
      const Exact r = gi / f(i, j);
      if (ratio == 0) ratio = r;
      if (r != ratio) return false;
    }
  return ratio > 0 || f.coefficient_sign() == CoefficientSign::Zero;
}

}  // namespace

TEST_CASE("Integer Bernstein: a positive multiple of the rational polynomial, split by quadrants",
          "[kernel][bernstein][exact]") {
  std::mt19937_64 rng(41);
  for (auto [m, n] : {std::pair{1, 1}, {3, 2}, {6, 9}, {12, 30}}) {
    CAPTURE(m, n);
    const Bernstein2<Exact> f = random_exact(rng, m, n);
    const IntegerBernstein2 g(f);
    CHECK(positive_multiple(g, f));
    CHECK(g.coefficient_sign() == f.coefficient_sign());
    for (int q = 0; q < 4; ++q) {
      const auto su = f.split_u(Exact(1, 2));
      const auto sv = ((q >> 1) ? su.second : su.first).split_v(Exact(1, 2));
      const Bernstein2<Exact>& fq = (q & 1) ? sv.second : sv.first;
      const IntegerBernstein2 gq = g.quadrant(q);
      CHECK(positive_multiple(gq, fq));
      // Two levels down, still the same polynomial piece.
      const auto su2 = fq.split_u(Exact(1, 2));
      CHECK(positive_multiple(gq.quadrant(0), su2.first.split_v(Exact(1, 2)).first));
    }
    CHECK_THROWS_AS(g.quadrant(4), ArgumentError);
  }
}

TEST_CASE("Integer Bernstein: dividing out a vanishing edge, enclosures, signs",
          "[kernel][bernstein][exact]") {
  std::mt19937_64 rng(43);
  const Bernstein2<Exact> g = random_exact(rng, 4, 5);
  const Bernstein2<Exact> s(1, 0, {Exact(0), Exact(1)}), one_minus_t(0, 1, {Exact(1), Exact(0)});
  // f = s (1 - t) g vanishes on s = 0 and t = 1.
  const Bernstein2<Exact> f = s * one_minus_t * g;
  const IntegerBernstein2 fi(f);
  CHECK(fi.edge_sign(BoxEdge::S0) == CoefficientSign::Zero);
  CHECK(fi.edge_sign(BoxEdge::T1) == CoefficientSign::Zero);
  CHECK(fi.edge_sign(BoxEdge::S1) != CoefficientSign::Zero);
  const IntegerBernstein2 d = fi.divide_edge(BoxEdge::S0).divide_edge(BoxEdge::T1);
  CHECK(positive_multiple(d, g));
  CHECK_THROWS_AS(fi.divide_edge(BoxEdge::S1), ArgumentError);
  // The enclosure holds a positive multiple of the exact coefficients: the ratios r with
  // r f_ij in interval ij, intersected over all coefficients, leave some r > 0.
  const Bernstein2<Interval> e = fi.enclosure();
  Exact r_lo(0), r_hi(-1);
  bool first = true;
  for (std::size_t k = 0; k < f.coefficients().size(); ++k) {
    const Exact& c = f.coefficients()[k];
    const Interval& x = e.coefficients()[k];
    if (c == 0) {
      CHECK(x.inf() == 0);
      CHECK(x.sup() == 0);
      continue;
    }
    CHECK(CGAL::sign(c) == (x.inf() > 0 ? CGAL::POSITIVE : CGAL::NEGATIVE));
    CHECK(x.sup() - x.inf() <= 1e-15 * std::max(std::abs(x.inf()), std::abs(x.sup())));
    const Exact a = Exact(x.inf()) / c, b = Exact(x.sup()) / c;
    const Exact lo = c > 0 ? a : b, hi = c > 0 ? b : a;
    if (first || lo > r_lo) r_lo = lo;
    if (first || hi < r_hi) r_hi = hi;
    first = false;
  }
  CHECK(r_lo <= r_hi);
  CHECK(r_hi > 0);
  // Tiny coefficients beside large ones keep their sign in the enclosure.
  const Bernstein2<Exact> wide(
      1, 1, {Exact(1), Exact(1, 1) / Exact(CGAL::Gmpz(1) << 1200), Exact(-3), Exact(0)});
  const Bernstein2<Interval> we = IntegerBernstein2(wide).enclosure();
  CHECK(we.coefficients()[1].inf() >= 0);
  CHECK(we.coefficients()[1].sup() > 0);
  CHECK(we.coefficients()[2].sup() < 0);
}
