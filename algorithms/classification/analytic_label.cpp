#include <regionmill/classification/analytic_label.h>

#include <cmath>
#include <string>

#include <regionmill/kernel/error.h>
#include <regionmill/kernel/number_text.h>

namespace regionmill {

std::optional<PointLabel> analytic_point_label(const AnalyticForm& form, bool flip_normal, double u,
                                               double v) {
  if (!std::isfinite(u) || !std::isfinite(v))
    throw ArgumentError("analytic_point_label: (u, v) = (" + format_double(u) + ", " +
                        format_double(v) + ") is not finite");
  // K and n's side do not depend on u.
  const int k = form.gauss_sign(v, v);
  const double b = form.map_v().to_occt(v);
  double K = 0;
  if (form.kind() == AnalyticKind::Sphere) K = 1 / (form.radius() * form.radius());
  if (form.kind() == AnalyticKind::Torus) {
    const double r = form.minor_radius();
    K = std::cos(b) / (r * (form.radius() + r * std::cos(b)));
  }
  const bool away = form.outward() != flip_normal;
  switch (k) {
    case 1:
      return PointLabel{away ? SurfaceLabel::Convex : SurfaceLabel::Concave, Certificate::Analytic,
                        K};
    case -1:
      return PointLabel{SurfaceLabel::Saddle, Certificate::Analytic, K};
    case 0:
      return PointLabel{
          form.kind() == AnalyticKind::Plane ? SurfaceLabel::Flat : SurfaceLabel::Developable,
          Certificate::Analytic, 0.0};
    default:
      return std::nullopt;
  }
}

}  // namespace regionmill
