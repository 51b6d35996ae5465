#pragma once
// The independent check of a milling toolpath (`regionmill verify`): it shares no code
// with the planner beyond the kernel's surface evaluation and trim clipping (which define
// the part), and its build target links neither the planner nor the mesh stage, so that a
// mistake in those cannot hide itself. Its mesh, tree and distances are its own. It
// samples the surfaces densely, measures the scallop left at every sample against the
// swept tool solids, and the gouge of every tool position against a triangle mesh of the
// surfaces.
//
// Tool solids (docs/toolpath-report.md), tip T, unit axis a (tip -> holder):
//  * flat end, radius r: the solid cylinder { T + s a + q : s >= 0, q . a = 0, |q| <= r };
//  * ball end, radius rho: the ball of centre c = T + rho a, radius rho, on a cylinder of
//    radius rho above c: the points within rho of the ray { c + s a : s >= 0 }.
// Consecutive CL points of a pass are joined by straight moves: tip and axis are
// interpolated linearly (the axis renormalised).
//
// Scallop at a sample x (unit normal n towards the tool side) = the smallest t >= 0 with
// x + t n inside the union of the swept solids, i.e. the material left above x along n.
// Each move is modelled as follows, and the modelling error is bounded by
// ToolpathCheckOptions::subsample_error * h:
//  * ball: the sphere swept along the move is the capsule around the chord of the centres
//    (exact when the axis is constant; a turning axis bends the centre path away from
//    the chord by rho (1 - cos(theta / 2)) <= rho theta^2 / 8, so moves are split until
//    that is within the budget); the holder cylinder is placed at sub-positions spaced
//    delta = 2 sqrt(e (2 rho - e)) apart (e the budget: the chord of the circle of
//    radius rho whose sagitta is e), whose cusps are <= e deep;
//  * flat end: the cylinder is placed at sub-positions spaced delta = 2 sqrt(e (2 R - e))
//    with R = 1 / max(1 / r, axis turning rate): the cusps between neighbouring disks
//    along the pass (rim: the sagitta of delta on the radius r; bottom on a surface of
//    curvature k: that on 1 / k) are within e. Leaving out the continuous sweep only removes tool,
//    so a scallop is never under-reported by more than sampling (see below).
// For the scallop, the holder above the cutting part is clipped at one tool radius above
// the ball centre (flat end: above the tip): that too only removes tool.
// Samples are a (u, v) grid per surface (samples outside trims skipped) with 3-D spacing
// d = s / samples_per_stepover, s = 2 sqrt(2 R h - h^2) the step-over of a ball of the
// smallest tool radius R on a plane: every strip between neighbouring passes gets about
// that many samples across. The maximum over samples misses the crest of a scallop by at
// most (slope of the scallop) * d / 2, about sqrt(2 h / R) * d / 2.
//
// Gouge of a tool position = the largest depth of a surface point inside its tool solid,
// measured to the solid's boundary: ball rho - dist(p, ray), flat min(s, r - |q|). Both
// are 1-Lipschitz in p, so the depth found on a mesh is within the mesh's chordal error of
// the depth on the exact surface. The mesh is built here from exact surface points on a
// (u, v) grid per surface, fine enough for the chordal estimate mesh_chordal; an AABB tree
// over its triangles is traversed with the tool solid (the holder up to the model's box).
// Tool positions: flat end, the CL points and the sub-positions of the moves; ball, the
// capsule of each move (the sphere swept exactly) with the holder rising from its start.
// Between two consecutive positions a turning axis swings the tool's upper part farther
// than its tip (dtheta per unit of length): above two radii from the tip, every position
// in between lies in one cylinder around the middle pose's axis, thickened by how far the
// part moves; where the mesh enters it deeper than the tolerance, the middle position is
// measured too, and both halves again, until the part moves within the sub-positions'
// spacing (ToolpathCheckResult::sweep_positions counts these).
#include <cstddef>
#include <string>
#include <vector>

#include <regionmill/kernel/error.h>
#include <regionmill/kernel/model.h>
#include <regionmill/kernel/progress.h>
#include <regionmill/toolpath/toolpath.h>

namespace regionmill {

/// One pass as the check needs it: which surface it mills, with which tool, and its
/// cutter locations in cutting order.
struct CheckPass {
  int surface = 0;  ///< index into Model::surfaces
  ToolKind tool = ToolKind::Ball;
  std::vector<ClPoint> cl;  ///< unit axes
};

/// A toolpath to check (io/toolpath_report_reader.h reads one from report.json).
struct ToolpathDescription {
  bool has_flat = false, has_ball = false;
  Tool flat{ToolKind::Flat, 1, 1};
  Tool ball{ToolKind::Ball, 1, 2};
  double scallop = 0;  ///< the scallop height h the toolpath was planned for
  /// The planner's --flip-normals: reverses every surface's normal (XOR with the
  /// surface's own flip_normal).
  bool flip_normals = false;
  /// Surfaces (model indices) the planner milled from the other side of their normal
  /// after flip_normals (its tool side: report.json "tool_sides"), ascending.
  std::vector<int> flipped_surfaces;
  /// Indices (into Model::surfaces) of the milled surfaces; empty means all.
  std::vector<int> faces;
  std::vector<CheckPass> passes;
  /// The planner's tool model for its interference check (report parameters): the tool
  /// solid's length above the tip (0: unbounded) and the largest ball-axis tilt off the
  /// normal, radians (0: the normal only). They define which samples are accessible.
  double tool_length = 0;
  double max_tilt = 0;
};

struct ToolpathCheckOptions {
  /// Allowed scallop height; 0 takes ToolpathDescription::scallop.
  double scallop = 0;
  /// Allowed gouge depth; 0 means gouge_relative * h. A gouge shallower than half the
  /// scallop height keeps the finished surface inside the band the scallop defines.
  double gouge_tolerance = 0;
  double gouge_relative = 0.5;
  /// Samples across each strip between passes (see the header comment); default 6.
  double samples_per_stepover = 6;
  /// When > 0, the spacing is chosen so that about this many samples are taken in all
  /// (overrides samples_per_stepover).
  long target_samples = 0;
  /// Upper bound on the number of samples: the spacing grows when it would be exceeded
  /// (ToolpathCheckResult::sample_spacing says what was used).
  long max_samples = 4'000'000;
  /// A sample whose normal ray meets no tool within this distance is uncovered; 0 means
  /// 10 h (the ray is cast only that far: larger scallops are reported as uncovered).
  double search_radius = 0;
  /// Budget for the modelling error of the moves, relative to h (default 0.05 h).
  double subsample_error = 0.05;
  /// Chordal error of the gouge mesh; 0 means gouge_tolerance / 4 (so the mesh's
  /// error stays well below the tolerance). The grid is capped at max_mesh_triangles.
  double mesh_chordal = 0;
  long max_mesh_triangles = 3'000'000;
  /// Upper bound on the tool positions plus swept pieces the moves are split into
  /// (estimate_check_work); check_toolpath throws LimitError above it. Their spacing
  /// shrinks like sqrt(h r): on the teapot a report claiming h = 1e-12 would need 2e9.
  long max_positions = 20'000'000;
  /// Length of the tool solid above its tip, for the gouge check (a real cutter and
  /// holder end somewhere); 0 means unbounded, as docs/toolpath-report.md models it (the
  /// check then runs the holder up to the model's box).
  double tool_length = 0;
  /// Check gouges against every surface of the model (the tool must not cut a face it
  /// does not mill either); false: only against ToolpathDescription::faces.
  bool gouge_all_faces = true;
  /// Reverse every normal once more, after ToolpathDescription::flip_normals (the CLI
  /// never sets it: its --flip-normals may only restate the report's flip_normals).
  bool flip_normals = false;
  /// Accessibility of the samples that fail (uncovered, or scallop > h): such a sample is
  /// exempt (counted as inaccessible, not as a failure) when every tool position
  /// touching it penetrates the model: the ball of the toolpath's ball end tangent at
  /// the sample, with its holder along every axis of a cone around the normal (tilts up
  /// to ToolpathDescription::max_tilt in access_tilt_steps steps, access_azimuths
  /// azimuths), enters the mesh deeper than the mesh's own error (mesh_chordal of the
  /// result, at least 1e-6 of the gouge tolerance: ToolpathCheckResult::access_tolerance),
  /// so the penetration is real; without a ball end, the flat end along the normal. The
  /// gouge tolerance allows for the errors of a planner's model of the tool and the
  /// surface, not for reaching further: a sample only a gouge within it touches is not
  /// one a tool can get at (and a planner that checks its positions with a margin, as
  /// regionmill's does, h / 4 on a mesh within h / 8, would otherwise be asked to cut
  /// what it must refuse). false: no exemption.
  bool exempt_inaccessible = true;
  int access_tilt_steps = 6;  ///< tilts k * max_tilt / access_tilt_steps, k = 1 ..
  int access_azimuths = 16;
  std::size_t max_failures_listed = 1000;
  /// Largest uncovered fraction that still passes; default 0.
  double max_uncovered_fraction = 0;
  /// Worker threads; 0 means std::thread::hardware_concurrency().
  unsigned threads = 0;
  /// Reports "scallop" sample rows and "gouge" tool positions done (kernel/progress.h);
  /// empty: none.
  ProgressFn progress;
};

/// A place on the model: surface index, parameters and point.
struct SurfaceSpot {
  int surface = -1;
  double u = 0, v = 0;
  Vec3 point = Vec3::Zero();
};

/// A tool position: pass index, index of the CL point that starts its move, the
/// fraction of the move (0 at that CL point), and where the deepest surface point is.
struct ToolSpot {
  int pass = -1, point = -1;
  double fraction = 0;
  int surface = -1;  ///< surface of the gouged triangle
  Vec3 point_xyz = Vec3::Zero();
};

/// The gouges of one pass: how many of its tool positions go deeper than the tolerance,
/// the deepest, and which surface that deepest one cuts.
struct PassGouge {
  int pass = -1;
  int surface = -1;  ///< the surface the pass mills
  ToolKind tool = ToolKind::Ball;
  long positions = 0;  ///< positions deeper than the tolerance
  double max_depth = 0;
  ToolSpot max_at;  ///< max_at.surface: the surface of the gouged triangle
};

struct ToolpathCheckResult {
  // What was used.
  double scallop_limit = 0;    ///< h
  double gouge_tolerance = 0;  ///< absolute
  /// A tool position touching a failing sample counts as blocked when it enters the mesh
  /// deeper than this (ToolpathCheckOptions::exempt_inaccessible).
  double access_tolerance = 0;
  double search_radius = 0;
  double sample_spacing = 0;  ///< 3-D spacing d of the sample grids
  double mesh_chordal = 0;    ///< estimated chordal error of the gouge mesh (depth error bound)
  double move_error = 0;      ///< modelling error budget of the moves (subsample_error * h)

  // Scallop.
  long samples = 0;             ///< samples checked (inside trims, with a normal)
  long boundary_samples = 0;    ///< of them, on the boundary of the (u, v) domain
  long skipped_trimmed = 0;     ///< grid points outside the trims
  long skipped_degenerate = 0;  ///< grid points where the normal vanishes (collapsed edges)
  long uncovered = 0;           ///< samples with no tool within search_radius
  long uncovered_boundary = 0;  ///< of them, on the domain boundary
  double uncovered_fraction = 0;
  double max_scallop = 0;  ///< over covered samples
  double p99_scallop = 0;
  double mean_scallop = 0;
  long over_limit = 0;  ///< covered samples with scallop > h (not exempt)
  /// Failing samples (uncovered or scallop > h) that no tool position can touch without
  /// a gouge (ToolpathCheckOptions::exempt_inaccessible): reported, not failures.
  long inaccessible = 0;
  long failing_checked = 0;  ///< failing samples tested for accessibility
  /// The failures (uncovered: scallop +inf, or scallop > h), not exempt, in (surface, u, v)
  /// order; at most ToolpathCheckOptions::max_failures_listed of them.
  std::vector<std::pair<SurfaceSpot, double>> failures;
  double inaccessible_max_scallop = 0;  ///< largest scallop among the exempt covered ones
  /// The samples' area (trapezoidal rule on the grids, model units squared) and how it
  /// divides: cut within h with the flat end / the ball end (the tool whose solid the
  /// sample's normal ray enters first), inaccessible (exempt), failing (uncovered or
  /// over h, not exempt).
  double area = 0, area_flat = 0, area_ball = 0, area_inaccessible = 0, area_failing = 0;
  SurfaceSpot max_scallop_at;
  SurfaceSpot first_uncovered_at;  ///< surface -1 when none

  // Gouge.
  long tool_positions = 0;  ///< CL points and move sub-positions checked
  /// Positions measured besides tool_positions: where a turning axis swings the tool's
  /// upper part (more than two radii above the tip) farther than the sub-positions'
  /// spacing and it may meet the mesh on the way (see the header's gouge paragraph).
  /// gouging_positions counts both kinds.
  long sweep_positions = 0;
  long primitives = 0;  ///< swept-solid pieces indexed for the scallop rays
  long mesh_triangles = 0;
  long gouging_positions = 0;  ///< positions deeper than gouge_tolerance
  /// The deepest the mesh enters any tool solid, as measured, also when within the
  /// tolerance (0: no tool position enters it).
  double max_gouge = 0;
  ToolSpot max_gouge_at;                  ///< where max_gouge was measured (pass -1 when it is 0)
  std::vector<PassGouge> gouging_passes;  ///< passes with a gouge, in pass order

  double seconds = 0;                                               ///< in all
  double seconds_scallop = 0, seconds_mesh = 0, seconds_gouge = 0;  ///< the phases

  bool scallop_ok() const {
    return uncovered_fraction <= allowed_uncovered && max_scallop <= scallop_limit;
  }
  bool gouge_ok() const { return max_gouge <= gouge_tolerance; }
  bool passed() const { return scallop_ok() && gouge_ok(); }
  double allowed_uncovered = 0;  ///< ToolpathCheckOptions::max_uncovered_fraction
};

/// Checks `toolpath` against `model`.
/// @throws ArgumentError when the model is empty, h is not > 0, a pass or face
///         names a surface the model does not have, a pass uses a tool the description
///         lacks, a CL point is not finite or its axis not a unit vector (beyond 1e-9),
///         a tool radius is not > 0, or an option is out of range; LimitError when the
///         moves would make more than options.max_positions tool positions and pieces.
ToolpathCheckResult check_toolpath(const Model& model, const ToolpathDescription& toolpath,
                                   const ToolpathCheckOptions& options = {});

/// What check_toolpath splits the moves into before it measures anything: the tool
/// positions of the gouge check and the swept pieces of the scallop rays (exact counts,
/// as doubles since they can exceed any integer type). The samples and the gouge mesh
/// are bounded by max_samples and max_mesh_triangles already.
struct ToolpathCheckWork {
  double tool_positions = 0;  ///< ToolpathCheckResult::tool_positions
  double swept_pieces = 0;    ///< ToolpathCheckResult::primitives
  double total() const { return tool_positions + swept_pieces; }
};

/// The counts for a toolpath check_toolpath accepts, with its h (options.scallop, else
/// toolpath.scallop) and options.subsample_error; no model needed, linear in the CL
/// points, nothing allocated.
/// @throws ArgumentError when h or subsample_error is not > 0, or a tool radius not > 0.
ToolpathCheckWork estimate_check_work(const ToolpathDescription& toolpath,
                                      const ToolpathCheckOptions& options = {});

}  // namespace regionmill
