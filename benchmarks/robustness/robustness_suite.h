#pragma once
// Robustness benchmark suite: surface families that are hard for
// floating-point curvature signs, three ways of computing the label of a point
// side by side, each compared with exact rational truth.
//
//  * naive double   point_numerators<double>, label from the signs of kappa, L', n
//  * interval-only  point_numerators<Interval>; undecided when an interval that
//                   matters contains 0 (no exact fallback)
//  * certified      PointClassifier: static filter -> interval -> exact rationals
//  * truth          point_numerators<Exact> (every double is a rational, so the
//                   exact signs are the truth); a subsample is cross-checked
//                   against the symbolic patch numerators (PatchCurvature::exact()),
//                   an independent formula path (Bernstein products, local (s, t)).
//
// Labels are compared at the level the point formulas decide: degenerate (n = 0),
// saddle (kappa < 0), zero (kappa = 0: parabolic, developable or flat — telling
// those apart is a property of the whole Bezier patch, decided exactly by the
// classifier and checked separately on the exactly developable families),
// convex (kappa > 0, L' < 0), concave (kappa > 0, L' > 0).
//
// Header-only so that the benchmark program and the Catch2 test
// (tests/classification/test_robustness_families.cpp) run the very same code; the
// library code of the project is not touched. Nothing here prints.
#include <CGAL/Gmpq.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <regionmill/classification/curvature_numerators.h>
#include <regionmill/classification/point_classifier.h>
#include <regionmill/classification/point_curvature.h>
#include <regionmill/classification/region_map.h>
#include <regionmill/kernel/analytic_surfaces.h>
#include <regionmill/kernel/model.h>
#include <regionmill/kernel/number_types.h>
#include <regionmill/mesh/tessellation.h>

namespace regionmill::robustness {

// ---------------------------------------------------------------- options

struct SuiteOptions {
  /// Sample points per row (case) of the table. 1000 keeps the full suite under
  /// two minutes on a loaded 2-core machine; the test uses a few dozen.
  int points = 1000;
  /// Seed of every random choice (control points, transforms, points).
  std::uint64_t seed = 20261213;
  /// Each method's pass over a case's points is repeated until this much time
  /// has been spent (at least once), so that the fast methods' ns/label are not
  /// clock noise. 0: one pass.
  double min_timing_seconds = 0.02;
  /// Run the mesh-vs-symbolic comparison (tessellate() vs compute_region_map())
  /// on the first `mesh_surfaces` surfaces of each case that allows it.
  bool mesh = true;
  int mesh_surfaces = 2;
  /// Only the cases whose family contains this text (empty: all).
  std::string family_filter;
  /// Relative tolerance of the region map used for the comparison.
  double region_tolerance = 1e-3;
  /// Points per case cross-checked against the symbolic exact numerators
  /// (cost grows fast with the degree; patches of degree > symbolic_max_degree skip it).
  int symbolic_points = 16;
  int symbolic_max_degree = 5;
};

// ---------------------------------------------------------------- random numbers

/// splitmix64: deterministic on every platform (the std distributions are not
/// specified bit for bit across standard libraries).
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : s_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (s_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  /// [0, 1) with 53 random bits.
  double unit() { return static_cast<double>(next() >> 11) * 0x1p-53; }
  /// Integer in [lo, hi].
  int integer(int lo, int hi) {
    return lo + static_cast<int>(next() % static_cast<std::uint64_t>(hi - lo + 1));
  }
  double uniform(double a, double b) { return a + (b - a) * unit(); }
  double sign() { return (next() >> 63) ? 1.0 : -1.0; }

 private:
  std::uint64_t s_;
};

// ---------------------------------------------------------------- labels

/// The label classes compared (see the file comment); Undecided only for interval-only.
enum class KClass { Degenerate, Saddle, Zero, Convex, Concave, Undecided };

inline const char* to_string(KClass k) {
  switch (k) {
    case KClass::Degenerate:
      return "degenerate";
    case KClass::Saddle:
      return "saddle";
    case KClass::Zero:
      return "zero";
    case KClass::Convex:
      return "convex";
    case KClass::Concave:
      return "concave";
    case KClass::Undecided:
      return "undecided";
  }
  return "?";
}

inline int sgn(double x) {
  return x > 0 ? 1 : (x < 0 ? -1 : 0);
}
inline int sgn(const Exact& x) {
  return CGAL::sign(x);
}

/// Label from numerators whose signs are taken at face value (double) or are exact.
template <class T>
KClass class_from_signs(const PointNumerators<T>& pn) {
  if (sgn(pn.n[0]) == 0 && sgn(pn.n[1]) == 0 && sgn(pn.n[2]) == 0) return KClass::Degenerate;
  const int k = sgn(pn.kappa);
  if (k < 0) return KClass::Saddle;
  // A NaN kappa (overflow) compares false both ways: naive double calls it zero.
  if (k == 0) return KClass::Zero;
  return sgn(pn.L) < 0 ? KClass::Convex : KClass::Concave;
}

/// Exact rational truth.
inline KClass exact_class(const NurbsSurface& s, double u, double v) {
  return class_from_signs(point_numerators<Exact>(s, u, v));
}

/// The uncertified baseline: the same numerators in plain double.
inline KClass naive_class(const NurbsSurface& s, double u, double v) {
  return class_from_signs(point_numerators<double>(s, u, v));
}

/// Interval arithmetic alone: undecided whenever an interval that matters contains 0
/// and is not exactly [0, 0].
inline KClass interval_class(const NurbsSurface& s, double u, double v) {
  [[maybe_unused]] RoundingGuard<Interval> guard;
  const PointNumerators<Interval> pn = point_numerators<Interval>(s, u, v);
  bool all_zero = true, some_nonzero = false;
  for (const Interval& c : pn.n) {
    if (!exactly_zero(c)) all_zero = false;
    if (certainly_positive(c) || certainly_negative(c)) some_nonzero = true;
  }
  if (all_zero) return KClass::Degenerate;
  if (!some_nonzero || !decided(pn.kappa)) return KClass::Undecided;
  const Sign k = sign_of(pn.kappa);
  if (k == Sign::Negative) return KClass::Saddle;
  if (k == Sign::Zero) return KClass::Zero;
  if (certainly_negative(pn.L)) return KClass::Convex;
  if (certainly_positive(pn.L)) return KClass::Concave;
  return KClass::Undecided;
}

inline KClass class_of(SurfaceLabel l) {
  switch (l) {
    case SurfaceLabel::Convex:
      return KClass::Convex;
    case SurfaceLabel::Concave:
      return KClass::Concave;
    case SurfaceLabel::Saddle:
      return KClass::Saddle;
    case SurfaceLabel::Parabolic:
    case SurfaceLabel::Developable:
    case SurfaceLabel::Flat:
      return KClass::Zero;
    case SurfaceLabel::Degenerate:
      return KClass::Degenerate;
  }
  return KClass::Undecided;
}

// ---------------------------------------------------------------- cases

struct Sample {
  int surface = 0;
  double u = 0, v = 0;
};

/// One row of the table: surfaces, points on them, and what is known by construction.
struct Case {
  std::string family;   ///< e.g. "developable+eps"
  std::string variant;  ///< e.g. "eps=2^-40"
  std::vector<NurbsSurface> surfaces;
  std::vector<Sample> samples;
  /// Every surface has K == 0 identically (by construction): the certified
  /// label must then be developable (or degenerate where n = 0).
  bool exactly_developable = false;
  /// The mesh-vs-symbolic comparison is run for this case (SuiteOptions::mesh), on
  /// surfaces [mesh_skip, mesh_skip + SuiteOptions::mesh_surfaces).
  bool mesh = true;
  int mesh_skip = 0;
};

namespace detail {

inline std::vector<double> bezier_knots(int p) {
  std::vector<double> k(static_cast<std::size_t>(p + 1), 0.0);
  k.insert(k.end(), static_cast<std::size_t>(p + 1), 1.0);
  return k;
}

inline bool representable(const Exact& x, double& d) {
  d = CGAL::to_double(x);
  return std::isfinite(d) && Exact(d) == x;
}

/// x -> A x + b with dyadic A (entries k/8) and b (k/4), applied exactly: retried
/// until every transformed coordinate is an exact double (so a point that was exactly
/// parabolic stays so: kappa' = det(A)^2 kappa). Affine maps break the axis alignment
/// that lets doubles cancel exactly. Returns the surface unchanged if no try fits.
inline NurbsSurface dyadic_affine(const NurbsSurface& s, Rng& rng) {
  for (int attempt = 0; attempt < 64; ++attempt) {
    double a[3][3], b[3];
    for (auto& row : a)
      for (double& x : row) x = rng.integer(-16, 16) / 8.0;
    for (double& x : b) x = rng.integer(-8, 8) / 4.0;
    const double det = a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) -
                       a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
                       a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
    if (std::fabs(det) < 0.5) continue;
    std::vector<Vec3> pts;
    bool ok = true;
    for (const Vec3& p : s.points()) {
      Vec3 q;
      for (int r = 0; r < 3 && ok; ++r) {
        Exact x(b[r]);
        for (int c = 0; c < 3; ++c) x += Exact(a[r][c]) * Exact(p[c]);
        ok = representable(x, q[r]);
      }
      if (!ok) break;
      pts.push_back(q);
    }
    if (ok) return NurbsSurface(s.knots_u(), s.knots_v(), std::move(pts), s.weights());
  }
  return s;
}

/// Control points multiplied by `factor`, rounded to double (a decimal scale like 1e-3
/// is not a power of two: the rounded surface is the one the truth is computed on).
inline NurbsSurface scaled(const NurbsSurface& s, double factor) {
  std::vector<Vec3> pts;
  for (const Vec3& p : s.points()) pts.push_back(p * factor);
  return NurbsSurface(s.knots_u(), s.knots_v(), std::move(pts), s.weights());
}

/// P_ij = F_i + G_j: a translational surface S = F(u) + G(v), so S_uv = 0, M' = 0 and
/// kappa = L'N' with L' = det(F'', F', G'). Where F'' = 0 (an inflection of a planar
/// F with linear x), kappa = 0 exactly along the whole iso line.
inline NurbsSurface translational(int p, const std::vector<double>& knots_u,
                                  const std::vector<Vec3>& f, int q, const std::vector<Vec3>& g) {
  std::vector<Vec3> pts;
  for (const Vec3& a : f)
    for (const Vec3& b : g) pts.push_back(a + b);
  return NurbsSurface(p, q, knots_u, bezier_knots(q), std::move(pts));
}

/// Bezier profile values y_0..y_p whose second differences d_k are antisymmetric
/// (d_k = -d_{p-2-k}, d_0 != 0): y'' is odd about u = 1/2, so it changes sign there.
inline std::vector<double> inflection_profile(int p, Rng& rng) {
  std::vector<double> d(static_cast<std::size_t>(p - 1), 0.0);
  for (int k = 0; k < p - 1; ++k) {
    const int m = p - 2 - k;
    if (k < m) {
      d[k] = rng.integer(1, 6) * rng.sign();
      d[m] = -d[k];
    }
  }
  std::vector<double> y{static_cast<double>(rng.integer(-3, 3)),
                        static_cast<double>(rng.integer(-3, 3))};
  for (int k = 0; k + 2 <= p; ++k) y.push_back(d[k] + 2 * y[k + 1] - y[k]);
  return y;
}

/// A space curve G_0..G_q with integer coordinates, mostly along z.
inline std::vector<Vec3> space_curve(int q, Rng& rng) {
  std::vector<Vec3> g;
  for (int j = 0; j <= q; ++j)
    g.emplace_back(rng.integer(-2, 2), rng.integer(-2, 2), 2.0 * j + rng.integer(-1, 1));
  return g;
}

/// Translational Bezier surface of degree (p, q) with kappa = 0 exactly on u = 1/2.
inline NurbsSurface inflection_surface(int p, int q, Rng& rng) {
  const std::vector<double> y = inflection_profile(p, rng);
  std::vector<Vec3> f;
  for (int i = 0; i <= p; ++i) f.emplace_back(i, y[static_cast<std::size_t>(i)], 0.0);
  return translational(p, bezier_knots(p), f, q, space_curve(q, rng));
}

/// Random Bezier patch with dyadic control points: a jittered grid, heights in [-2, 2].
inline NurbsSurface random_dyadic(int p, int q, Rng& rng) {
  std::vector<Vec3> pts;
  for (int i = 0; i <= p; ++i)
    for (int j = 0; j <= q; ++j)
      pts.emplace_back(i + rng.integer(-8, 8) / 32.0, j + rng.integer(-8, 8) / 32.0,
                       rng.integer(-64, 64) / 32.0);
  return NurbsSurface(p, q, bezier_knots(p), bezier_knots(q), std::move(pts));
}

/// 1/2 +- d with d in [2^-k, 2^-k+1) carrying random low bits (rounded to double), k in
/// [kmin, kmax]: a point near the line u = 1/2 whose basis values are not short dyadics.
inline double near_half(Rng& rng, int kmin, int kmax) {
  return 0.5 + rng.sign() * std::ldexp(1.0 + rng.unit(), -rng.integer(kmin, kmax));
}

/// A random double in the surface's domain.
inline std::pair<double, double> random_uv(const NurbsSurface& s, Rng& rng) {
  return {rng.uniform(s.knots_u().front(), s.knots_u().back()),
          rng.uniform(s.knots_v().front(), s.knots_v().back())};
}

/// Base surface plus `copies` dyadic affine images.
inline std::vector<NurbsSurface> with_affine_copies(const NurbsSurface& s, int copies, Rng& rng) {
  std::vector<NurbsSurface> out{s};
  for (int c = 0; c < copies; ++c) out.push_back(dyadic_affine(s, rng));
  return out;
}

/// `count` samples, surfaces in turn; `pick(surface index, k-th sample)` gives (u, v).
template <class Pick>
std::vector<Sample> samples(int count, int surfaces, Pick pick) {
  std::vector<Sample> out;
  for (int k = 0; k < count; ++k) {
    const int s = k % surfaces;
    const std::pair<double, double> uv = pick(s, k);
    out.push_back({s, uv.first, uv.second});
  }
  return out;
}

/// Extrusion (a_i, b_j, c_i): a generalised cylinder, K == 0; random dyadic profile.
inline NurbsSurface random_extrusion(int p, int q, Rng& rng) {
  std::vector<double> a, b, c;
  for (int i = 0; i <= p; ++i) {
    a.push_back(i + rng.integer(-4, 4) / 16.0);
    c.push_back(rng.integer(-32, 32) / 16.0);
  }
  // A profile with zero second differences would be planar (flat), not developable.
  if (p >= 2 && c[0] - 2 * c[1] + c[2] == 0) c[1] += 0.25;
  for (int j = 0; j <= q; ++j) b.push_back(1.5 * j + rng.integer(-4, 4) / 16.0);
  return analytic::extrusion(a, b, c);
}

/// Cone over a random dyadic cubic: P_i0 = apex for every i (the edge v = 0 collapses).
inline NurbsSurface random_cone(Rng& rng) {
  const Vec3 apex(rng.integer(-4, 4) / 4.0, rng.integer(-4, 4) / 4.0, 4.0);
  std::vector<Vec3> pts;
  for (int i = 0; i <= 3; ++i) {
    pts.push_back(apex);
    pts.emplace_back(i + rng.integer(-8, 8) / 16.0, rng.integer(-16, 16) / 16.0, 0.0);
  }
  return NurbsSurface(3, 1, bezier_knots(3), bezier_knots(1), std::move(pts));
}

/// Random dyadic bicubic whose edge u = 0 collapses to one point.
inline NurbsSurface collapsed_patch(Rng& rng) {
  const NurbsSurface r = random_dyadic(3, 3, rng);
  std::vector<Vec3> pts = r.points();
  for (int j = 0; j <= 3; ++j) pts[static_cast<std::size_t>(j)] = Vec3(0.0, 1.5, 0.25);
  return NurbsSurface(3, 3, bezier_knots(3), bezier_knots(3), std::move(pts));
}

/// Moves about a third of the coordinates of the interior control rows by a relative
/// eps: x -> x +- eps 2^floor(log2 |x|) (0 -> +-eps), an exact double for eps >= 2^-52,
/// so the surface is exactly eps (relatively) away from the developable one.
inline NurbsSurface perturbed(const NurbsSurface& s, double eps, Rng& rng) {
  std::vector<Vec3> pts = s.points();
  auto move = [&](double& x) {
    const double e = rng.sign() * (x == 0 ? eps : std::ldexp(eps, std::ilogb(x)));
    double d;
    if (!representable(Exact(x) + Exact(e), d)) return false;
    x = d;
    return true;
  };
  int changed = 0;
  for (int i = 1; i + 1 < s.count_u(); ++i)
    for (int j = 0; j < s.count_v(); ++j)
      for (int c = 0; c < 3; ++c)
        if (rng.integer(0, 2) == 0)
          changed += move(pts[static_cast<std::size_t>(i * s.count_v() + j)][c]);
  if (changed == 0) move(pts[static_cast<std::size_t>(s.count_v())][0]);  // something must move
  return NurbsSurface(s.knots_u(), s.knots_v(), std::move(pts), s.weights());
}

/// Cubic profile of two Bezier pieces on [0, 1/2] and [1/2, 1], each with an inflection at
/// its middle (u = 1/4, 3/4), joined C0 (triple knot) or C1 (double knot) at u = 1/2; the
/// curvature jumps there. Returns (knots, profile points (x, y, 0)), x linear in u.
inline std::pair<std::vector<double>, std::vector<Vec3>> jointed_profile(int continuity, Rng& rng) {
  auto piece = [&](double y0, double y1) {
    const double d0 = rng.integer(1, 6) * rng.sign();
    const double y2 = d0 + 2 * y1 - y0, y3 = -d0 + 2 * y2 - y1;
    return std::array<double, 4>{y0, y1, y2, y3};
  };
  const std::array<double, 4> l = piece(rng.integer(-3, 3), rng.integer(-3, 3));
  std::vector<double> knots{0, 0, 0, 0, 0.5, 0.5, 1, 1, 1, 1};
  std::vector<Vec3> f;
  if (continuity == 0) {
    knots.insert(knots.begin() + 4, 0.5);  // triple knot
    // Right piece starts at the joint with an independent tangent (a kink).
    const std::array<double, 4> r = piece(l[3], l[3] + rng.integer(-3, 3));
    for (int i = 0; i < 4; ++i) f.emplace_back(i, l[i], 0.0);
    for (int i = 1; i < 4; ++i) f.emplace_back(3 + i, r[i], 0.0);
  } else {
    // C1: y1 of the right piece continues the left tangent; x is linear either way
    // (control x 0, 1, 2, [3], 4, 5, 6 are 6 times the Greville abscissae).
    const std::array<double, 4> r = piece(l[3], 2 * l[3] - l[2]);
    for (int i = 0; i < 3; ++i) f.emplace_back(i, l[i], 0.0);
    for (int i = 1; i < 4; ++i) f.emplace_back(3 + i, r[i], 0.0);
  }
  return {knots, f};
}

}  // namespace detail

/// The families; `points` samples per case.
inline std::vector<Case> build_cases(const SuiteOptions& o) {
  using namespace detail;
  // Geometry and sample points draw from separate streams, the points' one reseeded
  // per case, so that the surfaces do not depend on the number of points (the test's
  // reduced suite sees the benchmark's surfaces).
  Rng rng(o.seed);
  Rng pr(o.seed);
  const int n = o.points;
  std::vector<Case> cases;
  auto add = [&](Case c) {
    cases.push_back(std::move(c));
    pr = Rng(o.seed ^ (0xD1B54A32D192ED03ull * (cases.size() + 1)));
  };

  // Baseline: random dyadic bicubic patches, random points.
  {
    Case c{"random-dyadic", "bicubic, random points", {}, {}};
    for (int k = 0; k < 8; ++k) c.surfaces.push_back(random_dyadic(3, 3, rng));
    c.samples = samples(n, 8, [&](int s, int) { return random_uv(c.surfaces[s], pr); });
    add(std::move(c));
  }
  // Exactly on the parabolic set: translational surfaces with an inflection line
  // u = 1/2, in general position; and the torus, whose parabolic circles lie on the
  // knot lines v = 1, 3.
  {
    Case c{"on-parabolic", "inflection line u=1/2", {}, {}};
    for (int k = 0; k < 3; ++k)
      c.surfaces.push_back(dyadic_affine(inflection_surface(3, 3, rng), rng));
    c.surfaces.push_back(dyadic_affine(inflection_surface(5, 2, rng), rng));
    c.samples = samples(n, 4, [&](int, int) { return std::make_pair(0.5, pr.unit()); });
    add(std::move(c));
    Case t{"on-parabolic", "rational torus, circles v=1,3", {}, {}};
    t.surfaces = with_affine_copies(analytic::torus(2.0, 1.0), 2, rng);
    t.samples = samples(
        n, 3, [&](int, int k) { return std::make_pair(rng.uniform(0, 4), k % 2 ? 1.0 : 3.0); });
    add(std::move(t));
  }
  // Near-tangential parabolic sets: y'' ~ (u - 1/2)^2 - eta (degree 4 in u): two
  // parabolic lines 2 sqrt(eta) apart, a double one (eta = 0), or none (eta < 0).
  for (const double e : {0.0, 0x1p-20, -0x1p-20}) {
    std::ostringstream name;
    name << (e == 0 ? "double line"
                    : (e > 0 ? "two lines 2^-10 apart" : "no line, min kappa ~2^-20"));
    Case c{"near-tangential", name.str(), {}, {}};
    for (int k = 0; k < 3; ++k) {
      const double m = 2.0 * rng.integer(1, 3);
      const double d[3] = {m * (1 - e), m * (-1 - e), m * (1 - e)};
      std::vector<double> y{static_cast<double>(rng.integer(-3, 3)),
                            static_cast<double>(rng.integer(-3, 3))};
      for (int i = 0; i < 3; ++i) y.push_back(d[i] + 2 * y[i + 1] - y[i]);
      std::vector<Vec3> f;
      for (int i = 0; i <= 4; ++i) f.emplace_back(i, y[static_cast<std::size_t>(i)], 0.0);
      c.surfaces.push_back(
          dyadic_affine(translational(4, bezier_knots(4), f, 3, space_curve(3, rng)), rng));
    }
    const double w = e == 0 ? 0.0 : 4 * std::sqrt(std::fabs(e) / 4);
    c.samples = samples(n, 3, [&](int, int k) {
      if (k % 10 == 0) return std::make_pair(0.5, pr.unit());
      if (k % 2 == 0 && w > 0) return std::make_pair(0.5 + pr.uniform(-w, w), pr.unit());
      return std::make_pair(near_half(pr, 6, 45), pr.unit());
    });
    add(std::move(c));
  }
  // Umbilics: the paraboloid z = x^2 + y^2 (umbilic at the centre) and the sphere
  // (umbilic everywhere); the monkey saddle's flat umbilic, where kappa = 0.
  {
    std::vector<Vec3> pts;
    const double x[3] = {-1, 0, 1}, xx[3] = {1, -1, 1};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) pts.emplace_back(x[i], x[j], xx[i] + xx[j]);
    const NurbsSurface parab(2, 2, bezier_knots(2), bezier_knots(2), std::move(pts));
    Case c{"umbilic", "paraboloid centre, sphere", with_affine_copies(parab, 2, rng), {}};
    c.surfaces.push_back(analytic::sphere_octant(1.0));
    c.samples = samples(n, 4, [&](int s, int) {
      if (s == 3) return std::make_pair(pr.unit(), 0.999 * pr.unit());  // away from the pole
      return std::make_pair(near_half(pr, 4, 50), near_half(pr, 4, 50));
    });
    add(std::move(c));
    Case m{"umbilic",
           "monkey saddle centre",
           with_affine_copies(analytic::monkey_saddle(), 3, rng),
           {}};
    m.samples = samples(n, 4, [&](int, int k) {
      if (k % 10 == 0) return std::make_pair(0.5, 0.5);
      if (k % 10 < 8) return std::make_pair(near_half(pr, 4, 50), near_half(pr, 4, 50));
      return std::make_pair(pr.unit(), pr.unit());
    });
    add(std::move(m));
  }
  // Exactly developable: dyadic extrusions in general position and the rational cylinder.
  std::vector<NurbsSurface> developable;
  for (int k = 0; k < 3; ++k)
    developable.push_back(dyadic_affine(random_extrusion(3, 2, rng), rng));
  {
    Case c{"developable", "exact (K == 0)", developable, {}};
    c.surfaces.push_back(dyadic_affine(analytic::cylinder(1.0, 2.0), rng));
    c.exactly_developable = true;
    c.samples = samples(n, 4, [&](int s, int) { return random_uv(c.surfaces[s], pr); });
    add(std::move(c));
  }
  // epsilon-perturbations of them: kappa ~ eps, below double noise for small eps.
  for (const int k : {20, 30, 40, 45, 50, 52}) {
    Case c{"developable+eps", "rel. eps=2^-" + std::to_string(k), {}, {}};
    // Below 2^-20 the region map's quadtree meets kappa ~ eps, which its interval
    // coefficients cannot separate from 0: it subdivides down to the tolerance (13 s
    // at 2^-40) and, at 2^-50, in exact arithmetic (stopped after two minutes). The
    // mesh comparison is therefore run for the largest eps only.
    c.mesh = k <= 20;
    for (const NurbsSurface& d : developable)
      c.surfaces.push_back(perturbed(d, std::ldexp(1.0, -k), rng));
    c.samples = samples(n, 3, [&](int s, int) { return random_uv(c.surfaces[s], pr); });
    add(std::move(c));
  }
  // Scale sweeps: an inflection surface and the torus scaled by decimal factors (the
  // control points are rounded, so the exact parabolic points become near-parabolic);
  // 1e+-60 go beyond the brief: kappa ~ scale^6 underflows / overflows in double.
  {
    const NurbsSurface infl = dyadic_affine(inflection_surface(3, 3, rng), rng);
    const NurbsSurface tor = analytic::torus(2.0, 1.0);
    for (const double f : {1e-60, 1e-6, 1e-3, 1.0, 1e3, 1e6, 1e60}) {
      std::ostringstream name;
      name << "scale " << f;
      Case c{"scale", name.str(), {detail::scaled(infl, f), detail::scaled(tor, f)}, {}};
      c.mesh = f >= 1e-6 && f <= 1e6;
      // Rounded by a decimal scale, the inflection line is no longer exactly a zero of
      // kappa but lies within ~1e-16 of the quadtree line u = 1/2: the region map then
      // resolves the sign cell by cell in exact arithmetic (19 s at 1e-3, 22 s at 1e-6
      // on this machine). Those rows compare the torus only.
      if (f < 1.0) c.mesh_skip = 1;
      c.samples = samples(n, 2, [&](int s, int k) {
        if (s == 0)
          return k % 4 == 0 ? std::make_pair(0.5, pr.unit())
                            : (k % 4 == 2 ? std::make_pair(near_half(pr, 10, 45), pr.unit())
                                          : std::make_pair(pr.unit(), pr.unit()));
        return k % 3 == 1 ? std::make_pair(pr.uniform(0, 4), 1.0)
                          : std::make_pair(pr.uniform(0, 4), pr.uniform(0, 4));
      });
      add(std::move(c));
    }
  }
  // Degrees 1..9: random dyadic patches (random points) and, from degree 3, inflection
  // surfaces of that degree (points on and near u = 1/2).
  for (int p = 1; p <= 9; ++p) {
    Case c{"degree", "p=q=" + std::to_string(p), {}, {}};
    c.surfaces.push_back(random_dyadic(p, p, rng));
    c.surfaces.push_back(dyadic_affine(random_dyadic(p, p, rng), rng));
    if (p >= 3) c.surfaces.push_back(dyadic_affine(inflection_surface(p, p, rng), rng));
    const int ns = static_cast<int>(c.surfaces.size());
    c.samples = samples(n, ns, [&](int s, int k) {
      if (s < 2) return random_uv(c.surfaces[s], pr);
      return (k / ns) % 2 ? std::make_pair(0.5, pr.unit())
                          : std::make_pair(near_half(pr, 10, 50), pr.unit());
    });
    add(std::move(c));
  }
  // C0 / C1 interior knots: two inflected cubic pieces joined at u = 1/2; points on the
  // knot line (the classifier takes the patch on the greater side, as does the truth),
  // next to it, on the inflection lines u = 1/4, 3/4, and anywhere.
  for (const int cont : {0, 1}) {
    Case c{"interior-knots", cont == 0 ? "C0 (triple knot)" : "C1 (double knot)", {}, {}};
    for (int k = 0; k < 3; ++k) {
      const auto [knots, f] = jointed_profile(cont, rng);
      c.surfaces.push_back(dyadic_affine(translational(3, knots, f, 3, space_curve(3, rng)), rng));
    }
    c.samples = samples(n, 3, [&](int, int k) {
      switch (k % 4) {
        case 0:
          return std::make_pair(0.5, pr.unit());
        case 1:
          return std::make_pair(near_half(pr, 10, 50), pr.unit());
        case 2:
          return std::make_pair(k % 8 == 2 ? 0.25 : 0.75, pr.unit());
        default:
          return std::make_pair(pr.unit(), pr.unit());
      }
    });
    add(std::move(c));
  }
  // Collapsed edges: the sphere's pole, a cone's apex, a random patch with u = 0 collapsed.
  {
    Case c{"collapsed", "sphere pole, cone apex, patch edge", {}, {}};
    c.surfaces.push_back(analytic::sphere_octant(1.0));
    c.surfaces.push_back(dyadic_affine(random_cone(rng), rng));
    c.surfaces.push_back(dyadic_affine(collapsed_patch(rng), rng));
    c.samples = samples(n, 3, [&](int s, int k) {
      const double t = pr.unit();
      const double at =
          (k / 3) % 2 ? 0.0 : std::ldexp(1.0, -pr.integer(8, 50));  // on the edge, or near it
      if (s == 0) return std::make_pair(t, 1.0 - at);
      if (s == 1) return std::make_pair(t, at);
      return std::make_pair(at, t);
    });
    add(std::move(c));
  }
  if (!o.family_filter.empty()) {
    std::vector<Case> kept;
    for (Case& c : cases)
      if ((c.family + " " + c.variant).find(o.family_filter) != std::string::npos)
        kept.push_back(std::move(c));
    cases = std::move(kept);
  }
  return cases;
}

// ---------------------------------------------------------------- running

struct MethodResult {
  long wrong = 0;      ///< decided, but not the exact label
  long undecided = 0;  ///< interval-only: an interval contained 0
  double ns_per_label = 0;
};

/// A certified label that differs from exact truth: a bug in the kernel, reported as is.
struct Mismatch {
  std::string family, variant;
  int surface = 0;
  double u = 0, v = 0;
  KClass expected = KClass::Undecided, got = KClass::Undecided;
  std::string what;  ///< "certified" or "developable" (label on an exactly developable patch)
};

struct MeshAgreement {
  bool run = false;
  long vertices = 0;           ///< mesh vertices with a region label (not on K = 0, n != 0)
  long vertices_compared = 0;  ///< of those, in a decided region-map piece
  long vertices_agree = 0;
  long faces = 0;  ///< decided mesh faces
  long faces_compared = 0;
  long faces_agree = 0;
  double seconds = 0;
};

struct CaseResult {
  std::string family, variant;
  int surfaces = 0;
  long points = 0;
  long truth_zero = 0, truth_degenerate = 0;
  MethodResult naive, interval, certified;
  double exact_ns_per_label = 0;
  SignStats certified_stats;  ///< deciding stage, first pass
  long symbolic_checked = 0, symbolic_mismatch = 0;
  MeshAgreement mesh;
  std::vector<Mismatch> mismatches;
  double seconds = 0;  ///< the whole case, mesh comparison included
};

namespace detail {

/// Runs `pass` (one labelling of every point) until min_seconds have elapsed; ns per label.
template <class Pass>
double timed(long points, double min_seconds, Pass pass) {
  const auto t0 = std::chrono::steady_clock::now();
  long passes = 0;
  double elapsed = 0;
  do {
    pass();
    ++passes;
    elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  } while (elapsed < min_seconds && passes < 1000);
  return points > 0 ? 1e9 * elapsed / (static_cast<double>(passes) * static_cast<double>(points))
                    : 0.0;
}

inline std::optional<RegionLabel> region_of(SurfaceLabel l) {
  switch (l) {
    case SurfaceLabel::Convex:
      return RegionLabel::Convex;
    case SurfaceLabel::Concave:
      return RegionLabel::Concave;
    case SurfaceLabel::Saddle:
      return RegionLabel::Saddle;
    case SurfaceLabel::Developable:
      return RegionLabel::Developable;
    case SurfaceLabel::Flat:
      return RegionLabel::Flat;
    default:
      return std::nullopt;  // parabolic and degenerate points lie on measure-zero sets
  }
}

/// Region-map labels at a (u, v): every decided piece containing the point (closed
/// polygons, so points on piece boundaries see both sides). Buckets by a 64 x 64 grid.
class RegionLocator {
 public:
  RegionLocator(const RegionMap& map, int surface, const NurbsSurface& s)
      : u0_(s.knots_u().front()),
        v0_(s.knots_v().front()),
        du_((s.knots_u().back() - u0_) / kGrid),
        dv_((s.knots_v().back() - v0_) / kGrid),
        buckets_(kGrid * kGrid) {
    for (std::size_t k = 0; k < map.pieces.size(); ++k) {
      const RegionPiece& p = map.pieces[k];
      if (p.surface != surface || p.uv.empty()) continue;
      double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300};
      for (const Vec2& q : p.uv)
        for (int c = 0; c < 2; ++c) lo[c] = std::min(lo[c], q[c]), hi[c] = std::max(hi[c], q[c]);
      for (int i = cell(lo[0], u0_, du_); i <= cell(hi[0], u0_, du_); ++i)
        for (int j = cell(lo[1], v0_, dv_); j <= cell(hi[1], v0_, dv_); ++j)
          buckets_[static_cast<std::size_t>(i * kGrid + j)].push_back(&p);
    }
  }
  /// Decided labels of the pieces containing (u, v); `undecided` set if only undecided ones do.
  std::set<RegionLabel> at(double u, double v, bool& undecided) const {
    std::set<RegionLabel> out;
    undecided = false;
    for (const RegionPiece* p :
         buckets_[static_cast<std::size_t>(cell(u, u0_, du_) * kGrid + cell(v, v0_, dv_))]) {
      if (!contains(*p, u, v)) continue;
      if (p->label == RegionLabel::Undecided)
        undecided = true;
      else
        out.insert(p->label);
    }
    if (!out.empty()) undecided = false;
    return out;
  }

 private:
  static constexpr int kGrid = 64;
  static int cell(double x, double x0, double dx) {
    return std::clamp(static_cast<int>(std::floor((x - x0) / dx)), 0, kGrid - 1);
  }
  bool contains(const RegionPiece& p, double u, double v) const {
    // Counter-clockwise convex polygon; a slack of 1e-14 of the domain keeps points on
    // shared edges inside both neighbours.
    const double slack = 1e-14 * std::max(du_, dv_) * kGrid;
    const std::size_t n = p.uv.size();
    for (std::size_t i = 0; i < n; ++i) {
      const Vec2& a = p.uv[i];
      const Vec2& b = p.uv[(i + 1) % n];
      const Vec2 e = b - a;
      const double cr = e.x() * (v - a.y()) - e.y() * (u - a.x());
      if (cr < -slack * e.norm()) return false;
    }
    return true;
  }
  double u0_, v0_, du_, dv_;
  std::vector<std::vector<const RegionPiece*>> buckets_;
};

inline MeshAgreement mesh_agreement(const std::vector<NurbsSurface>& surfaces,
                                    const SuiteOptions& o) {
  MeshAgreement out;
  out.run = true;
  const auto t0 = std::chrono::steady_clock::now();
  Model model;
  const int ns = std::min<int>(o.mesh_surfaces, static_cast<int>(surfaces.size()));
  for (int k = 0; k < ns; ++k)
    model.surfaces.push_back({"s" + std::to_string(k), surfaces[k], false, {}, {}, {}});
  RegionMapOptions ro;
  ro.tolerance = o.region_tolerance;
  const RegionMap map = compute_region_map(model, ro);
  const TaggedMesh tm = tessellate(model);
  std::vector<RegionLocator> loc;
  for (int k = 0; k < ns; ++k) loc.emplace_back(map, k, surfaces[k]);
  const Mesh& m = tm.mesh;
  const auto vuv = m.property_map<Mesh::Vertex_index, SurfaceUV>("v:uv").first;
  const auto vs = m.property_map<Mesh::Vertex_index, SurfaceLabel>("v:sign").first;
  const auto freg = m.property_map<Mesh::Face_index, RegionLabel>("f:region").first;
  for (const Mesh::Vertex_index v : m.vertices()) {
    const std::optional<RegionLabel> l = region_of(vs[v]);
    if (!l) continue;
    ++out.vertices;
    bool und = false;
    const std::set<RegionLabel> here =
        loc[static_cast<std::size_t>(vuv[v].surface)].at(vuv[v].u, vuv[v].v, und);
    if (here.empty()) continue;
    ++out.vertices_compared;
    if (here.count(*l)) ++out.vertices_agree;
  }
  for (const Mesh::Face_index f : m.faces()) {
    if (freg[f] == RegionLabel::Undecided) continue;
    // The face's (u, v) centroid, when its corners lie on one surface and close together
    // in (u, v) (welded seam and pole vertices carry another point's (u, v)).
    double u = 0, v = 0;
    int surf = -1;
    bool ok = true;
    double umin = 1e300, umax = -1e300, vmin = 1e300, vmax = -1e300;
    for (const Mesh::Vertex_index x : m.vertices_around_face(m.halfedge(f))) {
      const SurfaceUV& p = vuv[x];
      if (surf >= 0 && p.surface != surf) ok = false;
      surf = p.surface;
      u += p.u / 3;
      v += p.v / 3;
      umin = std::min(umin, p.u), umax = std::max(umax, p.u), vmin = std::min(vmin, p.v),
      vmax = std::max(vmax, p.v);
    }
    if (!ok || surf < 0) continue;
    const NurbsSurface& s = surfaces[static_cast<std::size_t>(surf)];
    if (umax - umin > 0.25 * (s.knots_u().back() - s.knots_u().front()) ||
        vmax - vmin > 0.25 * (s.knots_v().back() - s.knots_v().front()))
      continue;
    ++out.faces;
    bool und = false;
    const std::set<RegionLabel> here = loc[static_cast<std::size_t>(surf)].at(u, v, und);
    if (here.empty()) continue;
    ++out.faces_compared;
    if (here.count(freg[f])) ++out.faces_agree;
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

/// Sign of kappa from the patch's exact symbolic numerators at the point (local (s, t)).
class SymbolicTruth {
 public:
  explicit SymbolicTruth(const NurbsSurface& s) : s_(std::make_shared<const NurbsSurface>(s)) {}
  int kappa_sign(double u, double v) {
    const int a = patch_index(s_->knots_u(), u), b = patch_index(s_->knots_v(), v);
    auto it = patches_.find({a, b});
    if (it == patches_.end())
      it = patches_.emplace(std::make_pair(a, b), std::make_unique<PatchCurvature>(s_, a, b)).first;
    const PatchCurvature& pc = *it->second;
    const Exact su = (Exact(u) - Exact(pc.u0())) / (Exact(pc.u1()) - Exact(pc.u0()));
    const Exact sv = (Exact(v) - Exact(pc.v0())) / (Exact(pc.v1()) - Exact(pc.v0()));
    return CGAL::sign(pc.exact().kappa.evaluate(su, sv));
  }

 private:
  /// The patch KnotVector::find_span picks (the greater side on a knot), counted over
  /// non-empty spans as PointClassifier does.
  static int patch_index(const KnotVector& kv, double u) {
    const int span = kv.find_span(u);
    int k = 0;
    for (int s = kv.degree(); s < span; ++s)
      if (kv[s] < kv[s + 1]) ++k;
    return k;
  }
  std::shared_ptr<const NurbsSurface> s_;
  std::map<std::pair<int, int>, std::unique_ptr<PatchCurvature>> patches_;
};

}  // namespace detail

inline CaseResult run_case(const Case& c, const SuiteOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  CaseResult r;
  r.family = c.family;
  r.variant = c.variant;
  r.surfaces = static_cast<int>(c.surfaces.size());
  const long n = static_cast<long>(c.samples.size());
  r.points = n;
  std::vector<KClass> truth(c.samples.size()), got(c.samples.size());

  // Truth, timed once (it is the slow reference).
  {
    const auto t0 = std::chrono::steady_clock::now();
    for (std::size_t k = 0; k < c.samples.size(); ++k) {
      const Sample& s = c.samples[k];
      truth[k] = exact_class(c.surfaces[static_cast<std::size_t>(s.surface)], s.u, s.v);
    }
    r.exact_ns_per_label =
        n ? 1e9 * std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / n
          : 0;
  }
  for (const KClass t : truth) {
    r.truth_zero += t == KClass::Zero;
    r.truth_degenerate += t == KClass::Degenerate;
  }
  // Ground-truth cross-check: the direct exact evaluation against the symbolic patch numerators.
  {
    int maxdeg = 0;
    for (const NurbsSurface& s : c.surfaces)
      maxdeg = std::max({maxdeg, s.degree_u(), s.degree_v()});
    if (maxdeg <= o.symbolic_max_degree) {
      std::vector<detail::SymbolicTruth> sym;
      for (const NurbsSurface& s : c.surfaces) sym.emplace_back(s);
      for (std::size_t k = 0; k < c.samples.size() && static_cast<int>(k) < o.symbolic_points;
           ++k) {
        const Sample& s = c.samples[k];
        if (truth[k] == KClass::Degenerate)
          continue;  // kappa is 0 there by both formulas; nothing to compare
        const int ks = sym[static_cast<std::size_t>(s.surface)].kappa_sign(s.u, s.v);
        const int kt = truth[k] == KClass::Saddle ? -1 : (truth[k] == KClass::Zero ? 0 : 1);
        ++r.symbolic_checked;
        r.symbolic_mismatch += ks != kt;
      }
    }
  }
  auto score = [&](MethodResult& m) {
    for (std::size_t k = 0; k < got.size(); ++k) {
      if (got[k] == KClass::Undecided)
        ++m.undecided;
      else if (got[k] != truth[k])
        ++m.wrong;
    }
  };
  auto pass_of = [&](auto fn) {
    return [&, fn]() {
      for (std::size_t k = 0; k < c.samples.size(); ++k) {
        const Sample& s = c.samples[k];
        got[k] = fn(c.surfaces[static_cast<std::size_t>(s.surface)], s.u, s.v);
      }
    };
  };
  r.naive.ns_per_label = detail::timed(n, o.min_timing_seconds, pass_of(naive_class));
  score(r.naive);
  r.interval.ns_per_label = detail::timed(n, o.min_timing_seconds, pass_of(interval_class));
  score(r.interval);

  // Certified: one classifier per surface, fresh for the case (its first pass pays for
  // the exact patch shapes it needs); stats and labels from the first pass.
  std::vector<PointClassifier> cls;
  for (const NurbsSurface& s : c.surfaces) cls.emplace_back(s);
  std::vector<SurfaceLabel> full(c.samples.size());
  bool first = true;
  r.certified.ns_per_label = detail::timed(n, o.min_timing_seconds, [&]() {
    for (std::size_t k = 0; k < c.samples.size(); ++k) {
      const Sample& s = c.samples[k];
      const PointLabel l = cls[static_cast<std::size_t>(s.surface)].classify(s.u, s.v);
      if (first) full[k] = l.label;
    }
    if (first)
      for (const PointClassifier& p : cls) r.certified_stats += p.stats();
    first = false;
  });
  for (std::size_t k = 0; k < full.size(); ++k) got[k] = class_of(full[k]);
  score(r.certified);
  for (std::size_t k = 0; k < full.size(); ++k) {
    const Sample& s = c.samples[k];
    if (got[k] != truth[k])
      r.mismatches.push_back(
          {c.family, c.variant, s.surface, s.u, s.v, truth[k], got[k], "certified"});
    // On an exactly developable surface a zero is "developable", never "parabolic" or "flat".
    if (c.exactly_developable && got[k] == KClass::Zero && full[k] != SurfaceLabel::Developable)
      r.mismatches.push_back({c.family, c.variant, s.surface, s.u, s.v, KClass::Zero, KClass::Zero,
                              std::string("developable patch labelled ") + to_string(full[k])});
  }
  if (o.mesh && c.mesh)
    r.mesh = detail::mesh_agreement(
        std::vector<NurbsSurface>(c.surfaces.begin() + c.mesh_skip, c.surfaces.end()), o);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

// ---------------------------------------------------------------- output

namespace detail {
inline std::string fmt(const char* f, double x) {
  char b[64];
  std::snprintf(b, sizeof b, f, x);
  return b;
}
inline std::string pct(long a, long b) {
  if (b == 0) return "—";
  if (a == 0) return "0";
  if (a == b) return "100 %";
  const double p = 100.0 * static_cast<double>(a) / static_cast<double>(b);
  if (p > 99.99) return "> 99.99 %";
  // Two decimals near 100 % so that a disagreement never rounds to "100 %".
  return fmt(p >= 99.5 ? "%.2f %%" : (p >= 0.1 ? "%.1f %%" : "%.2f %%"), p);
}
inline std::string ns(double x) {
  return fmt(x >= 1e4 ? "%.3g" : (x >= 100 ? "%.0f" : "%.1f"), x);
}
}  // namespace detail

inline std::string csv(const std::vector<CaseResult>& rs) {
  std::ostringstream o;
  o << "family,variant,surfaces,points,truth_zero,truth_degenerate,"
       "naive_wrong,naive_ns,interval_wrong,interval_undecided,interval_ns,"
       "certified_wrong,certified_undecided,certified_ns,certified_static,certified_interval,"
       "certified_exact,"
       "exact_ns,symbolic_checked,symbolic_mismatch,"
       "mesh_vertices,mesh_vertices_compared,mesh_vertices_agree,mesh_faces,mesh_faces_compared,"
       "mesh_faces_agree,"
       "mesh_seconds\n";
  o.precision(6);
  for (const CaseResult& r : rs) {
    o << r.family << ",\"" << r.variant << "\"," << r.surfaces << ',' << r.points << ','
      << r.truth_zero << ',' << r.truth_degenerate << ',' << r.naive.wrong << ','
      << r.naive.ns_per_label << ',' << r.interval.wrong << ',' << r.interval.undecided << ','
      << r.interval.ns_per_label << ',' << r.certified.wrong << ',' << r.certified.undecided << ','
      << r.certified.ns_per_label << ',' << r.certified_stats.static_filter << ','
      << r.certified_stats.interval << ',' << r.certified_stats.exact << ',' << r.exact_ns_per_label
      << ',' << r.symbolic_checked << ',' << r.symbolic_mismatch << ',';
    if (r.mesh.run)
      o << r.mesh.vertices << ',' << r.mesh.vertices_compared << ',' << r.mesh.vertices_agree << ','
        << r.mesh.faces << ',' << r.mesh.faces_compared << ',' << r.mesh.faces_agree << ','
        << r.mesh.seconds << '\n';
    else
      o << ",,,,,,\n";
  }
  return o.str();
}

inline std::string markdown(const std::vector<CaseResult>& rs) {
  using detail::ns;
  using detail::pct;
  std::ostringstream o;
  o << "| family | variant | points | exact κ = 0 | exact n = 0 | naive double wrong | "
       "interval-only undecided | "
       "interval-only wrong "
       "| certified wrong | certified via exact | ns/label: naive · interval · certified · exact "
       "| mesh ↔ region map: vertices · faces |\n"
       "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
  for (const CaseResult& r : rs) {
    o << "| " << r.family << " | " << r.variant << " | " << r.points << " | "
      << pct(r.truth_zero, r.points) << " | " << pct(r.truth_degenerate, r.points) << " | "
      << pct(r.naive.wrong, r.points) << " | " << pct(r.interval.undecided, r.points) << " | "
      << pct(r.interval.wrong, r.points) << " | " << r.certified.wrong << " | "
      << pct(static_cast<long>(r.certified_stats.exact),
             static_cast<long>(r.certified_stats.total()))
      << " | " << ns(r.naive.ns_per_label) << " · " << ns(r.interval.ns_per_label) << " · "
      << ns(r.certified.ns_per_label) << " · " << ns(r.exact_ns_per_label) << " | ";
    if (r.mesh.run)
      o << pct(r.mesh.vertices_agree, r.mesh.vertices_compared) << " · "
        << pct(r.mesh.faces_agree, r.mesh.faces_compared);
    else
      o << "—";
    o << " |\n";
  }
  long wrong = 0, sym = 0, symbad = 0;
  std::size_t mism = 0;
  for (const CaseResult& r : rs) {
    wrong += r.certified.wrong;
    sym += r.symbolic_checked;
    symbad += r.symbolic_mismatch;
    mism += r.mismatches.size();
  }
  o << "\nCertified labels wrong against exact truth: " << wrong << " (mismatch records: " << mism
    << "). Ground truth cross-check, direct exact κ sign vs the symbolic patch numerators: "
    << symbad << " disagreements in " << sym << " points.\n";
  return o.str();
}

}  // namespace regionmill::robustness
