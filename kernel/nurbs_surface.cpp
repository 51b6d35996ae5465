#include <regionmill/kernel/nurbs_surface.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include <regionmill/kernel/bezier_patch.h>
#include <regionmill/kernel/nurbs_error.h>
#include <regionmill/kernel/surface_derivatives.h>

namespace regionmill {

namespace {

std::string where(int i, int j) {
  return "(" + std::to_string(i) + ", " + std::to_string(j) + ")";
}

void check_insertion(const KnotVector& k, double t, int times, const char* dir) {
  std::ostringstream m;
  m.precision(17);
  if (!(t > k.front() && t < k.back())) {
    m << "insert_knot_" << dir << ": " << t << " not inside (" << k.front() << ", " << k.back()
      << ")";
    throw NurbsError(NurbsRule::Parameter, m.str());
  }
  if (times < 0 || k.multiplicity(t) + times > k.degree()) {
    m << "insert_knot_" << dir << ": multiplicity of " << t << " would exceed degree "
      << k.degree();
    throw NurbsError(NurbsRule::KnotMultiplicity, m.str());
  }
}

KnotVector with_knot(const KnotVector& k, double t, int times) {
  std::vector<double> v = k.knots();
  v.insert(std::upper_bound(v.begin(), v.end(), t), static_cast<std::size_t>(times), t);
  return KnotVector(k.degree(), std::move(v));
}

}  // namespace

void NurbsSurface::parameter_error(double u, double v) const {
  std::ostringstream m;
  m.precision(17);
  m << "(u, v) = (" << u << ", " << v << ") not in [" << ku_.front() << ", " << ku_.back()
    << "] x [" << kv_.front() << ", " << kv_.back() << "]";
  throw NurbsError(NurbsRule::Parameter, m.str());
}

NurbsSurface::NurbsSurface(KnotVector knots_u, KnotVector knots_v, std::vector<Vec3> points,
                           std::vector<double> weights)
    : ku_(std::move(knots_u)),
      kv_(std::move(knots_v)),
      points_(std::move(points)),
      weights_(std::move(weights)) {
  const std::size_t n =
      static_cast<std::size_t>(ku_.count()) * static_cast<std::size_t>(kv_.count());
  // Before the counts: a reader that trusts the knots would allocate n points.
  if (n > static_cast<std::size_t>(kMaxControlPoints))
    throw NurbsError(NurbsRule::Size, std::to_string(ku_.count()) + " x " +
                                          std::to_string(kv_.count()) + " = " + std::to_string(n) +
                                          " control points (at most " +
                                          std::to_string(kMaxControlPoints) + ")");
  if (points_.size() != n)
    throw NurbsError(NurbsRule::Count, std::to_string(points_.size()) +
                                           " control points, knots need " +
                                           std::to_string(ku_.count()) + " x " +
                                           std::to_string(kv_.count()) + " = " + std::to_string(n));
  if (weights_.empty()) weights_.assign(n, 1.0);
  if (weights_.size() != n)
    throw NurbsError(NurbsRule::Count, std::to_string(weights_.size()) + " weights for " +
                                           std::to_string(n) + " control points");
  rational_ = false;
  const int nv = kv_.count();
  for (std::size_t k = 0; k < n; ++k) {
    const int i = static_cast<int>(k) / nv, j = static_cast<int>(k) % nv;
    if (!points_[k].allFinite())
      throw NurbsError(NurbsRule::NonFinite, "control point " + where(i, j));
    if (!std::isfinite(weights_[k]))
      throw NurbsError(NurbsRule::NonFinite, "weight " + where(i, j));
    if (!(weights_[k] > 0)) {
      std::ostringstream m;
      m << "weight " << where(i, j) << " = " << weights_[k];
      throw NurbsError(NurbsRule::Weight, m.str());
    }
    if (weights_[k] != 1.0) rational_ = true;
  }
  normalise_weights();
}

void NurbsSurface::normalise_weights() {
  if (!rational_) return;
  // Weights all equal: the surface is the polynomial one, exactly.
  if (std::all_of(weights_.begin(), weights_.end(),
                  [&](double w) { return w == weights_.front(); })) {
    weights_.assign(weights_.size(), 1.0);
    rational_ = false;
    return;
  }
  // Weights far from 1 (beyond 2^+-64: a whole-model scaling, 1e77 or 1e300) are scaled
  // by the power of two that brings the largest into [1, 2): exact (no weight is
  // rounded), the same surface, evaluations bit for bit the same, and the products of
  // weights that curvature and distance polynomials take far from overflow and
  // underflow. Weights of ordinary size (a circle's 1 and 2, or 1 and sqrt(2)/2) stay.
  const auto [lo, hi] = std::minmax_element(weights_.begin(), weights_.end());
  int k = std::ilogb(*hi);
  if (std::abs(k) <= 64) return;
  // Scaling down may not push the smallest weight below the normal range.
  if (k > 0)
    k = std::max(0, std::min(k, std::ilogb(*lo) - std::numeric_limits<double>::min_exponent + 1));
  if (k == 0) return;
  for (double& w : weights_) w = std::ldexp(w, -k);
}

NurbsSurface::NurbsSurface(int degree_u, int degree_v, std::vector<double> knots_u,
                           std::vector<double> knots_v, std::vector<Vec3> points,
                           std::vector<double> weights)
    : NurbsSurface(KnotVector(degree_u, std::move(knots_u)),
                   KnotVector(degree_v, std::move(knots_v)), std::move(points),
                   std::move(weights)) {}

SurfaceDerivatives NurbsSurface::derivatives(double u, double v) const {
  check_parameter(u, v);
  const HomogeneousDerivatives<double> hd = homogeneous_derivatives<double>(*this, u, v);
  auto a = [&](int k) { return Vec3(hd.h[k][0], hd.h[k][1], hd.h[k][2]); };
  auto w = [&](int k) { return hd.h[k][3]; };
  SurfaceDerivatives d;
  const double w0 = w(kD00);
  d.s = a(kD00) / w0;
  d.su = (a(kD10) - w(kD10) * d.s) / w0;
  d.sv = (a(kD01) - w(kD01) * d.s) / w0;
  d.suu = (a(kD20) - 2.0 * w(kD10) * d.su - w(kD20) * d.s) / w0;
  d.suv = (a(kD11) - w(kD10) * d.sv - w(kD01) * d.su - w(kD11) * d.s) / w0;
  d.svv = (a(kD02) - 2.0 * w(kD01) * d.sv - w(kD02) * d.s) / w0;
  return d;
}

Vec3 NurbsSurface::evaluate(double u, double v) const {
  return derivatives(u, v).s;
}

Box3 NurbsSurface::control_box() const {
  Box3 b;
  b.lo = b.hi = points_.front();
  for (const Vec3& p : points_) {
    b.lo = b.lo.cwiseMin(p);
    b.hi = b.hi.cwiseMax(p);
  }
  return b;
}

NurbsSurface NurbsSurface::insert_knot_u(double u, int times) const {
  check_insertion(ku_, u, times, "u");
  const int nu = count_u(), nv = count_v();
  std::vector<Vec3> pts(static_cast<std::size_t>((nu + times) * nv));
  std::vector<double> wts(pts.size());
  for (int j = 0; j < nv; ++j) {
    std::vector<Arr4<double>> col(static_cast<std::size_t>(nu));
    for (int i = 0; i < nu; ++i) {
      const double w = weight(i, j);
      const Vec3& x = point(i, j);
      col[i] = {w * x.x(), w * x.y(), w * x.z(), w};
    }
    KnotVector k = ku_;
    for (int r = 0; r < times; ++r) {
      col = insert_knot_once(k, col, u);
      k = with_knot(k, u, 1);
    }
    for (int i = 0; i < nu + times; ++i) {
      const std::size_t idx = static_cast<std::size_t>(i * nv + j);
      wts[idx] = col[i][3];
      pts[idx] = Vec3(col[i][0], col[i][1], col[i][2]) / col[i][3];
    }
  }
  return NurbsSurface(with_knot(ku_, u, times), kv_, std::move(pts),
                      rational_ ? std::move(wts) : std::vector<double>{});
}

NurbsSurface NurbsSurface::insert_knot_v(double v, int times) const {
  check_insertion(kv_, v, times, "v");
  const int nu = count_u(), nv = count_v();
  std::vector<Vec3> pts(static_cast<std::size_t>(nu * (nv + times)));
  std::vector<double> wts(pts.size());
  for (int i = 0; i < nu; ++i) {
    std::vector<Arr4<double>> row(static_cast<std::size_t>(nv));
    for (int j = 0; j < nv; ++j) {
      const double w = weight(i, j);
      const Vec3& x = point(i, j);
      row[j] = {w * x.x(), w * x.y(), w * x.z(), w};
    }
    KnotVector k = kv_;
    for (int r = 0; r < times; ++r) {
      row = insert_knot_once(k, row, v);
      k = with_knot(k, v, 1);
    }
    for (int j = 0; j < nv + times; ++j) {
      const std::size_t idx = static_cast<std::size_t>(i * (nv + times) + j);
      wts[idx] = row[j][3];
      pts[idx] = Vec3(row[j][0], row[j][1], row[j][2]) / row[j][3];
    }
  }
  return NurbsSurface(ku_, with_knot(kv_, v, times), std::move(pts),
                      rational_ ? std::move(wts) : std::vector<double>{});
}

NurbsSurface NurbsSurface::bezier_patch(int a, int b) const {
  const BezierPatch<double> bp = extract_bezier_patch<double>(*this, a, b);
  const int p = degree_u(), q = degree_v();
  std::vector<Vec3> pts(bp.hw.size());
  std::vector<double> wts(bp.hw.size());
  for (std::size_t k = 0; k < bp.hw.size(); ++k) {
    wts[k] = bp.hw[k][3];
    pts[k] = Vec3(bp.hw[k][0], bp.hw[k][1], bp.hw[k][2]) / bp.hw[k][3];
  }
  std::vector<double> knu(static_cast<std::size_t>(p + 1), bp.u0),
      knv(static_cast<std::size_t>(q + 1), bp.v0);
  knu.insert(knu.end(), static_cast<std::size_t>(p + 1), bp.u1);
  knv.insert(knv.end(), static_cast<std::size_t>(q + 1), bp.v1);
  return NurbsSurface(p, q, std::move(knu), std::move(knv), std::move(pts),
                      rational_ ? std::move(wts) : std::vector<double>{});
}

std::vector<NurbsSurface> NurbsSurface::bezier_patches() const {
  std::vector<NurbsSurface> out;
  const int na = ku_.span_count(), nb = kv_.span_count();
  for (int a = 0; a < na; ++a)
    for (int b = 0; b < nb; ++b) out.push_back(bezier_patch(a, b));
  return out;
}

NurbsCurve NurbsSurface::iso_curve_at_u(double u) const {
  check_parameter(u, kv_.front());
  const int p = degree_u();
  const int s = ku_.find_span(u);
  const BasisValues<double> b = basis_derivatives<double>(ku_, s, u, 0);
  std::vector<Vec3> pts(static_cast<std::size_t>(count_v()));
  std::vector<double> wts(pts.size());
  for (int j = 0; j < count_v(); ++j) {
    Vec4 h = Vec4::Zero();
    for (int a = 0; a <= p; ++a) {
      const int i = s - p + a;
      const double w = weight(i, j);
      h += b.d(0, a) * Vec4(w * point(i, j).x(), w * point(i, j).y(), w * point(i, j).z(), w);
    }
    wts[j] = h[3];
    pts[j] = h.head<3>() / h[3];
  }
  return NurbsCurve(kv_, std::move(pts), rational_ ? std::move(wts) : std::vector<double>{});
}

NurbsCurve NurbsSurface::iso_curve_at_v(double v) const {
  check_parameter(ku_.front(), v);
  const int q = degree_v();
  const int s = kv_.find_span(v);
  const BasisValues<double> b = basis_derivatives<double>(kv_, s, v, 0);
  std::vector<Vec3> pts(static_cast<std::size_t>(count_u()));
  std::vector<double> wts(pts.size());
  for (int i = 0; i < count_u(); ++i) {
    Vec4 h = Vec4::Zero();
    for (int c = 0; c <= q; ++c) {
      const int j = s - q + c;
      const double w = weight(i, j);
      h += b.d(0, c) * Vec4(w * point(i, j).x(), w * point(i, j).y(), w * point(i, j).z(), w);
    }
    wts[i] = h[3];
    pts[i] = h.head<3>() / h[3];
  }
  return NurbsCurve(ku_, std::move(pts), rational_ ? std::move(wts) : std::vector<double>{});
}

NurbsSurface NurbsSurface::transformed(const Mat3& a, const Vec3& b) const {
  std::vector<Vec3> pts = points_;
  for (Vec3& p : pts) p = a * p + b;
  return NurbsSurface(ku_, kv_, std::move(pts), rational_ ? weights_ : std::vector<double>{});
}

NurbsSurface NurbsSurface::reversed_u() const {
  const int nu = count_u(), nv = count_v();
  std::vector<double> k = ku_.knots();
  const double lo = k.front(), hi = k.back();
  std::vector<double> rk(k.size());
  for (std::size_t i = 0; i < k.size(); ++i) rk[i] = lo + hi - k[k.size() - 1 - i];
  std::vector<Vec3> pts(points_.size());
  std::vector<double> wts(points_.size());
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      pts[static_cast<std::size_t>(i * nv + j)] = point(nu - 1 - i, j);
      wts[static_cast<std::size_t>(i * nv + j)] = weight(nu - 1 - i, j);
    }
  return NurbsSurface(KnotVector(degree_u(), std::move(rk)), kv_, std::move(pts),
                      rational_ ? std::move(wts) : std::vector<double>{});
}

}  // namespace regionmill
