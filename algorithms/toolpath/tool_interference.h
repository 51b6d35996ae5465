#pragma once
// Global interference of the tool with the whole model: the paper's local-gouge
// test only keeps the flat end away from parabolic curves of the surface it mills; a
// real tool also meets *other* surfaces (a spout entering a body, a lid sitting in a
// rim) and far parts of its own surface (a ball in a concave neck narrower than itself).
//
// The check: a triangle mesh of every surface (exact surface points on a (u, v) grid per
// knot span, chordal error about `mesh_chordal`), a bounding-volume hierarchy of boxes
// over it, and boolean tests of the tool solid shrunk by the tolerance t:
//  * flat end, radius r, tip T, axis a: { T + s a + q : t < s < L, q . a = 0, |q| < r - t }
//    (a triangle meets it iff its piece inside the slab t < s < L, projected along a,
//    comes within r - t of the axis);
//  * ball end, radius rho, centre c = T + rho a: the points within rho - t of the segment
//    [c, c + (L - 2 rho) a] (ball and holder; the top end rounded inside the holder).
// L is InterferenceOptions::tool_length (0: the holder runs out of the model's box).
// A position collides when some mesh point lies inside that shrunk solid, i.e. the
// tool penetrates the mesh deeper than t. The mesh is within mesh_chordal of the
// surface, so a position found clear penetrates the exact surface by at most
// t + mesh_chordal.
//
// resolve_interference() applies it to planned passes: flat-end positions that collide
// go to the ball end (reason "interference"); ball-end positions that collide along the
// normal get the least-tilted clear axis of a search cone (the ball's centre, hence its
// contact, does not change with the axis); positions where no axis is clear (the ball
// itself collides, or every axis of the cone does) are cut out of the pass and reported
// (reason "inaccessible"), not emitted.
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include <regionmill/kernel/error.h>
#include <regionmill/kernel/model.h>
#include <regionmill/kernel/progress.h>
#include <regionmill/toolpath/toolpath.h>

namespace regionmill {

struct InterferenceOptions {
  /// Allowed penetration t of the tool into the model; required, > 0 (the planner uses
  /// h / 4, half of `verify`'s default gouge tolerance h / 2).
  double tolerance = 0;
  /// Chordal error of the check mesh; 0 means tolerance / 2 (with the planner's t = h / 4, a
  /// position found clear penetrates the surface by <= 3h / 8, which `verify`'s mesh
  /// (error h / 8) measures as <= h / 2, its default gouge tolerance).
  double mesh_chordal = 0;
  /// Length of the tool solid above its tip; 0 means unbounded (to the model's box).
  double tool_length = 0;
  /// Largest tilt of a ball-end axis away from the surface normal, radians (60°).
  double max_tilt = 1.0471975511965976;
  /// Tilt steps and azimuths of the search cone (tilt k * max_tilt / tilt_steps).
  int tilt_steps = 6;
  int azimuths = 16;
  /// Upper bound on the mesh size: the chordal error grows when it would be exceeded.
  long max_triangles = 2'000'000;
  /// Test every triangle of the mesh, without the bounding-volume hierarchy: the same
  /// answers, slowly (the reference the tests hold the hierarchy's pruning to).
  bool exhaustive = false;
};

/// A bounding-volume hierarchy (boxes) over a mesh of the model, built once (on all
/// cores), queried per tool position (cheap, thread-safe). The hierarchy only prunes:
/// every triangle whose box may reach the shrunk tool solid gets the exact test, so the
/// answers are those of testing every triangle (InterferenceOptions::exhaustive).
class InterferenceChecker {
 public:
  /// @throws ArgumentError when the model is empty or an option is out of range;
  ///         LimitError when max_triangles is below two per knot-span patch.
  InterferenceChecker(const Model& model, const InterferenceOptions& options);
  ~InterferenceChecker();
  InterferenceChecker(InterferenceChecker&&) noexcept;
  InterferenceChecker& operator=(InterferenceChecker&&) noexcept;

  /// Does the flat end (tip, unit axis, radius) penetrate the mesh deeper than t?
  bool flat_collides(const Vec3& tip, const Vec3& axis, double radius) const;
  /// Does the ball end with centre `centre` and unit axis penetrate deeper than t?
  bool ball_collides(const Vec3& centre, const Vec3& axis, double radius) const;
  /// Does the ball alone (no holder) penetrate deeper than t? Then no axis helps.
  bool sphere_collides(const Vec3& centre, double radius) const;
  /// A triangle of the mesh that met an earlier tool solid: holder_collides() tests it
  /// first and keeps there the triangle it finds. Any value gives the same answers (an
  /// invalid one is ignored); the one of the same search direction at the previous
  /// position of a pass mostly answers without a search.
  struct Blocker {
    int patch = -1, triangle = -1;
  };
  /// ball_collides() where the caller knows sphere_collides(centre, radius) is false:
  /// the same answer, faster (the solid's half below the centre is the ball's and is
  /// not searched again). Where the ball does collide, the answer is unspecified.
  bool holder_collides(const Vec3& centre, const Vec3& axis, double radius,
                       Blocker* blocker = nullptr) const;
  /// Does the cylinder {base + s axis + q : from < s < to, q . axis = 0, |q| < radius - t}
  /// meet the mesh (penetration deeper than t)? The tool's upper part thickened by how
  /// far it moves between two checked positions (resolve_interference()).
  bool cylinder_collides(const Vec3& base, const Vec3& axis, double from, double to,
                         double radius) const;
  /// How far the tool solid of radius `radius` may reach from `tip` along any axis: the
  /// tool length, or the farthest corner of the box its solids run to.
  double max_reach(const Vec3& tip, double radius) const;
  /// A clear axis for a ball end at `centre`: `preferred` if clear, else `hint` (the
  /// previous position's axis) if within max_tilt of `normal` and clear, else the
  /// least-tilted clear axis of the cone around `normal`; nullopt when there is none.
  std::optional<Vec3> clear_ball_axis(const Vec3& centre, double radius, const Vec3& normal,
                                      const Vec3& hint) const;

  double tolerance() const;
  const InterferenceOptions& options() const;
  double mesh_chordal() const;  ///< the chordal error used
  long triangles() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// What resolve_interference() did.
struct InterferenceReport {
  bool enabled = false;
  double tolerance = 0, mesh_chordal = 0, tool_length = 0;
  long mesh_triangles = 0;
  long positions_checked = 0;
  long flat_to_ball = 0;         ///< flat-end positions handed to the ball end
  long tilted = 0;               ///< ball-end positions whose axis was tilted off the normal
  long inaccessible = 0;         ///< ball-end positions cut out (no clear axis)
  long shifted = 0;              ///< ball-end positions moved across their iso curve
  long intermediate_passes = 0;  ///< ball passes added across strips handed on from the flat end
  double max_tilt_used = 0;      ///< radians
  double seconds = 0;
};

/// The passes after the check, and the pieces cut out.
struct InterferenceResult {
  std::vector<Pass> passes;        ///< cutting order kept; a pass may split into several
  std::vector<Pass> inaccessible;  ///< reason Inaccessible, CC points only, no CL points
  InterferenceReport report;
};

/// Applies the check to planned passes: flat passes become flat and ball pieces, ball
/// pieces are tilted or cut out. Moves are checked at sub-positions spaced
/// sqrt(8 t R) apart (R the tool radius; tip, axis and CC point interpolated linearly,
/// as the machine moves), and every change between clear and colliding is bisected to
/// a hundredth of that spacing. A turning axis swings the tool's upper part much
/// farther than its tip (a holder 100 R long moves 100 times the tip's way per radian):
/// between two checked positions, the part more than 2 R above the tip, where it moves
/// more than the spacing, is tested as one cylinder thickened by how far it moves, and
/// the move is split where that cylinder meets the mesh (until the part left moves less
/// than the spacing). A flat pass's axes are taken for the surface normals, as
/// the planner makes them (a ball put there has its tip at the CC point).
/// @throws ArgumentError when a pass's uv, cc and cl differ in size, a CL point is not
///         finite or its axis not a unit vector (beyond 1e-9), a tool radius is not a
///         finite number > 0, or ball_stepover is negative or not finite.
/// The surface point and unit normal (tool side) at (u, v) of the surface Pass::surface
/// names; nullopt outside its domain or where the normal vanishes.
using SurfacePointFn = std::function<std::optional<std::pair<Vec3, Vec3>>(int, const Vec2&)>;

/// With `evaluate`, an inaccessible ball position is first moved across its iso curve,
/// a third and two thirds of the way to either neighbouring iso curve of the same
/// surface and direction (nearest first): next to an inaccessible region (a spout
/// entering a body) the band between a blocked pass and its neighbour is still cut.
/// With `evaluate` and `ball_stepover` > 0 (the ball end's step-over at h), flat positions
/// handed to the ball end get intermediate ball passes across their neighbouring strips
/// (the flat end's step-over is wider than the ball's).
InterferenceResult resolve_interference(std::vector<Pass> passes, const Tool& flat,
                                        const Tool& ball, const InterferenceChecker& checker,
                                        const SurfacePointFn& evaluate = {},
                                        double ball_stepover = 0, const ProgressFn& progress = {});

}  // namespace regionmill
