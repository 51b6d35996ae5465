#pragma once
// The exact definition of a face that a model surface is a rational B-spline copy of:
// an elementary surface of a CAD file (plane, cylinder, cone, sphere, torus) in its
// own parameters, and the map from the model's (u, v) to them. The CAD reader fills
// it (ModelSurface::analytic); native formats have none. The region map and the
// point labels decide such a face from this closed form, not from its rounded copy.
//
// In the source's parameters (a, b), with the frame's origin o and axes x, y, z:
//   plane     P = o + a x + b y
//   cylinder  P = o + r (cos a x + sin a y) + b z
//   cone      P = o + (r + b sin w)(cos a x + sin a y) + b cos w z      (w: semi-angle)
//   sphere    P = o + r cos b (cos a x + sin a y) + r sin b z
//   torus     P = o + (R + r cos b)(cos a x + sin a y) + r sin b z
// and the model point (u, v) is P(map_u.to_occt(u), map_v.to_occt(v)) in exact
// arithmetic. The maps are increasing, so the model's n = S_u x S_v points where
// P_a x P_b does: away from the axis (or centre, or the torus's core circle) when the
// frame is right-handed ((x cross y) . z = 1), towards it when it is left-handed.
#include <vector>

#include <regionmill/kernel/parameter_map.h>
#include <regionmill/kernel/vec.h>

namespace regionmill {

enum class AnalyticKind { Plane, Cylinder, Cone, Sphere, Torus };
/// "plane", "cylinder", "cone", "sphere", "torus".
const char* to_string(AnalyticKind k);

/// An orthonormal frame (right- or left-handed).
struct Frame {
  Vec3 origin = Vec3::Zero();
  Vec3 x = Vec3::UnitX(), y = Vec3::UnitY(), z = Vec3::UnitZ();
};

class AnalyticForm {
 public:
  /// @throws ArgumentError when a value is not finite, the frame is not orthonormal
  ///         (to 1e-9), a radius is not positive (the cone's may be 0), the cone's
  ///         semi-angle is not in (-pi/2, pi/2) \ {0}, or a map does not fit the kind
  ///         (angle directions have breaks, sorted and increasing; the others none).
  static AnalyticForm plane(const Frame& f, ParameterMap u, ParameterMap v);
  static AnalyticForm cylinder(const Frame& f, double radius, ParameterMap u, ParameterMap v);
  static AnalyticForm cone(const Frame& f, double radius, double semi_angle, ParameterMap u,
                           ParameterMap v);
  static AnalyticForm sphere(const Frame& f, double radius, ParameterMap u, ParameterMap v);
  static AnalyticForm torus(const Frame& f, double major_radius, double minor_radius,
                            ParameterMap u, ParameterMap v);

  AnalyticKind kind() const { return kind_; }
  const Frame& frame() const { return frame_; }
  /// Cylinder, sphere: r; cone: r at b = 0; torus: R; plane: 0.
  double radius() const { return radius_; }
  /// Torus: r; otherwise 0.
  double minor_radius() const { return minor_; }
  /// Cone: w; otherwise 0.
  double semi_angle() const { return angle_; }
  const ParameterMap& map_u() const { return u_; }
  const ParameterMap& map_v() const { return v_; }
  /// P_a x P_b (and the model's S_u x S_v) points away from the axis, centre or core
  /// circle: the frame is right-handed.
  bool outward() const { return frame_.x.cross(frame_.y).dot(frame_.z) > 0; }

  /// P at source parameters (a, b), in double.
  Vec3 evaluate_source(double a, double b) const;
  /// P at model parameters (u, v), in double.
  Vec3 evaluate(double u, double v) const;

  /// Model lines v = const where K = 0 on a face whose other points have K != 0: the
  /// torus's parabolic circles cos b = 0 (for R > r), each enclosed rigorously, whose
  /// enclosure meets [v0, v1]; in increasing order. Empty for the other kinds.
  std::vector<Enclosure> parabolic_lines(double v0, double v1) const;
  /// Model lines v = const where n = 0: the sphere's poles (b = +-pi/2) and the cone's
  /// apex (r + b sin w = 0), enclosed rigorously, whose enclosure meets [v0, v1].
  std::vector<Enclosure> singular_lines(double v0, double v1) const;
  /// The certified sign of K (-1, 0, 1) at every model point with v in [v0, v1], or 2
  /// when the closed form does not decide it there (a parabolic or singular line's
  /// enclosure meets [v0, v1], or a torus with R <= r). K does not depend on u.
  int gauss_sign(double v0, double v1) const;

 private:
  AnalyticForm(AnalyticKind k, const Frame& f, double radius, double minor, double angle,
               ParameterMap u, ParameterMap v);
  AnalyticKind kind_;
  Frame frame_;
  double radius_, minor_, angle_;
  ParameterMap u_, v_;
};

}  // namespace regionmill
