#pragma once
// The curvature class of a surface point.
namespace regionmill {

enum class SurfaceLabel {
  Convex,       ///< K > 0, bends away from the normal (L' < 0): a flat end may cut here
  Concave,      ///< K > 0, bends toward the normal (L' > 0)
  Saddle,       ///< K < 0
  Parabolic,    ///< K = 0 exactly at the point, on a patch where K is not identically 0
  Developable,  ///< K == 0 identically on the point's patch, not planar
  Flat,         ///< L' == M' == N' == 0 identically on the point's patch
  Degenerate,   ///< n = S_u x S_v = 0 exactly (e.g. a collapsed edge)
};

/// "convex", "concave", "saddle", "parabolic", "developable", "flat", "degenerate".
const char* to_string(SurfaceLabel l);

}  // namespace regionmill
