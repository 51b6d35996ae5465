#pragma once
// Certified isolation of the real roots of a univariate Bernstein polynomial on
// [0, 1], from an interval enclosure of its coefficients (Descartes' rule of
// signs for the Bernstein basis + de Casteljau subdivision).
#include <vector>

#include <regionmill/kernel/bernstein.h>

namespace regionmill {

/// A closed interval [lo, hi] of [0, 1] that contains exactly one root, simple:
/// the polynomial has certified opposite signs at lo and hi (or lo == hi is an
/// exact zero of an exact-zero coefficient at an end of the domain).
struct RootBracket {
  double lo, hi;
  int sign_lo = 0;  ///< certified sign of the polynomial at lo (0 when lo == hi is the root)
  double mid() const { return 0.5 * (lo + hi); }
};

struct RootIsolation {
  std::vector<RootBracket> roots;  ///< increasing, disjoint
  /// False when some piece could not be decided (a multiple root, a root at an
  /// end of [0, 1] whose coefficient straddles 0, or too wide enclosures): then
  /// `roots` is incomplete and the caller must refine its domain or give up.
  bool complete = true;
};

struct RootOptions {
  double width = 1e-13;      ///< brackets are narrowed to this width (in [0,1] units)
  double min_piece = 1e-10;  ///< isolation gives up on pieces narrower than this
  /// Return as soon as the isolation is known to be incomplete (for callers that
  /// use only complete ones; the roots found so far are then not all there are).
  bool stop_when_incomplete = false;
};

/// Roots of f in [0, 1]: certified for every polynomial whose coefficients lie in f's
/// intervals (so for the exact one when f encloses it, as the callers build f).
/// @throws ArgumentError unless options.width > 0 and options.min_piece > 0
RootIsolation isolate_roots(const Bernstein<Interval>& f, const RootOptions& options = {});

/// Sign variations of the coefficient sequence, or -1 when a coefficient's sign
/// is not certain (an interval straddles 0). Zero coefficients are skipped.
int sign_variations(const std::vector<Interval>& c);

/// Narrows a bracket to `width`, by bisection on interval evaluations; stops early where
/// the evaluation cannot decide. A bracket with certified opposite end signs (b.sign_lo
/// at b.lo, as isolate_roots makes them) stays one.
/// @throws ArgumentError unless 0 <= b.lo <= b.hi <= 1 and width > 0
RootBracket refine_root(const Bernstein<Interval>& f, RootBracket b, double width);

/// The root of f in a bracket: Newton steps on the midpoints of the coefficients, then
/// a certified bracket of `width` around the estimate (two interval evaluations with
/// opposite signs); falls back to refine_root when that cannot be certified.
/// @throws ArgumentError as refine_root
RootBracket solve_root(const Bernstein<Interval>& f, RootBracket b, double width);

}  // namespace regionmill
