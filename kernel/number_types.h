#pragma once
// The number types every templated geometry routine is instantiated with, and
// the few operations the generic code needs beyond + - * /.
//
//  * double           plain floating point (fast, uncertified)
//  * Bounded          double with a forward error bound (static filter)
//  * Interval         CGAL::Interval_nt_advanced: callers hold a
//                     CGAL::Protect_FPU_rounding<true> while computing with it
//  * Exact            CGAL::Gmpq, exact rationals; every double is one
#include <CGAL/Gmpq.h>
#include <CGAL/Gmpz.h>
#include <CGAL/Interval_nt.h>

#include <algorithm>
#include <cmath>

#include <regionmill/kernel/static_filter.h>

namespace regionmill {

using Interval = CGAL::Interval_nt_advanced;
using Exact = CGAL::Gmpq;

/// Sign of a number: -1, 0, +1.
enum class Sign : int { Negative = -1, Zero = 0, Positive = 1 };

inline Sign sign_of(int s) {
  return s < 0 ? Sign::Negative : (s > 0 ? Sign::Positive : Sign::Zero);
}
inline Sign operator-(Sign s) {
  return static_cast<Sign>(-static_cast<int>(s));
}
inline Sign operator*(Sign a, Sign b) {
  return static_cast<Sign>(static_cast<int>(a) * static_cast<int>(b));
}

/// Number-type traits used by the generic code.
template <class T>
struct NumberTraits;

template <>
struct NumberTraits<double> {
  static double from(double x) { return x; }
  /// a - b for exact double inputs (the static filter treats it as one input).
  static double diff(double a, double b) { return a - b; }
  static double from_integer(const CGAL::Gmpz& z) { return z.to_double(); }
  static double to_double(double x) { return x; }
};

template <>
struct NumberTraits<Bounded> {
  static Bounded from(double x) { return Bounded(x); }
  static Bounded diff(double a, double b) { return Bounded::difference(a, b); }
  static Bounded from_integer(const CGAL::Gmpz& z) { return Bounded::rounded(z.to_double()); }
  static double to_double(const Bounded& x) { return x.value(); }
};

template <>
struct NumberTraits<Interval> {
  static Interval from(double x) { return Interval(x); }
  static Interval diff(double a, double b) { return Interval(a) - Interval(b); }
  static Interval from_integer(const CGAL::Gmpz& z) {
    return Interval(CGAL::to_interval(z).first, CGAL::to_interval(z).second);
  }
  static double to_double(const Interval& x) { return CGAL::to_double(x); }
};

template <>
struct NumberTraits<Exact> {
  static Exact from(double x) { return Exact(x); }
  static Exact diff(double a, double b) { return Exact(a) - Exact(b); }
  static Exact from_integer(const CGAL::Gmpz& z) { return Exact(z); }
  static double to_double(const Exact& x) { return CGAL::to_double(x); }
};

/// Convert a double (an exact rational) to T.
template <class T>
T num(double x) {
  return NumberTraits<T>::from(x);
}

/// a - b of two exact doubles, as T (one rounding for floating types).
template <class T>
T diff(double a, double b) {
  return NumberTraits<T>::diff(a, b);
}

/// Binomial coefficient C(n, k) as T (exact for Exact, enclosed for Interval).
template <class T>
T binomial(int n, int k) {
  CGAL::Gmpz z;
  mpz_bin_uiui(z.mpz(), static_cast<unsigned long>(n), static_cast<unsigned long>(k));
  return NumberTraits<T>::from_integer(z);
}

/// Sets the rounding mode that Interval arithmetic needs for its lifetime; a
/// no-op for the other number types. Every public routine that computes with
/// Interval holds one, so callers never have to.
template <class T>
struct RoundingGuard {};
template <>
struct RoundingGuard<Interval> {
  CGAL::Protect_FPU_rounding<true> protect;
};

/// Predicates that hold only when certain (an interval must not straddle).
inline bool certainly_positive(double x) {
  return x > 0;
}
inline bool certainly_negative(double x) {
  return x < 0;
}
inline bool exactly_zero(double x) {
  return x == 0;
}
inline bool certainly_positive(const Bounded& x) {
  return x.value() > 0 && x.sign_certain();
}
inline bool certainly_negative(const Bounded& x) {
  return x.value() < 0 && x.sign_certain();
}
inline bool exactly_zero(const Bounded& x) {
  return x.magnitude() == 0;
}
inline bool certainly_positive(const Interval& x) {
  return x.inf() > 0;
}
inline bool certainly_negative(const Interval& x) {
  return x.sup() < 0;
}
inline bool exactly_zero(const Interval& x) {
  return x.inf() == 0 && x.sup() == 0;
}
inline bool certainly_positive(const Exact& x) {
  return CGAL::sign(x) > 0;
}
inline bool certainly_negative(const Exact& x) {
  return CGAL::sign(x) < 0;
}
inline bool exactly_zero(const Exact& x) {
  return CGAL::sign(x) == 0;
}

/// Lattice min/max: the result bounds both arguments (for Interval, elementwise
/// on the endpoints).
inline double lattice_min(double a, double b) {
  return a < b ? a : b;
}
inline double lattice_max(double a, double b) {
  return a < b ? b : a;
}
inline Exact lattice_min(const Exact& a, const Exact& b) {
  return a < b ? a : b;
}
inline Exact lattice_max(const Exact& a, const Exact& b) {
  return a < b ? b : a;
}
inline Interval lattice_min(const Interval& a, const Interval& b) {
  return Interval(std::min(a.inf(), b.inf()), std::min(a.sup(), b.sup()));
}
inline Interval lattice_max(const Interval& a, const Interval& b) {
  return Interval(std::max(a.inf(), b.inf()), std::max(a.sup(), b.sup()));
}

/// Certified sign of an interval or exact number; Zero is also returned for an
/// interval containing 0 — use `decided()` first.
inline bool decided(const Interval& x) {
  return x.inf() > 0 || x.sup() < 0 || (x.inf() == 0 && x.sup() == 0);
}
inline Sign sign_of(const Interval& x) {
  return x.inf() > 0 ? Sign::Positive : (x.sup() < 0 ? Sign::Negative : Sign::Zero);
}
inline Sign sign_of(const Exact& x) {
  return sign_of(CGAL::sign(x));
}
inline Sign sign_of_double(double x) {
  return x > 0 ? Sign::Positive : (x < 0 ? Sign::Negative : Sign::Zero);
}

}  // namespace regionmill
