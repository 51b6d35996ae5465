#include <regionmill/classification/curvature_numerators.h>

namespace regionmill {

const char* to_string(PatchShape s) {
  switch (s) {
    case PatchShape::Generic:
      return "generic";
    case PatchShape::Developable:
      return "developable";
    case PatchShape::Flat:
      return "flat";
  }
  return "generic";
}

namespace {

template <class T>
Bernstein2<T> component(const BezierPatch<T>& patch, int c) {
  std::vector<T> coef(patch.hw.size());
  for (std::size_t k = 0; k < coef.size(); ++k) coef[k] = patch.hw[k][c];
  return Bernstein2<T>(patch.degree_u, patch.degree_v, std::move(coef));
}

template <class T>
Bernstein2<T> det3(const Arr3<Bernstein2<T>>& a, const Arr3<Bernstein2<T>>& b,
                   const Arr3<Bernstein2<T>>& c) {
  return dot(a, cross(b, c));
}

}  // namespace

template <class T>
CurvatureNumerators<T> curvature_numerators(const BezierPatch<T>& patch) {
  [[maybe_unused]] RoundingGuard<T> guard;
  CurvatureNumerators<T> out;
  if (!patch.rational) {
    Arr3<Bernstein2<T>> s{component(patch, 0), component(patch, 1), component(patch, 2)};
    Arr3<Bernstein2<T>> su, sv, suu, suv, svv;
    for (int c = 0; c < 3; ++c) {
      su[c] = s[c].derivative_u();
      sv[c] = s[c].derivative_v();
      suu[c] = su[c].derivative_u();
      suv[c] = su[c].derivative_v();
      svv[c] = sv[c].derivative_v();
    }
    out.n = cross(su, sv);
    out.L = dot(suu, out.n);
    out.M = dot(suv, out.n);
    out.N = dot(svv, out.n);
  } else {
    Arr4<Bernstein2<T>> h{component(patch, 0), component(patch, 1), component(patch, 2),
                          component(patch, 3)};
    Arr4<Bernstein2<T>> hu, hv, huu, huv, hvv;
    for (int c = 0; c < 4; ++c) {
      hu[c] = h[c].derivative_u();
      hv[c] = h[c].derivative_v();
      huu[c] = hu[c].derivative_u();
      huv[c] = hu[c].derivative_v();
      hvv[c] = hv[c].derivative_v();
    }
    // C = -(cofactors of the row X in det(H, H_u, H_v, X)), by 3x3 minors.
    auto cols = [](const Arr4<Bernstein2<T>>& r, int i, int j, int k) {
      return Arr3<Bernstein2<T>>{r[i], r[j], r[k]};
    };
    const Bernstein2<T> zero(0, 0);
    Arr4<Bernstein2<T>> cvec{det3(cols(h, 1, 2, 3), cols(hu, 1, 2, 3), cols(hv, 1, 2, 3)),
                             zero - det3(cols(h, 0, 2, 3), cols(hu, 0, 2, 3), cols(hv, 0, 2, 3)),
                             det3(cols(h, 0, 1, 3), cols(hu, 0, 1, 3), cols(hv, 0, 1, 3)),
                             zero - det3(cols(h, 0, 1, 2), cols(hu, 0, 1, 2), cols(hv, 0, 1, 2))};
    out.n = {cvec[0], cvec[1], cvec[2]};
    out.L = dot(cvec, huu);
    out.M = dot(cvec, huv);
    out.N = dot(cvec, hvv);
  }
  out.kappa = out.L * out.N - out.M * out.M;
  return out;
}

template <class T>
Bernstein2<T> mean_curvature_numerator(const BezierPatch<T>& patch) {
  [[maybe_unused]] RoundingGuard<T> guard;
  const CurvatureNumerators<T> cn = curvature_numerators(patch);
  Arr3<Bernstein2<T>> pu, pv;
  if (!patch.rational) {
    for (int c = 0; c < 3; ++c) {
      const Bernstein2<T> x = component(patch, c);
      pu[c] = x.derivative_u();
      pv[c] = x.derivative_v();
    }
  } else {
    const Bernstein2<T> w = component(patch, 3), wu = w.derivative_u(), wv = w.derivative_v();
    for (int c = 0; c < 3; ++c) {
      const Bernstein2<T> a = component(patch, c);
      pu[c] = w * a.derivative_u() - wu * a;
      pv[c] = w * a.derivative_v() - wv * a;
    }
  }
  const Bernstein2<T> E = dot(pu, pu), F = dot(pu, pv), G = dot(pv, pv);
  return cn.L * G - num<T>(2.0) * (cn.M * F) + cn.N * E;
}

template Bernstein2<Interval> mean_curvature_numerator(const BezierPatch<Interval>&);
template Bernstein2<Exact> mean_curvature_numerator(const BezierPatch<Exact>&);

template CurvatureNumerators<double> curvature_numerators(const BezierPatch<double>&);
template CurvatureNumerators<Interval> curvature_numerators(const BezierPatch<Interval>&);
template CurvatureNumerators<Exact> curvature_numerators(const BezierPatch<Exact>&);

PatchCurvature::PatchCurvature(const NurbsSurface& surface, int a, int b)
    : PatchCurvature(std::make_shared<const NurbsSurface>(surface), a, b) {}

PatchCurvature::PatchCurvature(std::shared_ptr<const NurbsSurface> surface, int a, int b)
    : surface_(std::move(surface)), a_(a), b_(b) {
  [[maybe_unused]] RoundingGuard<Interval> guard;
  const BezierPatch<Interval> patch = extract_bezier_patch<Interval>(*surface_, a, b);
  u0_ = patch.u0;
  u1_ = patch.u1;
  v0_ = patch.v0;
  v1_ = patch.v1;
  enclosure_ = curvature_numerators(patch);
}

const CurvatureNumerators<Exact>& PatchCurvature::exact() const {
  std::call_once(exact_once_, [this] {
    exact_ = std::make_unique<CurvatureNumerators<Exact>>(
        curvature_numerators(extract_bezier_patch<Exact>(*surface_, a_, b_)));
  });
  return *exact_;
}

PatchShape PatchCurvature::shape() const {
  // A certified non-zero coefficient of the enclosure already rules out kappa == 0.
  for (const Interval& c : enclosure_.kappa.coefficients())
    if (c.inf() > 0 || c.sup() < 0) return PatchShape::Generic;
  const CurvatureNumerators<Exact>& e = exact();
  if (e.kappa.coefficient_sign() != CoefficientSign::Zero) return PatchShape::Generic;
  const bool flat = e.L.coefficient_sign() == CoefficientSign::Zero &&
                    e.M.coefficient_sign() == CoefficientSign::Zero &&
                    e.N.coefficient_sign() == CoefficientSign::Zero;
  return flat ? PatchShape::Flat : PatchShape::Developable;
}

}  // namespace regionmill
