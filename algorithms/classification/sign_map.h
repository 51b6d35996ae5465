#pragma once
// Certified sign map of a bivariate Bernstein polynomial f on [0,1]^2: where f > 0,
// where f < 0, where it vanishes identically, and a thin certified band around its
// zero curves. The reference solver for the curvature regions (f = kappa) and
// the parabolic curves.
//
// Method: an adaptive quadtree on the interval enclosure of f's coefficients.
// A cell whose coefficients all have one certain sign is decided (convex hull
// property); one that the intervals cannot decide but whose exact coefficients
// do is decided "exact". Cell edges on which f vanishes identically (proved in
// exact arithmetic) are recorded and factored out (f = s * g), which handles
// parabolic curves on patch boundaries and on quadtree lines. A cell where f is
// monotone in one variable (all coefficients of f_t, or f_s, of one sign) holds
// its zero set as graphs t = g(s): it is not subdivided further; instead the
// graph is sampled (certified root brackets) at a spacing h chosen from rigorous
// bounds |g''| <= C (from the coefficient ranges of f's derivatives), so that the
// band chord +- (C h^2 / 8 + root error) certainly contains the curve. Cells at the
// resolution limit that are neither decided nor monotone are undecided: they
// hold crossings, tangencies or isolated zeros.
#include <functional>
#include <vector>

#include <regionmill/kernel/bernstein2.h>
#include <regionmill/kernel/certified_sign.h>
#include <regionmill/kernel/error.h>

namespace regionmill {

/// Axis-aligned box [s0, s1] x [t0, t1] of the polynomial's [0,1]^2.
struct Box2 {
  double s0 = 0, s1 = 1, t0 = 0, t1 = 1;
  double area() const { return (s1 - s0) * (t1 - t0); }
};

enum class SignClass { Positive, Negative, Zero, Undecided };
const char* to_string(SignClass c);

struct SignCell {
  Box2 box;
  SignClass sign;
  Certificate certificate;  ///< Interval or Exact (meaningless for Undecided)
};

/// A piece of the zero set in a monotone cell: the graph t = g(s) over s in [a0, a1]
/// (or, when `transposed`, s = g(t) over t in [a0, a1]), within `delta` (measured in
/// the dependent variable) of the chord from (a0, g0) to (a1, g1). The strip spans
/// [lo, hi] in the dependent variable; the sign is `below` between lo and the band
/// and `above` between the band and hi.
struct CurveStrip {
  bool transposed = false;
  double a0, a1, g0, g1, delta, lo, hi;
  Sign below, above;
  double band_area() const { return (a1 - a0) * 2.0 * delta; }
  double below_area() const { return (a1 - a0) * (0.5 * (g0 + g1) - delta - lo); }
  double above_area() const { return (a1 - a0) * (hi - 0.5 * (g0 + g1) - delta); }
  /// The chord's end points as (s, t).
  std::pair<double, double> start() const {
    return transposed ? std::make_pair(g0, a0) : std::make_pair(a0, g0);
  }
  std::pair<double, double> end() const {
    return transposed ? std::make_pair(g1, a1) : std::make_pair(a1, g1);
  }
};

/// A cell edge (axis-aligned segment) on which f vanishes identically.
struct ZeroEdge {
  double s0, t0, s1, t1;
};

/// Where a box lies relative to the part of [0,1]^2 whose signs are wanted.
enum class BoxSide { Inside, Outside, Crossed };

struct SignMapOptions {
  /// Smallest cell edge and band thickness, in [0,1]^2 units. Must be in [1e-12, 0.5].
  double tolerance = 1e-4;
  /// A monotone cell needing more samples than this is split instead.
  int max_samples_per_cell = 48;
  /// Exact work allowed per sign map, in coefficient operations of exact de Casteljau
  /// splits (a cell of degree (m, n) costs (m+1)(n+1)(m+n+2)). Cells whose exact
  /// coefficients would exceed it are not decided exactly: they are split further by
  /// intervals or end undecided (counted in stats.exact_skipped), never guessed.
  double exact_budget = 2e7;
  /// At most this many quadtree nodes are examined; the cells still pending then are
  /// undecided (counted in stats.nodes_skipped). Bounds time and memory where the
  /// polynomial cannot be resolved (an enclosure too loose for its values).
  long max_nodes = 1L << 18;
  /// The same bound in interval work: a node of degree (m, n) costs (m+1)(n+1)(m+n+2)
  /// coefficient operations (its split and derivatives), so high-degree polynomials
  /// get fewer nodes.
  double work_budget = 1e9;
  /// The part of [0,1]^2 whose signs are wanted (a trimmed face's share of a patch);
  /// empty: all of it. A cell it calls Outside is neither examined nor emitted and
  /// costs no budget (counted in stats.cells_outside); the descendants of a cell it
  /// calls Inside are not asked again. It must be conservative: Outside only for a
  /// cell of which nothing that matters lies inside.
  std::function<BoxSide(const Box2&)> region = {};
};

struct SignMapStats {
  long cells_interval = 0, cells_exact = 0, cells_undecided = 0, strips = 0, monotone_cells = 0;
  long exact_edge_proofs = 0, nodes = 0;
  long exact_skipped = 0;  ///< exact decisions not tried because of options.exact_budget
  long nodes_skipped = 0;  ///< cells left undecided because of max_nodes / work_budget
  long cells_outside = 0;  ///< cells options.region called Outside (not mapped)
  int max_depth = 0;
};

struct SignMap {
  std::vector<SignCell> cells;
  std::vector<CurveStrip> strips;
  std::vector<ZeroEdge> zero_edges;
  SignMapStats stats;
  /// Parameter areas (in [0,1]^2 units) by sign; bands and undecided cells are "undecided".
  double area(SignClass c) const;
};

/// Provides the exact coefficients of the same polynomial (computed lazily by the caller),
/// or of a positive multiple of it: only their signs are used.
using ExactPolynomial = std::function<const Bernstein2<Exact>&()>;

/// The map is certified for `exact` when it is c g with c > 0 and every coefficient of g
/// lies in the matching interval of `f`, as the callers build both (from one patch).
/// @throws ArgumentError when options.tolerance is outside [1e-12, 0.5]
SignMap sign_map(const Bernstein2<Interval>& f, const ExactPolynomial& exact,
                 const SignMapOptions& options = {});

}  // namespace regionmill
