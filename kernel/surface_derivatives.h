#pragma once
// Homogeneous partial derivatives of a NURBS surface at a point, generic in the
// number type: H = (w x, w y, w z, w) and its derivatives H_u ... H_vv are
// polynomial in the control data, so they are exact in Exact and rigorously
// enclosed in Interval (no quotient rule needed for the curvature signs).
#include <regionmill/kernel/basis.h>
#include <regionmill/kernel/nurbs_surface.h>

#include <type_traits>

namespace regionmill {

/// Order of the six derivatives: 00, 10 (u), 01 (v), 20 (uu), 11 (uv), 02 (vv).
enum DerivIndex { kD00 = 0, kD10 = 1, kD01 = 2, kD20 = 3, kD11 = 4, kD02 = 5 };

template <class T>
struct HomogeneousDerivatives {
  std::array<Arr4<T>, 6> h;  ///< h[k] = (w x, w y, w z, w) differentiated as DerivIndex k
};

namespace detail {
/// P, Q >= 0: degrees fixed at compile time (see basis_derivatives).
template <class T, int P, int Q>
HomogeneousDerivatives<T> homogeneous_derivatives_impl(const NurbsSurface& surface, double u,
                                                       double v) {
  const int p = P >= 0 ? P : surface.degree_u(), q = Q >= 0 ? Q : surface.degree_v();
  const int su = surface.knots_u().find_span(u);
  const int sv = surface.knots_v().find_span(v);
  const BasisValues<T> bu = basis_derivatives<T, P>(surface.knots_u(), su, u, 2);
  const BasisValues<T> bv = basis_derivatives<T, Q>(surface.knots_v(), sv, v, 2);
  const bool rational = surface.rational();
  const int nc = rational ? 4 : 3;
  // Row sums R_b[i] = sum_j N^(b)_j(v) Pw_ij, then H^(a,b) = sum_i N^(a)_i(u) R_b[i].
  HomogeneousDerivatives<T> out;
  for (auto& hk : out.h)
    for (auto& c : hk) c = num<T>(0.0);
  for (int a = 0; a <= p; ++a) {
    const int i = su - p + a;
    Arr4<T> r[3];
    for (int b = 0; b < 3; ++b)
      for (int c = 0; c < 4; ++c) r[b][c] = num<T>(0.0);
    for (int bb = 0; bb <= q; ++bb) {
      const int j = sv - q + bb;
      const Vec3& pt = surface.point(i, j);
      Arr4<T> pw;
      if (rational) {
        const T w = num<T>(surface.weight(i, j));
        pw = {w * num<T>(pt.x()), w * num<T>(pt.y()), w * num<T>(pt.z()), w};
      } else {
        pw = {num<T>(pt.x()), num<T>(pt.y()), num<T>(pt.z()), num<T>(1.0)};
      }
      for (int b = 0; b < 3; ++b)
        for (int c = 0; c < nc; ++c) r[b][c] = r[b][c] + bv.d(b, bb) * pw[c];
    }
    static constexpr int kA[6] = {0, 1, 0, 2, 1, 0};
    static constexpr int kB[6] = {0, 0, 1, 0, 1, 2};
    for (int k = 0; k < 6; ++k)
      for (int c = 0; c < nc; ++c) out.h[k][c] = out.h[k][c] + bu.d(kA[k], a) * r[kB[k]][c];
  }
  if (!rational) out.h[kD00][3] = num<T>(1.0);  // derivatives of w = 1 stay 0
  return out;
}
}  // namespace detail

namespace detail {
/// The static-filter version. Values are summed in plain double; magnitudes use
/// the cheaper bound  sum_ab |N_a| |M_b| |P_ab| <= (sum_a |N_a|)(sum_b |M_b|) max_ab |P_ab|,
/// which is valid because the error analysis only needs an upper bound of the
/// monomials' absolute sum (see static_filter.h). One depth bounds every entry
/// (a larger depth only loosens the bound).
///
/// With T = double the same loops give the fast plain evaluation (no bounds).
template <class T, int P, int Q, bool Rational>
HomogeneousDerivatives<T> homogeneous_derivatives_fast(const NurbsSurface& surface, double u,
                                                       double v) {
  static_assert(std::is_same_v<T, double> || std::is_same_v<T, Bounded>);
  constexpr int NC = Rational ? 4 : 3;  // components summed
  const int p = P >= 0 ? P : surface.degree_u(), q = Q >= 0 ? Q : surface.degree_v();
  const int su = surface.knots_u().find_span(u);
  const int sv = surface.knots_v().find_span(v);
  const auto bu = filtered_basis<P>(surface.knots_u(), su, u);
  const auto bv = filtered_basis<Q>(surface.knots_v(), sv, v);
  constexpr bool rational = Rational;
  const auto& buv = bu.v;
  const auto& bvv = bv.v;
  double sum_bum[3] = {0, 0, 0}, sum_bvm[3] = {0, 0, 0};
  for (int b = 0; b < 3; ++b) {
    for (int a = 0; a <= p; ++a) sum_bum[b] += bu.m[b][a];
    for (int a = 0; a <= q; ++a) sum_bvm[b] += bv.m[b][a];
  }
  const int ku = std::max(bu.depth[0], std::max(bu.depth[1], bu.depth[2]));
  const int kv = std::max(bv.depth[0], std::max(bv.depth[1], bv.depth[2]));
  static constexpr int kA[6] = {0, 1, 0, 2, 1, 0};
  static constexpr int kB[6] = {0, 0, 1, 0, 1, 2};
  double hv[6][4] = {}, pmax[4] = {0, 0, 0, 0};
  for (int a = 0; a <= p; ++a) {
    const int i = su - p + a;
    double rv[3][4] = {};
    for (int bb = 0; bb <= q; ++bb) {
      const int j = sv - q + bb;
      const Vec3& pt = surface.point(i, j);
      double pv[4];
      if (rational) {
        const double w = surface.weight(i, j);
        pv[0] = w * pt.x(), pv[1] = w * pt.y(), pv[2] = w * pt.z(), pv[3] = w;
      } else {
        pv[0] = pt.x(), pv[1] = pt.y(), pv[2] = pt.z(), pv[3] = 1.0;
      }
      for (int c = 0; c < NC; ++c) pmax[c] = std::max(pmax[c], std::fabs(pv[c]));
      for (int b = 0; b < 3; ++b)
        for (int c = 0; c < NC; ++c) rv[b][c] += bvv[b][bb] * pv[c];
    }
    for (int k = 0; k < 6; ++k)
      for (int c = 0; c < NC; ++c) hv[k][c] += buv[kA[k]][a] * rv[kB[k]][c];
  }
  // Depth: control value (1 rounding if w x), product with a v basis value, q+1
  // sequential additions, product with a u basis value, p+1 additions; the
  // magnitude bound takes no more roundings than that.
  HomogeneousDerivatives<T> out;
  if constexpr (std::is_same_v<T, double>) {
    for (int k = 0; k < 6; ++k)
      for (int c = 0; c < 4; ++c) out.h[k][c] = hv[k][c];
    if (!rational)
      for (int k = 0; k < 6; ++k) out.h[k][3] = k == kD00 ? 1.0 : 0.0;
  } else {
    const int depth = ku + kv + (rational ? 1 : 0) + 2 + (p + 1) + (q + 1);
    for (int k = 0; k < 6; ++k) {
      const double mk = sum_bum[kA[k]] * sum_bvm[kB[k]];
      for (int c = 0; c < 4; ++c) out.h[k][c] = Bounded::from_parts(hv[k][c], mk * pmax[c], depth);
    }
    if (!rational)
      for (int k = 0; k < 6; ++k) out.h[k][3] = Bounded(k == kD00 ? 1.0 : 0.0);  // w = 1 exactly
  }
  return out;
}
}  // namespace detail

/// Callers guarantee surface.contains(u, v): NurbsSurface::derivatives and
/// point_numerators check it; this, the hot path, does not.
template <class T>
HomogeneousDerivatives<T> homogeneous_derivatives(const NurbsSurface& surface, double u, double v) {
  const int p = surface.degree_u(), q = surface.degree_v();
  if (p == q) {
    if (p == 3) return detail::homogeneous_derivatives_impl<T, 3, 3>(surface, u, v);
    if (p == 2) return detail::homogeneous_derivatives_impl<T, 2, 2>(surface, u, v);
  }
  return detail::homogeneous_derivatives_impl<T, -1, -1>(surface, u, v);
}

namespace detail {
template <class T>
HomogeneousDerivatives<T> dispatch_fast(const NurbsSurface& surface, double u, double v) {
  const int p = surface.degree_u(), q = surface.degree_v();
  if (!surface.rational()) {
    if (p == 3 && q == 3) return homogeneous_derivatives_fast<T, 3, 3, false>(surface, u, v);
    if (p == 2 && q == 2) return homogeneous_derivatives_fast<T, 2, 2, false>(surface, u, v);
    return homogeneous_derivatives_fast<T, -1, -1, false>(surface, u, v);
  }
  if (p == 2 && q == 2) return homogeneous_derivatives_fast<T, 2, 2, true>(surface, u, v);
  if (p == 3 && q == 3) return homogeneous_derivatives_fast<T, 3, 3, true>(surface, u, v);
  return homogeneous_derivatives_fast<T, -1, -1, true>(surface, u, v);
}
}  // namespace detail

/// The static filter's version and the plain double version share the fast loops.
template <>
inline HomogeneousDerivatives<Bounded> homogeneous_derivatives<Bounded>(const NurbsSurface& surface,
                                                                        double u, double v) {
  return detail::dispatch_fast<Bounded>(surface, u, v);
}
template <>
inline HomogeneousDerivatives<double> homogeneous_derivatives<double>(const NurbsSurface& surface,
                                                                      double u, double v) {
  return detail::dispatch_fast<double>(surface, u, v);
}

}  // namespace regionmill
