#pragma once
// Linking: turns the planner's ordered passes into one machine-independent
// sequence of moves: tool changes, rapids on a safety sphere, feed plunges along the
// tool axis, cuts, retracts along the tool axis. The writers (io/apt_writer.h,
// io/gcode_writer.h) translate the moves one for one.
//
// Safety model: the part lies inside the sphere (Toolpath::safe_centre,
// Toolpath::safe_radius). Every rapid and every retract end lies outside it, and the
// straight segment between two consecutive rapid points never enters it: the rapid
// points sit on a slightly larger sphere (radius R / cos(step / 2)), so the chord of
// each great-circle step stays at distance >= R from the centre. Inside the sphere the
// tool moves only along its own axis (plunge, retract) or along a pass (cut).
#include <vector>

#include <regionmill/kernel/error.h>
#include <regionmill/toolpath/toolpath.h>

namespace regionmill {

enum class MoveKind {
  ToolChange,  ///< no motion: load `tool`; tip/axis are those of the next move
  Rapid,       ///< rapid traverse to tip/axis (outside the safety sphere)
  Plunge,      ///< feed move along the axis down to the first CL point of a pass
  Cut,         ///< feed move to the next CL point of a pass
  Retract,     ///< rapid move along the axis from the last CL point out of the sphere
};
/// "tool-change", "rapid", "plunge", "cut", "retract".
const char* to_string(MoveKind k);

/// One move: go to `tip` with tool axis `axis` (unit, tip -> holder), in the
/// Toolpath's (part) coordinates.
struct Move {
  MoveKind kind = MoveKind::Rapid;
  Vec3 tip = Vec3::Zero();
  Vec3 axis = Vec3::UnitZ();
  int tool = 0;  ///< tool number (Tool::number) in use
  ToolKind tool_kind = ToolKind::Ball;
  double feed = 0;  ///< model units per minute; 0 for rapids, retracts, tool changes
  int pass = -1;    ///< Plunge/Cut: index into Toolpath::passes, else -1
  int point = -1;   ///< Plunge/Cut: index into that pass's cl, else -1
};

struct LinkOptions {
  double feed_flat = 1000;    ///< cutting feed of the flat end, model units per minute
  double feed_ball = 500;     ///< cutting feed of the ball end, model units per minute
  double plunge_ratio = 0.3;  ///< plunge feed as a fraction of the tool's cutting feed, in (0, 1]
  /// Largest angle (radians) between consecutive rapid points on the safety sphere, seen
  /// from its centre, in (0, pi/2]. Smaller steps keep the chords closer to the sphere
  /// (and, on a rotary machine, the interpolated path closer to the arc).
  double rapid_step = 0.0873;  // 5 degrees
  /// Start and end every tool group at the top of the safety sphere (centre + R' z,
  /// axis +z): a place a tool change can be reached from by a straight move up.
  bool park_on_top = true;
};

/// Links the passes of `toolpath`, in the given order (the planner orders them zig-zag
/// inside each tool group). For every maximal run of passes with the same tool: a
/// ToolChange, then per pass: Rapid (great-circle steps on the safety sphere) to the
/// point where the pass's first axis line leaves the sphere, Plunge along that axis to
/// the first CL point, Cut to each further CL point, Retract along the last axis until
/// outside the sphere. With park_on_top, rapids also lead from and back to the top.
/// Every CL point of every pass is the target of exactly one Plunge or Cut, in order.
/// @throws ArgumentError for bad options, safe_radius <= 0, a pass without CL
///         points, a non-unit (beyond 1e-9) or non-finite CL point, or flat and ball with
///         one number.
std::vector<Move> link_toolpath(const Toolpath& toolpath, const LinkOptions& options = {});

}  // namespace regionmill
