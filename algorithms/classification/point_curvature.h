#pragma once
// Curvature numerators at one parameter point, generic in the number type: the
// same formulas as the symbolic patch numerators (curvature_numerators.h), but
// in the surface's own (u, v) and evaluated directly from the homogeneous
// derivatives. Instantiated with double (plain), Bounded (static filter),
// Interval and Exact (the certified stages).
#include <regionmill/kernel/surface_derivatives.h>

namespace regionmill {

template <class T>
struct PointNumerators {
  Arr3<T> n;  ///< w^3 (S_u x S_v); w = 1 for polynomial surfaces
  T L, M, N;  ///< w^4 (L', M', N')
  T kappa;    ///< L N - M^2 = w^8 (L'N' - M'^2): the sign of K
  T w;        ///< the weight function at the point
};

/// @throws NurbsError (Parameter) unless (u, v) is finite and in the surface's domain
template <class T>
PointNumerators<T> point_numerators(const NurbsSurface& surface, double u, double v) {
  surface.check_parameter(u, v);
  const HomogeneousDerivatives<T> hd = homogeneous_derivatives<T>(surface, u, v);
  const auto& h = hd.h;
  PointNumerators<T> out;
  if (!surface.rational()) {
    const Arr3<T> su{h[kD10][0], h[kD10][1], h[kD10][2]}, sv{h[kD01][0], h[kD01][1], h[kD01][2]};
    out.n = cross(su, sv);
    out.L = dot(Arr3<T>{h[kD20][0], h[kD20][1], h[kD20][2]}, out.n);
    out.M = dot(Arr3<T>{h[kD11][0], h[kD11][1], h[kD11][2]}, out.n);
    out.N = dot(Arr3<T>{h[kD02][0], h[kD02][1], h[kD02][2]}, out.n);
    out.w = num<T>(1.0);
  } else {
    const Arr4<T>& a = h[kD00];
    const Arr4<T>& b = h[kD10];
    const Arr4<T>& c = h[kD01];
    // 2x2 minors of rows (b, c), then the 3x3 minors of (a, b, c) by expansion along a.
    auto m2 = [&](int i, int j) { return b[i] * c[j] - b[j] * c[i]; };
    const T m01 = m2(0, 1), m02 = m2(0, 2), m03 = m2(0, 3), m12 = m2(1, 2), m13 = m2(1, 3),
            m23 = m2(2, 3);
    auto det3 = [&](int i, int j, int k, const T& mjk, const T& mik, const T& mij) {
      return a[i] * mjk - a[j] * mik + a[k] * mij;
    };
    Arr4<T> cv{det3(1, 2, 3, m23, m13, m12), -det3(0, 2, 3, m23, m03, m02),
               det3(0, 1, 3, m13, m03, m01), -det3(0, 1, 2, m12, m02, m01)};
    out.n = {cv[0], cv[1], cv[2]};
    out.L = dot(cv, h[kD20]);
    out.M = dot(cv, h[kD11]);
    out.N = dot(cv, h[kD02]);
    out.w = a[3];
  }
  out.kappa = out.L * out.N - out.M * out.M;
  return out;
}

/// Gaussian curvature from numerators computed in double: K = kappa w^4 / |n|^4.
inline double gaussian_curvature(const PointNumerators<double>& pn) {
  const double nn = pn.n[0] * pn.n[0] + pn.n[1] * pn.n[1] + pn.n[2] * pn.n[2];
  const double w2 = pn.w * pn.w;
  return pn.kappa * (w2 * w2) / (nn * nn);
}

}  // namespace regionmill
