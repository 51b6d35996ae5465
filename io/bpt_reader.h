#pragma once
// Reader for .bpt files (Bezier patch text, e.g. the Utah teapot): the patch
// count, then per patch a line "p q" (u and v degree) and (p+1)(q+1) points
// "x y z", row-major with row i = u index. Tokens are separated by any blanks.
#include <string>
#include <string_view>

#include <regionmill/kernel/model.h>

namespace regionmill {

/// Most patches a .bpt file may declare; a larger count is a corrupt file, not a model.
constexpr long long kMaxBptPatches = 1000000;

/// Each patch becomes a Bezier NurbsSurface on [0,1]^2 named "patch N" (N = its
/// 0-based index, which is also its surface index); units "mm", no flipped normals.
/// @param file the name to put in error messages
/// @throws InputError with place "line L" for: an empty or truncated file, a token
///         that is not a number (or not an integer where a degree or count is
///         expected), NaN or infinite coordinates, a degree outside 1..kMaxDegree,
///         a patch count outside 1..kMaxBptPatches, and anything after the last patch.
Model parse_bpt(std::string_view text, const std::string& file);

/// Reads and parses the file at `path`.
/// @throws InputError as parse_bpt, and with an empty place when the file cannot be read.
Model read_bpt(const std::string& path);

}  // namespace regionmill
