#pragma once
// A bivariate Bernstein polynomial known up to a positive factor, with integer
// coefficients: the exact path of the sign maps, which only asks for signs. Halving a
// cell (de Casteljau at 1/2 in both variables) is additions and shifts of integers, and
// dividing out a vanishing edge multiplies by small integers, so no rational arithmetic,
// no gcd and no denominators are involved; common powers of two are shifted out after
// each step so the integers grow only as the values' digits require. (The rational
// de Casteljau reduces every intermediate by a gcd: for numerators of degree (12, 84)
// that made each exact cell cost milliseconds.)
#include <gmpxx.h>

#include <vector>

#include <regionmill/kernel/bernstein2.h>

namespace regionmill {

/// An edge of [0, 1]^2: s = 0, s = 1, t = 0, t = 1.
enum class BoxEdge { S0, S1, T0, T1 };

class IntegerBernstein2 {
 public:
  /// A positive multiple of `f` (its coefficients times the lcm of their denominators).
  explicit IntegerBernstein2(const Bernstein2<Exact>& f);

  int degree_u() const { return m_; }
  int degree_v() const { return n_; }
  const mpz_class& operator()(int i, int j) const { return c_[idx(i, j)]; }

  /// The sign every coefficient certifies (Positive, Negative, Zero) or Mixed.
  CoefficientSign coefficient_sign() const;
  /// The same for the coefficients on one edge (the restriction to that edge).
  CoefficientSign edge_sign(BoxEdge e) const;

  /// A positive multiple of the piece on a quarter of [0, 1]^2, reparametrised to
  /// [0, 1]^2: quadrant 0 is s, t <= 1/2, 1 is s <= 1/2 <= t, 2 is t <= 1/2 <= s, 3 is
  /// s, t >= 1/2.
  IntegerBernstein2 quadrant(int q) const;

  /// A positive multiple of f / s, f / (1 - s), f / t or f / (1 - t).
  /// @throws ArgumentError unless f vanishes on that edge and its degree there is > 0
  IntegerBernstein2 divide_edge(BoxEdge e) const;

  /// Interval coefficients enclosing a positive multiple of the polynomial (scaled by a
  /// power of two so the largest is near 1): an enclosure as tight as doubles allow,
  /// relative to this polynomial's own magnitude.
  Bernstein2<Interval> enclosure() const;

 private:
  IntegerBernstein2(int m, int n) : m_(m), n_(n), c_(static_cast<std::size_t>((m + 1) * (n + 1))) {}
  std::size_t idx(int i, int j) const { return static_cast<std::size_t>(i * (n_ + 1) + j); }
  /// Shifts out the power of two common to all coefficients.
  void normalise();
  int m_ = 0, n_ = 0;
  std::vector<mpz_class> c_;
};

}  // namespace regionmill
