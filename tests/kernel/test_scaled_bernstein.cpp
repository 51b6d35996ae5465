#include <catch2/catch.hpp>
#include <random>

#include <regionmill/kernel/scaled_bernstein2.h>

using namespace regionmill;

namespace {

/// Random integers of up to `bits` bits, mixed signs, about a fifth of them zero.
ScaledBernstein2 random_poly(std::mt19937_64& rng, int m, int n, int bits) {
  ScaledBernstein2 p(m, n);
  std::uniform_int_distribution<int> len(0, bits), zero(0, 4), sign(0, 1);
  for (int i = 0; i <= m; ++i)
    for (int j = 0; j <= n; ++j) {
      if (zero(rng) == 0) continue;
      mpz_class x = 0;
      const int b = len(rng);
      for (int k = 0; k < b; k += 32)
        x = (x << 32) + mpz_class(static_cast<unsigned long>(rng() >> 32));
      x >>= (b + 31) / 32 * 32 - b;
      p(i, j) = sign(rng) ? x : mpz_class(-x);
    }
  return p;
}

Bernstein2<Exact> to_exact(const ScaledBernstein2& p) {
  std::vector<Exact> c;
  for (int i = 0; i <= p.degree_u(); ++i)
    for (int j = 0; j <= p.degree_v(); ++j) {
      Exact x(CGAL::Gmpz(p(i, j).get_mpz_t()));
      c.push_back(x / (binomial<Exact>(p.degree_u(), i) * binomial<Exact>(p.degree_v(), j)));
    }
  return Bernstein2<Exact>(p.degree_u(), p.degree_v(), std::move(c));
}

}  // namespace

TEST_CASE("Kronecker products equal direct convolution, signs and zeros included",
          "[kernel][bernstein][exact]") {
  std::mt19937_64 rng(71);
  std::uniform_int_distribution<int> deg(0, 9);
  for (int t = 0; t < 60; ++t) {
    const int bits = t % 3 == 0 ? 3 : (t % 3 == 1 ? 70 : 700);
    const ScaledBernstein2 a = random_poly(rng, deg(rng), deg(rng), bits),
                           b = random_poly(rng, deg(rng), deg(rng), bits),
                           c = random_poly(rng, a.degree_u(), a.degree_v(), bits / 2 + 1),
                           d = random_poly(rng, b.degree_u(), b.degree_v(), bits);
    const ScaledBernstein2 ab = a * b;
    REQUIRE(ab.coefficients() == multiply_naive(a, b).coefficients());
    // A signed sum of products, a square among them, with one unpacking.
    const ScaledBernstein2 s = sum_of_products({{&a, &b, 1}, {&c, &d, -1}, {&a, &a, -1}});
    const int m = std::max(a.degree_u() + b.degree_u(), 2 * a.degree_u()),
              n = std::max(a.degree_v() + b.degree_v(), 2 * a.degree_v());
    const ScaledBernstein2 ref =
        (multiply_naive(a, b) - multiply_naive(c, d) - multiply_naive(a, a)).elevate(m, n);
    REQUIRE(s.degree_u() == m);
    REQUIRE(s.coefficients() == ref.coefficients());
  }
  // All-negative and all-zero operands.
  ScaledBernstein2 neg(2, 3), zero(4, 1);
  for (int i = 0; i <= 2; ++i)
    for (int j = 0; j <= 3; ++j) neg(i, j) = -(mpz_class(1) << (64 * i + j));
  CHECK((neg * neg).coefficients() == multiply_naive(neg, neg).coefficients());
  CHECK((neg * zero).coefficients() == multiply_naive(neg, zero).coefficients());
  // Extremal magnitudes, all of one sign: the sums reach the guard-bit bound.
  for (const int bits : {1, 63, 64, 65, 300}) {
    const mpz_class big = (mpz_class(1) << bits) - 1;
    ScaledBernstein2 x(5, 7), y(6, 3);
    for (int i = 0; i <= 5; ++i)
      for (int j = 0; j <= 7; ++j) x(i, j) = -big;
    for (int i = 0; i <= 6; ++i)
      for (int j = 0; j <= 3; ++j) y(i, j) = big;
    CHECK((x * y).coefficients() == multiply_naive(x, y).coefficients());
    const ScaledBernstein2 s = sum_of_products({{&x, &y, -1}, {&x, &y, -1}, {&x, &y, -1}});
    const ScaledBernstein2 xy = multiply_naive(x, y);
    const ScaledBernstein2 none(xy.degree_u(), xy.degree_v());
    CHECK(s.coefficients() == (none - xy - xy - xy).coefficients());
  }
}

TEST_CASE(
    "The scaled basis is the Bernstein basis times binomials: products, derivatives, "
    "elevation and the conversion back agree with Bernstein2<Exact>",
    "[kernel][bernstein][exact]") {
  std::mt19937_64 rng(72);
  std::uniform_int_distribution<int> deg(0, 6);
  for (int t = 0; t < 30; ++t) {
    const ScaledBernstein2 a = random_poly(rng, deg(rng), deg(rng), 90),
                           b = random_poly(rng, deg(rng), deg(rng), 90);
    const Bernstein2<Exact> ea = to_exact(a), eb = to_exact(b);
    CHECK(to_exact(a * b).coefficients() == (ea * eb).coefficients());
    CHECK(to_exact(a.derivative_u()).coefficients() == ea.derivative_u().coefficients());
    CHECK(to_exact(a.derivative_v()).coefficients() == ea.derivative_v().coefficients());
    CHECK(to_exact(a.elevate(a.degree_u() + 2, a.degree_v() + 1)).coefficients() ==
          ea.elevate(a.degree_u() + 2, a.degree_v() + 1).coefficients());
    long e = -1;
    const Bernstein2<Exact> back = a.to_bernstein(&e);
    REQUIRE(e >= 0);
    Exact two_e = 1;
    mpq_mul_2exp(two_e.mpq(), two_e.mpq(), static_cast<mp_bitcnt_t>(e));
    Exact largest = 0;
    for (std::size_t k = 0; k < back.coefficients().size(); ++k) {
      CHECK(back.coefficients()[k] * two_e == ea.coefficients()[k]);
      largest = std::max(largest, CGAL::abs(back.coefficients()[k]));
    }
    CHECK(largest < 2);
    // The largest |a_ij| has bit length e + 1, so some quotient is at least 1 / (largest binomial).
    if (a.max_bits() > 0)
      CHECK(largest * binomial<Exact>(a.degree_u(), a.degree_u() / 2) *
                binomial<Exact>(a.degree_v(), a.degree_v() / 2) >=
            1);
  }
}
