#pragma once
// NURBS curve of any degree, rational or not; validated on construction.
#include <vector>

#include <regionmill/kernel/knot_vector.h>
#include <regionmill/kernel/vec.h>

namespace regionmill {

/// Point and derivatives of a curve at one parameter.
struct CurveDerivatives {
  Vec3 c;    ///< C(t)
  Vec3 ct;   ///< C'(t)
  Vec3 ctt;  ///< C''(t)
};

class NurbsCurve {
 public:
  /// @param weights empty for a polynomial curve, else one weight > 0 per point.
  /// @throws NurbsError when counts mismatch, a value is not finite or a weight <= 0.
  NurbsCurve(KnotVector knots, std::vector<Vec3> points, std::vector<double> weights = {});
  NurbsCurve(int degree, std::vector<double> knots, std::vector<Vec3> points,
             std::vector<double> weights = {});

  int degree() const { return knots_.degree(); }
  const KnotVector& knots() const { return knots_; }
  int count() const { return static_cast<int>(points_.size()); }
  const std::vector<Vec3>& points() const { return points_; }
  /// Weights, one per point (all 1 for a polynomial curve).
  const std::vector<double>& weights() const { return weights_; }
  bool rational() const { return rational_; }
  double front() const { return knots_.front(); }
  double back() const { return knots_.back(); }

  /// @throws NurbsError (Parameter) when t is outside the domain.
  Vec3 evaluate(double t) const;
  /// Point, first and second derivative (quotient rule for rational curves).
  /// @throws NurbsError (Parameter)
  CurveDerivatives derivatives(double t) const;

  /// The same curve with t inserted `times` more times (Boehm).
  /// @throws NurbsError when t is outside the open domain or the multiplicity would exceed degree.
  NurbsCurve insert_knot(double t, int times = 1) const;
  /// Bezier pieces, one per non-empty span, each on its own span interval.
  std::vector<NurbsCurve> bezier_segments() const;

 private:
  KnotVector knots_;
  std::vector<Vec3> points_;
  std::vector<double> weights_;
  bool rational_;
};

}  // namespace regionmill
