#pragma once
// The tool side of every surface: the side of the surface a 5-axis tool held along its
// normal comes from. The planner mills each surface from the side its normal n points to
// (n = S_u x S_v, reversed by flip_normal); a model whose normals point into the part
// would be milled from inside. find_tool_sides() finds the side from the geometry:
//   1. Enclosed: where the model bounds a volume, outward. Points just off the surface
//      on both sides are tested for being inside the model's triangle soup (the parity
//      of ray crossings, four of five rays agreeing: robust to the small gaps between
//      faces, undecided around open sheets, and independent of how the faces are
//      oriented, which is what is being found): one side inside and the other outside
//      says which side is out.
//   2. BRep: elsewhere, on a model whose orientation comes from a B-rep (Model::oriented:
//      STEP, BREP), the normal as the file gives it.
//   3. Reachable: elsewhere (open sheets of IGES surfaces, .bpt, JSON), the side from
//      which more of the surface can be reached: rays along +n and -n from points just
//      off the surface that leave the model without meeting it.
// Samples are centroids of the faces' triangles (up to 16 per surface, spread over the
// surface), offset by a thousandth of their triangle's size along its normal.
#include <vector>

#include <regionmill/kernel/model.h>

namespace regionmill {

/// How the tool side of each surface is chosen.
enum class Orientation {
  Auto,  ///< found by find_tool_sides (see the file comment)
  AsIs,  ///< the side n points to, as the model gives it
  Flip,  ///< the other side on every surface
};
/// "auto", "as-is", "flip" (as `mill --orientation` names them).
const char* to_string(Orientation o);

/// What a surface's tool side rests on.
enum class ToolSideBasis {
  AsGiven,      ///< Orientation::AsIs
  Flipped,      ///< Orientation::Flip
  Enclosed,     ///< the winding number: outward from the volume the model bounds
  BRep,         ///< the B-rep's orientation (the winding number did not decide)
  Reachable,    ///< the side more rays leave the model from
  Undetermined  ///< nothing decided (no sample, or as many rays on both sides): as given
};
/// "as-given", "flipped", "enclosed", "b-rep", "reachable", "undetermined".
const char* to_string(ToolSideBasis b);

struct ToolSide {
  bool flip = false;  ///< mill from the side -n (n with the surface's flip_normal)
  ToolSideBasis basis = ToolSideBasis::AsGiven;
  int samples = 0;          ///< points tested
  int enclosed_out = 0;     ///< samples outside the model on the +n side, inside on the -n side
  int enclosed_in = 0;      ///< the reverse
  int reachable_front = 0;  ///< samples whose ray along +n leaves the model
  int reachable_back = 0;   ///< along -n
};

struct ToolSideOptions {
  /// Chordal tolerance of the triangle soup, relative to the model's control-box
  /// diagonal, in (0, 0.1].
  double chordal_relative = 2e-3;
  /// Largest number of sample points per surface, >= 1.
  int samples = 16;
  /// A surface's samples must agree this much (fraction of them, in (0.5, 1]) for the
  /// winding number to decide.
  double agreement = 0.75;
};

/// The tool side of every surface of the model, in order.
/// @throws ArgumentError for an empty model or options out of range
std::vector<ToolSide> find_tool_sides(const Model& model, Orientation orientation,
                                      const ToolSideOptions& options = {});

/// The model with each surface's flip_normal reversed where sides[k].flip.
/// @throws ArgumentError when sides and surfaces differ in number
Model with_tool_sides(Model model, const std::vector<ToolSide>& sides);

}  // namespace regionmill
