#pragma once
// Shared generators for the tests: random NURBS with dyadic data, so that
// translations and 2^k scalings are exact.
#include <random>
#include <vector>

#include <regionmill/kernel/nurbs_surface.h>

namespace regionmill::test {

/// Uniform dyadic value k * 2^-bits in [lo, hi].
inline double dyadic(std::mt19937_64& rng, double lo, double hi, int bits = 10) {
  const double scale = std::ldexp(1.0, bits);
  std::uniform_int_distribution<long long> d(static_cast<long long>(std::ceil(lo * scale)),
                                             static_cast<long long>(std::floor(hi * scale)));
  return static_cast<double>(d(rng)) / scale;
}

/// Clamped knot vector with `spans` spans and random dyadic interior knots,
/// interior multiplicities 1..max_mult.
inline std::vector<double> random_knots(std::mt19937_64& rng, int p, int spans, int max_mult = 1) {
  std::vector<double> k(static_cast<std::size_t>(p + 1), 0.0);
  std::vector<double> inner;
  for (int i = 1; i < spans; ++i)
    inner.push_back(static_cast<double>(i) / spans + dyadic(rng, -0.25, 0.25, 8) / spans);
  std::sort(inner.begin(), inner.end());
  inner.erase(std::unique(inner.begin(), inner.end()), inner.end());
  std::uniform_int_distribution<int> m(1, std::max(1, std::min(max_mult, p)));
  for (double x : inner) k.insert(k.end(), static_cast<std::size_t>(m(rng)), x);
  k.insert(k.end(), static_cast<std::size_t>(p + 1), 1.0);
  return k;
}

/// Random surface of degrees (p, q) over a grid-like control net with dyadic
/// perturbations (so it is not self-folding), optionally rational.
inline NurbsSurface random_surface(std::mt19937_64& rng, int p, int q, int spans_u, int spans_v,
                                   bool rational, int max_mult = 1, double bumpiness = 1.0) {
  std::vector<double> ku = random_knots(rng, p, spans_u, max_mult),
                      kv = random_knots(rng, q, spans_v, max_mult);
  const int nu = static_cast<int>(ku.size()) - p - 1, nv = static_cast<int>(kv.size()) - q - 1;
  std::vector<Vec3> pts;
  std::vector<double> w;
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      pts.emplace_back(i + dyadic(rng, -0.25, 0.25), j + dyadic(rng, -0.25, 0.25),
                       dyadic(rng, -bumpiness, bumpiness));
      w.push_back(rational ? dyadic(rng, 0.5, 2.0, 6) : 1.0);
    }
  return NurbsSurface(p, q, std::move(ku), std::move(kv), std::move(pts),
                      rational ? std::move(w) : std::vector<double>{});
}

inline double uniform(std::mt19937_64& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

/// z = -(X^3 / 300 + Y^2 / 20) on [-10, 10]^2 as one Bezier patch of degree (3, 2), u and
/// v linear in X and Y (X = 10 x, x = -1 + 2u; x^3 has the Bernstein coefficients
/// (-1, 1, -1, 1), y^2 (1, -1, 1)). f_XX f_YY = X / 500: K has the sign of X, a dome
/// (convex seen from +z, the normal's side) for X > 0, a saddle for X < 0; the parabolic
/// curve is X = 0, C(Y) = (0, Y, -Y^2 / 20).
inline NurbsSurface monge_dome_saddle() {
  const double x[4] = {-1, -1.0 / 3, 1.0 / 3, 1}, x3[4] = {-1, 1, -1, 1};
  const double y[3] = {-1, 0, 1}, y2[3] = {1, -1, 1};
  std::vector<Vec3> pts;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 3; ++j)
      pts.emplace_back(10 * x[i], 10 * y[j], -(1000 * x3[i] / 300 + 100 * y2[j] / 20));
  return NurbsSurface(3, 2, {0, 0, 0, 0, 1, 1, 1, 1}, {0, 0, 0, 1, 1, 1}, std::move(pts));
}

}  // namespace regionmill::test
