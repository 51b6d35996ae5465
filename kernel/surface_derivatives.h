#pragma once
// Homogeneous partial derivatives of a NURBS surface at a point, generic in the
// number type: H = (w x, w y, w z, w) and its derivatives H_u ... H_vv are
// polynomial in the control data, so they are exact in Exact and rigorously
// enclosed in Interval (no quotient rule needed for the curvature signs).
#include "kernel/basis.h"
#include "kernel/nurbs_surface.h"

namespace regionmill {

/// Order of the six derivatives: 00, 10 (u), 01 (v), 20 (uu), 11 (uv), 02 (vv).
enum DerivIndex { kD00 = 0, kD10 = 1, kD01 = 2, kD20 = 3, kD11 = 4, kD02 = 5 };

template <class T>
struct HomogeneousDerivatives {
  std::array<Arr4<T>, 6> h;  ///< h[k] = (w x, w y, w z, w) differentiated as DerivIndex k
};

/// @pre surface.contains(u, v) (callers check; this is the hot path)
template <class T>
HomogeneousDerivatives<T> homogeneous_derivatives(const NurbsSurface& surface, double u, double v) {
  const int p = surface.degree_u(), q = surface.degree_v();
  const int su = surface.knots_u().find_span(u);
  const int sv = surface.knots_v().find_span(v);
  const BasisValues<T> bu = basis_derivatives<T>(surface.knots_u(), su, u, 2);
  const BasisValues<T> bv = basis_derivatives<T>(surface.knots_v(), sv, v, 2);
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
        for (int c = 0; c < nc; ++c) r[b][c] = r[b][c] + bv.d[b][bb] * pw[c];
    }
    static constexpr int kA[6] = {0, 1, 0, 2, 1, 0};
    static constexpr int kB[6] = {0, 0, 1, 0, 1, 2};
    for (int k = 0; k < 6; ++k)
      for (int c = 0; c < nc; ++c) out.h[k][c] = out.h[k][c] + bu.d[kA[k]][a] * r[kB[k]][c];
  }
  if (!rational) out.h[kD00][3] = num<T>(1.0);  // derivatives of w = 1 stay 0
  return out;
}

}  // namespace regionmill
