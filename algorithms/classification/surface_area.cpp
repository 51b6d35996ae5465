#include <regionmill/classification/surface_area.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <regionmill/kernel/error.h>
#include <regionmill/kernel/number_text.h>

namespace regionmill {

namespace {

// Gauss-Legendre nodes on [0, 1] and weights (sum 1), for n = 1..8.
struct Rule {
  std::array<double, 8> x, w;
};

Rule gauss(int n) {
  static const double nodes[8][8] = {
      {0},
      {-0.5773502691896257, 0.5773502691896257},
      {-0.7745966692414834, 0, 0.7745966692414834},
      {-0.8611363115940526, -0.3399810435848563, 0.3399810435848563, 0.8611363115940526},
      {-0.9061798459386640, -0.5384693101056831, 0, 0.5384693101056831, 0.9061798459386640},
      {-0.9324695142031521, -0.6612093864662645, -0.2386191860831969, 0.2386191860831969,
       0.6612093864662645, 0.9324695142031521},
      {-0.9491079123427585, -0.7415311855993945, -0.4058451513773972, 0, 0.4058451513773972,
       0.7415311855993945, 0.9491079123427585},
      {-0.9602898564975363, -0.7966664774136267, -0.5255324099163290, -0.1834346424956498,
       0.1834346424956498, 0.5255324099163290, 0.7966664774136267, 0.9602898564975363}};
  static const double weights[8][8] = {
      {2},
      {1, 1},
      {0.5555555555555556, 0.8888888888888888, 0.5555555555555556},
      {0.3478548451374538, 0.6521451548625461, 0.6521451548625461, 0.3478548451374538},
      {0.2369268850561891, 0.4786286704993665, 0.5688888888888889, 0.4786286704993665,
       0.2369268850561891},
      {0.1713244923791704, 0.3607615730481386, 0.4679139345726910, 0.4679139345726910,
       0.3607615730481386, 0.1713244923791704},
      {0.1294849661688697, 0.2797053914892766, 0.3818300505051189, 0.4179591836734694,
       0.3818300505051189, 0.2797053914892766, 0.1294849661688697},
      {0.1012285362903763, 0.2223810344533745, 0.3137066458778873, 0.3626837833783620,
       0.3626837833783620, 0.3137066458778873, 0.2223810344533745, 0.1012285362903763}};
  if (n < 1 || n > 8) throw ArgumentError("gauss: n must be 1..8");
  Rule r{};
  for (int i = 0; i < n; ++i) {
    r.x[i] = 0.5 * (nodes[n - 1][i] + 1.0);
    r.w[i] = 0.5 * weights[n - 1][i];
  }
  return r;
}

double clampu(const NurbsSurface& s, double u) {
  return std::clamp(u, s.knots_u().front(), s.knots_u().back());
}
double clampv(const NurbsSurface& s, double v) {
  return std::clamp(v, s.knots_v().front(), s.knots_v().back());
}

}  // namespace

double quad_area(const NurbsSurface& s, const std::array<Vec2, 4>& q, int n, int split) {
  if (n < 1 || n > 8 || split < 1)
    throw ArgumentError("quad_area: n must be in 1..8 and split >= 1 (they are " +
                        std::to_string(n) + " and " + std::to_string(split) + ")");
  for (const Vec2& c : q)
    if (!c.allFinite())
      throw ArgumentError("quad_area: corner (" + format_double(c.x()) + ", " +
                          format_double(c.y()) + ") is not finite");
  const Rule r = gauss(n);
  double total = 0;
  for (int a = 0; a < split; ++a)
    for (int b = 0; b < split; ++b)
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          const double x = (a + r.x[i]) / split, y = (b + r.x[j]) / split;
          // Bilinear map P(x, y) and its Jacobian.
          const Vec2 p =
              (1 - x) * (1 - y) * q[0] + x * (1 - y) * q[1] + x * y * q[2] + (1 - x) * y * q[3];
          const Vec2 px = (1 - y) * (q[1] - q[0]) + y * (q[2] - q[3]);
          const Vec2 py = (1 - x) * (q[3] - q[0]) + x * (q[2] - q[1]);
          const double jac = std::fabs(px.x() * py.y() - px.y() * py.x());
          const double nn = s.derivatives(clampu(s, p.x()), clampv(s, p.y())).normal().norm();
          total += r.w[i] * r.w[j] * nn * jac / (split * split);
        }
  return total;
}

double box_area(const NurbsSurface& s, double u0, double u1, double v0, double v1) {
  const double du = s.knots_u().back() - s.knots_u().front(),
               dv = s.knots_v().back() - s.knots_v().front();
  const int split =
      std::clamp(static_cast<int>(std::ceil(8.0 * std::max((u1 - u0) / du, (v1 - v0) / dv))), 1, 8);
  return quad_area(s, {Vec2(u0, v0), Vec2(u1, v0), Vec2(u1, v1), Vec2(u0, v1)}, 5, split);
}

}  // namespace regionmill
