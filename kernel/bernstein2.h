#pragma once
// Tensor-product bivariate polynomials in Bernstein form on [0,1]^2, generic in
// the number type (explicitly instantiated for double, Interval, Exact). The
// curvature numerators of a Bezier patch live here.
#include <array>
#include <utility>
#include <vector>

#include <regionmill/kernel/bernstein.h>
#include <regionmill/kernel/error.h>

namespace regionmill {

/// f(s,t) = sum_ij c_ij B^m_i(s) B^n_j(t); c_ij stored row-major (i along s).
template <class T>
class Bernstein2 {
 public:
  /// The zero polynomial of degree (m, n). @throws ArgumentError when m or n < 0
  Bernstein2(int m = 0, int n = 0);
  /// @throws ArgumentError when c.size() != (m+1)(n+1)
  Bernstein2(int m, int n, std::vector<T> c);

  int degree_u() const { return m_; }
  int degree_v() const { return n_; }
  const std::vector<T>& coefficients() const { return c_; }
  const T& operator()(int i, int j) const { return c_[idx(i, j)]; }
  T& operator()(int i, int j) { return c_[idx(i, j)]; }

  T evaluate(const T& s, const T& t) const;
  Bernstein2 derivative_u() const;
  Bernstein2 derivative_v() const;
  /// @throws ArgumentError when m < degree_u() or n < degree_v()
  Bernstein2 elevate(int m, int n) const;
  std::pair<Bernstein2, Bernstein2> split_u(const T& s) const;
  std::pair<Bernstein2, Bernstein2> split_v(const T& t) const;
  /// Piece on [s0,s1] x [t0,t1], reparametrised to [0,1]^2. Callers keep 0 <= s0 < s1 <= 1,
  /// the same for t (SurfaceBernstein::box_bounds checks its box): unchecked, as restrict.
  Bernstein2 restrict(const T& s0, const T& s1, const T& t0, const T& t1) const;
  /// Univariate polynomial t -> f(s, t).
  Bernstein<T> at_u(const T& s) const;
  /// Univariate polynomial s -> f(s, t).
  Bernstein<T> at_v(const T& t) const;
  CoefficientSign coefficient_sign() const;
  /// g(t, s) = f(s, t): the roles of the two variables swapped.
  Bernstein2 transposed() const;
  /// Coefficients of the edge s = 0 (row 0), s = 1, t = 0 (column 0), t = 1 as
  /// univariate polynomials (the restrictions to those edges).
  Bernstein<T> edge_s0() const;
  Bernstein<T> edge_s1() const;
  Bernstein<T> edge_t0() const;
  Bernstein<T> edge_t1() const;
  /// (min, max) of the coefficients, bounding the values on [0,1]^2.
  std::pair<T, T> coefficient_range() const;

  friend Bernstein2 operator+(const Bernstein2& a, const Bernstein2& b) { return add(a, b, false); }
  friend Bernstein2 operator-(const Bernstein2& a, const Bernstein2& b) { return add(a, b, true); }
  friend Bernstein2 operator*(const Bernstein2& a, const Bernstein2& b) { return multiply(a, b); }
  friend Bernstein2 operator*(const T& s, const Bernstein2& a) { return scale(a, s); }

 private:
  std::size_t idx(int i, int j) const { return static_cast<std::size_t>(i * (n_ + 1) + j); }
  static Bernstein2 add(const Bernstein2& a, const Bernstein2& b, bool subtract);
  static Bernstein2 multiply(const Bernstein2& a, const Bernstein2& b);
  static Bernstein2 scale(const Bernstein2& a, const T& s);
  /// In place: the half [s, 1] (keep_right) or [0, s] of the split along u (v) at s, the
  /// same coefficients as split_u (split_v) computes. w and other: scratch.
  void keep_u(const T& s, bool keep_right, std::vector<T>& w, std::vector<T>& other);
  void keep_v(const T& t, bool keep_right, std::vector<T>& w, std::vector<T>& other);
  int m_, n_;
  std::vector<T> c_;
};

/// Vector-valued polynomials are arrays of scalar ones; dot() and cross() of
/// kernel/vec.h apply (the curvature numerators use them).
template <class T>
using Bernstein2Vec3 = std::array<Bernstein2<T>, 3>;

extern template class Bernstein2<double>;
extern template class Bernstein2<Interval>;
extern template class Bernstein2<Exact>;

}  // namespace regionmill
