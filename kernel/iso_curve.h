#pragma once
// Iso curves of a NURBS surface as rigorous Bernstein pieces: per Bezier span
// of the running parameter, the homogeneous components (w x, w y, w z, w) of the curve
// as Bernstein<Interval> polynomials in the span's local parameter, each coefficient
// enclosing the exact one. Also rigorous enclosures of position and curvature over a
// parameter box, which the planner's step-over and gouge tests rely on.
#include <array>
#include <memory>
#include <vector>

#include <regionmill/kernel/bernstein.h>
#include <regionmill/kernel/bernstein2.h>
#include <regionmill/kernel/direction.h>
#include <regionmill/kernel/nurbs_surface.h>

namespace regionmill {

/// Homogeneous components of a curve piece: [0..2] = w x, w y, w z; [3] = w.
using HomogeneousCurve = std::array<Bernstein<Interval>, 4>;

/// Enclosures over a parameter box of one Bezier patch.
struct BoxBounds {
  std::array<Interval, 3> position;  ///< S over the box
  /// Upper bound of the largest principal curvature measured "bending away from the
  /// (possibly flipped) normal" (positive on convex regions); +inf when n may vanish.
  double bend_away_max = 0;
  /// Upper bounds of the normal curvature "bending away" across the iso curves: in the
  /// tangent direction perpendicular to S_u (curves running along u; index 0) or to S_v
  /// (along v; index 1). The scallop between neighbouring passes lies in that normal
  /// section. Never above bend_away_max (both bound it); +inf when n may vanish.
  std::array<double, 2> bend_away_across = {0, 0};
  /// K > 0 and L' < 0 (flipped as the normal is) everywhere in the box.
  bool certainly_convex = false;
  /// K > 0 and L' < 0 somewhere in the box is not excluded.
  bool possibly_convex = true;
};

/// The Bezier patches of one surface in interval homogeneous Bernstein form, computed
/// once (knot insertion in Interval), then cheap iso-curve extraction.
class SurfaceBernstein {
 public:
  explicit SurfaceBernstein(std::shared_ptr<const NurbsSurface> surface);

  const NurbsSurface& surface() const { return *surface_; }
  /// Span breakpoints of u and v (increasing, distinct).
  const std::vector<double>& breaks(Direction direction) const {
    return direction == Direction::U ? bu_ : bv_;
  }
  int spans(Direction direction) const { return static_cast<int>(breaks(direction).size()) - 1; }
  /// Span index of a parameter (the greater one on a breakpoint, the last at the end).
  int span_of(Direction direction, double x) const;
  /// The 4 homogeneous components of patch (a, b) in local (s, t) in [0,1]^2.
  const std::array<Bernstein2<Interval>, 4>& patch(int a, int b) const;

  /// The iso curve that runs along `direction` (U: along u at v = iso; V: along v at
  /// u = iso) on span `span` of the running parameter, in that span's local parameter.
  /// @throws ArgumentError unless iso lies in the domain of the other parameter and span
  ///         is a span of `direction`
  HomogeneousCurve iso_span(Direction direction, double iso, int span) const;

  /// Bounds over the box [s0,s1] x [t0,t1] (local) of patch (a, b).
  /// @throws ArgumentError unless (a, b) is a patch, 0 <= s0 < s1 <= 1 and 0 <= t0 < t1 <= 1
  BoxBounds box_bounds(int a, int b, double s0, double s1, double t0, double t1,
                       bool flip_normal) const;

  /// box_bounds(), tightened where the interval bound is loose: a box whose curvature
  /// bounds exceed 1.5 times the curvatures at its centre plus `slack` (curvature units:
  /// 1 / model units; negative values taken as 0), or are infinite, is bounded again from
  /// the derivatives' polynomial numerators (rational patches up to bicubic) and, if still
  /// loose, split in four, at most `depth` times. The bounds are the largest of the
  /// pieces' (each is rigorous, and so is their maximum); the centre values only decide
  /// where to split.
  /// @throws ArgumentError as box_bounds, or when slack < 0 or depth is not in [0, 8]
  BoxBounds refined_box_bounds(int a, int b, double s0, double s1, double t0, double t1,
                               bool flip_normal, double slack, int depth) const;

 private:
  /// box_bounds(); `numerators`: a rational patch's derivatives from their polynomial
  /// numerators (tighter, dearer) rather than by the quotient rule.
  BoxBounds bounds(int a, int b, double s0, double s1, double t0, double t1, bool flip_normal,
                   bool numerators) const;

  std::shared_ptr<const NurbsSurface> surface_;
  std::vector<double> bu_, bv_;
  std::vector<std::array<Bernstein2<Interval>, 4>> patches_;  // a * spans_v + b
};

/// Local parameter of x in [lo, hi] as an interval (rounding enclosed), clamped to [0, 1].
Interval local_parameter(double x, double lo, double hi);

}  // namespace regionmill
