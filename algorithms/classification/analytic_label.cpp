#include <regionmill/classification/analytic_label.h>

#include <cmath>

namespace regionmill {

std::optional<PointLabel> analytic_point_label(const AnalyticForm& form, bool flip_normal, double u,
                                               double v) {
  (void)u;  // K and n's side do not depend on u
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
