#pragma once
// The toolpath value types: tools, passes with their cutter-contact (CC) and
// cutter-location (CL) points, in cutting order. The planner (toolpath_planner.h)
// produces them; linking (toolpath_linking.h) turns them into moves; io/ writes APT,
// G-code, report.json and toolpath.svg from them. No CGAL, no OCCT here.
#include <string>
#include <vector>

#include <regionmill/kernel/direction.h>
#include <regionmill/kernel/vec.h>

namespace regionmill {

enum class ToolKind { Flat, Ball };
/// "flat", "ball".
const char* to_string(ToolKind k);

/// A milling cutter. Flat end: a cylinder of `radius` whose end disk is the cutting
/// face. Ball end: a sphere of `radius` on a cylinder of the same radius.
struct Tool {
  ToolKind kind = ToolKind::Ball;
  double radius = 1;  ///< model units
  int number = 1;     ///< tool number for LOADTL / T (1 = flat, 2 = ball by default)
};

/// Why a pass (or piece of an iso curve) has its tool.
enum class PassReason {
  Convex,         ///< K > 0, bends away from the tool: flat end
  Concave,        ///< K > 0, bends toward the tool: ball end
  Saddle,         ///< K < 0: ball end
  NearParabolic,  ///< convex, but within r of a parabolic curve (local gouge): ball end
  Developable,    ///< K == 0 on a 2-D region; flat end when the surface bends away
  Flat,           ///< planar region: flat end
  Parabolic,      ///< on the parabolic set itself (K == 0 along the iso curve): ball
  Undecided,      ///< the sign could not be certified: ball end (never guessed flat)
  Unreachable,    ///< --ball-axis z and the normal points down: reported, not emitted
  Interference,   ///< the flat end would meet the model elsewhere (tool_interference.h): ball
  Inaccessible,   ///< no ball-end axis is clear of the model: reported, not emitted
};
/// "convex", "concave", "saddle", "near-parabolic", "developable", "flat", "parabolic",
/// "undecided", "unreachable", "interference", "inaccessible".
const char* to_string(PassReason r);

/// A cutter location: the tool tip (flat end: centre of the end disk; ball end: the
/// lowest point of the sphere along the axis, centre - radius * axis) and the unit
/// tool axis, pointing from the tip into the holder (away from the part).
struct ClPoint {
  Vec3 tip = Vec3::Zero();
  Vec3 axis = Vec3::UnitZ();
};

/// One cutting pass: a piece of one iso curve of one surface, cut by one tool.
struct Pass {
  int surface = 0;  ///< index of the surface in the model (file index)
  ToolKind tool = ToolKind::Ball;
  PassReason reason = PassReason::Convex;
  /// U: the pass runs along u on the iso curve v = iso; V: along v at u = iso.
  Direction direction = Direction::U;
  double iso = 0;
  /// Parameter range of the running parameter, in cutting order (t0 > t1 when the
  /// pass runs backwards, zig-zag).
  double t0 = 0, t1 = 0;
  std::vector<Vec2> uv;      ///< per point, the surface parameters of the CC point
  std::vector<Vec3> cc;      ///< cutter-contact points S(u, v)
  std::vector<ClPoint> cl;   ///< cutter locations, same count as cc
  double length() const;     ///< length of the CL tip polyline
  double cc_length() const;  ///< length of the CC polyline (the path on the surface)
};

struct Toolpath {
  std::string units = "mm";
  Tool flat{ToolKind::Flat, 1, 1};
  Tool ball{ToolKind::Ball, 1, 2};
  /// Passes in cutting order: all passes of one tool group together (zig-zag inside
  /// a group), one tool change between groups.
  std::vector<Pass> passes;
  /// Safety: the linking moves stay outside the sphere with this centre and radius
  /// (the model's bounding sphere grown by the clearance).
  Vec3 safe_centre = Vec3::Zero();
  double safe_radius = 0;
};

}  // namespace regionmill
