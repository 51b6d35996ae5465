#pragma once
// Univariate polynomials in Bernstein form on [0, 1], generic in the number type
// (double, Interval, Exact; explicitly instantiated for those three).
#include <utility>
#include <vector>

#include <regionmill/kernel/error.h>
#include <regionmill/kernel/number_types.h>

namespace regionmill {

/// What the coefficients alone certify about the sign of a polynomial on its box
/// (convex hull property).
enum class CoefficientSign {
  Positive,  ///< every coefficient certainly > 0: the polynomial is > 0
  Negative,  ///< every coefficient certainly < 0
  Zero,      ///< every coefficient is exactly 0: the polynomial vanishes identically
  Mixed,     ///< not decided by the coefficients (mixed signs, or intervals straddling 0)
};
const char* to_string(CoefficientSign s);

/// f(t) = sum_i c_i C(n,i) t^i (1-t)^(n-i), t in [0, 1].
template <class T>
class Bernstein {
 public:
  /// The zero polynomial of degree n.
  /// @throws ArgumentError when n < 0
  explicit Bernstein(int n = 0);
  /// @throws ArgumentError when `c` is empty
  explicit Bernstein(std::vector<T> c);

  int degree() const { return static_cast<int>(c_.size()) - 1; }
  const std::vector<T>& coefficients() const { return c_; }
  const T& operator[](int i) const { return c_[static_cast<std::size_t>(i)]; }
  T& operator[](int i) { return c_[static_cast<std::size_t>(i)]; }

  /// de Casteljau evaluation at t.
  T evaluate(const T& t) const;
  /// f' (degree n-1; the zero polynomial of degree 0 when n = 0).
  Bernstein derivative() const;
  /// The same polynomial written with degree m >= degree().
  /// @throws ArgumentError when m < degree()
  Bernstein elevate(int m) const;
  /// Pieces on [0, t] and [t, 1], each reparametrised to [0, 1].
  std::pair<Bernstein, Bernstein> split(const T& t) const;
  /// The piece on [a, b] reparametrised to [0, 1]. Callers keep 0 <= a < b <= 1 (they
  /// restrict to pieces of [0, 1]; near_intervals checks its range): unchecked here, a
  /// hot step, and for intervals the order may not be decidable.
  Bernstein restrict(const T& a, const T& b) const;
  CoefficientSign coefficient_sign() const;
  /// (min, max) of the coefficients: by the convex hull property the polynomial's
  /// values on [0, 1] lie between them (for Interval: lattice min and max).
  std::pair<T, T> coefficient_range() const;

  friend Bernstein operator+(const Bernstein& a, const Bernstein& b) { return add(a, b, false); }
  friend Bernstein operator-(const Bernstein& a, const Bernstein& b) { return add(a, b, true); }
  /// Product (degree m + n): h_k = sum_{i+j=k} C(m,i) C(n,j) / C(m+n,k) f_i g_j.
  friend Bernstein operator*(const Bernstein& a, const Bernstein& b) { return multiply(a, b); }
  friend Bernstein operator*(const T& s, const Bernstein& a) { return scale(a, s); }

 private:
  static Bernstein add(const Bernstein& a, const Bernstein& b, bool subtract);
  static Bernstein multiply(const Bernstein& a, const Bernstein& b);
  static Bernstein scale(const Bernstein& a, const T& s);
  std::vector<T> c_;
};

extern template class Bernstein<double>;
extern template class Bernstein<Interval>;
extern template class Bernstein<Exact>;

}  // namespace regionmill
