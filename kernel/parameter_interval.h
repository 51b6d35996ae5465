#pragma once
// Points of a parameter interval by fraction, never outside it.
#include <algorithm>

namespace regionmill {

/// The point at fraction x in [0, 1] of the parameter interval [a, b] (a <= b).
/// The exact value a + x (b - a) lies in [a, b], but its floating-point evaluation
/// need not: a + 1 * (b - a) rounds to one ulp above b for many (a, b) (hammer.iges:
/// u in [-0.00293838206, 0.717049977] gives 0.71704997700000006 > b), and b is the
/// surface's last knot, so evaluating there throws. The ends are therefore returned
/// exactly, and an interior value is clamped to [a, b]: the clamp only undoes that
/// rounding (it moves a value by at most one rounding error of the affine map, never
/// a value whose exact counterpart is outside the interval). For x = k / 2^m this is
/// a + (b - a) * k / 2^m bit for bit wherever that lies in [a, b].
inline double lerp_in(double a, double b, double x) {
  if (x <= 0) return a;
  if (x >= 1) return b;
  return std::clamp(a + x * (b - a), a, b);
}

}  // namespace regionmill
