#pragma once
// Tensor-product NURBS surface of any degrees, rational or not; validated on
// construction, immutable afterwards.
#include <cmath>
#include <vector>

#include <regionmill/kernel/knot_vector.h>
#include <regionmill/kernel/nurbs_curve.h>
#include <regionmill/kernel/vec.h>

namespace regionmill {

/// Point and partial derivatives up to order 2 at one parameter point.
struct SurfaceDerivatives {
  Vec3 s, su, sv, suu, suv, svv;
  /// Unnormalised normal n = S_u x S_v.
  Vec3 normal() const { return su.cross(sv); }
};

/// Axis-aligned box.
struct Box3 {
  Vec3 lo = Vec3::Constant(0.0);
  Vec3 hi = Vec3::Constant(0.0);
  double diagonal() const { return (hi - lo).norm(); }
};

class NurbsSurface {
 public:
  /// @param points row-major: points[i * count_v() + j], i along u, j along v.
  /// @param weights empty (polynomial) or one weight > 0 per point, same layout. Stored
  ///        normalised (the same surface): all equal -> all 1; largest beyond 2^+-64 ->
  ///        all scaled by a power of two so that the largest lies in [1, 2).
  /// @throws NurbsError when counts mismatch, a value is not finite or a weight <= 0
  ///         (KnotVector validates the knots and degrees).
  NurbsSurface(KnotVector knots_u, KnotVector knots_v, std::vector<Vec3> points,
               std::vector<double> weights = {});
  NurbsSurface(int degree_u, int degree_v, std::vector<double> knots_u, std::vector<double> knots_v,
               std::vector<Vec3> points, std::vector<double> weights = {});

  int degree_u() const { return ku_.degree(); }
  int degree_v() const { return kv_.degree(); }
  const KnotVector& knots_u() const { return ku_; }
  const KnotVector& knots_v() const { return kv_; }
  int count_u() const { return ku_.count(); }
  int count_v() const { return kv_.count(); }
  const Vec3& point(int i, int j) const {
    return points_[static_cast<std::size_t>(i * count_v() + j)];
  }
  double weight(int i, int j) const {
    return weights_[static_cast<std::size_t>(i * count_v() + j)];
  }
  const std::vector<Vec3>& points() const { return points_; }
  const std::vector<double>& weights() const { return weights_; }
  /// True when some weight differs from 1.
  bool rational() const { return rational_; }
  bool contains(double u, double v) const { return ku_.contains(u) && kv_.contains(v); }
  /// @throws NurbsError (Parameter) unless (u, v) is finite and in the domain (cheap:
  ///         inline comparisons, for the evaluations that check their parameters).
  void check_parameter(double u, double v) const {
    if (!(std::isfinite(u) && std::isfinite(v) && contains(u, v))) parameter_error(u, v);
  }

  /// @throws NurbsError (Parameter) outside the domain.
  Vec3 evaluate(double u, double v) const;
  /// Cartesian derivatives by the rational quotient rule.
  /// @throws NurbsError (Parameter) outside the domain.
  SurfaceDerivatives derivatives(double u, double v) const;

  /// Box of the control points (contains the surface).
  Box3 control_box() const;
  /// Number of Bezier patches (non-empty span pairs).
  int patch_count() const { return ku_.span_count() * kv_.span_count(); }

  /// Same surface with u (resp. v) inserted `times` more times.
  /// @throws NurbsError when the knot is outside the open domain or the multiplicity would exceed
  /// the degree.
  NurbsSurface insert_knot_u(double u, int times = 1) const;
  NurbsSurface insert_knot_v(double v, int times = 1) const;
  /// Bezier patch (a, b): a-th non-empty u span, b-th non-empty v span, on its own parameter box.
  NurbsSurface bezier_patch(int a, int b) const;
  /// All Bezier patches, a-major.
  std::vector<NurbsSurface> bezier_patches() const;
  /// Iso curve v -> S(u, v) at fixed u (exact in exact arithmetic: degree_v, knots_v).
  NurbsCurve iso_curve_at_u(double u) const;
  /// Iso curve u -> S(u, v) at fixed v.
  NurbsCurve iso_curve_at_v(double v) const;
  /// x -> A x + b applied to the control points (weights unchanged).
  NurbsSurface transformed(const Mat3& a, const Vec3& b) const;
  /// The surface with u reversed (flips the normal, keeps the shape).
  NurbsSurface reversed_u() const;

 private:
  [[noreturn]] void parameter_error(double u, double v) const;
  KnotVector ku_, kv_;
  std::vector<Vec3> points_;
  std::vector<double> weights_;
  /// Equal weights become 1 (polynomial); weights beyond 2^+-64 are scaled by the power of
  /// two that puts the largest in [1, 2) (exact: the same surface).
  void normalise_weights();
  bool rational_;
};

}  // namespace regionmill
