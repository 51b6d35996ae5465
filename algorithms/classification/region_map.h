#pragma once
// The certified trichotomy of a model (paper section 2): every
// Bezier patch of every surface is split by the sign of K into convex, concave
// and saddle pieces (plus developable / flat patches, and an undecided remainder
// whose area shrinks linearly with the tolerance), and the parabolic curves
// K = 0 are extracted as certified polylines. This is the reference solver that
// the mesh path is checked against.
#include <optional>
#include <string>
#include <vector>

#include <regionmill/classification/sign_map.h>
#include <regionmill/kernel/error.h>
#include <regionmill/kernel/model.h>
#include <regionmill/kernel/progress.h>

namespace regionmill {

struct RegionMapOptions {
  /// Smallest quadtree cell and band thickness, relative to each Bezier patch's
  /// parameter box (so 1e-4 means 1e-4 of the patch's width). Valid: [1e-9, 0.1].
  double tolerance = 1e-4;
  /// xyz chord error of the parabolic polylines, relative to the model's
  /// control-box diagonal.
  double chord_tolerance = 1e-5;
  /// Reverse every surface's normal (XOR with each surface's flip_normal).
  bool flip_normals = false;
  /// Budgets of each sign map (one per Bezier patch, one more per developable patch
  /// for the sign of H), as in SignMapOptions: exact work (<= 0: no exact decisions)
  /// and quadtree nodes (>= 0). Cells a budget leaves open are split further by
  /// intervals or undecided, counted in stats.exact_skipped / stats.nodes_skipped,
  /// never guessed.
  double exact_budget = SignMapOptions{}.exact_budget;
  long max_nodes = SignMapOptions{}.max_nodes;
  /// Worker threads over the Bezier patches; 0 means std::thread::hardware_concurrency().
  /// The result does not depend on it.
  unsigned threads = 0;
  /// Reports "region map" patches done (kernel/progress.h); empty: none.
  ProgressFn progress;
};

enum class RegionLabel { Convex, Concave, Saddle, Developable, Flat, Undecided };
/// "convex", "concave", "saddle", "developable", "flat", "undecided".
const char* to_string(RegionLabel l);

/// One piece of a surface's parameter domain with a label: a convex polygon in the
/// surface's (u, v) (a quadtree cell, or a part of a curve strip, clipped to its cell).
struct RegionPiece {
  int surface = 0;
  int patch_u = 0, patch_v = 0;  ///< Bezier patch (span indices) it belongs to
  std::vector<Vec2> uv;          ///< convex polygon, counter-clockwise
  RegionLabel label = RegionLabel::Undecided;
  Certificate certificate = Certificate::Interval;
  /// For developable pieces: the non-zero principal curvature bends away from n
  /// (a flat end may machine it) — decided by the sign of the mean-curvature numerator.
  bool bends_away = false;
  double area = 0;  ///< 3-D area
};

/// What a parabolic curve runs along. A chain has one kind.
enum class CurveKind {
  Interior,       ///< inside patches
  Boundary,       ///< K == 0 along a patch or knot boundary
  Discontinuity,  ///< K changes sign across a C0/C1 knot line or a boundary shared by two
                  ///< surfaces without vanishing
};
/// "interior", "boundary", "discontinuity" (classification.json, parabolic.obj).
const char* to_string(CurveKind k);

/// What a singular point stands for.
enum class SingularKind {
  Unresolved,  ///< undecided cells (crossings, tangencies, isolated flat points)
  Degenerate,  ///< n = 0 on an edge (a collapsed edge)
};
/// "unresolved", "degenerate".
const char* to_string(SingularKind k);

/// A parabolic curve (K = 0) as a polyline.
struct ParabolicCurve {
  CurveKind kind = CurveKind::Interior;
  std::vector<int> surface;  ///< per vertex: the surface it lies on
  std::vector<Vec2> uv;      ///< per vertex, in that surface's (u, v)
  std::vector<Vec3> xyz;     ///< per vertex
  bool closed = false;
  double length = 0;  ///< of the xyz polyline
  /// True when every piece of the curve was traced in a cell where K is monotone in
  /// one parameter, so the zero set there is one arc inside a certified band.
  bool topology_certified = true;
  /// Largest band half-width (in the surfaces' parameters) that contains the true curve.
  double band = 0;
};

/// A point the curves cannot resolve: undecided cells (crossings of parabolic curves,
/// tangencies, isolated flat points like the monkey saddle's centre) or n = 0.
struct SingularPoint {
  int surface = 0;
  Vec2 uv;
  Vec3 xyz;
  SingularKind kind = SingularKind::Unresolved;
  double size = 0;  ///< parameter extent of the undecided cells it stands for
};

/// 3-D areas per region label. The one place totals are added up (the region map, the
/// mesh, the CLI's summaries), so a new field is summed everywhere.
struct RegionTotals {
  double convex = 0, concave = 0, saddle = 0, developable = 0, flat = 0, undecided = 0;
  /// Of `developable`: where the other principal curvature bends away from the normal
  /// (or is 0), so that a flat end may cut it.
  double developable_bends_away = 0;
  double total() const { return convex + concave + saddle + developable + flat + undecided; }
  /// Adds `area` to the field of `label` (developable_bends_away is not touched).
  void add(RegionLabel label, double area);
  /// Adds every field of `other`.
  RegionTotals& operator+=(const RegionTotals& other);
};

struct RegionStats {
  long cells = 0, interval = 0, exact = 0, undecided = 0, strips = 0, patches = 0;
  long developable_patches = 0, flat_patches = 0, exact_edge_proofs = 0;
  /// Exact decisions not tried because a patch's exact budget was spent, or the patch
  /// is mapped by intervals alone (those cells were split further by intervals or
  /// counted undecided).
  long exact_skipped = 0;
  /// Cells left undecided because a sign map's node or work budget was spent.
  long nodes_skipped = 0;
  /// Trimmed faces: Bezier patches wholly outside the face (not mapped, not in
  /// `patches`), and quadtree cells of the patches the trims cross that lie wholly
  /// outside it (not mapped, not in `cells`).
  long patches_outside = 0, cells_outside = 0;
  /// Surfaces labelled from their analytic definition (RegionMap::basis), and their
  /// Bezier patches (not in `patches`).
  long analytic_surfaces = 0, analytic_patches = 0;
  double undecided_area_param = 0;  ///< sum over patches, in patch-local units
  double largest_undecided = 0;     ///< largest undecided cell edge, patch-local units
  double seconds = 0;
  /// Adds the counts and areas of `other`, takes the larger largest_undecided; `seconds`
  /// is not added (the parts of a map run side by side).
  RegionStats& operator+=(const RegionStats& other);
};

struct RegionMap {
  std::vector<RegionPiece> pieces;
  std::vector<ParabolicCurve> curves;
  std::vector<SingularPoint> singular_points;
  std::vector<RegionTotals> per_surface;  ///< 3-D areas, one entry per model surface
  /// Per model surface what its labels rest on: the kind of analytic definition whose
  /// closed form decided them (certificate Analytic), or nothing: the certified sign
  /// map of its rational B-spline.
  std::vector<std::optional<AnalyticKind>> basis;
  RegionTotals totals;
  RegionStats stats;
};

/// @throws ArgumentError for options out of range
RegionMap compute_region_map(const Model& model, const RegionMapOptions& options = {});

}  // namespace regionmill
