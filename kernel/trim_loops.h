#pragma once
// Plane geometry of trimming loops in a surface's (u, v) domain: areas, point
// containment and iso-line clipping (the CAD reader, the planner and info use it).
#include <vector>

#include <regionmill/kernel/direction.h>
#include <regionmill/kernel/model.h>

namespace regionmill {

/// Shoelace area of the closed polygon: > 0 counter-clockwise, < 0 clockwise.
double signed_area(const std::vector<Vec2>& polygon);

/// Area of the trimmed (u, v) domain: the sum of the loops' signed areas (outer
/// loops are counter-clockwise, holes clockwise), or the area of the whole
/// parameter rectangle when the surface has no trims.
double trimmed_uv_area(const ModelSurface& surface);

/// Winding number of the loops around `uv` (points on an edge count as whichever
/// side rounding puts them; callers that care keep away from the boundary).
int winding_number(const std::vector<TrimLoop>& loops, const Vec2& uv);

/// True when (u, v) lies in the trimmed face: inside the parameter rectangle and,
/// for a trimmed surface, with a positive winding number of its loops.
bool inside_trims(const ModelSurface& surface, const Vec2& uv);

}  // namespace regionmill

namespace regionmill {

/// The parts of the iso line (direction U: v = iso, running u in [lo, hi]; V: u = iso)
/// that lie in the trimmed face, as increasing running-parameter intervals [a, b].
/// Without trims: {[lo, hi]}. Crossings with the loop edges are computed in double.
std::vector<std::pair<double, double>> clip_iso_line(const ModelSurface& surface,
                                                     Direction direction, double iso, double lo,
                                                     double hi);

/// The shadow of the band w0 <= w <= w1 (w the iso parameter: v for direction U, u for
/// V) of the trimmed face on the running parameter: the t in [lo, hi] for which some
/// point (t, w), w in [w0, w1], lies in the trimmed face, as increasing intervals.
/// An iso curve at w in [w0, w1] that runs over the shadow serves every point of the face
/// between it and its neighbours w0 and w1 at the same t, which is what the planner's
/// step-over bound is about; one clipped to the face itself would leave the corners
/// between its end, its neighbour's and a slanted trim edge uncovered.
/// Without trims: {[lo, hi]}.
/// @throws ArgumentError unless w0 <= w1
std::vector<std::pair<double, double>> band_shadow(const ModelSurface& surface, Direction direction,
                                                   double w0, double w1, double lo, double hi);

}  // namespace regionmill
