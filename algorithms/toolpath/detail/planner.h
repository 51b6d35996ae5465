#pragma once
// The phases of plan_toolpath (toolpath_planner.h) as the members of one class, public
// so that each phase can be run and tested alone. A library user calls plan_toolpath;
// this interface follows the planner's implementation and may change with it.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <utility>
#include <vector>

#include <regionmill/gouge/gouge_classifier.h>
#include <regionmill/kernel/iso_curve.h>
#include <regionmill/kernel/parameter_interval.h>
#include <regionmill/toolpath/toolpath_planner.h>

namespace regionmill {

class TrimmedDomain;

namespace detail {

using Intervals = std::vector<ParamInterval>;
using Segments = std::vector<std::array<Vec3, 2>>;

/// An iso curve (or the part of one that Elber-Cohen refinement inserted).
struct IsoPiece {
  double iso;
  Intervals ranges;
};

/// A piece of an iso curve with one tool.
struct ToolPiece {
  double lo, hi;
  ToolKind tool;
  PassReason reason;
};

/// Per iso curve (sorted by iso value), the running-parameter intervals to cut. On a
/// trimmed surface each range is restricted to the shadow of the face in the band between
/// the curve's neighbours at the same t (band_shadow): the step-over bound holds between
/// neighbouring curves, so both must run wherever the face lies between them. Clipping
/// each curve to the face itself would leave the corners between a curve's end, its
/// neighbour and a slanted trim edge uncovered (scallops of several h next to the trims).
/// The extension beyond the trims stays within one strip; the interference check keeps
/// it off the neighbouring faces. [i0, i1]: the iso parameter's range; a closed surface
/// (its last boundary curve dropped as the first one again) wraps around.
std::vector<Intervals> cut_ranges(const TrimmedDomain& dom, Direction d,
                                  const std::vector<IsoPiece>& curves, double i0, double i1);

/// A surface's Bernstein form, trimmed domain, point classifier and lazily filled
/// curvature caches (toolpath_planner.cpp); one per surface, used by one thread at a time.
struct SurfaceContext;
struct SurfaceContextDeleter {
  void operator()(SurfaceContext* c) const;
};
using SurfaceContextPtr = std::unique_ptr<SurfaceContext, SurfaceContextDeleter>;
/// The squared distance of two iso curves over a strip, in Bernstein form.
struct StripPolynomials;

class Planner {
 public:
  Planner(const Model& model, const MillOptions& o, const std::vector<std::size_t>& index,
          const Model* obstacles)
      : model_(model), obstacles_(obstacles ? *obstacles : model), o_(o), index_(index) {}

  /// check_inputs, empty_result, find_parabolic_set, plan_iso_curves, plan_surfaces,
  /// check_interference (when asked), summarise, then the area by tool.
  MillResult run();

  /// One surface's iso curves (plan_iso_curves), with its caches.
  struct SurfacePlan {
    SurfaceContextPtr c;
    Direction d = Direction::U, ball_only_d = Direction::U;
    long floor_hits = 0;
    std::vector<IsoPiece> curves, ball_only_curves;
    std::vector<Intervals> cut;  ///< per curve, the running ranges it is cut over
  };
  /// One surface's share of the result (plan_surface): its passes before the
  /// interference check, its counts, gouge intervals and unreachable pieces.
  struct SurfaceOut {
    MillResult res;
    std::vector<Pass> flat_passes, ball_passes;
  };

  // ---- the phases of run(), in order; public so that each can be run and tested ----
  /// Options and file indices (@throws ArgumentError); the radii and tolerances derived.
  void check_inputs();
  /// @throws ToolpathLimitError when a lower bound on the interference check's
  ///         positions (the model's area over the widest step-over and the position
  ///         spacing) exceeds max_check_positions: refused before any planning
  void check_work_estimate() const;
  /// The tools, units and safety sphere of the toolpath; nothing planned.
  MillResult empty_result() const;
  /// The region map, the parabolic set R as segments, the local-gouge distance r_gouge_
  /// and the trees that answer "closer than r_gouge_ to R" (and, strict, to the concave
  /// and saddle triangles).
  void find_parabolic_set(MillResult& res);
  /// Per surface (in parallel): the direction and the iso curves, and the ball-only
  /// toolpath's curves for the comparison.
  std::vector<SurfacePlan> plan_iso_curves(MillResult& res) const;
  /// Per surface (in parallel, plan_surface), merged in surface order into `res` and the
  /// two pass lists.
  void plan_surfaces(std::vector<SurfacePlan>& plans, MillResult& res,
                     std::vector<Pass>& flat_passes, std::vector<Pass>& ball_passes) const;
  /// One surface: the ball-only length, then per iso curve split (tool by region),
  /// trimming near R, merging, sampling, zig-zag order.
  SurfaceOut plan_surface(std::size_t si, SurfacePlan& sp) const;
  /// A flat piece with its ranges within r_gouge_ of R (symbolic and AABB, cross-checked)
  /// handed to the ball end, appended to `out`.
  void trim_near_parabolic(SurfaceContext& c, Direction d, double iso, const ToolPiece& tp,
                           int file, MillResult& res, std::vector<ToolPiece>& out) const;
  /// Neighbouring pieces with one tool and reason joined.
  static std::vector<ToolPiece> merge_pieces(const std::vector<ToolPiece>& pieces);
  /// The pieces of one iso curve sampled into passes (collapsed curves as one point,
  /// 3-axis ball passes split where the normal turns down).
  void sample_pieces(SurfaceContext& c, Direction d, double iso,
                     const std::vector<ToolPiece>& pieces, int file, MillResult& res,
                     std::vector<Pass>& flat_here, std::vector<Pass>& ball_here) const;
  /// A collapsed iso curve (a pole, an apex) as the one-point pass that cuts it.
  Pass sample_collapsed(SurfaceContext& c, Direction d, double iso, const ToolPiece& tp, int file,
                        const Pass& pass) const;
  /// --ball-axis z: the pass split into the runs the ball reaches from above; the others
  /// go to res.unreachable.
  void split_by_reach(SurfaceContext& c, Direction d, double iso, const ToolPiece& tp,
                      const Pass& pass, MillResult& res, std::vector<Pass>& ball_here) const;
  /// The global interference check over all passes (interference.h), with the strips it
  /// hands to the ball end completed; passes regrouped into the two lists.
  void check_interference(std::vector<SurfacePlan>& plans, MillResult& res,
                          std::vector<Pass>& flat_passes, std::vector<Pass>& ball_passes) const;
  /// @throws ToolpathLimitError when the check would test more than max_check_positions
  void check_budget(const InterferenceOptions& io, const std::vector<Pass>& flat_passes,
                    const std::vector<Pass>& ball_passes) const;
  /// Ball passes for the strips whose real neighbour lies beyond the next iso value.
  std::vector<Pass> strip_completion_passes(
      std::vector<SurfacePlan>& plans, const InterferenceResult& ir,
      const std::map<std::pair<int, Direction>, std::vector<double>>& family,
      const std::map<std::pair<int, double>, Intervals>& flat_ranges,
      const std::map<int, std::size_t>& model_of, double s_ball) const;
  /// Lengths, times, counts; the passes into the toolpath (flat first).
  void summarise(MillResult& res, std::vector<Pass> flat_passes,
                 std::vector<Pass> ball_passes) const;

  // ---- what the phases derive, for their tests ----
  /// Surface `si`'s Bernstein form, classifier and caches, as plan_iso_curves makes it.
  SurfaceContextPtr context(std::size_t si) const;
  double ball_radius() const { return rho_; }  ///< rho (check_inputs)
  double chordal() const { return chordal_; }  ///< chord error along a pass (check_inputs)
  /// The cross-feed cusp limit h - chordal (check_inputs).
  double cusp_limit() const { return h_cusp_; }
  /// The local-gouge distance (find_parabolic_set).
  double gouge_distance() const { return r_gouge_; }
  /// The parabolic set R as segments (find_parabolic_set).
  const Segments& parabolic_segments() const { return segments_; }

  /// The largest step-over from the curve at x0 toward x1 (running span `run_span`,
  /// iso range [ia, ib] of the strip) that keeps the cusp within cusp_limit().
  double allowed_stepover(SurfaceContext& c, Direction d, int run_span, double x0, double x1,
                          double ia, double ib, bool adaptive, bool* could_be_flat = nullptr,
                          const StripPolynomials* curves = nullptr) const;

  /// The iso curves of one surface in direction d, each within the step-over bound of
  /// the one before (Elber-Cohen refinement where a strip needs it); empty (not computed to the
  /// end) when there would be more than `limit` of them.
  std::vector<IsoPiece> iso_curves(SurfaceContext& c, Direction d, bool adaptive, long& floor_hits,
                                   std::size_t limit = SIZE_MAX) const;
  // ---- split, trim, sample: parts of plan_surface, public for their tests ----
  /// The iso curve `iso` over [lo, hi] in pieces of one tool each, split at the
  /// certified roots of kappa; `undecided` counts the pieces no sign was certified for.
  std::vector<ToolPiece> split_piece(SurfaceContext& c, Direction d, double iso, double lo,
                                     double hi, long& undecided) const;
  /// The running ranges of [lo, hi] closer than gouge_distance() to R by the AABB tree.
  Intervals aabb_near(SurfaceContext& c, Direction d, double iso, double lo, double hi,
                      const GougeClassifier& tree) const;
  /// The tool side's unit normal at t (nudged inside [lo, hi] where it vanishes).
  Vec3 unit_normal(SurfaceContext& c, Direction d, double iso, double t, double lo,
                   double hi) const;
  /// The piece as a pass: CC points within chordal() of the surface's iso curve, CL
  /// points for its tool (the flat end on the normal, the ball centre rho along it).
  Pass sample(SurfaceContext& c, Direction d, double iso, const ToolPiece& p,
              int surface_file) const;
  /// The CL length of these iso curves over their cut ranges (cut_ranges).
  double path_length(SurfaceContext& c, Direction d, const std::vector<IsoPiece>& curves) const;
  Vec2 uv(Direction d, double iso, double t) const {
    return d == Direction::U ? Vec2(t, iso) : Vec2(iso, t);
  }

 private:
  /// The interference check's allowed penetration: the option, else h / 4.
  double interference_tolerance() const {
    return o_.interference_tolerance > 0 ? o_.interference_tolerance : o_.scallop / 4;
  }
  /// The check's sub-position spacing sqrt(8 t R) for the smaller tool (check_budget).
  double position_spacing(double tolerance) const {
    return std::sqrt(8 * tolerance * std::min(o_.tool_radius, rho_));
  }
  bool strip_needs(SurfaceContext& c, Direction d, int j, const StripPolynomials& sp, double lo,
                   double hi, double ia, double ib, bool adaptive, Intervals& out) const;
  double sampled_bend_away(SurfaceContext& c, double u, double v) const;
  BoxBounds cell_bounds(SurfaceContext& c, int a, int b, double s0, double s1, double t0,
                        double t1) const;

  const Model& model_;
  const Model& obstacles_;  ///< what the interference check keeps the tool clear of
  MillOptions o_;
  mutable std::atomic<long> sampled_boxes_{0};
  std::vector<std::size_t> index_;
  double rho_ = 0, chordal_ = 0, h_cusp_ = 0;
  double diag_ = 0;  ///< the model's control-box diagonal
  /// The local-gouge distance: r, plus how far the true parabolic set may lie from its
  /// polylines (their chord error and band), so that r from the polylines is r from R.
  double r_gouge_ = 0;
  Segments segments_;
  std::unique_ptr<GougeClassifier> tree_, strict_tree_;
};

}  // namespace detail
}  // namespace regionmill
