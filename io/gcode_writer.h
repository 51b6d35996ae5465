#pragma once
// toolpath.ngc: the linked moves as ISO 6983 G-code in the LinuxCNC (rs274ngc) dialect
// (it must run through LinuxCNC's `rs274` interpreter without error).
//
// Two machines:
//  * "xyz": a 3-axis mill, spindle along +z; every tool axis must be +z.
//  * "ac-table": a table-table 5-axis mill. The spindle stays along machine +Z; the part
//    sits on a C table (rotation about the table's Z axis) carried by an A cradle
//    (tilt about machine X). The program's X Y Z is the tool tip (tool length offsets
//    come from the control, G43 H<tool>), in machine coordinates of a frame that
//    coincides with the part's at A = C = 0. With the C axis through (cx, cy) and the
//    A axis through (y, z) = (ay, az), both given in that frame, a part point p is at
//        m = Ra(A) (Rc(C) (p - c) + c - a) + a,   c = (cx, cy, 0), a = (0, ay, az),
//    Ra, Rc the right-handed rotations about +X and +Z by A and C (degrees in the
//    program): positive A and C turn the part counter-clockwise seen from +X and +Z.
//    A tool axis t (part frame) must map to the spindle: Ra(A) Rc(C) t = +Z, so
//    cos A = t_z and C = 90 deg - atan2(t_y, t_x) (or A negated and C + 180 deg).
//    A machine whose positive table rotations turn the other way (ISO 841 A', C')
//    needs the signs of A and C negated by its post.
#include <string>
#include <vector>

#include <regionmill/kernel/error.h>
#include <regionmill/toolpath/toolpath.h>
#include <regionmill/toolpath/toolpath_linking.h>

namespace regionmill {

/// Parameters of the "ac-table" kinematics (see the file comment); lengths in model
/// units, angles in degrees.
struct AcTableKinematics {
  Vec2 c_axis = Vec2::Zero();  ///< (x, y) where the C axis crosses the plane z = 0 at A = 0
  Vec2 a_axis = Vec2::Zero();  ///< (y, z) where the A axis crosses the plane x = 0
  double a_min = -120;         ///< A travel, degrees; solutions outside are not used
  double a_max = 120;
  /// Tilt (radians) below which the axis counts as vertical: A = 0 and C keeps its
  /// previous value (C is free there; the tool axis is then off by at most this angle).
  double singular_angle = 1e-10;
};

/// One machine position: tool tip X Y Z and table angles A C (degrees).
struct MachinePose {
  double x = 0, y = 0, z = 0, a = 0, c = 0;
};

/// Machine pose for tool tip `cl.tip` with axis `cl.axis` (part frame). Of the two
/// solutions (A, C) and (-A, C + 180) inside the A travel, the one closest to
/// `previous` (|dA| + |dC|, C unwrapped to the nearest turn of previous.c) is taken, so
/// that C runs continuously and passing near A = 0 changes the sign of A instead of
/// turning C half a turn.
/// @throws ArgumentError when the axis needs a tilt outside [a_min, a_max].
MachinePose ac_table_pose(const AcTableKinematics& k, const ClPoint& cl,
                          const MachinePose& previous);
/// The inverse: tool tip and axis in the part frame of machine pose `m`.
ClPoint ac_table_part_point(const AcTableKinematics& k, const MachinePose& m);

/// The machine the program is for.
enum class Kinematics {
  Xyz,      ///< 3-axis, tool along +Z: every tool axis must be +z
  AcTable,  ///< 5-axis table-table: a C table about Z on an A cradle about X (AcTableKinematics)
};
/// "xyz", "ac-table" (as `mill --machine` names them).
const char* to_string(Kinematics k);

struct GcodeOptions {
  Kinematics kinematics = Kinematics::Xyz;
  AcTableKinematics ac;  ///< used by Kinematics::AcTable
  /// ac-table only: feed moves in inverse time (G93, F = feed / tip path length per
  /// move), so the tip moves over the part at the programmed feed whatever the
  /// rotary axes do; false: G94 units per minute as for "xyz".
  bool inverse_time = true;
  int decimals = 10;           ///< digits after the point, 1..15 (trailing zeros dropped)
  double spindle_rpm = 10000;  ///< S word after every tool change (M3); 0: no spindle words
  bool tool_length_compensation = true;  ///< G43 H<tool> after every tool change
  bool comments = true;                  ///< ( ... ) comments: header, tools, passes
};

/// One motion line of the program: what the interpreter's canonical move should be.
struct GcodeMotion {
  bool rapid = false;    ///< G0 (else G1)
  MachinePose pose;      ///< exact (unrounded) machine coordinates; b = 0, a = c = 0 for xyz
  ClPoint cl;            ///< the tool tip and axis it puts on the part (part frame)
  double f = 0;          ///< F word of a G1 (units/min, or 1/min in inverse time)
  std::size_t move = 0;  ///< index of the Move it comes from (or leads to, when inserted)
  /// ac-table: an extra rapid point on the way to `move` (see generate_gcode).
  bool inserted = false;
};

struct GcodeProgram {
  std::string text;
  std::vector<GcodeMotion> motions;  ///< one per G0/G1 line, in order
};

/// Checks the options as generate_gcode does, for a caller that validates before work.
/// @throws ArgumentError naming the option out of range.
void check_gcode_options(const GcodeOptions& o);

/// Writes the program: header comments, G21/G20 from toolpath.units ("mm", "inch"/"in"),
/// G90 G94 G17 G40 G49 G80 (G93 for inverse time), per tool group T<n> M6, G43 H<n>,
/// S M3, the moves (rapids and retracts as G0, plunges and cuts as G1 with F), M5, M2.
/// Axis words are modal: a word is written only when its text changes; a move whose
/// words all repeat the previous position is left out.
/// ac-table: a G0 moves X Y Z A C linearly together, so between two rapid points on the
/// safety sphere the tip's path over the part is not the chord linking planned; where
/// that path (sampled) would come inside Toolpath's safety sphere, rapid points are
/// inserted around the sphere's centre (radius, direction and axis interpolated) until
/// it does not, up to 64 pieces per rapid.
/// @throws ArgumentError for bad options, other units, or "xyz" with a tool axis
///         that is not +z (within 1e-9); ArgumentError as ac_table_pose.
GcodeProgram generate_gcode(const Toolpath& toolpath, const std::vector<Move>& moves,
                            const GcodeOptions& options = {});
/// generate_gcode(...).text
std::string write_gcode(const Toolpath& toolpath, const std::vector<Move>& moves,
                        const GcodeOptions& options = {});

}  // namespace regionmill
