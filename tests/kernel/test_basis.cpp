#include <catch2/catch.hpp>
#include <random>

#include <regionmill/kernel/basis.h>
#include "test_support.h"

using namespace regionmill;

TEST_CASE("B-spline basis: partition of unity, derivatives sum to zero, finite differences",
          "[kernel][basis]") {
  std::mt19937_64 rng(1);
  for (int p = 1; p <= 9; ++p) {
    for (int trial = 0; trial < 20; ++trial) {
      const KnotVector kv(p, test::random_knots(rng, p, 1 + trial % 6, p));
      for (int k = 0; k < 20; ++k) {
        const double u = test::uniform(rng, 0.0, 1.0);
        const int s = kv.find_span(u);
        const BasisValues<double> b = basis_derivatives<double>(kv, s, u, 2);
        double sum = 0, d1 = 0, d2 = 0, a1 = 0, a2 = 0;
        for (int j = 0; j <= p; ++j) {
          CHECK(b.d(0, j) >= 0.0);
          sum += b.d(0, j);
          d1 += b.d(1, j);
          d2 += b.d(2, j);
          a1 += std::fabs(b.d(1, j));
          a2 += std::fabs(b.d(2, j));
        }
        CHECK(sum == Approx(1.0).margin(1e-14));
        CHECK(std::fabs(d1) <= 1e-13 * a1);
        CHECK(std::fabs(d2) <= 1e-13 * a2);
        // Central differences inside the span (the basis is a polynomial there).
        const double h = 1e-6 * (kv[s + 1] - kv[s]);
        if (u - h > kv[s] && u + h < kv[s + 1]) {
          const BasisValues<double> bp = basis_derivatives<double>(kv, s, u + h, 1);
          const BasisValues<double> bm = basis_derivatives<double>(kv, s, u - h, 1);
          for (int j = 0; j <= p; ++j) {
            const double fd1 = (bp.d(0, j) - bm.d(0, j)) / (2 * h);
            const double fd2 = (bp.d(1, j) - bm.d(1, j)) / (2 * h);
            const double scale1 = 1 + std::fabs(b.d(1, j)), scale2 = 1 + std::fabs(b.d(2, j));
            CHECK(std::fabs(fd1 - b.d(1, j)) < 1e-5 * scale1 * p);
            CHECK(std::fabs(fd2 - b.d(2, j)) < 1e-3 * scale2 * p * p);
          }
        }
      }
    }
  }
}

TEST_CASE("B-spline basis in exact arithmetic: sums are exactly 1 and 0, intervals enclose",
          "[kernel][basis][exact]") {
  std::mt19937_64 rng(2);
  for (int p = 1; p <= 6; ++p) {
    const KnotVector kv(p, test::random_knots(rng, p, 4, p));
    for (int k = 0; k < 10; ++k) {
      const double u = test::uniform(rng, 0.0, 1.0);
      const int s = kv.find_span(u);
      const BasisValues<Exact> e = basis_derivatives<Exact>(kv, s, u, 2);
      Exact sum(0), d1(0), d2(0);
      for (int j = 0; j <= p; ++j) {
        sum += e.d(0, j);
        d1 += e.d(1, j);
        d2 += e.d(2, j);
      }
      CHECK(sum == Exact(1));
      CHECK(d1 == Exact(0));
      CHECK(d2 == Exact(0));
      [[maybe_unused]] RoundingGuard<Interval> guard;
      const BasisValues<Interval> iv = basis_derivatives<Interval>(kv, s, u, 2);
      const BasisValues<double> dv = basis_derivatives<double>(kv, s, u, 2);
      for (int order = 0; order < 3; ++order)
        for (int j = 0; j <= p; ++j) {
          const Interval& x = iv.d(order, j);
          CHECK(Exact(x.inf()) <= e.d(order, j));
          CHECK(e.d(order, j) <= Exact(x.sup()));
          CHECK(std::fabs(dv.d(order, j) - CGAL::to_double(e.d(order, j))) <=
                1e-12 * (1 + std::fabs(dv.d(order, j))));
        }
    }
  }
}
