#pragma once
// Certified labels of points of a face from its analytic definition (a plane,
// cylinder, cone, sphere or torus of a CAD file, kernel/analytic_form.h) instead of
// its rounded rational B-spline copy: the closed form's sign of K, and n's side.
#include <optional>

#include <regionmill/classification/point_classifier.h>
#include <regionmill/kernel/analytic_form.h>

namespace regionmill {

/// The label of the model point (u, v) with certificate Analytic, and K in double
/// (for information), or nothing where the closed form does not decide it: within the
/// enclosure of a torus's parabolic circle, a sphere's pole or a cone's apex (a few
/// ulps wide), and on a torus with R <= r. Plane: flat; cylinder, cone: developable;
/// sphere: convex or concave; torus: convex or concave where cos b > 0, saddle where
/// cos b < 0. Convex (and a cylinder or cone bending away from n) where n points away
/// from the axis, centre or core circle (AnalyticForm::outward), unless flipped. Beyond
/// the face's domain the label is that of the elementary surface the face lies on.
/// @throws ArgumentError when u or v is not finite
std::optional<PointLabel> analytic_point_label(const AnalyticForm& form, bool flip_normal, double u,
                                               double v);

}  // namespace regionmill
