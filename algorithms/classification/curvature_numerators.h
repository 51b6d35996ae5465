#pragma once
// Symbolic curvature numerators of a Bezier patch as Bernstein polynomials in the
// patch's local parameters (s, t) in [0,1]^2 (s = (u - u0)/(u1 - u0)).
//
// Polynomial patch S: n = S_s x S_t, L = <S_ss, n>, M = <S_st, n>, N = <S_tt, n>.
// Rational patch with homogeneous H = w (S, 1): C = the 4-vector with
// det(H, H_s, H_t, X) = -<C, X>; then C = w^3 (n, *), and
// L = <C, H_ss> = w^4 L', M = <C, H_st> = w^4 M', N = <C, H_tt> = w^4 N',
// so the signs are those of L', M', N' because w > 0.
// kappa = L N - M^2 has the sign of the Gaussian curvature K; for a bicubic
// polynomial patch its degree is (14, 14), for a rational one (8p-4, 8q-4).
#include <memory>
#include <mutex>

#include <regionmill/kernel/bernstein2.h>
#include <regionmill/kernel/bezier_patch.h>

namespace regionmill {

template <class T>
struct CurvatureNumerators {
  Arr3<Bernstein2<T>> n;  ///< normal numerator (w^3 n for rational patches)
  Bernstein2<T> L, M, N;  ///< signs of L', M', N'
  Bernstein2<T> kappa;    ///< sign of K
};

/// Numerators of one Bezier patch, computed in T from its control points in T.
template <class T>
CurvatureNumerators<T> curvature_numerators(const BezierPatch<T>& patch);

extern template CurvatureNumerators<double> curvature_numerators(const BezierPatch<double>&);
extern template CurvatureNumerators<Interval> curvature_numerators(const BezierPatch<Interval>&);
extern template CurvatureNumerators<Exact> curvature_numerators(const BezierPatch<Exact>&);

/// Mean-curvature numerator eta with the sign of L'G - 2M'F + N'E (E, F, G the first
/// fundamental form): for rational patches w^8 times it, from P_u = w A_u - w_u A
/// (= w^2 S_u, A the first three homogeneous coordinates). On a developable patch
/// eta < 0 where the non-zero principal curvature bends away from n.
template <class T>
Bernstein2<T> mean_curvature_numerator(const BezierPatch<T>& patch);

extern template Bernstein2<Interval> mean_curvature_numerator(const BezierPatch<Interval>&);
extern template Bernstein2<Exact> mean_curvature_numerator(const BezierPatch<Exact>&);

/// The exact numerators up to one positive factor per polynomial, computed in
/// integers: the homogeneous control points times D (the lcm of their denominators)
/// are integers, and scaling H by D > 0 scales n by D^3, L, M, N by D^4 and kappa by
/// D^8 (polynomial patches: S by D, n by D^2, L, M, N by D^3, kappa by D^6). The
/// products are Kronecker-substituted integer convolutions in the scaled Bernstein
/// basis (kernel/scaled_bernstein2.h), and each polynomial is finally divided by a
/// power of two so that its largest coefficient is below 2 in magnitude (D^8 alone
/// would overflow a double in the outward rounding the callers do). So
/// poly.X == factor.X * (exact X) coefficient by coefficient, factor.X = D^k 2^-e > 0:
/// the signs of the coefficients and of every value, the zero sets and the
/// identically-zero tests are those of the exact numerators; magnitudes are not, and
/// the polynomials carry different factors (kappa is not poly.L * poly.N - poly.M^2).
struct ScaledCurvatureNumerators {
  CurvatureNumerators<Exact> poly;
  struct Factors {
    Arr3<Exact> n;
    Exact L, M, N, kappa;
  } factor;
};

/// The same numerators as curvature_numerators<Exact>, times the positive factors above.
ScaledCurvatureNumerators scaled_curvature_numerators(const BezierPatch<Exact>& patch);

/// What the exact numerators say about a whole patch.
enum class PatchShape {
  Generic,      ///< kappa is not identically zero
  Developable,  ///< kappa == 0 identically (exact coefficients all zero)
  Flat,         ///< L, M, N == 0 identically: planar
};
const char* to_string(PatchShape s);

/// Curvature numerators of patch (a, b) of a surface: a rigorous interval
/// enclosure computed eagerly, the exact rational coefficients on demand
/// (thread-safe, computed once).
class PatchCurvature {
 public:
  /// @throws NurbsError (Parameter) when (a, b) is not a patch of the surface
  PatchCurvature(const NurbsSurface& surface, int a, int b);
  /// Shares the surface instead of copying it.
  PatchCurvature(std::shared_ptr<const NurbsSurface> surface, int a, int b);

  double u0() const { return u0_; }
  double u1() const { return u1_; }
  double v0() const { return v0_; }
  double v1() const { return v1_; }
  /// Coefficients as intervals, each containing the exact coefficient.
  const CurvatureNumerators<Interval>& enclosure() const { return enclosure_; }
  /// The exact coefficients, each polynomial times its own positive factor (computed
  /// on first call, in integers: scaled_curvature_numerators). Every user needs only
  /// what a positive factor keeps: coefficient signs and identically-zero tests (shape(),
  /// zero edges, the sign map's exact cells and its exact de Casteljau splits, which are
  /// linear), signs of values at points (L' of convex / concave cells, point labels),
  /// root locations (the planner's kappa along iso curves, the mesh's kappa derivative
  /// on edges) and outward-rounded enclosures of the same scaled polynomial, which the
  /// sign map and the point classifier use only for signs.
  const CurvatureNumerators<Exact>& exact() const;
  /// exact() with its factors.
  const ScaledCurvatureNumerators& exact_scaled() const;
  /// Decided exactly (uses exact() unless the enclosure already decides).
  PatchShape shape() const;
  const NurbsSurface& surface() const { return *surface_; }
  int index_u() const { return a_; }
  int index_v() const { return b_; }

 private:
  std::shared_ptr<const NurbsSurface> surface_;
  int a_, b_;
  double u0_, u1_, v0_, v1_;
  CurvatureNumerators<Interval> enclosure_;
  mutable std::once_flag exact_once_;
  mutable std::unique_ptr<ScaledCurvatureNumerators> exact_;
};

}  // namespace regionmill
