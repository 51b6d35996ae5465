#pragma once
// The symbolic side of local-gouge trimming (paper eq. 6): for a curve
// piece C(u) and the parabolic polylines R (segments R(w) = A + w (B - A)), the
// u-intervals where min_w Q(u, w) < 0 with Q = ||C(u) - R(w)||^2 - r^2, found by
// Bernstein subdivision of Q (homogeneous for rational C: Q w_c^2 keeps the sign) in
// interval arithmetic. Independent of the AABB tree of gouge_classifier.h: the two
// answers are cross-checked by the planner.
#include <array>
#include <vector>

#include <regionmill/kernel/iso_curve.h>
#include <regionmill/kernel/vec.h>

namespace regionmill {

struct ParamInterval {
  double lo = 0, hi = 0;
};

struct ProximityOptions {
  /// Interval boundaries are located to this width in the curve's running parameter
  /// (surface units): a piece narrower than this that neither test decides counts as
  /// near (conservative: it goes to the ball end).
  double resolution = 1e-10;
};

struct ProximityResult {
  std::vector<ParamInterval> near;  ///< increasing, disjoint, merged
  long boxes = 0;                   ///< sub-intervals examined
  long unresolved = 0;              ///< resolution-wide pieces counted as near
};

/// Where the curve piece `curve` (homogeneous, local parameter s in [0,1] mapping to
/// [t_lo, t_hi]) comes closer than r to some segment, restricted to [a, b].
/// @throws ArgumentError unless t_lo <= a < b <= t_hi and r > 0 (finite)
ProximityResult near_intervals(const HomogeneousCurve& curve, double t_lo, double t_hi, double a,
                               double b, const std::vector<std::array<Vec3, 2>>& segments, double r,
                               const ProximityOptions& options = {});

/// Is p closer than r to segment [A, B]? +1 certainly (squared distance < r^2), -1
/// certainly not (>= r^2 up to rounding enclosed in intervals: an exact tie is -1 only
/// when the intervals prove it), 0 when the interval evaluation cannot decide.
int symbolic_point_closer(const Vec3& p, double r, const std::array<Vec3, 2>& segment);

}  // namespace regionmill
