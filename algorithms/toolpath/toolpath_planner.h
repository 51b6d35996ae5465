#pragma once
// Algorithm 1 of the paper: adaptive iso-parametric toolpaths (Elber-Cohen),
// split at the exact roots of kappa along every iso curve, flat end on the convex
// regions, ball end on the rest, and local-gouge trimming against the parabolic
// curves, decided symbolically (Bernstein subdivision of Q(u, w)) and by the AABB tree
// with exact predicates, cross-checked.
#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

#include <regionmill/classification/region_map.h>
#include <regionmill/gouge/parabolic_proximity.h>
#include <regionmill/kernel/error.h>
#include <regionmill/kernel/model.h>
#include <regionmill/kernel/progress.h>
#include <regionmill/toolpath/tool_areas.h>
#include <regionmill/toolpath/tool_interference.h>
#include <regionmill/toolpath/toolpath.h>

namespace regionmill {

enum class MillStrategy {
  Paper,     ///< one toolpath with the ball-end step-over everywhere, then F = P ∩ X, B = rest
  Adaptive,  ///< as Paper, but strips the flat end will cut get its wider step-over
  BallOnly,  ///< the baseline: ball end everywhere
};
enum class GougeCheck {
  Paper,   ///< flat end farther than r from every parabolic curve (paper eq. 6)
  Strict,  ///< also farther than r from every concave or saddle mesh face
};
enum class BallAxis {
  Normal,  ///< 5-axis: the ball's axis along the surface normal
  Z,       ///< 3-axis: +z; pieces whose normal points down are reported, not emitted
};
/// The direction of the passes asked for: one for every surface, or chosen per surface.
enum class DirectionChoice {
  Auto,  ///< per surface, the direction with fewer passes (ties: the shorter toolpath)
  U,     ///< passes run along u (iso curves v = const)
  V,     ///< passes run along v (iso curves u = const)
};
/// "paper", "adaptive", "ball-only"; "paper", "strict"; "normal", "z"; "auto", "u", "v".
const char* to_string(MillStrategy s);
const char* to_string(GougeCheck g);
const char* to_string(BallAxis a);
const char* to_string(DirectionChoice d);

struct MillOptions {
  double tool_radius = 0;  ///< r of the flat end, model units; required, > 0
  double ball_radius = 0;  ///< rho of the ball end; 0 means tool_radius
  double scallop = 0;      ///< h, model units; required, 0 < h < rho
  MillStrategy strategy = MillStrategy::Adaptive;
  GougeCheck gouge_check = GougeCheck::Paper;
  BallAxis ball_axis = BallAxis::Normal;
  /// U (passes run along u, iso curves v = const), V, or Auto (per surface the direction
  /// with fewer passes under this strategy; ties: the shorter planned toolpath). The
  /// adaptive strategy's ball-only comparison picks its own direction the same way.
  DirectionChoice direction = DirectionChoice::Auto;
  /// Largest distance between the CL path's polyline and the exact CL curve, and
  /// between the CC polyline and the surface curve; 0 means scallop / 10. It comes out
  /// of the scallop budget: the step-over is planned for cusps of scallop - chordal.
  double chordal = 0;
  /// The flat end's step-over never exceeds flat_stepover_cap * 2 r: the disks of
  /// neighbouring passes must overlap to leave no uncut ridge between them.
  double flat_stepover_cap = 0.9;
  /// Axis change between consecutive CL points, radians (5-axis interpolation error).
  double max_axis_step = 0.05;
  /// Iso curves are never inserted closer than this fraction of the iso parameter range
  /// (reached only where the curvature bound degenerates, e.g. at a collapsed edge).
  double min_iso_gap = 1e-5;
  /// Step-over tests subdivide the running parameter down to this fraction of a span
  /// before deciding conservatively.
  double min_subrange = 1.0 / 512;
  /// Region map resolution (RegionMapOptions::tolerance).
  double region_tolerance = 1e-4;
  /// Trimming boundaries are located to this width in the running parameter.
  double trim_resolution = 1e-10;
  bool flip_normals = false;
  /// Linking moves stay outside the model's bounding sphere grown by this; 0 means 5 %
  /// of the control-box diagonal.
  double clearance = 0;
  double feed_flat = 1000;  ///< model units per minute
  double feed_ball = 1000;  ///< model units per minute
  /// Global interference check of the tool against every surface of the model
  /// (tool_interference.h): flat-end positions that meet the model go to the ball end,
  /// ball-end axes tilt within max_tilt, positions with no clear axis are reported in
  /// MillResult::unreachable (reason "inaccessible") and not emitted.
  bool interference = true;
  /// Allowed penetration of the check; 0 means scallop / 4 (verify's default gouge
  /// tolerance is scallop / 2; the check mesh's error is a quarter of this).
  double interference_tolerance = 0;
  /// Length of the tool solid above its tip (cutter and holder); 0 means unbounded.
  double tool_length = 0;
  /// Largest tilt of a ball-end axis off the surface normal, radians (60°).
  double max_tilt = 1.0471975511965976;
  /// Bound on the interference check's work: the tool positions it would test (CL points
  /// and sub-positions sqrt(8 t R) apart along the planned passes, estimated before it
  /// starts). Above it plan_toolpath throws ToolpathLimitError rather than run for hours
  /// (a tool and scallop tiny against the part). 0: no bound. About 10 µs per position.
  long max_check_positions = 5'000'000;
  /// Bound on the toolpath's CL points, estimated before planning from a lower bound (the
  /// passes' least length over the doubly curved area, where the chord error needs a
  /// point every sqrt(8 chordal / kappa)): with or without the interference check, above
  /// it plan_toolpath throws ToolpathLimitError. 0: no bound. About 100 bytes each in
  /// memory and in each document, about 8 µs each to plan and write: the default is a
  /// few minutes of work (real parts at h = 0.05 % of their size have under 10^5).
  long max_cl_points = 5'000'000;
  /// Reports the phases' progress (kernel/progress.h): "region map" patches, "iso
  /// curves" and "passes" surfaces, "interference" passes; empty: none.
  ProgressFn progress;
};

/// The planned toolpath is larger than a MillOptions bound allows; the message says how
/// large, the bound, and what makes it smaller.
class ToolpathLimitError : public LimitError {
 public:
  /// Which MillOptions bound was exceeded.
  enum class Bound { CheckPositions, ClPoints };
  ToolpathLimitError(Bound bound, const std::string& message)
      : LimitError(message), bound_(bound) {}
  Bound bound() const noexcept { return bound_; }

 private:
  Bound bound_;
};

/// One u-interval (running parameter) of a flat piece that moves to the ball end.
struct TrimInterval {
  int surface = 0;  ///< file index
  Direction direction = Direction::U;
  double iso = 0, lo = 0, hi = 0;
};

struct GougeReport {
  std::vector<TrimInterval> symbolic;  ///< from Bernstein subdivision of Q(u, w)
  std::vector<TrimInterval> aabb;      ///< from the AABB tree + exact predicates (sampled, refined)
  std::vector<TrimInterval> strict;    ///< --gouge-check strict: near concave/saddle faces
  long segments = 0;                   ///< parabolic segments (the primitives of R)
  long flat_pieces_checked = 0;
  long symbolic_unresolved = 0;  ///< resolution-wide pieces counted as near
  double length_moved = 0;       ///< CL length that moved from flat to ball
};

struct CrossCheck {
  long matched = 0;                    ///< intervals found by both
  long symbolic_only = 0;              ///< found only symbolically (too narrow for the samples)
  long aabb_only = 0;                  ///< found only by the AABB path
  double max_boundary_difference = 0;  ///< in the running parameter, over matched intervals
  double tolerance = 1e-8;             ///< the agreement asked for
  bool agree = true;                   ///< every interval matched within tolerance
};

struct MillSummary {
  long flat_passes = 0, ball_passes = 0, unreachable_passes = 0;
  /// More than a tenth of the planned passes (emitted + unreachable) are unreachable:
  /// worth a warning (a wrong tool side, or faces the tool cannot get at).
  bool many_unreachable() const { return 10 * unreachable_passes > planned_passes(); }
  /// Most planned passes are unreachable: the emitted toolpath is no result to compare
  /// (no ratio to ball-only is reported for it).
  bool mostly_unreachable() const { return 2 * unreachable_passes > planned_passes(); }
  long planned_passes() const { return flat_passes + ball_passes + unreachable_passes; }
  double flat_length = 0, ball_length = 0;
  double ball_only_length = 0;  ///< the ball-only strategy's length at the same h
  /// The comparison with ball-only is made on the CC paths (the cut on the surface): a
  /// tilted ball axis lengthens the tip's path, not the cut, and the ball-only toolpath
  /// is not interference-checked. Emitted passes (flat + ball), the ball-only ones, and
  /// the pieces not emitted (res.unreachable: ball pieces at the ball end's step-over, so
  /// about what the ball-only toolpath has over the same area, which no tool gets at).
  double cc_length = 0, ball_only_cc_length = 0, unreachable_cc_length = 0;
  /// The ball-only CC length over the area the toolpath reaches: the like-for-like
  /// baseline (an all-ball plan has ratio 1 to it).
  double accessible_ball_only_cc_length() const {
    return std::max(0.0, ball_only_cc_length - unreachable_cc_length);
  }
  /// cc_length over accessible_ball_only_cc_length(); 0 without a baseline.
  double ratio_to_ball_only() const {
    const double b = accessible_ball_only_cc_length();
    return b > 0 ? cc_length / b : 0;
  }
  double flat_time = 0, ball_time = 0, ball_only_time = 0;  ///< minutes
  long iso_curves = 0, ball_only_iso_curves = 0;
  long undecided_pieces = 0;    ///< pieces whose sign could not be certified (ball end)
  long collapsed_pieces = 0;    ///< iso-curve pieces that are one point (poles): one CL point each
  long iso_gap_floor_hits = 0;  ///< strips that reached min_iso_gap
  /// Step-over boxes where n may vanish (collapsed edges): no interval curvature bound,
  /// the curvature was sampled (5 x 5 points, doubled) instead.
  long sampled_curvature_boxes = 0;
  double seconds = 0;
  /// Where the time went: region map, iso curves (incl. the auto direction's second
  /// try and the ball-only curves), ball-only length, splitting at kappa roots, gouge
  /// trimming (symbolic + AABB), CL sampling and ordering.
  double seconds_region_map = 0, seconds_iso_curves = 0, seconds_ball_only = 0, seconds_split = 0,
         seconds_trimming = 0, seconds_sampling = 0, seconds_areas = 0;
  double total_length() const { return flat_length + ball_length; }
  /// Lengths before the interference check (flat, ball): what the ball-only length is
  /// compared with (it is not interference-checked either).
  double planned_flat_length = 0, planned_ball_length = 0;
};

struct MillResult {
  Toolpath toolpath;
  std::vector<Pass> unreachable;      ///< --ball-axis z pieces without CL points
  std::vector<Direction> directions;  ///< per model surface
  GougeReport gouge;
  CrossCheck cross_check;
  InterferenceReport interference;
  MillSummary summary;
  /// How the milled area divides among the tools (tool_areas.h).
  ToolAreas areas;
  RegionMap regions;
  double chordal = 0;  ///< the absolute CL spacing tolerance used
};

/// Checks the options on their own (what plan_toolpath checks before it reads the model),
/// so that a caller can refuse bad options before it reads a large file.
/// @throws ArgumentError naming the first option out of range and its value
void check_mill_options(const MillOptions& options);

/// Plans the toolpath of every surface of the model.
/// @param file_index per model surface the index it has in the file (Pass::surface);
///        empty means 0, 1, 2, ...
/// @param obstacles the whole part, which the interference check keeps the tool clear of
///        when only some of its faces are milled (nullptr: the milled model itself)
/// @throws ArgumentError for options out of range (check_mill_options), an empty model,
///         or a file_index of the wrong size
MillResult plan_toolpath(const Model& model, const MillOptions& options,
                         const std::vector<std::size_t>& file_index = {},
                         const Model* obstacles = nullptr);

/// The allowed step-over (the chord between neighbouring CC points) of a ball of radius
/// rho for scallop h where the surface bends away with normal curvature kappa (> 0
/// convex; negative values are taken as 0, which is conservative): exact on a circle of
/// curvature kappa, 2 sqrt(2 rho h - h^2) on a plane.
double ball_stepover(double rho, double h, double kappa);
/// The flat end's (the disks held along the normal): exact on a circle of curvature kappa,
/// 2 sqrt(h (2 + kappa h) / kappa) / (1 + kappa h) (about sqrt(8 h / kappa)), at most
/// cap * 2 r (kappa <= 0: the cap).
double flat_stepover(double r, double h, double kappa, double cap);

class GougeClassifier;
/// True only if every point of the rational Bezier curve piece c (homogeneous, every
/// weight > 0) is at least r from every primitive of the tree, proven on the box of its
/// projected control points (convex hull property; interval arithmetic): the ball around
/// the box's centre through its corners, grown by r, is clear. False when unproven. The
/// planner gives a strip the flat end's step-over only where both bounding passes pass
/// this test (then trimming moves none of them to the ball end).
bool curve_piece_far(const HomogeneousCurve& c, const GougeClassifier& tree, double r);

}  // namespace regionmill
