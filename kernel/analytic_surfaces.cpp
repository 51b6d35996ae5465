#include <regionmill/kernel/analytic_surfaces.h>

#include <regionmill/kernel/nurbs_error.h>

namespace regionmill::analytic {

namespace {

struct Arc {
  std::vector<double> knots;
  std::vector<Vec2> pts;
  std::vector<double> w;
};

// Quarter arc from (1,0) to (0,1): control (1,0),(1,1),(0,1), weights 1,1,2.
Arc quarter() {
  return {{0, 0, 0, 1, 1, 1}, {{1, 0}, {1, 1}, {0, 1}}, {1, 1, 2}};
}

// Full unit circle from (1,0), counter-clockwise: four arcs with weights
// (1,1,2), (2,1,1), (1,1,2), (2,1,1) so that the joint weights match.
Arc full_circle() {
  return {{0, 0, 0, 1, 1, 2, 2, 3, 3, 4, 4, 4},
          {{1, 0}, {1, 1}, {0, 1}, {-1, 1}, {-1, 0}, {-1, -1}, {0, -1}, {1, -1}, {1, 0}},
          {1, 1, 2, 1, 1, 1, 2, 1, 1}};
}

std::vector<double> bezier_knots(int p, double a, double b) {
  std::vector<double> k(static_cast<std::size_t>(p + 1), a);
  k.insert(k.end(), static_cast<std::size_t>(p + 1), b);
  return k;
}

}  // namespace

NurbsSurface sphere_octant(double r) {
  // u: circle of longitude, v: meridian (cos, sin of latitude); east x north points out.
  const Arc c = quarter(), m = quarter();
  std::vector<Vec3> pts;
  std::vector<double> w;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      pts.emplace_back(r * m.pts[j].x() * c.pts[i].x(), r * m.pts[j].x() * c.pts[i].y(),
                       r * m.pts[j].y());
      w.push_back(c.w[i] * m.w[j]);
    }
  return NurbsSurface(2, 2, c.knots, m.knots, std::move(pts), std::move(w));
}

NurbsSurface torus(double R, double r) {
  const Arc a = full_circle(), t = full_circle();
  std::vector<Vec3> pts;
  std::vector<double> w;
  // S = (R + r X(v)) (A(u), 0) + (0, 0, r Y(v)): homogeneous tensor product.
  for (std::size_t i = 0; i < a.pts.size(); ++i)
    for (std::size_t j = 0; j < t.pts.size(); ++j) {
      const double rho = R + r * t.pts[j].x();
      pts.emplace_back(rho * a.pts[i].x(), rho * a.pts[i].y(), r * t.pts[j].y());
      w.push_back(a.w[i] * t.w[j]);
    }
  return NurbsSurface(2, 2, a.knots, t.knots, std::move(pts), std::move(w));
}

NurbsSurface cylinder(double r, double h) {
  const Arc a = full_circle();
  std::vector<Vec3> pts;
  std::vector<double> w;
  for (std::size_t i = 0; i < a.pts.size(); ++i)
    for (int j = 0; j < 2; ++j) {
      pts.emplace_back(r * a.pts[i].x(), r * a.pts[i].y(), j * h);
      w.push_back(a.w[i]);
    }
  return NurbsSurface(2, 1, a.knots, bezier_knots(1, 0, 1), std::move(pts), std::move(w));
}

NurbsSurface saddle() {
  // x = -1 + 2s has Bernstein coefficients (-1, 0, 1); x^2 has (1, -1, 1).
  const double x[3] = {-1, 0, 1}, xx[3] = {1, -1, 1};
  std::vector<Vec3> pts;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) pts.emplace_back(x[i], x[j], xx[i] - xx[j]);
  return NurbsSurface(2, 2, bezier_knots(2, 0, 1), bezier_knots(2, 0, 1), std::move(pts));
}

NurbsSurface monkey_saddle() {
  // With X = 3x, Y = 3y on [-3, 3] (x, y in [-1, 1], x = -1 + 2s) every degree-3
  // Bernstein coefficient is an integer: X (-3, -1, 1, 3), X^3 = 27 x^3
  // (-27, 27, -27, 27), Y^2 = 9 y^2 (9, -3, -3, 9); Z = X^3 - 3 X Y^2 exactly.
  const double X[4] = {-3, -1, 1, 3}, X3[4] = {-27, 27, -27, 27}, Y2[4] = {9, -3, -3, 9};
  std::vector<Vec3> pts;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) pts.emplace_back(X[i], X[j], X3[i] - 3 * X[i] * Y2[j]);
  return NurbsSurface(3, 3, bezier_knots(3, 0, 1), bezier_knots(3, 0, 1), std::move(pts));
}

NurbsSurface extrusion(const std::vector<double>& a, const std::vector<double>& b,
                       const std::vector<double>& c) {
  if (a.size() != c.size()) throw NurbsError(NurbsRule::Count, "extrusion: a and c differ in size");
  const int p = static_cast<int>(a.size()) - 1, q = static_cast<int>(b.size()) - 1;
  std::vector<Vec3> pts;
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t j = 0; j < b.size(); ++j) pts.emplace_back(a[i], b[j], c[i]);
  return NurbsSurface(p, q, bezier_knots(p, 0, 1), bezier_knots(q, 0, 1), std::move(pts));
}

NurbsSurface plane() {
  std::vector<Vec3> pts;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) pts.emplace_back(i, j, 0.0);
  return NurbsSurface(3, 3, bezier_knots(3, 0, 1), bezier_knots(3, 0, 1), std::move(pts));
}

}  // namespace regionmill::analytic
