#include <regionmill/kernel/nurbs_curve.h>

#include <cmath>
#include <sstream>

#include <regionmill/kernel/basis.h>
#include <regionmill/kernel/knot_insertion.h>
#include <regionmill/kernel/nurbs_error.h>

namespace regionmill {

namespace {

std::vector<Arr4<double>> homogeneous(const std::vector<Vec3>& p, const std::vector<double>& w) {
  std::vector<Arr4<double>> h(p.size());
  for (std::size_t i = 0; i < p.size(); ++i)
    h[i] = {w[i] * p[i].x(), w[i] * p[i].y(), w[i] * p[i].z(), w[i]};
  return h;
}

void split(const std::vector<Arr4<double>>& h, std::vector<Vec3>& p, std::vector<double>& w) {
  p.resize(h.size());
  w.resize(h.size());
  for (std::size_t i = 0; i < h.size(); ++i) {
    w[i] = h[i][3];
    p[i] = Vec3(h[i][0] / w[i], h[i][1] / w[i], h[i][2] / w[i]);
  }
}

void check_parameter(const KnotVector& k, double t) {
  if (!std::isfinite(t) || !k.contains(t)) {
    std::ostringstream s;
    s.precision(17);
    s << "t = " << t << " not in [" << k.front() << ", " << k.back() << "]";
    throw NurbsError(NurbsRule::Parameter, s.str());
  }
}

}  // namespace

NurbsCurve::NurbsCurve(KnotVector knots, std::vector<Vec3> points, std::vector<double> weights)
    : knots_(std::move(knots)), points_(std::move(points)), weights_(std::move(weights)) {
  const int n = knots_.count();
  if (static_cast<int>(points_.size()) != n)
    throw NurbsError(NurbsRule::Count, std::to_string(points_.size()) +
                                           " control points, knots need " + std::to_string(n));
  if (weights_.empty()) weights_.assign(points_.size(), 1.0);
  if (weights_.size() != points_.size())
    throw NurbsError(NurbsRule::Count, std::to_string(weights_.size()) + " weights for " +
                                           std::to_string(points_.size()) + " control points");
  rational_ = false;
  for (int i = 0; i < n; ++i) {
    if (!points_[i].allFinite())
      throw NurbsError(NurbsRule::NonFinite, "control point " + std::to_string(i));
    if (!std::isfinite(weights_[i]))
      throw NurbsError(NurbsRule::NonFinite, "weight " + std::to_string(i));
    if (!(weights_[i] > 0))
      throw NurbsError(NurbsRule::Weight,
                       "weight " + std::to_string(i) + " = " + std::to_string(weights_[i]));
    if (weights_[i] != 1.0) rational_ = true;
  }
}

NurbsCurve::NurbsCurve(int degree, std::vector<double> knots, std::vector<Vec3> points,
                       std::vector<double> weights)
    : NurbsCurve(KnotVector(degree, std::move(knots)), std::move(points), std::move(weights)) {}

CurveDerivatives NurbsCurve::derivatives(double t) const {
  check_parameter(knots_, t);
  const int p = degree();
  const int s = knots_.find_span(t);
  const BasisValues<double> b = basis_derivatives<double>(knots_, s, t, 2);
  Vec4 h[3] = {Vec4::Zero(), Vec4::Zero(), Vec4::Zero()};
  for (int j = 0; j <= p; ++j) {
    const int i = s - p + j;
    const Vec4 pw(weights_[i] * points_[i].x(), weights_[i] * points_[i].y(),
                  weights_[i] * points_[i].z(), weights_[i]);
    for (int k = 0; k < 3; ++k) h[k] += b.d(k, j) * pw;
  }
  // Quotient rule: C = A/w, C' = (A' - w'C)/w, C'' = (A'' - 2w'C' - w''C)/w.
  CurveDerivatives d;
  const double w = h[0][3];
  d.c = h[0].head<3>() / w;
  d.ct = (h[1].head<3>() - h[1][3] * d.c) / w;
  d.ctt = (h[2].head<3>() - 2.0 * h[1][3] * d.ct - h[2][3] * d.c) / w;
  return d;
}

Vec3 NurbsCurve::evaluate(double t) const {
  return derivatives(t).c;
}

NurbsCurve NurbsCurve::insert_knot(double t, int times) const {
  if (!(t > front() && t < back())) {
    std::ostringstream s;
    s.precision(17);
    s << "insert_knot: t = " << t << " not inside (" << front() << ", " << back() << ")";
    throw NurbsError(NurbsRule::Parameter, s.str());
  }
  if (knots_.multiplicity(t) + times > degree())
    throw NurbsError(NurbsRule::KnotMultiplicity, "insert_knot: multiplicity would exceed degree");
  KnotVector kv = knots_;
  std::vector<Arr4<double>> h = homogeneous(points_, weights_);
  for (int r = 0; r < times; ++r) {
    h = insert_knot_once(kv, h, t);
    std::vector<double> k = kv.knots();
    k.insert(std::upper_bound(k.begin(), k.end(), t), t);
    kv = KnotVector(degree(), std::move(k));
  }
  std::vector<Vec3> p;
  std::vector<double> w;
  split(h, p, w);
  return NurbsCurve(std::move(kv), std::move(p), rational_ ? std::move(w) : std::vector<double>{});
}

std::vector<NurbsCurve> NurbsCurve::bezier_segments() const {
  const int p = degree();
  const std::vector<Arr4<double>> h = homogeneous(points_, weights_);
  std::vector<NurbsCurve> out;
  for (int s = p; s < knots_.count(); ++s) {
    if (!(knots_[s] < knots_[s + 1])) continue;
    std::vector<Arr4<double>> local(h.begin() + (s - p), h.begin() + s + 1);
    std::vector<Vec3> pts;
    std::vector<double> w;
    split(bezier_span_points(knots_, s, local), pts, w);
    std::vector<double> k(static_cast<std::size_t>(p + 1), knots_[s]);
    k.insert(k.end(), static_cast<std::size_t>(p + 1), knots_[s + 1]);
    out.emplace_back(p, std::move(k), std::move(pts),
                     rational_ ? std::move(w) : std::vector<double>{});
  }
  return out;
}

}  // namespace regionmill
