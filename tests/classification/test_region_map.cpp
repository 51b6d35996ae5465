#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <stdexcept>

#include <regionmill/classification/point_curvature.h>
#include <regionmill/classification/region_map.h>
#include <regionmill/io/surface_reader.h>
#include <regionmill/kernel/analytic_surfaces.h>
#include <regionmill/kernel/trim_loops.h>
#include "test_support.h"

using namespace regionmill;

namespace {

Model model_of(const NurbsSurface& s, bool flip = false) {
  Model m;
  m.surfaces.push_back(ModelSurface{"s", s, flip, {}, {}});
  return m;
}

double fraction(const RegionMap& r, RegionLabel l) {
  const RegionTotals& t = r.totals;
  const double a = l == RegionLabel::Convex        ? t.convex
                   : l == RegionLabel::Concave     ? t.concave
                   : l == RegionLabel::Saddle      ? t.saddle
                   : l == RegionLabel::Developable ? t.developable
                   : l == RegionLabel::Flat        ? t.flat
                                                   : t.undecided;
  return a / t.total();
}

/// Torus with the tube circle's start rotated by atan2(4, 3): the parabolic circles
/// (tube angle +-90 deg) then lie inside v spans, not on knot lines.
NurbsSurface rotated_torus(double R, double r) {
  const std::vector<Vec2> c = {{1, 0},   {1, 1},  {0, 1},  {-1, 1}, {-1, 0},
                               {-1, -1}, {0, -1}, {1, -1}, {1, 0}};
  const std::vector<double> w = {1, 1, 2, 1, 1, 1, 2, 1, 1};
  const std::vector<double> k = {0, 0, 0, 1, 1, 2, 2, 3, 3, 4, 4, 4};
  std::vector<Vec3> pts;
  std::vector<double> ws;
  for (std::size_t i = 0; i < c.size(); ++i)
    for (std::size_t j = 0; j < c.size(); ++j) {
      const Vec2 t(0.6 * c[j].x() - 0.8 * c[j].y(), 0.8 * c[j].x() + 0.6 * c[j].y());
      const double rho = R + r * t.x();
      pts.emplace_back(rho * c[i].x(), rho * c[i].y(), r * t.y());
      ws.push_back(w[i] * w[j]);
    }
  return NurbsSurface(2, 2, k, k, pts, ws);
}

void check_torus_circles(const RegionMap& map, double R, double r, double tol) {
  REQUIRE(map.curves.size() == 2);
  double zs[2];
  for (int k = 0; k < 2; ++k) {
    const ParabolicCurve& c = map.curves[static_cast<std::size_t>(k)];
    CHECK(c.closed);
    CHECK(c.topology_certified);
    CHECK(c.length == Approx(2 * M_PI * R).epsilon(1e-3));
    double zmin = 1e9, zmax = -1e9;
    for (const Vec3& x : c.xyz) {
      CHECK(std::fabs(std::hypot(x.x(), x.y()) - R) <= tol);
      zmin = std::min(zmin, x.z());
      zmax = std::max(zmax, x.z());
    }
    CHECK(zmax - zmin <= 2 * tol);
    CHECK(std::fabs(std::fabs(zmin) - r) <= tol);
    zs[k] = zmin;
  }
  CHECK(zs[0] * zs[1] < 0);  // one circle at +r, one at -r
}

}  // namespace

TEST_CASE("Torus: two parabolic circles, convex and saddle fractions", "[algorithms][regions]") {
  const double R = 2, r = 1;
  const double convex = (M_PI * R + 2 * r) / (2 * M_PI * R),
               saddle = (M_PI * R - 2 * r) / (2 * M_PI * R);
  // Parabolic circles on the v knot lines: proved exactly, reported as boundary curves.
  const RegionMap on_knots = compute_region_map(model_of(analytic::torus(R, r)), {1e-4});
  check_torus_circles(on_knots, R, r, 1e-12);
  CHECK(on_knots.curves[0].kind == CurveKind::Boundary);
  CHECK(fraction(on_knots, RegionLabel::Convex) == Approx(convex).margin(1e-3));
  CHECK(fraction(on_knots, RegionLabel::Saddle) == Approx(saddle).margin(1e-3));
  CHECK(on_knots.totals.total() == Approx(4 * M_PI * M_PI * R * r).epsilon(1e-6));
  // Circles inside the spans: traced, within 1e-6.
  const RegionMap inside = compute_region_map(model_of(rotated_torus(R, r)), {1e-7});
  check_torus_circles(inside, R, r, 1e-6);
  CHECK(inside.curves[0].kind == CurveKind::Interior);
  CHECK(fraction(inside, RegionLabel::Convex) == Approx(convex).margin(1e-3));
  CHECK(fraction(inside, RegionLabel::Saddle) == Approx(saddle).margin(1e-3));
  CHECK(fraction(inside, RegionLabel::Undecided) < 1e-5);
  // Refining the tolerance 10x cuts the undecided area at least 5x.
  const RegionMap coarse = compute_region_map(model_of(rotated_torus(R, r)), {1e-3});
  const RegionMap fine = compute_region_map(model_of(rotated_torus(R, r)), {1e-4});
  CHECK(coarse.totals.undecided > 0);
  CHECK(fine.totals.undecided * 5 <= coarse.totals.undecided);
}

TEST_CASE("Analytic surfaces: sphere, cylinder, extrusion, plane, saddles",
          "[algorithms][regions]") {
  const RegionMap sphere = compute_region_map(model_of(analytic::sphere_octant(2)), {1e-4});
  CHECK(fraction(sphere, RegionLabel::Convex) == Approx(1.0));
  CHECK(sphere.totals.total() == Approx(M_PI * 4 / 2).epsilon(1e-9));
  CHECK(sphere.curves.empty());
  REQUIRE(sphere.singular_points.size() == 1);  // the collapsed pole edge, n = 0
  CHECK(sphere.singular_points[0].kind == SingularKind::Degenerate);
  CHECK((sphere.singular_points[0].xyz - Vec3(0, 0, 2)).norm() < 1e-12);
  const RegionMap inner = compute_region_map(model_of(analytic::sphere_octant(2), true), {1e-4});
  CHECK(fraction(inner, RegionLabel::Concave) == Approx(1.0));
  RegionMapOptions flip_all;
  flip_all.flip_normals = true;
  CHECK(fraction(compute_region_map(model_of(analytic::sphere_octant(2), true), flip_all),
                 RegionLabel::Convex) == Approx(1.0));

  const RegionMap cyl = compute_region_map(model_of(analytic::cylinder(1, 2)), {1e-4});
  CHECK(fraction(cyl, RegionLabel::Developable) == Approx(1.0));
  CHECK(cyl.totals.developable_bends_away ==
        Approx(cyl.totals.developable));  // outward normal: bends away
  CHECK(cyl.curves.empty());
  const RegionMap ext = compute_region_map(
      model_of(analytic::extrusion({0, 1, 2, 3}, {0, 2}, {0, 1, -1, 0})), {1e-4});
  CHECK(fraction(ext, RegionLabel::Developable) == Approx(1.0));
  // The extrusion's profile has an inflection: it bends away on one part only.
  CHECK(ext.totals.developable_bends_away > 0.1 * ext.totals.developable);
  CHECK(ext.totals.developable_bends_away < 0.9 * ext.totals.developable);
  CHECK(fraction(compute_region_map(model_of(analytic::plane()), {1e-4}), RegionLabel::Flat) ==
        Approx(1.0));
  const RegionMap saddle = compute_region_map(model_of(analytic::saddle()), {1e-4});
  CHECK(fraction(saddle, RegionLabel::Saddle) == Approx(1.0));
  CHECK(saddle.curves.empty());
  // Monkey saddle: K < 0 except at the flat point at the origin, reported as singular.
  const RegionMap monkey = compute_region_map(model_of(analytic::monkey_saddle()), {1e-4});
  CHECK(fraction(monkey, RegionLabel::Saddle) > 1 - 1e-6);
  REQUIRE(!monkey.singular_points.empty());
  for (const SingularPoint& p : monkey.singular_points) {
    CHECK(p.kind == SingularKind::Unresolved);
    CHECK(p.xyz.norm() < 1e-3);
  }
}

TEST_CASE("Region map budgets: the cells a budget leaves open are undecided and counted",
          "[algorithms][regions][budget]") {
  // Default budgets: the sphere and the torus get all the work they need.
  const RegionMap sphere = compute_region_map(model_of(analytic::sphere_octant(2)), {1e-4});
  CHECK(sphere.stats.exact_skipped == 0);
  CHECK(sphere.stats.nodes_skipped == 0);
  const double R = 2, r = 1, area = 4 * M_PI * M_PI * R * r;
  const RegionMap full = compute_region_map(model_of(analytic::torus(R, r)), {1e-4});
  CHECK(full.stats.exact_skipped == 0);
  CHECK(full.stats.nodes_skipped == 0);
  REQUIRE(full.stats.exact_edge_proofs > 0);  // the circles on the knot lines: proved exactly

  // No exact work: the K = 0 knot lines cannot be proved, the cells along them end
  // undecided. (At a coarse tolerance: at 1e-4 they split until the node budget, for
  // minutes.)
  const RegionMap coarse = compute_region_map(model_of(analytic::torus(R, r)), {0.1});
  CHECK(coarse.stats.exact_skipped == 0);
  RegionMapOptions no_exact;
  no_exact.tolerance = 0.1;
  no_exact.exact_budget = 0;
  const RegionMap ne = compute_region_map(model_of(analytic::torus(R, r)), no_exact);
  CHECK(ne.stats.exact_skipped > 0);
  CHECK(ne.stats.exact_edge_proofs == 0);
  CHECK(coarse.totals.undecided == 0);
  CHECK(ne.totals.undecided > 0.01 * area);
  CHECK(ne.totals.total() == Approx(area).epsilon(1e-6));

  // No nodes at all: every Bezier patch's root cell is undecided (16 patches), nothing
  // is guessed, and the whole area is undecided.
  RegionMapOptions no_nodes;
  no_nodes.max_nodes = 0;
  const RegionMap nn = compute_region_map(model_of(analytic::torus(R, r)), no_nodes);
  CHECK(nn.stats.patches == 16);
  CHECK(nn.stats.nodes_skipped == 16);
  CHECK(nn.stats.undecided == 16);
  CHECK(nn.totals.undecided == Approx(area).epsilon(1e-6));
  CHECK(nn.totals.convex == 0);
  CHECK(nn.totals.saddle == 0);

  // A few nodes: the patches along the traced circles run out, the rest is decided.
  RegionMapOptions few;
  few.tolerance = 1e-3;
  few.max_nodes = 8;
  const RegionMap fw = compute_region_map(model_of(rotated_torus(R, r)), few);
  const RegionMap fw_full = compute_region_map(model_of(rotated_torus(R, r)), {1e-3});
  CHECK(fw_full.stats.nodes_skipped == 0);
  CHECK(fw.stats.nodes_skipped > 0);
  CHECK(fw.stats.undecided >= fw.stats.nodes_skipped);
  CHECK(fw.totals.undecided > 10 * fw_full.totals.undecided);
  CHECK(fw.totals.undecided < fw.totals.total());
  CHECK(fw.totals.convex + fw.totals.saddle > 0);

  RegionMapOptions bad;
  bad.max_nodes = -1;
  CHECK_THROWS_AS(compute_region_map(model_of(analytic::sphere_octant(2)), bad),
                  regionmill::ArgumentError);
}

TEST_CASE("Monge patch z = x^3 + y^2: one parabolic line x = 0", "[algorithms][regions]") {
  // Bernstein coefficients on [-2, 2] (x = -2 + 4s) are dyadic: x (-2, -2/3, ...) is not,
  // so use x in [-1, 3]: x = -1 + 4s has coefficients (-1, 1/3, ...). Instead scale: the
  // control net of X = 3x on [-3, 3] is integral (see monkey_saddle).
  const double X[4] = {-3, -1, 1, 3}, X3[4] = {-27, 27, -27, 27}, Y2[4] = {9, -3, -3, 9};
  std::vector<Vec3> pts;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) pts.emplace_back(X[i], X[j], X3[i] + Y2[j]);
  const NurbsSurface m(3, 3, {0, 0, 0, 0, 1, 1, 1, 1}, {0, 0, 0, 0, 1, 1, 1, 1}, pts);
  const RegionMap map = compute_region_map(model_of(m, true), {1e-5});
  REQUIRE(map.curves.size() == 1);
  CHECK(!map.curves[0].closed);
  for (const Vec3& p : map.curves[0].xyz) CHECK(std::fabs(p.x()) < 1e-9);
  // The image is the parabola z = y^2, y in [-3, 3]: length 2 (a/2 sqrt(1 + 4a^2) + asinh(2a)/4), a
  // = 3.
  CHECK(map.curves[0].length ==
        Approx(2 * (1.5 * std::sqrt(37.0) + std::asinh(6.0) / 4)).epsilon(1e-4));
  CHECK(fraction(map, RegionLabel::Saddle) + fraction(map, RegionLabel::Convex) +
            fraction(map, RegionLabel::Concave) >
        1 - 1e-6);
}

TEST_CASE("Teapot: every piece agrees with exact evaluation, parabolic points are zeros of K",
          "[algorithms][regions][exact]") {
  const Model teapot = read_model(REGIONMILL_SOURCE_DIR "/data/teapot.bpt");
  RegionMapOptions o;
  o.tolerance = 1e-5;
  o.flip_normals = true;
  const RegionMap map = compute_region_map(teapot, o);
  CHECK(map.stats.undecided == 0);
  long checked = 0;
  for (const RegionPiece& p : map.pieces) {
    if (p.label == RegionLabel::Undecided) continue;
    Vec2 c = Vec2::Zero();
    for (const Vec2& q : p.uv) c += q;
    c /= static_cast<double>(p.uv.size());
    const NurbsSurface& s = teapot.surfaces[static_cast<std::size_t>(p.surface)].surface;
    const PointNumerators<Exact> e = point_numerators<Exact>(s, c.x(), c.y());
    const int k = CGAL::sign(e.kappa), l = CGAL::sign(e.L);
    ++checked;
    switch (p.label) {
      case RegionLabel::Convex:
        CHECK((k > 0 && l > 0));
        break;  // flipped normals: L' > 0 bends away from -n
      case RegionLabel::Concave:
        CHECK((k > 0 && l < 0));
        break;
      case RegionLabel::Saddle:
        CHECK(k < 0);
        break;
      default:
        CHECK(false);
    }
  }
  CHECK(checked > 1000);
  // Curve vertices: kappa is tiny there compared with its size on the patch (max over a grid).
  long vertices = 0;
  long discontinuities = 0;
  for (const ParabolicCurve& c : map.curves) {
    if (c.kind == CurveKind::Discontinuity) {
      ++discontinuities;
      continue;  // a sign jump across a C1 boundary: K does not vanish there
    }
    for (std::size_t i = 0; i < c.uv.size(); i += 7) {
      const NurbsSurface& s = teapot.surfaces[static_cast<std::size_t>(c.surface[i])].surface;
      double scale = 0;
      for (int a = 0; a <= 8; ++a)
        for (int b = 0; b <= 8; ++b)
          scale = std::max(scale, std::fabs(point_numerators<double>(s, a / 8.0, b / 8.0).kappa));
      CHECK(std::fabs(point_numerators<double>(s, c.uv[i].x(), c.uv[i].y()).kappa) <= 1e-4 * scale);
      ++vertices;
    }
  }
  CHECK(vertices > 100);
  // The rim (K > 0 at its lower edge) meets the body (K < 0 just below z = 2.4) along a C1 seam.
  CHECK(discontinuities > 0);
  // 10x finer: >= 5x less undecided area.
  o.tolerance = 1e-4;
  const RegionMap coarse = compute_region_map(teapot, o);
  CHECK(map.totals.undecided * 5 <= coarse.totals.undecided);
}

TEST_CASE("Region map: two K = 0 boundary curves joining the same two points are both kept",
          "[algorithms][regions]") {
  // The teapot handle's end loop is the u = 0 edges of surfaces 12 and 13: S_u and S_uu
  // are parallel to the x axis there, so L' = M' = 0 and kappa vanishes identically on
  // both. The two halves (y < 0 and y > 0) join the same two points; taking equal end
  // points for a duplicate dropped the second half.
  const Model teapot = read_model(REGIONMILL_SOURCE_DIR "/data/teapot.bpt");
  Model handle;
  for (const std::size_t si : {std::size_t{12}, std::size_t{13}}) {
    handle.surfaces.push_back(teapot.surfaces[si]);
    const NurbsSurface& s = teapot.surfaces[si].surface;
    // The identity the test relies on: kappa = 0 exactly along u = 0.
    for (const double v : {0.1, 0.3, 9.0 / 17, 0.8})
      REQUIRE(CGAL::sign(point_numerators<Exact>(s, 0.0, v).kappa) == CGAL::ZERO);
  }
  RegionMapOptions o;
  o.flip_normals = true;
  const RegionMap map = compute_region_map(handle, o);
  const double diag = handle.control_box().diagonal();
  auto distance_to_curves = [&](const Vec3& p) {
    double best = INFINITY;
    for (const ParabolicCurve& c : map.curves) {
      if (c.kind != CurveKind::Boundary) continue;
      const std::size_t n = c.xyz.size();
      for (std::size_t i = 0; i + 1 < n + (c.closed ? 1 : 0); ++i) {
        const Vec3 a = c.xyz[i], b = c.xyz[(i + 1) % n], d = b - a;
        const double t = std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
        best = std::min(best, (p - (a + t * d)).norm());
      }
    }
    return best;
  };
  for (std::size_t k = 0; k < 2; ++k) {
    const NurbsSurface& s = handle.surfaces[k].surface;
    for (int j = 0; j <= 64; ++j) {
      const Vec3 p = s.evaluate(0.0, j / 64.0);
      INFO("surface " << k << " v = " << j / 64.0);
      // Chord error of the polyline (1e-5 of the diagonal by default), with a margin.
      CHECK(distance_to_curves(p) <= 2e-5 * diag);
    }
  }
}

namespace {

/// A regular n-gon of radius r around c in (u, v), counter-clockwise (or clockwise).
TrimLoop polygon_loop(Vec2 c, double r, int n, bool ccw) {
  TrimLoop l;
  l.outer = ccw;
  for (int k = 0; k < n; ++k) {
    const double a = 2 * M_PI * (ccw ? k : -k) / n;
    l.uv.push_back(c + r * Vec2(std::cos(a), std::sin(a)));
  }
  return l;
}

/// z = -x^3 - y^2 on [-1, 1]^2 ((u, v) in [0, 1]^2, x = 2u - 1, y = 2v - 1): convex for
/// x > 0, saddle for x < 0 (upward normal), parabolic line x = 0.
NurbsSurface monge() {
  const double cx[4] = {-1, 1, -1, 1}, cy[3] = {1, -1, 1};
  std::vector<Vec3> p;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 3; ++j) p.push_back(Vec3(-1 + 2.0 * i / 3, -1.0 + j, -cx[i] - cy[j]));
  return NurbsSurface(3, 2, {0, 0, 0, 0, 1, 1, 1, 1}, {0, 0, 0, 1, 1, 1}, p);
}

/// Integral of f over the regular n-gon of radius r around the origin (x, y), by polar
/// Gauss-Legendre quadrature per sector (the radius of the n-gon in direction t is
/// r cos(pi/n) / cos(t - t_k), t_k the middle of the sector).
template <class F>
double polygon_integral(F&& f, double r, int n) {
  static const double x8[8] = {-0.9602898564975363, -0.7966664774136267, -0.5255324099163290,
                               -0.1834346424956498, 0.1834346424956498,  0.5255324099163290,
                               0.7966664774136267,  0.9602898564975363};
  static const double w8[8] = {0.1012285362903763, 0.2223810344533745, 0.3137066458778873,
                               0.3626837833783620, 0.3626837833783620, 0.3137066458778873,
                               0.2223810344533745, 0.1012285362903763};
  double sum = 0;
  const double h = M_PI / n;  // half a sector
  for (int k = 0; k < n; ++k) {
    const double tk = 2 * M_PI * k / n + h;
    for (int i = 0; i < 8; ++i) {
      const double t = tk + h * x8[i];
      const double R = r * std::cos(h) / std::cos(t - tk);
      double inner = 0;
      for (int j = 0; j < 8; ++j) {
        const double rho = 0.5 * R * (1 + x8[j]);
        inner += w8[j] * f(rho * std::cos(t), rho * std::sin(t)) * rho;
      }
      sum += w8[i] * h * 0.5 * R * inner;
    }
  }
  return sum;
}

}  // namespace

TEST_CASE("Trimmed faces: areas count only the trimmed domain, holes subtract",
          "[regions][trims]") {
  // The plane z = 0 on [0, 3]^2: 3-D area = 9 x the (u, v) area of the face.
  Model m = model_of(analytic::plane());
  const double full = compute_region_map(m).totals.flat;
  CHECK(full == Approx(9.0).epsilon(1e-12));
  const TrimLoop outer = polygon_loop(Vec2(0.5, 0.5), 0.4, 64, true);
  const TrimLoop hole = polygon_loop(Vec2(0.45, 0.55), 0.1, 32, false);
  m.surfaces[0].trims = {outer};
  const double a1 = compute_region_map(m).totals.flat;
  CHECK(a1 == Approx(9 * signed_area(outer.uv)).epsilon(1e-12));
  m.surfaces[0].trims = {outer, hole};
  const double a2 = compute_region_map(m).totals.flat;
  CHECK(a2 == Approx(9 * (signed_area(outer.uv) + signed_area(hole.uv))).epsilon(1e-12));
  CHECK(a2 < a1);
  // A loop wholly outside the rectangle leaves nothing.
  m.surfaces[0].trims = {polygon_loop(Vec2(3, 3), 0.2, 16, true)};
  CHECK(compute_region_map(m).totals.flat == 0);
}

TEST_CASE("Trimmed faces: the parabolic line is clipped to the face, areas integrate |n| inside",
          "[regions][trims]") {
  // Face: the disk of radius 0.5 around the origin in (x, y) (a 512-gon in (u, v)).
  const int n = 512;
  Model m = model_of(monge());
  m.surfaces[0].trims = {polygon_loop(Vec2(0.5, 0.5), 0.25, n, true)};
  const RegionMap r = compute_region_map(m);
  // Area: |S_u x S_v| = 4 sqrt(1 + 9 x^4 + 4 y^2) per (u, v), i.e. sqrt(...) per (x, y).
  const double exact = polygon_integral(
      [](double x, double y) { return std::sqrt(1 + 9 * x * x * x * x + 4 * y * y); }, 0.5, n);
  const double total = r.totals.convex + r.totals.saddle + r.totals.undecided;
  CHECK(total == Approx(exact).epsilon(1e-9));
  CHECK(r.totals.convex > 0);
  CHECK(r.totals.saddle > 0);
  // The parabolic line x = 0 (u = 1/2) inside the face only: v from 1/2 - R to 1/2 + R,
  // R the 512-gon's radius along v (a vertex: exactly 0.25).
  REQUIRE(r.curves.size() == 1);
  const ParabolicCurve& c = r.curves.front();
  double vmin = 1, vmax = 0;
  for (const Vec2& q : c.uv) {
    CHECK(std::abs(q.x() - 0.5) < 1e-9);
    CHECK(inside_trims(m.surfaces[0], q + Vec2(0, q.y() < 0.5 ? 1e-9 : -1e-9)));
    vmin = std::min(vmin, q.y());
    vmax = std::max(vmax, q.y());
  }
  CHECK(vmin == Approx(0.25).margin(1e-9));
  CHECK(vmax == Approx(0.75).margin(1e-9));
  // Its length: the curve (0, y, -y^2) for |y| <= 1/2.
  const double len = 0.5 * std::sqrt(2.0) + 0.5 * std::asinh(1.0);
  CHECK(c.length == Approx(len).epsilon(1e-4));
}

TEST_CASE("Trimmed faces: patches outside the trims are not mapped, the face's areas stay exact",
          "[regions][trims]") {
  // The Monge patch cut into 4 x 4 Bezier patches by knot insertion (same surface; the
  // parabolic line u = 1/2 inside a span).
  NurbsSurface s = monge();
  for (double k : {0.2, 0.45, 0.7}) s = s.insert_knot_u(k).insert_knot_v(k);
  Model m = model_of(s);
  const int n = 256;
  // |S_u x S_v| per (x, y) as in the test above, around (cx, cy) in (x, y).
  auto exact_area = [&](double cx, double cy, double r) {
    return polygon_integral(
        [&](double x, double y) {
          x += cx, y += cy;
          return std::sqrt(1 + 9 * x * x * x * x + 4 * y * y);
        },
        r, n);
  };
  SECTION("a face inside one patch: the other 15 are skipped, the face is convex") {
    m.surfaces[0].trims = {polygon_loop(Vec2(0.62, 0.62), 0.05, n, true)};
    const RegionMap r = compute_region_map(m);
    CHECK(r.stats.patches_outside == 15);
    CHECK(r.stats.patches == 1);
    CHECK(r.totals.convex == Approx(exact_area(0.24, 0.24, 0.1)).epsilon(1e-9));
    CHECK(r.totals.saddle == 0);
    CHECK(r.totals.undecided == 0);
  }
  SECTION("a face across the parabolic line and a knot line: the 2 patches it meets are mapped") {
    m.surfaces[0].trims = {polygon_loop(Vec2(0.5, 0.32), 0.1, n, true)};
    const RegionMap r = compute_region_map(m);
    CHECK(r.stats.patches_outside == 14);
    CHECK(r.stats.patches == 2);
    const double total = r.totals.convex + r.totals.saddle + r.totals.undecided;
    CHECK(total == Approx(exact_area(0, -0.36, 0.2)).epsilon(1e-9));
    // x = 0 halves the disk; the integrand is even in x.
    CHECK(r.totals.convex == Approx(r.totals.saddle).epsilon(1e-3));
    REQUIRE(r.curves.size() == 1);
    for (const Vec2& q : r.curves.front().uv) CHECK(std::abs(q.x() - 0.5) < 1e-9);
  }
}

TEST_CASE("RegionTotals: add() by label and += field by field", "[classification][regions]") {
  RegionTotals t;
  t.add(RegionLabel::Convex, 1);
  t.add(RegionLabel::Concave, 2);
  t.add(RegionLabel::Saddle, 4);
  t.add(RegionLabel::Developable, 8);
  t.add(RegionLabel::Flat, 16);
  t.add(RegionLabel::Undecided, 32);
  CHECK(t.convex == 1);
  CHECK(t.concave == 2);
  CHECK(t.saddle == 4);
  CHECK(t.developable == 8);
  CHECK(t.flat == 16);
  CHECK(t.undecided == 32);
  CHECK(t.developable_bends_away == 0);
  CHECK(t.total() == 63);
  RegionTotals u = t;
  u.developable_bends_away = 0.5;
  u += t;
  CHECK(u.total() == 126);
  CHECK(u.developable == 16);
  CHECK(u.developable_bends_away == 0.5);
  RegionStats a, b;
  a.cells = 3, a.largest_undecided = 0.25, a.undecided_area_param = 1;
  b.cells = 4, b.largest_undecided = 0.125, b.undecided_area_param = 2, b.exact_skipped = 1;
  a += b;
  CHECK(a.cells == 7);
  CHECK(a.largest_undecided == 0.25);
  CHECK(a.undecided_area_param == 3);
  CHECK(a.exact_skipped == 1);
}

TEST_CASE("Region map per surface: each surface's totals are those of its own map, bit for bit",
          "[region_map]") {
  // The whole model's map adds each patch job's share into its surface; mapping one
  // surface alone adds the same shares in the same order.
  const Model teapot = read_model(REGIONMILL_SOURCE_DIR "/data/teapot.bpt");
  RegionMapOptions o;
  o.flip_normals = true;
  const RegionMap all = compute_region_map(teapot, o);
  REQUIRE(all.per_surface.size() == teapot.surfaces.size());
  RegionTotals sum;
  for (std::size_t k = 0; k < teapot.surfaces.size(); ++k) {
    CAPTURE(k);
    Model one;
    one.surfaces.push_back(teapot.surfaces[k]);
    const RegionTotals alone = compute_region_map(one, o).totals;
    const RegionTotals& t = all.per_surface[k];
    CHECK(t.convex == alone.convex);
    CHECK(t.concave == alone.concave);
    CHECK(t.saddle == alone.saddle);
    CHECK(t.developable == alone.developable);
    CHECK(t.flat == alone.flat);
    CHECK(t.undecided == alone.undecided);
    CHECK(t.developable_bends_away == alone.developable_bends_away);
    CHECK(t.total() > 0);
    sum += t;
  }
  CHECK(all.totals.total() == sum.total());
}
