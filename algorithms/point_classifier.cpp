#include "algorithms/point_classifier.h"

#include <cmath>
#include <limits>
#include <sstream>

#include "algorithms/point_curvature.h"
#include "kernel/nurbs_error.h"

namespace regionmill {

namespace {

/// Signs that one stage proved, or nothing.
struct Decision {
  bool degenerate;
  Sign kappa;
  Sign L;  ///< meaningful when kappa is Positive
};

/// Tri-state sign of one value in the stage's number type.
template <class T>
std::optional<Sign> proven_sign(const T& x) {
  if (certainly_positive(x)) return Sign::Positive;
  if (certainly_negative(x)) return Sign::Negative;
  if (exactly_zero(x)) return Sign::Zero;
  return std::nullopt;
}
// The static filter's bound computed once (the hot path).
template <>
std::optional<Sign> proven_sign(const Bounded& x) {
  const double b = x.error_bound();
  if (x.value() > b) return Sign::Positive;
  if (x.value() < -b) return Sign::Negative;
  if (x.magnitude() == 0) return Sign::Zero;
  return std::nullopt;
}

template <class T>
std::optional<Decision> decide(const PointNumerators<T>& pn) {
  bool all_zero = true;
  bool some_nonzero = false;
  for (const T& c : pn.n) {
    const std::optional<Sign> s = proven_sign(c);
    if (!s) {
      all_zero = false;
    } else if (*s != Sign::Zero) {
      some_nonzero = true;
      all_zero = false;
    }
  }
  if (all_zero) return Decision{true, Sign::Zero, Sign::Zero};
  if (!some_nonzero) return std::nullopt;
  const std::optional<Sign> k = proven_sign(pn.kappa);
  if (!k) return std::nullopt;
  if (*k != Sign::Positive) return Decision{false, *k, Sign::Zero};
  const std::optional<Sign> l = proven_sign(pn.L);
  if (!l || *l == Sign::Zero) return std::nullopt;  // L' != 0 when K > 0; a zero here is not proven
  return Decision{false, *k, *l};
}

void check_parameter(const NurbsSurface& s, double u, double v) {
  if (std::isfinite(u) && std::isfinite(v) && s.contains(u, v)) return;
  std::ostringstream m;
  m.precision(17);
  m << "(u, v) = (" << u << ", " << v << ") not in [" << s.knots_u().front() << ", " << s.knots_u().back()
    << "] x [" << s.knots_v().front() << ", " << s.knots_v().back() << "]";
  throw NurbsError(NurbsRule::Parameter, m.str());
}

std::vector<int> span_map(const KnotVector& kv) {
  std::vector<int> m(static_cast<std::size_t>(kv.size()), -1);
  int k = 0;
  for (int s = kv.degree(); s < kv.count(); ++s)
    if (kv[s] < kv[s + 1]) m[static_cast<std::size_t>(s)] = k++;
  return m;
}

double informational_k(const PointNumerators<double>& pn) {
  const double k = gaussian_curvature(pn);
  return std::isfinite(k) ? k : std::numeric_limits<double>::quiet_NaN();
}

PointNumerators<double> values_of(const PointNumerators<Bounded>& b) {
  PointNumerators<double> d;
  for (int c = 0; c < 3; ++c) d.n[c] = b.n[c].value();
  d.L = b.L.value();
  d.M = b.M.value();
  d.N = b.N.value();
  d.kappa = b.kappa.value();
  d.w = b.w.value();
  return d;
}

}  // namespace

PointClassifier::PointClassifier(const NurbsSurface& surface, bool flip_normal)
    : PointClassifier(std::make_shared<const NurbsSurface>(surface), flip_normal) {}

PointClassifier::PointClassifier(std::shared_ptr<const NurbsSurface> surface, bool flip_normal)
    : surface_(std::move(surface)),
      flip_(flip_normal),
      span_to_patch_u_(span_map(surface_->knots_u())),
      span_to_patch_v_(span_map(surface_->knots_v())),
      shapes_(static_cast<std::size_t>(surface_->patch_count())) {}

PatchShape PointClassifier::patch_shape(int a, int b) {
  const std::size_t k = static_cast<std::size_t>(a * surface_->knots_v().span_count() + b);
  if (k >= shapes_.size()) throw NurbsError(NurbsRule::Parameter, "patch index out of range");
  if (!shapes_[k]) shapes_[k] = PatchCurvature(surface_, a, b).shape();
  return *shapes_[k];
}

namespace {

/// The three stages in order; returns the decision and the stage, plus K.
struct Staged {
  Decision d;
  Certificate c;
  double K;
};

Staged run_stages(const NurbsSurface& s, double u, double v) {
  {
    FpFlagGuard guard;
    PointNumerators<Bounded> pb = point_numerators<Bounded>(s, u, v);
    double kv = pb.kappa.value(), km = pb.kappa.magnitude(), lv = pb.L.value(), lm = pb.L.magnitude();
    FpFlagGuard::touch(kv, km, lv, lm);
    if (!guard.tripped()) {
      if (const std::optional<Decision> d = decide(pb)) return {*d, Certificate::StaticFilter, informational_k(values_of(pb))};
    }
  }
  const double K = informational_k(point_numerators<double>(s, u, v));
  {
    [[maybe_unused]] RoundingGuard<Interval> guard;
    if (const std::optional<Decision> d = decide(point_numerators<Interval>(s, u, v)))
      return {*d, Certificate::Interval, K};
  }
  const std::optional<Decision> d = decide(point_numerators<Exact>(s, u, v));
  return {*d, Certificate::Exact, K};  // exact arithmetic always decides
}

}  // namespace

CertifiedSign PointClassifier::kappa_sign(double u, double v) {
  check_parameter(*surface_, u, v);
  const Staged st = run_stages(*surface_, u, v);
  stats_.count(st.c);
  return {st.d.kappa, st.c};
}

PointLabel PointClassifier::classify(double u, double v) {
  check_parameter(*surface_, u, v);
  const Staged st = run_stages(*surface_, u, v);
  stats_.count(st.c);
  const Decision& d = st.d;
  if (d.degenerate) return {SurfaceLabel::Degenerate, st.c, std::numeric_limits<double>::quiet_NaN()};
  switch (d.kappa) {
    case Sign::Negative: return {SurfaceLabel::Saddle, st.c, st.K};
    case Sign::Positive: {
      const bool bends_away = (d.L == Sign::Negative) != flip_;  // flipping n negates L'
      return {bends_away ? SurfaceLabel::Convex : SurfaceLabel::Concave, st.c, st.K};
    }
    case Sign::Zero: break;
  }
  const int a = span_to_patch_u_[static_cast<std::size_t>(surface_->knots_u().find_span(u))];
  const int b = span_to_patch_v_[static_cast<std::size_t>(surface_->knots_v().find_span(v))];
  switch (patch_shape(a, b)) {
    case PatchShape::Generic: return {SurfaceLabel::Parabolic, st.c, st.K};
    case PatchShape::Developable: return {SurfaceLabel::Developable, Certificate::Exact, st.K};
    case PatchShape::Flat: return {SurfaceLabel::Flat, Certificate::Exact, st.K};
  }
  return {SurfaceLabel::Parabolic, st.c, st.K};
}

PointLabel classify_point(const NurbsSurface& surface, double u, double v, bool flip_normal) {
  return PointClassifier(surface, flip_normal).classify(u, v);
}

}  // namespace regionmill
