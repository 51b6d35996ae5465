#pragma once
// Grid sizing from the chord error, for every mesh the planner's side builds (the tagged
// mesh of tessellate() and the interference checker's mesh), so that both mean the same
// by a chordal tolerance. The independent toolpath check sizes its own mesh.
//
// A triangle with legs hu, hv of a (u, v) grid cell deviates from the surface by about
// (hu^2 |Suu| + 2 hu hv |Suv| + hv^2 |Svv|) / 8. With 2 hu hv <= l hu^2 + hv^2 / l for any
// l > 0 (AM-GM), bounding hu^2 (|Suu| + l |Suv|) / 8 and hv^2 (|Svv| + |Suv| / l) / 8 by
// tol / 3 each keeps the sum below tol; l = sqrt(|Suu| / |Svv|) makes the split, and so
// the grid, independent of how each parameter is scaled (a span 1.5 wide in u and 6 in v
// is not meshed finer in v for its units). A factor 1.5 covers what the 5 x 5 sample of
// the second derivatives misses.
#include <regionmill/kernel/nurbs_surface.h>

namespace regionmill {

/// Largest norms of the second derivatives of a surface over a parameter rectangle,
/// sampled on a 5 x 5 grid (its sides included): an estimate, not a bound.
struct SpanSecondDerivatives {
  double suu = 0, suv = 0, svv = 0;
  /// |Suu| + l |Suv| and |Svv| + |Suv| / l, l = sqrt(|Suu| / |Svv|) (1 when either is 0):
  /// the `bound` of chord_segments for u and for v.
  double bound_u() const;
  double bound_v() const;
};

/// The sampled maxima over [u0, u1] x [v0, v1].
/// @throws NurbsError when the rectangle leaves the surface's domain
SpanSecondDerivatives span_second_derivatives(const NurbsSurface& s, double u0, double u1,
                                              double v0, double v1);

/// Intervals across `width` of one parameter (clamped to [min_segments, max_segments]) so
/// that its share of the chord error stays within tol / 3; `bound` is
/// SpanSecondDerivatives::bound_u() for u, bound_v() for v.
/// @throws ArgumentError when tol is not > 0 or min_segments > max_segments
int chord_segments(double width, double bound, double tol, int min_segments, int max_segments);

}  // namespace regionmill
