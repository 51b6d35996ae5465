#include <catch2/catch.hpp>
#include <cmath>
#include <stdexcept>

#include <regionmill/toolpath/toolpath_linking.h>
#include "toolpath_fixtures.h"

using namespace regionmill;

namespace {

/// Distance from c to the segment [p, q].
double segment_distance(const Vec3& p, const Vec3& q, const Vec3& c) {
  const Vec3 d = q - p;
  const double l2 = d.squaredNorm();
  const double t = l2 > 0 ? std::clamp((c - p).dot(d) / l2, 0.0, 1.0) : 0.0;
  return (p + t * d - c).norm();
}

double angle(const Vec3& a, const Vec3& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

bool is_linking(MoveKind k) {
  return k == MoveKind::Rapid || k == MoveKind::Retract;
}

}  // namespace

TEST_CASE("linking: rapids and retract ends stay outside the safety sphere", "[linking]") {
  for (bool five : {true, false}) {
    const Toolpath tp = test::sphere_toolpath(five);
    LinkOptions o;
    const std::vector<Move> moves = link_toolpath(tp, o);
    REQUIRE(!moves.empty());
    const double r = tp.safe_radius;
    int rapids = 0;
    for (std::size_t i = 0; i < moves.size(); ++i) {
      const Move& m = moves[i];
      if (is_linking(m.kind)) {
        ++rapids;
        CHECK((m.tip - tp.safe_centre).norm() >= r);
        CHECK(m.feed == 0);
      }
      // Every straight rapid segment (retract end -> rapid, rapid -> rapid) misses the sphere.
      if (m.kind == MoveKind::Rapid && i > 0 && is_linking(moves[i - 1].kind)) {
        CHECK(segment_distance(moves[i - 1].tip, m.tip, tp.safe_centre) >= r);
        CHECK(angle(moves[i - 1].tip - tp.safe_centre, m.tip - tp.safe_centre) <=
              o.rapid_step * (1 + 1e-12));
        CHECK(angle(moves[i - 1].axis, m.axis) <= o.rapid_step * (1 + 1e-12));
      }
    }
    CHECK(rapids > static_cast<int>(2 * tp.passes.size()));
  }
}

TEST_CASE("linking: every CL point is cut once, in order, exactly as given", "[linking]") {
  const Toolpath tp = test::sphere_toolpath(true);
  const std::vector<Move> moves = link_toolpath(tp);
  std::size_t pass = 0, point = 0, targets = 0;
  for (const Move& m : moves) {
    if (m.kind != MoveKind::Plunge && m.kind != MoveKind::Cut) {
      CHECK(m.pass == -1);
      continue;
    }
    REQUIRE(pass < tp.passes.size());
    CHECK(m.pass == static_cast<int>(pass));
    CHECK(m.point == static_cast<int>(point));
    CHECK((m.kind == MoveKind::Plunge) == (point == 0));
    const ClPoint& cl = tp.passes[pass].cl[point];
    CHECK(m.tip == cl.tip);
    CHECK(m.axis == cl.axis);
    CHECK(m.tool_kind == tp.passes[pass].tool);
    ++targets;
    if (++point == tp.passes[pass].cl.size()) point = 0, ++pass;
  }
  CHECK(pass == tp.passes.size());
  std::size_t total = 0;
  for (const Pass& p : tp.passes) total += p.cl.size();
  CHECK(targets == total);
}

TEST_CASE("linking: plunge and retract run along the tool axis", "[linking]") {
  const Toolpath tp = test::sphere_toolpath(true);
  const LinkOptions o;
  const std::vector<Move> moves = link_toolpath(tp, o);
  int plunges = 0, retracts = 0;
  for (std::size_t i = 1; i < moves.size(); ++i) {
    const Move& m = moves[i];
    const Move& prev = moves[i - 1];
    if (m.kind == MoveKind::Plunge) {
      ++plunges;
      // From the entry point on the first axis line, outside the sphere, down the axis.
      CHECK(prev.kind == MoveKind::Rapid);
      CHECK(prev.axis == m.axis);
      const Vec3 d = prev.tip - m.tip;
      CHECK(d.dot(m.axis) > 0);
      CHECK(d.cross(m.axis).norm() <= 1e-12 * d.norm());
      const double feed = m.tool_kind == ToolKind::Flat ? o.feed_flat : o.feed_ball;
      CHECK(m.feed == Approx(feed * o.plunge_ratio));
    }
    if (m.kind == MoveKind::Retract) {
      ++retracts;
      CHECK(prev.kind == MoveKind::Cut);
      CHECK(prev.axis == m.axis);
      const Vec3 d = m.tip - prev.tip;
      CHECK(d.dot(m.axis) > 0);
      CHECK(d.cross(m.axis).norm() <= 1e-12 * d.norm());
    }
    if (m.kind == MoveKind::Cut)
      CHECK(m.feed == (m.tool_kind == ToolKind::Flat ? o.feed_flat : o.feed_ball));
  }
  CHECK(plunges == static_cast<int>(tp.passes.size()));
  CHECK(retracts == static_cast<int>(tp.passes.size()));
}

TEST_CASE("linking: one tool change per tool group, parked on top", "[linking]") {
  Toolpath tp = test::sphere_toolpath(false);
  // flat, flat, flat, ball x4 -> add a flat pass at the end: three groups.
  tp.passes.push_back(test::sphere_pass(ToolKind::Flat, 0.1, 0, 0.3, 5, false, 0));
  const std::vector<Move> moves = link_toolpath(tp);
  std::vector<int> tools;
  for (std::size_t i = 0; i < moves.size(); ++i) {
    const Move& m = moves[i];
    if (m.kind != MoveKind::ToolChange) continue;
    tools.push_back(m.tool);
    REQUIRE(i + 1 < moves.size());
    // The change carries the next position: the top of the safety sphere.
    CHECK(moves[i + 1].kind == MoveKind::Rapid);
    CHECK(m.tip == moves[i + 1].tip);
    CHECK(m.tip.x() == 0);
    CHECK(m.tip.y() == 0);
    CHECK(m.tip.z() > tp.safe_radius);
    if (i > 0) CHECK(moves[i - 1].tip == m.tip);  // the previous group ended there
  }
  CHECK(tools == std::vector<int>{1, 2, 1});
  CHECK(moves.front().kind == MoveKind::ToolChange);
  for (const Move& m : moves) CHECK(m.tool == (m.tool_kind == ToolKind::Flat ? 1 : 2));
  CHECK(moves.back().kind == MoveKind::Rapid);
}

TEST_CASE("linking: without parking, a straight rapid to the first entry", "[linking]") {
  const Toolpath tp = test::sphere_toolpath(true);
  LinkOptions o;
  o.park_on_top = false;
  o.rapid_step = 0.02;
  const std::vector<Move> moves = link_toolpath(tp, o);
  REQUIRE(moves.size() > 3);
  CHECK(moves[0].kind == MoveKind::ToolChange);
  CHECK(moves[1].kind == MoveKind::Rapid);
  CHECK(moves[2].kind == MoveKind::Plunge);
  CHECK(moves.back().kind == MoveKind::Retract);
  for (std::size_t i = 1; i < moves.size(); ++i)
    if (moves[i].kind == MoveKind::Rapid && is_linking(moves[i - 1].kind))
      CHECK(segment_distance(moves[i - 1].tip, moves[i].tip, tp.safe_centre) >= tp.safe_radius);
}

TEST_CASE("linking: antipodal rapids and a one-point pass", "[linking]") {
  Toolpath tp;
  tp.safe_radius = 5;
  Pass a, b;
  a.tool = b.tool = ToolKind::Ball;
  a.cl.push_back({Vec3(1, 0, 0), Vec3::UnitX()});
  b.cl.push_back({Vec3(-1, 0, 0), -Vec3::UnitX()});
  b.cl.push_back({Vec3(-1, 0.5, 0), -Vec3::UnitX()});
  tp.passes = {a, b};
  const std::vector<Move> moves = link_toolpath(tp);
  int rapids_between = 0;
  bool between = false;
  for (std::size_t i = 1; i < moves.size(); ++i) {
    const Move& m = moves[i];
    if (m.kind == MoveKind::Retract && m.pass == -1 && !between)
      between = true;
    else if (between && m.kind == MoveKind::Rapid)
      ++rapids_between;
    else if (m.kind == MoveKind::Plunge && m.pass == 1)
      break;
    if (m.kind == MoveKind::Rapid) {
      CHECK((m.tip - tp.safe_centre).norm() >= tp.safe_radius);
      CHECK(segment_distance(moves[i - 1].tip, m.tip, tp.safe_centre) >= tp.safe_radius);
      CHECK(std::abs(m.axis.norm() - 1) < 1e-12);
    }
  }
  CHECK(rapids_between >= 36);  // half a turn in 5 degree steps
}

TEST_CASE("linking: bad input is refused", "[linking]") {
  Toolpath tp = test::sphere_toolpath(false);
  LinkOptions o;
  o.feed_flat = 0;
  CHECK_THROWS_AS(link_toolpath(tp, o), regionmill::ArgumentError);
  o = {};
  o.plunge_ratio = 1.5;
  CHECK_THROWS_AS(link_toolpath(tp, o), regionmill::ArgumentError);
  o = {};
  o.rapid_step = 0;
  CHECK_THROWS_AS(link_toolpath(tp, o), regionmill::ArgumentError);
  Toolpath bad = tp;
  bad.safe_radius = 0;
  CHECK_THROWS_AS(link_toolpath(bad), regionmill::ArgumentError);
  bad = tp;
  bad.passes[1].cl.clear();
  CHECK_THROWS_AS(link_toolpath(bad), regionmill::ArgumentError);
  bad = tp;
  bad.passes[0].cl[3].axis = Vec3(0, 0, 2);
  CHECK_THROWS_AS(link_toolpath(bad), regionmill::ArgumentError);
  bad = tp;
  bad.passes[0].cl[3].tip.x() = NAN;
  CHECK_THROWS_AS(link_toolpath(bad), regionmill::ArgumentError);
  bad = tp;
  bad.ball.number = bad.flat.number;
  CHECK_THROWS_AS(link_toolpath(bad), regionmill::ArgumentError);
  CHECK(link_toolpath(Toolpath{[] {
          Toolpath t;
          t.safe_radius = 1;
          return t;
        }()})
            .empty());
}
