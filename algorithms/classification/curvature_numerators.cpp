#include <regionmill/classification/curvature_numerators.h>

#include <regionmill/kernel/scaled_bernstein2.h>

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

namespace {

/// Coordinate c of the patch's homogeneous control points times d, in the scaled basis.
ScaledBernstein2 scaled_component(const BezierPatch<Exact>& patch, int c, const mpz_class& d) {
  ScaledBernstein2 out(patch.degree_u, patch.degree_v);
  mpz_class bi, bj, q;
  for (int i = 0; i <= patch.degree_u; ++i) {
    mpz_bin_uiui(bi.get_mpz_t(), static_cast<unsigned long>(patch.degree_u),
                 static_cast<unsigned long>(i));
    for (int j = 0; j <= patch.degree_v; ++j) {
      mpz_bin_uiui(bj.get_mpz_t(), static_cast<unsigned long>(patch.degree_v),
                   static_cast<unsigned long>(j));
      const mpq_t& x = patch.at(i, j)[c].mpq();
      mpz_divexact(q.get_mpz_t(), d.get_mpz_t(), mpq_denref(x));
      mpz_mul(q.get_mpz_t(), q.get_mpz_t(), mpq_numref(x));
      out(i, j) = q * bi * bj;
    }
  }
  return out;
}

ScaledBernstein2 scaled_dot(const ScaledBernstein2* a, const ScaledBernstein2* b, int n) {
  std::vector<ScaledProduct> t;
  for (int c = 0; c < n; ++c) t.push_back({&a[c], &b[c], 1});
  return sum_of_products(t);
}

Exact power_factor(const mpz_class& d, int k, long e) {
  mpz_class num, den = 1;
  mpz_pow_ui(num.get_mpz_t(), d.get_mpz_t(), static_cast<unsigned long>(k));
  mpz_mul_2exp(den.get_mpz_t(), den.get_mpz_t(), static_cast<mp_bitcnt_t>(e));
  Exact f;
  mpq_set_num(f.mpq(), num.get_mpz_t());
  mpq_set_den(f.mpq(), den.get_mpz_t());
  mpq_canonicalize(f.mpq());
  return f;
}

}  // namespace

ScaledCurvatureNumerators scaled_curvature_numerators(const BezierPatch<Exact>& patch) {
  const int dims = patch.rational ? 4 : 3;
  mpz_class d = 1;
  for (const Arr4<Exact>& h : patch.hw)
    for (int c = 0; c < dims; ++c) mpz_lcm(d.get_mpz_t(), d.get_mpz_t(), mpq_denref(h[c].mpq()));
  ScaledBernstein2 h[4], hu[4], hv[4], huu[4], huv[4], hvv[4];
  for (int c = 0; c < dims; ++c) {
    h[c] = scaled_component(patch, c, d);
    hu[c] = h[c].derivative_u();
    hv[c] = h[c].derivative_v();
    huu[c] = hu[c].derivative_u();
    huv[c] = hu[c].derivative_v();
    hvv[c] = hv[c].derivative_v();
  }
  ScaledBernstein2 cvec[4];
  if (!patch.rational) {
    // n = S_s x S_t.
    for (int c = 0; c < 3; ++c) {
      const int i = (c + 1) % 3, j = (c + 2) % 3;
      cvec[c] = sum_of_products({{&hu[i], &hv[j], 1}, {&hu[j], &hv[i], -1}});
    }
  } else {
    // C = -(cofactors of X in det(H, H_s, H_t, X)) as in curvature_numerators: with the
    // minors m_kl = H_s,k H_t,l - H_s,l H_t,k, det of rows (H, H_s, H_t) on columns
    // (i, j, k) is h_i m_jk - h_j m_ik + h_k m_ij.
    ScaledBernstein2 m[4][4];
    for (int k = 0; k < 4; ++k)
      for (int l = k + 1; l < 4; ++l)
        m[k][l] = sum_of_products({{&hu[k], &hv[l], 1}, {&hu[l], &hv[k], -1}});
    auto det = [&](int i, int j, int k, int sign) {
      return sum_of_products(
          {{&h[i], &m[j][k], sign}, {&h[j], &m[i][k], -sign}, {&h[k], &m[i][j], sign}});
    };
    cvec[0] = det(1, 2, 3, 1);
    cvec[1] = det(0, 2, 3, -1);
    cvec[2] = det(0, 1, 3, 1);
    cvec[3] = det(0, 1, 2, -1);
  }
  const ScaledBernstein2 L = scaled_dot(cvec, huu, dims), M = scaled_dot(cvec, huv, dims),
                         N = scaled_dot(cvec, hvv, dims);
  const ScaledBernstein2 kappa = sum_of_products({{&L, &N, 1}, {&M, &M, -1}});
  // Powers of d per polynomial: n, L (M, N), kappa.
  const int pn = patch.rational ? 3 : 2, pl = pn + 1, pk = 2 * pl;
  ScaledCurvatureNumerators out;
  long e = 0;
  for (int c = 0; c < 3; ++c) {
    out.poly.n[c] = cvec[c].to_bernstein(&e);
    out.factor.n[c] = power_factor(d, pn, e);
  }
  out.poly.L = L.to_bernstein(&e);
  out.factor.L = power_factor(d, pl, e);
  out.poly.M = M.to_bernstein(&e);
  out.factor.M = power_factor(d, pl, e);
  out.poly.N = N.to_bernstein(&e);
  out.factor.N = power_factor(d, pl, e);
  out.poly.kappa = kappa.to_bernstein(&e);
  out.factor.kappa = power_factor(d, pk, e);
  return out;
}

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

const ScaledCurvatureNumerators& PatchCurvature::exact_scaled() const {
  std::call_once(exact_once_, [this] {
    exact_ = std::make_unique<ScaledCurvatureNumerators>(
        scaled_curvature_numerators(extract_bezier_patch<Exact>(*surface_, a_, b_)));
  });
  return *exact_;
}

const CurvatureNumerators<Exact>& PatchCurvature::exact() const {
  return exact_scaled().poly;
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
