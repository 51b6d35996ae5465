// Global interference (tool_interference.h) on planes whose answers are known:
// a floor z = 0 and a square plate above it, facing down.
#include <catch2/catch.hpp>

#include <cmath>
#include <map>
#include <random>
#include <set>

#include <regionmill/kernel/analytic_surfaces.h>
#include <regionmill/toolpath/tool_interference.h>
#include <regionmill/verify/toolpath_check.h>

using namespace regionmill;

namespace {

/// Bilinear plane patch with corners (x0, y0) .. (x1, y1) at height z; the normal of
/// S_u x S_v is +z (flip reverses it).
ModelSurface square(double x0, double y0, double x1, double y1, double z, bool flip,
                    const char* name) {
  NurbsSurface s(1, 1, {0, 0, 1, 1}, {0, 0, 1, 1},
                 {Vec3(x0, y0, z), Vec3(x0, y1, z), Vec3(x1, y0, z), Vec3(x1, y1, z)});
  return ModelSurface{name, std::move(s), flip, {}, ""};
}

/// Floor [-2, 2]^2 at z = 0, plate [-a, a]^2 at z = H.
Model slot(double a, double H) {
  Model m;
  m.surfaces.push_back(square(-2, -2, 2, 2, 0, false, "floor"));
  m.surfaces.push_back(square(-a, -a, a, a, H, true, "plate"));
  return m;
}

/// Distance from the line c + s axis (s >= 0) to the plate's square [-a, a]^2 at z = H,
/// sampled finely (the plate is where the holder may pass close).
double holder_to_plate(const Vec3& c, const Vec3& axis, double a, double H) {
  double best = 1e300;
  for (int i = 0; i <= 400; ++i)
    for (int j = 0; j <= 400; ++j) {
      const Vec3 p(-a + 2 * a * i / 400.0, -a + 2 * a * j / 400.0, H);
      const double s = std::max(0.0, (p - c).dot(axis));
      best = std::min(best, (p - (c + s * axis)).norm());
    }
  return best;
}

/// A pass along x on the floor at height y, from x0 to x1 in n moves, tip at the CC point
/// and axis +z: flat passes are convex, ball passes saddle (the reason is not looked at).
Pass floor_pass(double y, double x0, double x1, int n, ToolKind tool) {
  Pass p;
  p.surface = 0;
  p.direction = Direction::U;
  p.iso = (y + 2) / 4;
  p.tool = tool;
  p.reason = tool == ToolKind::Flat ? PassReason::Convex : PassReason::Saddle;
  for (int k = 0; k <= n; ++k) {
    const double x = x0 + (x1 - x0) * k / n;
    p.uv.push_back(Vec2((x + 2) / 4, p.iso));
    p.cc.push_back(Vec3(x, y, 0));
    p.cl.push_back({Vec3(x, y, 0), Vec3::UnitZ()});
  }
  p.t0 = p.uv.front().x(), p.t1 = p.uv.back().x();
  return p;
}

}  // namespace

TEST_CASE("Interference: a flat end under a plate, with and without a tool length",
          "[toolpath][interference]") {
  const double H = 0.5, r = 0.2, t = 1e-3;
  InterferenceOptions o;
  o.tolerance = t;
  const InterferenceChecker unbounded(slot(1, H), o);
  const Vec3 up = Vec3::UnitZ();
  // On the floor: the holder rises into the plate.
  CHECK(unbounded.flat_collides(Vec3(0, 0, 0), up, r));
  // Beside the plate by more than r: clear; by less than r - t: the side meets the edge.
  CHECK_FALSE(unbounded.flat_collides(Vec3(1 + r + 0.01, 0, 0), up, r));
  CHECK(unbounded.flat_collides(Vec3(1 + r - 0.01, 0, 0), up, r));
  // The floor itself under the tip is not a collision (depth 0 <= t).
  CHECK_FALSE(unbounded.flat_collides(Vec3(1.5, 1.5, 0), up, r));
  // A tool shorter than the gap fits under the plate; one longer does not.
  o.tool_length = H - 0.05;
  CHECK_FALSE(InterferenceChecker(slot(1, H), o).flat_collides(Vec3(0, 0, 0), up, r));
  o.tool_length = H + 0.05;
  CHECK(InterferenceChecker(slot(1, H), o).flat_collides(Vec3(0, 0, 0), up, r));
  // A flat end sunk deeper than t into the floor collides with the floor.
  CHECK(unbounded.flat_collides(Vec3(1.5, 1.5, -2 * t), up, r));
  CHECK_FALSE(unbounded.flat_collides(Vec3(1.5, 1.5, -0.5 * t), up, r));
}

TEST_CASE("Interference: a ball end under a plate tilts its axis past the plate's edge",
          "[toolpath][interference]") {
  const double H = 0.5, rho = 0.1, t = 1e-3;
  InterferenceOptions o;
  o.tolerance = t;
  const Vec3 up = Vec3::UnitZ();
  const Vec3 c(0, 0, rho);  // ball touching the floor at the origin
  {
    // A small plate: the least tilt that clears it is about atan((a + rho) / (H - rho)).
    const double a = 0.2;
    const InterferenceChecker ck(slot(a, H), o);
    CHECK_FALSE(ck.sphere_collides(c, rho));
    CHECK(ck.ball_collides(c, up, rho));
    const std::optional<Vec3> axis = ck.clear_ball_axis(c, rho, up, up);
    REQUIRE(axis.has_value());
    CHECK(std::abs(axis->norm() - 1) < 1e-12);
    const double tilt = std::acos(axis->dot(up));
    CHECK(tilt <= o.max_tilt + 1e-12);
    // Cleared: the holder keeps rho - t from the plate (fine sampling of the plate).
    CHECK(holder_to_plate(c, *axis, a, H) >= rho - t - 1e-3);
    // The least tilt of the grid: the one a step smaller does not clear.
    const double need = std::atan((a + rho - t) / (H - rho));
    CHECK(tilt >= need - 1e-9);
    CHECK(tilt <= need + o.max_tilt / o.tilt_steps + 1e-9);
  }
  {
    // A plate too wide for 60 degrees: no axis; the ball alone is still clear.
    const InterferenceChecker ck(slot(1.5, H), o);
    CHECK_FALSE(ck.sphere_collides(c, rho));
    CHECK_FALSE(ck.clear_ball_axis(c, rho, up, up).has_value());
  }
  {
    // A gap narrower than the ball: the sphere itself collides.
    const InterferenceChecker ck(slot(1, 1.5 * rho), o);
    CHECK(ck.sphere_collides(c, rho));
    CHECK_FALSE(ck.clear_ball_axis(c, rho, up, up).has_value());
  }
}

TEST_CASE("Interference: the holder's side meets a face after its axis has left the model's box",
          "[toolpath][interference]") {
  // Floor [-200, 200]^2 at z = 0, a plate over y in [100, 200] at z = 60 (the box's top).
  // A ball of radius 10 on the floor at the origin, axis tilted 60 degrees towards +y:
  // the axis leaves the box (z = 60) at y = 86.6, but the plate's edge (y = 100, z = 60)
  // lies (100 - 50 tan 60) cos 60 = 6.7 from the axis line, at axis length 111.6 (z = 65.8).
  const double rho = 10, t = 1e-3, tilt = 3.14159265358979323846 / 3;
  Model m;
  m.surfaces.push_back(square(-200, -200, 200, 200, 0, false, "floor"));
  m.surfaces.push_back(square(-200, 100, 200, 200, 60, true, "plate"));
  InterferenceOptions o;
  o.tolerance = t;
  const InterferenceChecker ck(m, o);
  const Vec3 centre(0, 0, rho), axis(0, std::sin(tilt), std::cos(tilt));
  const double s = 100 * std::sin(tilt) + 50 * std::cos(tilt);
  const Vec3 foot = centre + s * axis;
  REQUIRE(foot.z() > 60 + rho / 2);  // the nearest axis point is well outside the box
  REQUIRE((foot - Vec3(0, 100, 60)).norm() < rho - 3);
  CHECK_FALSE(ck.sphere_collides(centre, rho));
  CHECK(ck.ball_collides(centre, axis, rho));
  CHECK(ck.holder_collides(centre, axis, rho));
  // Tilted the other way, nothing is near the holder.
  CHECK_FALSE(ck.ball_collides(centre, Vec3(0, -std::sin(tilt), std::cos(tilt)), rho));
  // A flat end of radius 10 with the same axis, its tip at (0, -1.7, 9) (its disc clears
  // the floor by 0.34): the plate's edge lies 6.7 from its axis at axis length 113.6,
  // past the box again (z = 65.8).
  const Vec3 tip(0, -1.7, 9);
  const double sf = 101.7 * std::sin(tilt) + 51 * std::cos(tilt);
  REQUIRE((tip + sf * axis).z() > 60 + rho / 2);
  REQUIRE((tip + sf * axis - Vec3(0, 100, 60)).norm() < rho - 3);
  CHECK(ck.flat_collides(tip, axis, rho));
  CHECK_FALSE(ck.flat_collides(tip, Vec3(0, -std::sin(tilt), std::cos(tilt)), rho));
}

TEST_CASE("Interference: passes under a plate split, tilt and report what they cannot reach",
          "[toolpath][interference]") {
  const double H = 0.5, rho = 0.1, t = 1e-3;
  InterferenceOptions o;
  o.tolerance = t;
  const InterferenceChecker ck(slot(1.5, H), o);
  // One flat and one ball pass along x on the floor at y = 0, from x = -1.9 to 1.9.
  Pass flat, ball;
  for (Pass* p : {&flat, &ball}) {
    p->surface = 0;
    p->direction = Direction::U;
    p->iso = 0.5;
    for (int k = 0; k <= 38; ++k) {
      const double x = -1.9 + 0.1 * k;
      p->uv.push_back(Vec2((x + 2) / 4, 0.5));
      p->cc.push_back(Vec3(x, 0, 0));
      p->cl.push_back({Vec3(x, 0, 0), Vec3::UnitZ()});
    }
    p->t0 = p->uv.front().x(), p->t1 = p->uv.back().x();
  }
  flat.tool = ToolKind::Flat;
  flat.reason = PassReason::Convex;
  ball.tool = ToolKind::Ball;
  ball.reason = PassReason::Saddle;
  const Tool ft{ToolKind::Flat, 0.2, 1}, bt{ToolKind::Ball, rho, 2};
  const InterferenceResult r = resolve_interference({flat, ball}, ft, bt, ck);
  CHECK(r.report.flat_to_ball > 0);
  CHECK(r.report.inaccessible > 0);
  CHECK(r.report.tilted > 0);
  // Nothing emitted collides, and the flat end stays where its holder clears the plate.
  long flat_points = 0;
  for (const Pass& p : r.passes) {
    REQUIRE(p.cc.size() == p.cl.size());
    for (std::size_t k = 0; k < p.cl.size(); ++k) {
      const ClPoint& q = p.cl[k];
      if (p.tool == ToolKind::Flat) {
        ++flat_points;
        CHECK(std::abs(q.tip.x()) >= 1.5 + 0.2 - t - 1e-6);
        CHECK_FALSE(ck.flat_collides(q.tip, q.axis, 0.2));
      } else {
        CHECK_FALSE(ck.ball_collides(q.tip + rho * q.axis, q.axis, rho));
        // The ball still touches the floor at its CC point.
        CHECK((q.tip + rho * q.axis - (p.cc[k] + rho * Vec3::UnitZ())).norm() < 1e-9);
      }
    }
  }
  CHECK(flat_points > 0);
  // The cut-out pieces lie under the plate, where no 60-degree axis gets past its edge.
  for (const Pass& p : r.inaccessible) {
    CHECK(p.reason == PassReason::Inaccessible);
    CHECK(p.cl.empty());
    for (const Vec3& s : p.cc) CHECK(std::abs(s.x()) < 1.5);
  }
}

TEST_CASE("Interference: the mesh of a trimmed face is the face, not its cells", "[interference]") {
  // Floor [-2, 2]^2 with a round hole of radius 0.8 at the origin (u, v centre (0.5, 0.5),
  // radius 0.2): the bilinear floor's grid has a few large cells, which the hole crosses.
  Model m;
  m.surfaces.push_back(square(-2, -2, 2, 2, 0, false, "floor"));
  TrimLoop outer, hole;
  outer.uv = {Vec2(0, 0), Vec2(1, 0), Vec2(1, 1), Vec2(0, 1)};
  hole.outer = false;
  for (int k = 0; k < 96; ++k) {
    const double t = -2 * 3.14159265358979323846 * k / 96;
    hole.uv.push_back(Vec2(0.5, 0.5) + 0.2 * Vec2(std::cos(t), std::sin(t)));
  }
  m.surfaces[0].trims = {outer, hole};
  InterferenceOptions o;
  o.tolerance = 0.01;
  const InterferenceChecker c(m, o);
  // The 96-gon's inradius is 0.8 cos(pi / 96) = 0.79957.
  CHECK_FALSE(c.sphere_collides(Vec3(0, 0, 0), 0.75));
  CHECK_FALSE(c.sphere_collides(Vec3(0.3, -0.2, 0.1), 0.4));
  CHECK(c.sphere_collides(Vec3(0, 0, 0), 0.83));
  CHECK(c.sphere_collides(Vec3(0.9, 0, 0), 0.2));
  // A flat end standing in the hole, its face below the floor: clear; moved under the
  // floor's material: it collides.
  CHECK_FALSE(c.flat_collides(Vec3(0, 0, -0.5), Vec3::UnitZ(), 0.7));
  CHECK(c.flat_collides(Vec3(0.5, 0, -0.5), Vec3::UnitZ(), 0.7));
  // No triangle of the mesh lies in the hole: a ball through the middle passes.
  CHECK_FALSE(c.ball_collides(Vec3(0, 0, -1), Vec3::UnitZ(), 0.7));
}

TEST_CASE("Interference: the hierarchy answers as testing every triangle",
          "[toolpath][interference]") {
  // The hierarchy only prunes; its answers must be those of the exact test applied to
  // every triangle, for tool solids of every kind near a curved mesh (a torus: convex
  // outside, saddle-shaped inside, and a far side for a holder to reach).
  Model m;
  m.surfaces.push_back(ModelSurface{"torus", analytic::torus(2, 1), false, {}, ""});
  InterferenceOptions o;
  o.tolerance = 2e-3;
  const InterferenceChecker tree(m, o);
  o.exhaustive = true;
  const InterferenceChecker all(m, o);
  REQUIRE(tree.triangles() == all.triangles());
  const NurbsSurface& s = m.surfaces[0].surface;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> unit(0, 1), sym(-1, 1);
  long collide[3] = {0, 0, 0}, clear[3] = {0, 0, 0};
  long holders_colliding = 0, holders_clear = 0, blockers_kept = 0;
  InterferenceChecker::Blocker kept;
  for (int k = 0; k < 400; ++k) {
    const double u = s.knots_u().front() + unit(rng) * (s.knots_u().back() - s.knots_u().front());
    const double v = s.knots_v().front() + unit(rng) * (s.knots_v().back() - s.knots_v().front());
    const SurfaceDerivatives d = s.derivatives(u, v);
    Vec3 n = d.normal().normalized();
    if (k % 2) n = -n;  // inside the tube too
    const double rho = 0.05 + 0.3 * unit(rng);
    // Depths around the tolerance: the chordal error and t decide here, not the tree.
    const double depth = o.tolerance * 3 * sym(rng);
    const Vec3 centre = d.s + (rho - depth) * n;
    Vec3 axis = (n + 0.6 * Vec3(sym(rng), sym(rng), sym(rng))).normalized();
    const bool sphere = tree.sphere_collides(centre, rho);
    CHECK(sphere == all.sphere_collides(centre, rho));
    const bool ball = tree.ball_collides(centre, axis, rho);
    CHECK(ball == all.ball_collides(centre, axis, rho));
    // Where the ball alone is clear, the holder test that skips the ball's lower half
    // answers the same, with the hierarchy or without, and with a blocker kept from the
    // earlier queries (mostly another position's), a stale one or none.
    if (!sphere) {
      CHECK(tree.holder_collides(centre, axis, rho) == ball);
      CHECK(all.holder_collides(centre, axis, rho) == ball);
      CHECK(tree.holder_collides(centre, axis, rho, &kept) == ball);
      InterferenceChecker::Blocker stale{k, 1 << 30};
      CHECK(tree.holder_collides(centre, axis, rho, &stale) == ball);
      if (ball) {
        // A colliding query leaves a triangle that makes this one collide.
        CHECK(kept.patch >= 0);
        InterferenceChecker::Blocker again = kept;
        CHECK(tree.holder_collides(centre, axis, rho, &again));
        CHECK((again.patch == kept.patch && again.triangle == kept.triangle));
        ++blockers_kept;
      }
      ++(ball ? holders_colliding : holders_clear);
    }
    // A flat face tilted off the normal digs its rim in: mostly along the normal.
    const Vec3 tip = d.s + depth * n;
    const Vec3 flat_axis = k % 4 < 3 ? n : axis;
    const bool flat = tree.flat_collides(tip, flat_axis, rho);
    CHECK(flat == all.flat_collides(tip, flat_axis, rho));
    const bool got[3] = {sphere, ball, flat};
    for (int i = 0; i < 3; ++i) ++(got[i] ? collide : clear)[i];
  }
  // Both answers occur for every kind of solid (else the comparison proves little).
  for (int i = 0; i < 3; ++i) {
    INFO("solid " << i << ": " << collide[i] << " collide, " << clear[i] << " clear");
    CHECK(collide[i] > 20);
    CHECK(clear[i] > 20);
  }
  CHECK(holders_colliding > 20);
  CHECK(holders_clear > 20);
  CHECK(blockers_kept > 20);
}

TEST_CASE("Interference: the grid hierarchy over patches and trimmed faces answers exhaustively",
          "[toolpath][interference]") {
  // The hierarchy is built from the patch grids (a subtree per knot span, empty
  // rectangles of trimmed faces dropped, cells clipped to trims as single leaves): its
  // answers must be those of testing every triangle. A trimmed torus (a slanted outer
  // loop and a hole: crossed cells and whole halves trimmed away), a sphere octant (its
  // pole's degenerate triangles), and a one-cell floor with a hole (one cell, many
  // triangles).
  Model m;
  m.surfaces.push_back(ModelSurface{"torus", analytic::torus(2, 1), false, {}, ""});
  {
    const NurbsSurface& s = m.surfaces[0].surface;
    const double u0 = s.knots_u().front(), du = s.knots_u().back() - u0;
    const double v0 = s.knots_v().front(), dv = s.knots_v().back() - v0;
    auto uv = [&](double a, double b) { return Vec2(u0 + a * du, v0 + b * dv); };
    TrimLoop outer, hole;
    outer.uv = {uv(0, 0), uv(0.8, 0), uv(0.3, 1), uv(0, 1)};
    hole.outer = false;
    for (int k = 0; k < 40; ++k) {
      const double t = -2 * 3.14159265358979323846 * k / 40;
      hole.uv.push_back(uv(0.25 + 0.1 * std::cos(t), 0.5 + 0.2 * std::sin(t)));
    }
    m.surfaces[0].trims = {outer, hole};
  }
  m.surfaces.push_back(ModelSurface{"octant", analytic::sphere_octant(1), false, {}, ""});
  m.surfaces.push_back(square(-3.5, -3.5, 3.5, 3.5, -1.05, false, "floor"));
  {
    TrimLoop outer, hole;
    outer.uv = {Vec2(0, 0), Vec2(1, 0), Vec2(1, 1), Vec2(0, 1)};
    hole.outer = false;
    for (int k = 0; k < 64; ++k) {
      const double t = -2 * 3.14159265358979323846 * k / 64;
      hole.uv.push_back(Vec2(0.6, 0.4) + 0.25 * Vec2(std::cos(t), std::sin(t)));
    }
    m.surfaces[2].trims = {outer, hole};
  }
  InterferenceOptions o;
  o.tolerance = 4e-3;
  const InterferenceChecker tree(m, o);
  o.exhaustive = true;
  const InterferenceChecker all(m, o);
  REQUIRE(tree.triangles() == all.triangles());
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(0, 1), sym(-1, 1);
  long collide[4] = {0, 0, 0, 0}, clear[4] = {0, 0, 0, 0};
  long axes_found = 0, axes_none = 0;
  for (int k = 0; k < 600; ++k) {
    const NurbsSurface& s = m.surfaces[static_cast<std::size_t>(k % 3)].surface;
    const double u = s.knots_u().front() + unit(rng) * (s.knots_u().back() - s.knots_u().front());
    const double v = s.knots_v().front() + unit(rng) * (s.knots_v().back() - s.knots_v().front());
    const SurfaceDerivatives d = s.derivatives(u, v);
    if (!(d.normal().norm() > 1e-9)) continue;
    Vec3 n = d.normal().normalized();
    if (k % 2) n = -n;
    const double rho = 0.05 + 0.4 * unit(rng);
    const double depth = o.tolerance * 3 * sym(rng);
    const Vec3 centre = d.s + (rho - depth) * n;
    const Vec3 axis = (n + 0.8 * Vec3(sym(rng), sym(rng), sym(rng))).normalized();
    const bool sphere = tree.sphere_collides(centre, rho);
    CHECK(sphere == all.sphere_collides(centre, rho));
    const bool ball = tree.ball_collides(centre, axis, rho);
    CHECK(ball == all.ball_collides(centre, axis, rho));
    bool holder = ball;
    if (!sphere) {
      holder = tree.holder_collides(centre, axis, rho);
      CHECK(holder == all.holder_collides(centre, axis, rho));
      CHECK(holder == ball);
    }
    const Vec3 tip = d.s + depth * n;
    const Vec3 flat_axis = k % 4 < 2 ? n : axis;
    const bool flat = tree.flat_collides(tip, flat_axis, rho);
    CHECK(flat == all.flat_collides(tip, flat_axis, rho));
    if (k % 5 == 0) {
      // The cone search: the same axis, bit for bit, or none from both.
      const std::optional<Vec3> a = tree.clear_ball_axis(centre, rho, n, axis);
      const std::optional<Vec3> b = all.clear_ball_axis(centre, rho, n, axis);
      REQUIRE(a.has_value() == b.has_value());
      if (a) CHECK(*a == *b);
      ++(a ? axes_found : axes_none);
    }
    const bool got[4] = {sphere, ball, holder && !sphere, flat};
    for (int i = 0; i < 4; ++i) ++(got[i] ? collide : clear)[i];
  }
  for (int i = 0; i < 4; ++i) {
    INFO("solid " << i << ": " << collide[i] << " collide, " << clear[i] << " clear");
    CHECK(collide[i] > 20);
    CHECK(clear[i] > 20);
  }
  CHECK(axes_found > 5);
  CHECK(axes_none > 0);
}

TEST_CASE("Interference: a tool exactly t deep is clear, a hair deeper collides, tree or not",
          "[toolpath][interference]") {
  // The floor z = 0 has exact vertices: a ball centre at rho - t and a flat face at -t
  // touch the shrunk solid's boundary exactly, where the box pruning's rounding margins
  // must not cut off the triangle the exact test decides on.
  const double H = 0.5, rho = 0.125, t = 1.0 / 512;  // binary fractions: exact sums
  InterferenceOptions o;
  o.tolerance = t;
  const InterferenceChecker tree(slot(0.25, H), o);
  o.exhaustive = true;
  const InterferenceChecker all(slot(0.25, H), o);
  const Vec3 up = Vec3::UnitZ();
  for (const double x : {1.0, 1.37, -1.6}) {
    const Vec3 touch(x, 0.3, rho - t), deeper(x, 0.3, std::nextafter(rho - t, 0.0));
    CHECK_FALSE(tree.sphere_collides(touch, rho));
    CHECK_FALSE(all.sphere_collides(touch, rho));
    CHECK(tree.sphere_collides(deeper, rho));
    CHECK(all.sphere_collides(deeper, rho));
    CHECK_FALSE(tree.ball_collides(touch, up, rho));
    CHECK_FALSE(all.ball_collides(touch, up, rho));
    CHECK(tree.ball_collides(deeper, up, rho));
    CHECK(all.ball_collides(deeper, up, rho));
    const Vec3 face(x, 0.3, -t), sunk(x, 0.3, std::nextafter(-t, -1.0));
    CHECK_FALSE(tree.flat_collides(face, up, rho));
    CHECK_FALSE(all.flat_collides(face, up, rho));
    CHECK(tree.flat_collides(sunk, up, rho));
    CHECK(all.flat_collides(sunk, up, rho));
  }
  // Beside the plate's edge at exactly rho - t from it (the holder's side): clear.
  const Vec3 beside(0.25 + rho - t, 0, rho);
  CHECK_FALSE(tree.ball_collides(beside, up, rho));
  CHECK_FALSE(all.ball_collides(beside, up, rho));
  const Vec3 closer(std::nextafter(0.25 + rho - t, 0.0), 0, rho);
  CHECK(tree.ball_collides(closer, up, rho));
  CHECK(all.ball_collides(closer, up, rho));
  // The ball alone is clear there: the holder test answers the same.
  REQUIRE_FALSE(tree.sphere_collides(closer, rho));
  CHECK_FALSE(tree.holder_collides(beside, up, rho));
  CHECK(tree.holder_collides(closer, up, rho));
  // Resting exactly t deep on the floor the ball is clear, and so is its holder.
  CHECK_FALSE(tree.holder_collides(Vec3(1, 0.3, rho - t), up, rho));
}

TEST_CASE("Interference: resolved passes are the same with the hierarchy and without",
          "[toolpath][interference]") {
  // resolve_interference() asks repeated positions once (its memo): the passes and
  // counters must equal those of a checker that tests every triangle every time.
  const double H = 0.5, rho = 0.1, t = 1e-3;
  InterferenceOptions o;
  o.tolerance = t;
  const InterferenceChecker tree(slot(0.7, H), o);
  o.exhaustive = true;
  const InterferenceChecker all(slot(0.7, H), o);
  Pass flat, ball;
  for (Pass* p : {&flat, &ball}) {
    p->surface = 0;
    p->direction = Direction::U;
    p->iso = 0.5;
    for (int k = 0; k <= 38; ++k) {
      const double x = -1.9 + 0.1 * k;
      p->uv.push_back(Vec2((x + 2) / 4, 0.5));
      p->cc.push_back(Vec3(x, 0.05, 0));
      p->cl.push_back({Vec3(x, 0.05, 0), Vec3::UnitZ()});
    }
    p->t0 = p->uv.front().x(), p->t1 = p->uv.back().x();
  }
  flat.tool = ToolKind::Flat;
  flat.reason = PassReason::Convex;
  ball.tool = ToolKind::Ball;
  ball.reason = PassReason::Saddle;
  const Tool ft{ToolKind::Flat, 0.2, 1}, bt{ToolKind::Ball, rho, 2};
  const InterferenceResult a = resolve_interference({flat, ball}, ft, bt, tree);
  const InterferenceResult b = resolve_interference({flat, ball}, ft, bt, all);
  CHECK(a.report.tilted > 0);
  CHECK(a.report.flat_to_ball > 0);
  CHECK(a.report.positions_checked == b.report.positions_checked);
  CHECK(a.report.flat_to_ball == b.report.flat_to_ball);
  CHECK(a.report.tilted == b.report.tilted);
  CHECK(a.report.inaccessible == b.report.inaccessible);
  CHECK(a.report.max_tilt_used == b.report.max_tilt_used);
  REQUIRE(a.passes.size() == b.passes.size());
  for (std::size_t i = 0; i < a.passes.size(); ++i) {
    const Pass &p = a.passes[i], &q = b.passes[i];
    CHECK(p.tool == q.tool);
    REQUIRE(p.cl.size() == q.cl.size());
    for (std::size_t k = 0; k < p.cl.size(); ++k) {
      CHECK(p.cl[k].tip == q.cl[k].tip);
      CHECK(p.cl[k].axis == q.cl[k].axis);
    }
  }
  CHECK(a.inaccessible.size() == b.inaccessible.size());
}

TEST_CASE("Interference: ball passes added across a strip end at a hole in the face",
          "[toolpath][interference]") {
  // Flat passes at y = -0.6, 0 and 0.6 on the floor; a small plate over the origin hands
  // the middle one to the ball end, which adds passes across both strips (step-over 0.1).
  // The face has a hole (a disc of radius 0.08 at (0, 0.25)) between the middle pass and
  // the one above: the added passes that meet it must stop at its edge, not run across.
  const double H = 0.5, rho = 0.1, t = 1e-3, hole = 0.08;
  const Vec2 hole_at(0, 0.25);
  InterferenceOptions o;
  o.tolerance = t;
  const InterferenceChecker ck(slot(0.2, H), o);
  auto in_hole = [&](double x, double y) { return (Vec2(x, y) - hole_at).norm() < hole; };
  const SurfacePointFn floor_point = [&](int surface,
                                         const Vec2& uv) -> std::optional<std::pair<Vec3, Vec3>> {
    const double x = 4 * uv.x() - 2, y = 4 * uv.y() - 2;
    if (surface != 0 || in_hole(x, y)) return std::nullopt;
    return std::make_pair(Vec3(x, y, 0), Vec3::UnitZ());
  };
  std::vector<Pass> passes;
  for (double y : {-0.6, 0.0, 0.6}) passes.push_back(floor_pass(y, -1.9, 1.9, 38, ToolKind::Flat));
  const Tool ft{ToolKind::Flat, 0.2, 1}, bt{ToolKind::Ball, rho, 2};
  const InterferenceResult r = resolve_interference(passes, ft, bt, ck, floor_point, 0.1);
  REQUIRE(r.report.flat_to_ball > 0);
  REQUIRE(r.report.intermediate_passes > 0);
  // Some added pass runs at a height through the hole, on both sides of it.
  long beside_hole = 0;
  for (const Pass& p : r.passes) {
    REQUIRE(p.cc.size() == p.cl.size());
    for (std::size_t k = 0; k + 1 < p.cc.size(); ++k) {
      const Vec3 a = p.cc[k], b = p.cc[k + 1];
      // The move from one CC point to the next stays on the face.
      for (int j = 0; j <= 20; ++j) {
        const Vec3 m = a + (b - a) * (j / 20.0);
        CHECK_FALSE(in_hole(m.x(), m.y()));
      }
    }
    for (const Vec3& c : p.cc)
      beside_hole += std::abs(c.y() - hole_at.y()) < hole && std::abs(c.x()) < 2 * hole;
  }
  CHECK(beside_hole > 0);
}

TEST_CASE("Interference: ball passes added across a strip run up to a slanted trim edge",
          "[toolpath][interference]") {
  // As above, but the face ends at a trim edge slanted across the strip above the middle
  // pass: x > -0.45 + 1.2 y. The flat end's positions are sparse (t large: about 0.18
  // apart), so an added pass whose samples stopped short of the edge would leave up to
  // that much uncut beside it; each must reach the edge within a hundredth of the ball's
  // spacing (0.05). The ball (rho 0.05) is clear of the plate for x < -0.25.
  const double H = 0.5, rho = 0.05, t = 0.02;
  InterferenceOptions o;
  o.tolerance = t;
  const InterferenceChecker ck(slot(0.2, H), o);
  auto edge_x = [](double y) { return -0.45 + 1.2 * y; };
  const SurfacePointFn floor_point = [&](int surface,
                                         const Vec2& uv) -> std::optional<std::pair<Vec3, Vec3>> {
    const double x = 4 * uv.x() - 2, y = 4 * uv.y() - 2;
    if (surface != 0 || x < edge_x(y)) return std::nullopt;
    return std::make_pair(Vec3(x, y, 0), Vec3::UnitZ());
  };
  std::vector<Pass> passes;
  for (double y : {-0.6, 0.0, 0.6})
    passes.push_back(floor_pass(y, std::max(edge_x(y), -1.8), 1.8, 6, ToolKind::Flat));
  const Tool ft{ToolKind::Flat, 0.2, 1}, bt{ToolKind::Ball, rho, 2};
  const InterferenceResult r = resolve_interference(passes, ft, bt, ck, floor_point, 0.05);
  REQUIRE(r.report.intermediate_passes > 0);
  // Per added iso curve whose edge lies where the middle pass went to the ball end (it
  // stays flat up to x = -0.38: y > 0.06) and the ball reaches it (y < 0.16): its CC
  // point nearest the edge, over all its pieces.
  std::map<double, double> nearest;
  for (const Pass& p : r.passes)
    for (const Vec3& c : p.cc) {
      CHECK(c.x() >= edge_x(c.y()) - 1e-12);  // on the face
      const double y = 4 * p.iso - 2;
      if (y > 0.06 && y < 0.16) {
        auto [it, fresh] = nearest.try_emplace(y, 1e300);
        it->second = std::min(it->second, c.x() - edge_x(c.y()));
      }
    }
  CHECK(nearest.size() >= 2);
  for (const auto& [y, d] : nearest) {
    INFO("added pass at y = " << y << ": nearest CC point " << d << " from the edge");
    CHECK(d < 0.01 * rho * 1.01);
  }
}

TEST_CASE("Interference: a position moved across its iso curve is not joined by a colliding move",
          "[toolpath][interference]") {
  // A low plate (z = 0.15, |x| < 0.3, |y| < 0.1) over the middle of three ball passes on
  // the floor (y = -0.6, 0, 0.6): the ball meets it under the plate and from about
  // x = -0.39 on, and (no tilt allowed) is moved 0.2 across its iso curve there, clear of
  // the plate. The
  // straight move from the last position on the curve to the first moved one passes
  // within 0.09 of the plate's edge, closer than the ball's radius 0.1: the pass must
  // end before it instead. Every move of every emitted pass is clear, finely sampled.
  const double rho = 0.1, t = 1e-3;
  Model m;
  m.surfaces.push_back(square(-2, -2, 2, 2, 0, false, "floor"));
  m.surfaces.push_back(square(-0.3, -0.1, 0.3, 0.1, 0.15, true, "plate"));
  InterferenceOptions o;
  o.tolerance = t;
  o.max_tilt = 0;  // no tilting: the ball is either on its curve or moved off it
  const InterferenceChecker ck(m, o);
  const SurfacePointFn floor_point = [](int surface,
                                        const Vec2& uv) -> std::optional<std::pair<Vec3, Vec3>> {
    if (surface != 0) return std::nullopt;
    return std::make_pair(Vec3(4 * uv.x() - 2, 4 * uv.y() - 2, 0), Vec3::UnitZ());
  };
  std::vector<Pass> passes;
  for (double y : {-0.6, 0.0, 0.6}) passes.push_back(floor_pass(y, -0.8, 0.8, 16, ToolKind::Ball));
  const Tool ft{ToolKind::Flat, 0.2, 1}, bt{ToolKind::Ball, rho, 2};
  const InterferenceResult r = resolve_interference(passes, ft, bt, ck, floor_point, 0.1);
  REQUIRE(r.report.shifted > 0);
  long moves = 0;
  for (const Pass& p : r.passes)
    for (std::size_t k = 0; k + 1 < p.cl.size(); ++k) {
      const ClPoint &a = p.cl[k], &b = p.cl[k + 1];
      for (int j = 0; j <= 40; ++j) {
        const double f = j / 40.0;
        const Vec3 tip = (1 - f) * a.tip + f * b.tip;
        const Vec3 axis = ((1 - f) * a.axis + f * b.axis).normalized();
        INFO("move " << k << " of a pass at y = " << 4 * p.iso - 2 << ", from " << a.tip.transpose()
                     << " to " << b.tip.transpose() << ", at " << f);
        CHECK_FALSE(ck.ball_collides(tip + rho * axis, axis, rho));
      }
      ++moves;
    }
  CHECK(moves > 0);
}

TEST_CASE("Interference: a strip whose neighbouring curve lies on the face's edge is completed",
          "[toolpath][interference]") {
  // Flat passes at y = -0.6, 0 and 0.6 on a floor that ends at y = 0.6 (a trim loop along
  // the top pass: evaluation there says off the face, as a point on a loop's edge may).
  // The plate over the origin hands the middle pass to the ball end; the strip up to the
  // top pass must get ball passes too (step-over 0.1), its width taken just short of the
  // edge.
  const double H = 0.5, rho = 0.1, t = 1e-3;
  InterferenceOptions o;
  o.tolerance = t;
  const InterferenceChecker ck(slot(0.2, H), o);
  const SurfacePointFn floor_point = [](int surface,
                                        const Vec2& uv) -> std::optional<std::pair<Vec3, Vec3>> {
    const double x = 4 * uv.x() - 2, y = 4 * uv.y() - 2;
    if (surface != 0 || y >= 0.6) return std::nullopt;
    return std::make_pair(Vec3(x, y, 0), Vec3::UnitZ());
  };
  std::vector<Pass> passes;
  for (double y : {-0.6, 0.0, 0.6}) passes.push_back(floor_pass(y, -1.9, 1.9, 38, ToolKind::Flat));
  const Tool ft{ToolKind::Flat, 0.2, 1}, bt{ToolKind::Ball, rho, 2};
  const InterferenceResult r = resolve_interference(passes, ft, bt, ck, floor_point, 0.1);
  std::set<double> below, above;
  for (const Pass& p : r.passes) {
    const double y = 4 * p.iso - 2;
    if (y > -0.55 && y < -0.05) below.insert(y);
    if (y > 0.05 && y < 0.55) above.insert(y);
  }
  // Six strips of 0.1 each way; each side adds the half next to the middle pass.
  CHECK(below.size() >= 2);
  CHECK(above.size() == below.size());
}

TEST_CASE("Interference: a strip whose two curves both go to the ball end is cut once",
          "[toolpath][interference]") {
  // Three flat passes 0.6 apart under a wide plate: all three go to the ball end over
  // |x| < 1.2, and the strips between them need ball passes every 0.2 (step-over 0.25,
  // 3 parts). Each curve adds those in its half of each strip: every added iso value
  // once, not both added from both sides.
  const double H = 0.5, rho = 0.1, t = 1e-3;
  InterferenceOptions o;
  o.tolerance = t;
  const InterferenceChecker ck(slot(1.0, H), o);
  const SurfacePointFn floor_point = [](int surface,
                                        const Vec2& uv) -> std::optional<std::pair<Vec3, Vec3>> {
    if (surface != 0) return std::nullopt;
    return std::make_pair(Vec3(4 * uv.x() - 2, 4 * uv.y() - 2, 0), Vec3::UnitZ());
  };
  std::vector<Pass> passes;
  for (double y : {-0.6, 0.0, 0.6}) passes.push_back(floor_pass(y, -1.9, 1.9, 38, ToolKind::Flat));
  const Tool ft{ToolKind::Flat, 0.2, 1}, bt{ToolKind::Ball, rho, 2};
  const InterferenceResult r = resolve_interference(passes, ft, bt, ck, floor_point, 0.25);
  REQUIRE(r.report.intermediate_passes > 0);
  // Per iso value strictly inside a strip, how many pieces (cut or cut out) cover x = 0.
  std::map<long, int> at_middle;
  for (const std::vector<Pass>* list : {&r.passes, &r.inaccessible})
    for (const Pass& p : *list) {
      const double y = 4 * p.iso - 2;
      if (std::abs(std::remainder(y, 0.6)) < 1e-9 || p.uv.empty()) continue;
      const double lo = std::min(p.uv.front().x(), p.uv.back().x()),
                   hi = std::max(p.uv.front().x(), p.uv.back().x());
      if (lo <= 0.5 && 0.5 <= hi) ++at_middle[std::lround(y * 1e6)];
    }
  CHECK(at_middle.size() == 4);  // y = -0.4, -0.2, 0.2, 0.4
  for (const auto& [y, n] : at_middle) {
    INFO("iso y = " << y * 1e-6);
    CHECK(n == 1);
  }
}

TEST_CASE("Interference: resolve_interference refuses passes it cannot read",
          "[toolpath][interference]") {
  InterferenceOptions o;
  o.tolerance = 1e-3;
  const InterferenceChecker ck(slot(1.5, 0.5), o);
  Pass p;
  p.surface = 0;
  p.tool = ToolKind::Ball;
  for (int k = 0; k <= 4; ++k) {
    const double x = -1.9 + 0.1 * k;
    p.uv.push_back(Vec2((x + 2) / 4, 0.5));
    p.cc.push_back(Vec3(x, 0, 0));
    p.cl.push_back({Vec3(x, 0, 0), Vec3::UnitZ()});
  }
  const Tool ft{ToolKind::Flat, 0.2, 1}, bt{ToolKind::Ball, 0.1, 2};
  CHECK_NOTHROW(resolve_interference({p}, ft, bt, ck));
  Pass short_uv = p;
  short_uv.uv.pop_back();
  CHECK_THROWS_AS(resolve_interference({short_uv}, ft, bt, ck), ArgumentError);
  Pass long_axis = p;
  long_axis.cl[2].axis = Vec3(0, 0, 1.001);
  CHECK_THROWS_AS(resolve_interference({long_axis}, ft, bt, ck), ArgumentError);
  const Tool no_ball{ToolKind::Ball, 0, 2};
  CHECK_THROWS_AS(resolve_interference({p}, ft, no_ball, ck), ArgumentError);
  CHECK_THROWS_AS(resolve_interference({p}, ft, bt, ck, {}, -1), ArgumentError);
}

TEST_CASE("Interference: a turning axis does not swing the holder through a thin plate",
          "[toolpath][interference]") {
  // A ball of radius 0.2 on the floor at the origin while its axis turns from 30 degrees
  // towards -y to 30 degrees towards +y (the centre stays), and a plate 0.2 x 0.1 across
  // y = -4.42, 10 above the tip where the axis 26.25 degrees towards -y passes: every
  // position the pass's spacing puts on the move (tilts -30, -18, -6, ...) clears it by
  // more than a radius, the holder in between sweeps through it. The check must not
  // emit that move as it is; what it emits, `verify` (its own sweep test) finds clear.
  const double rho = 0.2, pi = 3.14159265358979323846;
  Model m;
  m.surfaces.push_back(square(-2, -2, 2, 2, 0, false, "floor"));
  const double a = 26.25 * pi / 180, y = -10 * std::sin(a), z = 10 * std::cos(a);
  m.surfaces.push_back({"plate",
                        NurbsSurface(1, 1, {0, 0, 1, 1}, {0, 0, 1, 1},
                                     {Vec3(-0.1, y, z - 0.05), Vec3(-0.1, y, z + 0.05),
                                      Vec3(0.1, y, z - 0.05), Vec3(0.1, y, z + 0.05)}),
                        false,
                        {},
                        ""});
  InterferenceOptions o;
  o.tolerance = 1e-3;
  const InterferenceChecker ck(m, o);
  Pass p;
  p.surface = 0;
  p.direction = Direction::U;
  p.iso = 0.5;
  p.tool = ToolKind::Ball;
  p.reason = PassReason::Saddle;
  const Vec3 centre(0, 0, rho);
  for (double deg : {-30.0, 30.0}) {
    const double t = deg * pi / 180;
    const Vec3 axis(0, std::sin(t), std::cos(t));
    p.uv.push_back(Vec2(0.5, 0.5));
    p.cc.push_back(Vec3(0, 0, 0));
    p.cl.push_back({centre - rho * axis, axis});
  }
  p.t0 = p.t1 = 0.5;
  const Tool ft{ToolKind::Flat, rho, 1}, bt{ToolKind::Ball, rho, 2};
  const InterferenceResult r = resolve_interference({p}, ft, bt, ck, {}, 0);
  // Not the one move from -30 to +30 degrees.
  bool unchanged = false;
  for (const Pass& q : r.passes)
    for (std::size_t k = 0; k + 1 < q.cl.size(); ++k)
      unchanged =
          unchanged ||
          (q.cl[k].axis - p.cl[0].axis).norm() + (q.cl[k + 1].axis - p.cl[1].axis).norm() < 1e-9;
  CHECK_FALSE(unchanged);
  ToolpathDescription tp;
  tp.has_ball = true;
  tp.ball = bt;
  tp.scallop = 4 * o.tolerance;
  tp.faces = {0};
  tp.max_tilt = o.max_tilt;
  for (const Pass& q : r.passes) {
    CheckPass c;
    c.surface = 0;
    c.tool = ToolKind::Ball;
    c.cl = q.cl;
    tp.passes.push_back(c);
  }
  REQUIRE_FALSE(tp.passes.empty());
  const ToolpathCheckResult v = check_toolpath(m, tp, {});
  INFO("passes " << r.passes.size() << ", max gouge " << v.max_gouge << " (tolerance "
                 << v.gouge_tolerance << "), sweep positions " << v.sweep_positions);
  CHECK(v.gouging_positions == 0);
}
