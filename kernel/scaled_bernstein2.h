#pragma once
// Bivariate polynomials with integer coefficients in the scaled Bernstein basis
// s^i (1-s)^(m-i) t^j (1-t)^(n-j): a_ij = C(m, i) C(n, j) c_ij for the Bernstein
// coefficients c_ij. In this basis a product is a plain convolution of the
// coefficient arrays and a derivative stays integer (d_i = (i+1) a_(i+1) - (m-i) a_i),
// so exact curvature numerators need no division and no gcd until the end; the
// binomials are positive, so a_ij and c_ij have the same sign.
//
// Products go through Kronecker substitution: both arrays are packed into one
// integer each (coefficient k at bit k * b, b large enough that no sum of terms
// overflows into its neighbour), multiplied once by GMP (FFT for large operands)
// and unpacked as balanced digits. For a degree (44, 76) product this is one
// multiplication of two ~2 Mbit integers instead of 10^6 small ones.
#include <gmpxx.h>

#include <vector>

#include <regionmill/kernel/bernstein2.h>

namespace regionmill {

class ScaledBernstein2 {
 public:
  /// The zero polynomial of degree (m, n). @throws ArgumentError when m or n < 0
  explicit ScaledBernstein2(int m = 0, int n = 0);
  /// @throws ArgumentError when a.size() != (m+1)(n+1)
  ScaledBernstein2(int m, int n, std::vector<mpz_class> a);

  int degree_u() const { return m_; }
  int degree_v() const { return n_; }
  const std::vector<mpz_class>& coefficients() const { return a_; }
  const mpz_class& operator()(int i, int j) const { return a_[idx(i, j)]; }
  mpz_class& operator()(int i, int j) { return a_[idx(i, j)]; }

  /// Exact partial derivatives (degree 0 stays degree 0, as in Bernstein2).
  ScaledBernstein2 derivative_u() const;
  ScaledBernstein2 derivative_v() const;
  /// @throws ArgumentError when m < degree_u() or n < degree_v()
  ScaledBernstein2 elevate(int m, int n) const;
  /// Largest bit length of |a_ij| (0 for the zero polynomial).
  std::size_t max_bits() const;
  /// The Bernstein coefficients times 2^-e, e >= 0 chosen so that the largest has
  /// magnitude below 2 (so rounding to double neither overflows nor loses the large
  /// ones); e is returned in *exponent when given. Each coefficient is the quotient
  /// a_ij / (C(m, i) C(n, j) 2^e) in lowest terms, reduced without a large gcd.
  Bernstein2<Exact> to_bernstein(long* exponent = nullptr) const;

  friend ScaledBernstein2 operator+(const ScaledBernstein2& a, const ScaledBernstein2& b);
  friend ScaledBernstein2 operator-(const ScaledBernstein2& a, const ScaledBernstein2& b);
  /// Kronecker-substitution product.
  friend ScaledBernstein2 operator*(const ScaledBernstein2& a, const ScaledBernstein2& b);

 private:
  std::size_t idx(int i, int j) const { return static_cast<std::size_t>(i * (n_ + 1) + j); }
  int m_, n_;
  std::vector<mpz_class> a_;
};

/// One term sign * a * b of a sum of products.
struct ScaledProduct {
  const ScaledBernstein2* a;
  const ScaledBernstein2* b;
  int sign;  ///< +1 or -1
};

/// sum_k sign_k a_k b_k by Kronecker substitution with one unpacking: the products
/// are accumulated packed. Terms of lower degree are elevated to the highest one.
/// @throws ArgumentError when terms is empty or a sign is not +-1
ScaledBernstein2 sum_of_products(const std::vector<ScaledProduct>& terms);

/// The same product by direct convolution (mpz_addmul per pair of coefficients): the
/// reference the Kronecker product is tested and measured against.
ScaledBernstein2 multiply_naive(const ScaledBernstein2& a, const ScaledBernstein2& b);

}  // namespace regionmill
