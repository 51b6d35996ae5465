#pragma once
// How the area of a milled model divides among the tools of its toolpath: which share
// the flat end cuts, which the ball end, which no tool can get at, and the share the
// flat end could take at best (the convex area farther than r from every parabolic
// curve). Lengths do not say this: the flat end's step-over is wider than the ball's, so
// a flat pass cuts more area per unit of length.
//
// Measured on samples: per surface a (u, v) grid of cell centres inside the trims, each
// weighted by its 3-D area |S_u x S_v| du dv (midpoint rule). A sample belongs to the
// pass nearest to it across the passes (in the iso parameter, among the pieces whose
// running range contains it): the strip between two passes is split halfway. Its label
// is the region map's (the certified piece containing it). The shares are estimates
// whose error is about one sample spacing times the strip boundaries' length; the
// totals are the midpoint rule's.
#include <vector>

#include <regionmill/classification/region_map.h>
#include <regionmill/kernel/direction.h>
#include <regionmill/kernel/model.h>
#include <regionmill/toolpath/toolpath.h>

namespace regionmill {

class GougeClassifier;

/// Areas in model units squared.
struct ToolAreaTotals {
  double total = 0;        ///< inside the trims
  double flat = 0;         ///< nearest pass emitted with the flat end
  double ball = 0;         ///< nearest pass emitted with the ball end
  double unreachable = 0;  ///< nearest pass is a piece no tool gets at (not emitted)
  double unassigned = 0;   ///< no pass on either side at this running parameter
  double convex = 0;       ///< certified convex (bends away from the tool), sampled
  /// The region map's convex area (its pieces' areas): what `convex` estimates.
  double convex_certified = 0;
  /// Of `convex`: within the flat end's radius r of a parabolic curve (the flat end
  /// hands such toolpath to the ball end).
  double convex_near_parabolic = 0;
  /// The flat end's best share: convex and farther than r from every parabolic curve.
  double flat_eligible() const { return convex - convex_near_parabolic; }
  /// Of flat_eligible(): the area whose nearest pass is a ball pass (what the flat end
  /// could have cut and did not: interference, strip ends), or an unreachable piece.
  double eligible_ball = 0, eligible_unreachable = 0;
  ToolAreaTotals& operator+=(const ToolAreaTotals& o);
};

struct SurfaceToolAreas {
  int surface = 0;  ///< file index
  ToolAreaTotals areas;
};

struct ToolAreas {
  std::vector<SurfaceToolAreas> surfaces;  ///< one per model surface, in model order
  ToolAreaTotals totals;
  long samples = 0;  ///< samples inside the trims, all surfaces
  /// Shares of the total area (0 when there is none).
  double share(double area) const { return totals.total > 0 ? area / totals.total : 0; }
};

struct ToolAreaOptions {
  /// Samples in all, shared among the surfaces by area (each gets at least 8 x 8).
  long target_samples = 200'000;
  /// Worker threads; 0 means hardware concurrency. The result does not depend on it.
  unsigned threads = 0;
};

/// @param file_index per model surface its file index (Pass::surface); empty: 0, 1, ...
/// @param directions per model surface the direction its passes run in
/// @param passes the emitted passes; @param unreachable the pieces not emitted
/// @param parabolic the parabolic curves' tree (nullptr: there are none)
/// @param r the flat end's radius (the band around the parabolic curves)
/// @pre regions is the region map of `model` (per_surface and pieces by model index)
/// @throws ArgumentError when directions or file_index do not have one entry per surface
ToolAreas measure_tool_areas(const Model& model, const std::vector<std::size_t>& file_index,
                             const std::vector<Direction>& directions,
                             const std::vector<Pass>& passes, const std::vector<Pass>& unreachable,
                             const RegionMap& regions, const GougeClassifier* parabolic, double r,
                             const ToolAreaOptions& options = {});

}  // namespace regionmill
