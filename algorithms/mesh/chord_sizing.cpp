#include <regionmill/mesh/chord_sizing.h>

#include <algorithm>
#include <cmath>
#include <string>

#include <regionmill/kernel/error.h>
#include <regionmill/kernel/number_text.h>

namespace regionmill {

SpanSecondDerivatives span_second_derivatives(const NurbsSurface& s, double u0, double u1,
                                              double v0, double v1) {
  SpanSecondDerivatives m;
  for (int i = 0; i <= 4; ++i) {
    for (int j = 0; j <= 4; ++j) {
      // a + (b - a) can round past b: keep the samples in the rectangle (in the domain).
      const double u = std::min(u0 + (u1 - u0) * i / 4.0, u1);
      const double v = std::min(v0 + (v1 - v0) * j / 4.0, v1);
      const SurfaceDerivatives d = s.derivatives(u, v);
      m.suu = std::max(m.suu, d.suu.norm());
      m.suv = std::max(m.suv, d.suv.norm());
      m.svv = std::max(m.svv, d.svv.norm());
    }
  }
  return m;
}

namespace {
double cross_split(const SpanSecondDerivatives& m) {
  return m.suu > 0 && m.svv > 0 ? std::sqrt(m.suu / m.svv) : 1.0;
}
}  // namespace

double SpanSecondDerivatives::bound_u() const {
  return suu + cross_split(*this) * suv;
}
double SpanSecondDerivatives::bound_v() const {
  return svv + suv / cross_split(*this);
}

int chord_segments(double width, double bound, double tol, int min_segments, int max_segments) {
  if (!(tol > 0))
    throw ArgumentError("chord_segments: the tolerance must be > 0 (it is " + format_double(tol) +
                        ")");
  if (min_segments > max_segments)
    throw ArgumentError("chord_segments: min_segments " + std::to_string(min_segments) +
                        " > max_segments " + std::to_string(max_segments));
  const double h = std::sqrt(8.0 * tol / (3.0 * 1.5 * std::max(bound, 1e-300)));
  const double n = std::ceil(width / h);
  return static_cast<int>(
      std::clamp(n, static_cast<double>(min_segments), static_cast<double>(max_segments)));
}

}  // namespace regionmill
