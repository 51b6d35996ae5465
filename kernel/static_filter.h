#pragma once
// Static floating-point filter: a double that carries a rigorous forward error
// bound, the way CGAL's static filters bound an expression from the magnitudes
// of its inputs.
//
// Invariant (Higham, "Accuracy and Stability", ch. 3): the computed value is
// v = sum_i m_i (1 + theta_i) with |theta_i| <= gamma_k, k = depth(), where the
// m_i are the monomials of the exact expression (over exact double inputs).
// magnitude() computes sum |m_i| with the same structure, so
//     |v - exact| <= gamma_k / (1 - gamma_k) * magnitude().
// The invariant assumes no underflow or overflow in products and quotients;
// FpFlagGuard detects both, and a caller whose guard trips must not trust the
// bound (it falls back to interval arithmetic).
//
// Division is only allowed by an input or a single rounding of inputs whose
// monomials share a sign (depth <= 1 and magnitude == |value|, e.g. a knot
// difference): such b is b_exact (1 + delta), so a / b keeps the monomial form.
#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace regionmill {

class Bounded {
 public:
  Bounded() = default;  // uninitialised, like double
  /// An exact input.
  explicit Bounded(double x) : v_(x), m_(std::fabs(x)), k_(0) {}
  /// a - b for exact inputs a, b: one rounding, relative error <= u.
  static Bounded difference(double a, double b) {
    Bounded r;
    r.v_ = a - b;
    r.m_ = std::fabs(r.v_);
    r.k_ = 1;
    return r;
  }
  /// A value already rounded once from an exact one (e.g. a large binomial).
  static Bounded rounded(double x) {
    Bounded r(x);
    r.k_ = 1;
    return r;
  }

  /// A value computed elsewhere whose invariant the caller guarantees: the
  /// computed value v of an exact expression whose monomials have absolute sum
  /// m (computed with the same operations), after at most k roundings along
  /// any monomial. Used by hand-vectorised kernels (surface_derivatives.h).
  static Bounded from_parts(double v, double m, int k) {
    Bounded r;
    r.v_ = v;
    r.m_ = m;
    r.k_ = k;
    return r;
  }

  double value() const { return v_; }
  double magnitude() const { return m_; }
  int depth() const { return k_; }
  /// True when division by this value keeps the error analysis valid.
  bool relative() const { return k_ <= 1 && m_ == std::fabs(v_); }

  /// Upper bound on |value() - exact value|, valid when no FP flag tripped.
  double error_bound() const {
    // gamma_k/(1-gamma_k) <= (k+1) u for k < 1e6, including the rounding of
    // this product. u = 2^-52 rather than 2^-53 so that the bound also holds
    // under a directed rounding mode left set by a caller.
    return m_ * (static_cast<double>(k_ + 1) * 0x1p-52);
  }
  /// True when the sign of the exact value is certainly the sign of value().
  bool sign_certain() const { return std::fabs(v_) > error_bound() || m_ == 0.0; }

  friend Bounded operator+(const Bounded& a, const Bounded& b) {
    Bounded r;
    r.v_ = a.v_ + b.v_;
    r.m_ = a.m_ + b.m_;
    r.k_ = std::max(a.k_, b.k_) + 1;
    return r;
  }
  friend Bounded operator-(const Bounded& a, const Bounded& b) {
    Bounded r;
    r.v_ = a.v_ - b.v_;
    r.m_ = a.m_ + b.m_;
    r.k_ = std::max(a.k_, b.k_) + 1;
    return r;
  }
  friend Bounded operator-(const Bounded& a) {
    Bounded r = a;
    r.v_ = -a.v_;
    return r;
  }
  friend Bounded operator*(const Bounded& a, const Bounded& b) {
    Bounded r;
    r.v_ = a.v_ * b.v_;
    r.m_ = a.m_ * b.m_;
    r.k_ = a.k_ + b.k_ + 1;
    return r;
  }
  /// Throws std::logic_error unless b.relative(): a programming error, not a data error.
  friend Bounded operator/(const Bounded& a, const Bounded& b) {
    if (!b.relative()) throw std::logic_error("Bounded: division by a computed quantity");
    Bounded r;
    r.v_ = a.v_ / b.v_;
    r.m_ = a.m_ / std::fabs(b.v_);
    r.k_ = a.k_ + b.k_ + 1;
    return r;
  }
  Bounded& operator+=(const Bounded& b) { return *this = *this + b; }
  Bounded& operator-=(const Bounded& b) { return *this = *this - b; }
  Bounded& operator*=(const Bounded& b) { return *this = *this * b; }

 private:
  // No default member initialisers: Bounded stays trivial, so the fixed-size
  // buffers of the basis evaluation cost nothing to create.
  double v_;
  double m_;
  int k_;
};

/// Watches the floating-point underflow/overflow/invalid/divide-by-zero flags
/// over its lifetime: `tripped()` tells whether any was raised since
/// construction. On destruction the caller's flags are restored exactly: what
/// the filtered computation raised is its own business (it falls back), and the
/// caller's raised flags survive. MXCSR is written only when the flags differ,
/// which keeps the common path cheap.
/// Values whose bound must be trusted are passed through `touch()` first, so
/// the compiler has computed them before the flags are read.
class FpFlagGuard {
 public:
  FpFlagGuard();
  ~FpFlagGuard();
  FpFlagGuard(const FpFlagGuard&) = delete;
  FpFlagGuard& operator=(const FpFlagGuard&) = delete;
  bool tripped() const;
  template <class... D>
  static void touch(D&... d) {
    (barrier(d), ...);
  }

 private:
  static void barrier(double& d) {
#if defined(__x86_64__) || defined(__SSE2__)
    asm volatile("" : "+x"(d));
#else
    asm volatile("" : "+m"(d));
#endif
  }
  unsigned saved_;
};

#if defined(__SSE2__)
// MXCSR exception flags: IE 0x01, ZE 0x04, OE 0x08, UE 0x10 (not DE, PE).
inline FpFlagGuard::FpFlagGuard() {
  saved_ = __builtin_ia32_stmxcsr();
  if (saved_ & 0x1Du) __builtin_ia32_ldmxcsr(saved_ & ~0x1Du);
}
inline FpFlagGuard::~FpFlagGuard() {
  const unsigned cur = __builtin_ia32_stmxcsr();
  if ((cur & 0x1Du) != (saved_ & 0x1Du)) __builtin_ia32_ldmxcsr((cur & ~0x1Du) | (saved_ & 0x1Du));
}
inline bool FpFlagGuard::tripped() const {
  return (__builtin_ia32_stmxcsr() & 0x1Du) != 0;
}
#endif

}  // namespace regionmill
