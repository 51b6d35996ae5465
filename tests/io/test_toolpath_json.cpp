// write_toolpath_json writes the passes straight into the text; these tests hold it to
// the nlohmann DOM + dump(1) it replaced (kept below as the reference), byte for byte.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <regionmill/io/toolpath_json.h>
#include "toolpath_fixtures.h"

using namespace regionmill;

namespace {

// ---- the reference: the DOM writer as it was before the passes were hand-written ----
using ordered = nlohmann::ordered_json;

ordered vec(const Vec2& v) {
  return ordered::array({v.x(), v.y()});
}
ordered vec(const Vec3& v) {
  return ordered::array({v.x(), v.y(), v.z()});
}

/// ToolAreaTotals as report.json writes them; the shares and sample count with `shares`.
ordered areas(const ToolAreaTotals& a, bool shares, long samples) {
  ordered e{{"total", a.total},
            {"flat", a.flat},
            {"ball", a.ball},
            {"unreachable", a.unreachable},
            {"unassigned", a.unassigned},
            {"convex", a.convex},
            {"convex_certified", a.convex_certified},
            {"convex_near_parabolic", a.convex_near_parabolic},
            {"eligible_ball", a.eligible_ball},
            {"eligible_unreachable", a.eligible_unreachable}};
  if (shares) {
    e["flat_share"] = a.total > 0 ? a.flat / a.total : 0.0;
    e["flat_eligible_share"] = a.total > 0 ? a.flat_eligible() / a.total : 0.0;
    e["samples"] = samples;
  }
  return e;
}

ordered pass_json(const Pass& p, bool with_cl) {
  ordered j;
  j["surface"] = p.surface;
  j["tool"] = to_string(p.tool);
  j["reason"] = to_string(p.reason);
  j["direction"] = std::string(1, to_char(p.direction));
  j["iso"] = p.iso;
  j["range"] = ordered::array({p.t0, p.t1});
  ordered uv = ordered::array(), cc = ordered::array(), cl = ordered::array();
  for (std::size_t k = 0; k < p.cc.size(); ++k) {
    uv.push_back(vec(p.uv[k]));
    cc.push_back(vec(p.cc[k]));
    if (with_cl) {
      const ClPoint& c = p.cl[k];
      cl.push_back(
          ordered::array({c.tip.x(), c.tip.y(), c.tip.z(), c.axis.x(), c.axis.y(), c.axis.z()}));
    }
  }
  j["uv"] = std::move(uv);
  j["cc"] = std::move(cc);
  if (with_cl) {
    j["cl"] = std::move(cl);
    j["length"] = p.length();
  }
  return j;
}

ordered intervals(const std::vector<TrimInterval>& v) {
  ordered a = ordered::array();
  for (const TrimInterval& t : v)
    a.push_back(ordered{{"surface", t.surface},
                        {"direction", std::string(1, to_char(t.direction))},
                        {"iso", t.iso},
                        {"range", ordered::array({t.lo, t.hi})}});
  return a;
}

std::string dom_toolpath_json(const MillResult& r, const ToolpathReportInfo& info) {
  const MillOptions& o = info.options;
  const MillSummary& s = r.summary;
  ordered j;
  j["format"] = "regionmill-toolpath";
  j["version"] = 1;
  j["surface_file"] = info.file;
  j["units"] = r.toolpath.units;
  j["flip_normals"] = o.flip_normals;
  j["faces"] = info.faces;
  j["orientation"] = to_string(info.orientation);
  j["tool_sides"] = ordered::array();
  for (std::size_t k = 0; k < info.sides.size(); ++k)
    j["tool_sides"].push_back(
        ordered{{"surface", k < info.faces.size() ? info.faces[k] : k},
                {"flipped", info.sides[k].flip && info.orientation == Orientation::Auto},
                {"basis", to_string(info.sides[k].basis)},
                {"samples", info.sides[k].samples}});
  j["tools"] = ordered{
      {"flat",
       {{"type", "flat"}, {"radius", r.toolpath.flat.radius}, {"number", r.toolpath.flat.number}}},
      {"ball",
       {{"type", "ball"}, {"radius", r.toolpath.ball.radius}, {"number", r.toolpath.ball.number}}}};
  ordered dirs = ordered::array();
  for (Direction d : r.directions) dirs.push_back(std::string(1, to_char(d)));
  j["parameters"] =
      ordered{{"scallop", o.scallop},
              {"strategy", to_string(o.strategy)},
              {"gouge_check", to_string(o.gouge_check)},
              {"ball_axis", to_string(o.ball_axis)},
              {"direction", to_string(o.direction)},
              {"directions", std::move(dirs)},
              {"chordal", r.chordal},
              {"region_tolerance", o.region_tolerance},
              {"flat_stepover_cap", o.flat_stepover_cap},
              {"feed_flat", o.feed_flat},
              {"feed_ball", o.feed_ball},
              {"interference", o.interference},
              {"tool_length", o.tool_length},
              {"max_tilt_degrees", o.max_tilt * 180 / 3.14159265358979323846},
              {"safe_sphere",
               {{"centre", vec(r.toolpath.safe_centre)}, {"radius", r.toolpath.safe_radius}}}};
  ordered passes = ordered::array();
  for (const Pass& p : r.toolpath.passes) passes.push_back(pass_json(p, true));
  j["passes"] = std::move(passes);
  ordered unreachable = ordered::array();
  for (const Pass& p : r.unreachable) unreachable.push_back(pass_json(p, false));
  j["unreachable"] = std::move(unreachable);
  const double total = s.total_length();
  const double time = s.flat_time + s.ball_time;
  j["summary"] = ordered{
      {"passes",
       {{"flat", s.flat_passes}, {"ball", s.ball_passes}, {"unreachable", s.unreachable_passes}}},
      {"iso_curves", s.iso_curves},
      {"ball_only_iso_curves", s.ball_only_iso_curves},
      {"length", {{"flat", s.flat_length}, {"ball", s.ball_length}, {"total", total}}},
      {"ball_only_length", s.ball_only_length},
      {"planned_length",
       {{"flat", s.planned_flat_length},
        {"ball", s.planned_ball_length},
        {"total", s.planned_flat_length + s.planned_ball_length}}},
      {"cc_length",
       {{"emitted", s.cc_length},
        {"ball_only", s.ball_only_cc_length},
        {"unreachable", s.unreachable_cc_length},
        {"ball_only_reached", std::max(0.0, s.ball_only_cc_length - s.unreachable_cc_length)}}},
      {"ratio_to_ball_only",
       s.mostly_unreachable()
           ? ordered(nullptr)
           : ordered(s.ball_only_cc_length - s.unreachable_cc_length > 0
                         ? s.cc_length / (s.ball_only_cc_length - s.unreachable_cc_length)
                         : 0.0)},
      {"planned_ratio_to_ball_only",
       s.mostly_unreachable()
           ? ordered(nullptr)
           : ordered(s.ball_only_length > 0
                         ? (s.planned_flat_length + s.planned_ball_length) / s.ball_only_length
                         : 0.0)},
      {"unreachable_share", s.planned_passes() > 0 ? static_cast<double>(s.unreachable_passes) /
                                                         static_cast<double>(s.planned_passes())
                                                   : 0.0},
      {"time",
       {{"flat", s.flat_time},
        {"ball", s.ball_time},
        {"total", time},
        {"ball_only", s.ball_only_time}}},
      {"area", areas(r.areas.totals, true, r.areas.samples)},
      {"undecided_pieces", s.undecided_pieces},
      {"collapsed_pieces", s.collapsed_pieces},
      {"iso_gap_floor_hits", s.iso_gap_floor_hits},
      {"sampled_curvature_boxes", s.sampled_curvature_boxes},
      {"seconds", s.seconds},
      {"seconds_by_phase",
       {{"region_map", s.seconds_region_map},
        {"iso_curves", s.seconds_iso_curves},
        {"ball_only_length", s.seconds_ball_only},
        {"split", s.seconds_split},
        {"trimming", s.seconds_trimming},
        {"sampling", s.seconds_sampling},
        {"interference", r.interference.seconds},
        {"areas", s.seconds_areas}}}};
  ordered per_surface = ordered::array();
  for (const SurfaceToolAreas& a : r.areas.surfaces) {
    ordered e{{"surface", a.surface}};
    const ordered fields = areas(a.areas, false, 0);
    for (const auto& [k, v] : fields.items()) e[k] = v;
    per_surface.push_back(std::move(e));
  }
  j["surface_areas"] = std::move(per_surface);
  const GougeReport& g = r.gouge;
  j["gouge"] = ordered{
      {"check", to_string(o.gouge_check)},      {"tool_radius", r.toolpath.flat.radius},
      {"parabolic_segments", g.segments},       {"flat_pieces_checked", g.flat_pieces_checked},
      {"length_moved_to_ball", g.length_moved}, {"symbolic_unresolved", g.symbolic_unresolved},
      {"symbolic", intervals(g.symbolic)},      {"aabb", intervals(g.aabb)},
      {"strict", intervals(g.strict)}};
  const InterferenceReport& x = r.interference;
  j["interference"] =
      ordered{{"enabled", x.enabled},
              {"tolerance", x.tolerance},
              {"mesh_chordal", x.mesh_chordal},
              {"mesh_triangles", x.mesh_triangles},
              {"tool_length", x.tool_length},
              {"positions_checked", x.positions_checked},
              {"flat_to_ball", x.flat_to_ball},
              {"tilted", x.tilted},
              {"max_tilt_used_degrees", x.max_tilt_used * 180 / 3.14159265358979323846},
              {"shifted", x.shifted},
              {"intermediate_passes", x.intermediate_passes},
              {"inaccessible", x.inaccessible},
              {"seconds", x.seconds}};
  const CrossCheck& c = r.cross_check;
  j["cross_check"] =
      ordered{{"matched", c.matched},     {"symbolic_only", c.symbolic_only},
              {"aabb_only", c.aabb_only}, {"max_boundary_difference", c.max_boundary_difference},
              {"tolerance", c.tolerance}, {"agree", c.agree}};
  return j.dump(1) + "\n";
}

// ---- synthetic results ----

/// A pass whose numbers are the awkward cases of the float printer.
Pass awkward_pass(bool with_cl) {
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<double> x = {0.0,
                                 -0.0,
                                 1.0,
                                 -1.0,
                                 0.1,
                                 1e-300,
                                 1.5e+20,
                                 5e-324,
                                 1.7976931348623157e308,
                                 -2.5e-5,
                                 1e-4,
                                 123456789012345.0,
                                 1e15,
                                 1e16,
                                 1e17,
                                 0.30000000000000004,
                                 2.0 / 3,
                                 -1e-7,
                                 std::nan(""),
                                 inf,
                                 -inf,
                                 12.0,
                                 100.5};
  Pass p;
  p.surface = 7;
  p.tool = ToolKind::Flat;
  p.reason = PassReason::Convex;
  p.direction = Direction::V;
  p.iso = 0.0;
  p.t0 = 1.0, p.t1 = -0.0;
  for (std::size_t k = 0; k + 5 < x.size(); ++k) {
    p.uv.emplace_back(x[k], x[k + 1]);
    p.cc.emplace_back(x[k + 2], x[k + 3], x[k + 4]);
    if (with_cl) p.cl.push_back({Vec3(x[k + 5], x[k], x[k + 1]), Vec3(0, 0, 1)});
  }
  return p;
}

MillResult sample_result() {
  MillResult r;
  r.toolpath.units = "mm";
  r.toolpath.flat = {ToolKind::Flat, 0.16, 1};
  r.toolpath.ball = {ToolKind::Ball, 0.5, 2};
  for (int k = 0; k < 6; ++k) {
    Pass p = test::sphere_pass(k % 2 ? ToolKind::Ball : ToolKind::Flat, 0.1 + 0.1 * k, 0, 0.25,
                               12 + k, k < 3, 0.5);
    p.surface = k;
    r.toolpath.passes.push_back(std::move(p));
  }
  r.toolpath.passes.push_back(awkward_pass(true));
  Pass one = test::sphere_pass(ToolKind::Ball, 0.5, 0.3, 0.4, 2, true, 0.5);
  one.uv.pop_back(), one.cc.pop_back(), one.cl.pop_back();  // a single point
  r.toolpath.passes.push_back(one);
  r.toolpath.passes.push_back(Pass{});  // no points at all: "uv": [] ...
  r.toolpath.safe_centre = Vec3(1, -2, 0.5);
  r.toolpath.safe_radius = 42.25;
  r.unreachable.push_back(awkward_pass(false));
  r.unreachable.back().cl.clear();
  r.unreachable.push_back(Pass{});
  r.directions = {Direction::U, Direction::V};
  r.chordal = 8e-4;
  r.summary.flat_length = 1.5;
  r.summary.seconds = 0.125;
  r.summary.ball_only_length = 4.25;
  r.summary.cc_length = 3.125;
  r.summary.ball_only_cc_length = 4.0;
  r.summary.unreachable_cc_length = 0.75;
  r.gouge.symbolic.push_back({3, Direction::U, 0.5, 0.25, 0.75});
  for (int k = 0; k < 2; ++k) {
    SurfaceToolAreas a;
    a.surface = 3 * k + 1;
    a.areas = {2.5 + k, 1.25, 0.75, 0.5, 1e-300, 1.0 / 3, 0.375, 0.125, 0.0625, 1.0 / 7};
    r.areas.surfaces.push_back(a);
    r.areas.totals += a.areas;
  }
  r.areas.samples = 1234;
  return r;
}

ToolpathReportInfo sample_info() {
  ToolpathReportInfo info;
  info.file = "parts/\"odd\" name\n\u00e9.bpt";
  info.faces = {0, 1, 2, 3, 4, 5, 7};
  info.options.scallop = 0.008;
  info.options.tool_radius = 0.16;
  info.orientation = Orientation::Auto;
  for (std::size_t k = 0; k < info.faces.size(); ++k) {
    ToolSide t;
    t.flip = k % 3 == 1;
    t.basis = t.flip ? ToolSideBasis::Enclosed : ToolSideBasis::Reachable;
    t.samples = static_cast<int>(k);
    info.sides.push_back(t);
  }
  return info;
}

}  // namespace

TEST_CASE("toolpath json: the passes are written as the DOM dump(1) wrote them",
          "[io][toolpath_json]") {
  const MillResult r = sample_result();
  const ToolpathReportInfo info = sample_info();
  const std::string text = write_toolpath_json(r, info), reference = dom_toolpath_json(r, info);
  CHECK(text == reference);
  for (const char* number : {"\n     -0.0,\n", "\n     1e-300,\n", "\n     1.5e+20,\n",
                             "\n     1.0,\n", "\n     5e-324,\n", "\n     null,\n"})
    CHECK(text.find(number) != std::string::npos);
  const nlohmann::json j = nlohmann::json::parse(text);
  CHECK(j == nlohmann::json::parse(reference));
  REQUIRE(j["passes"].size() == r.toolpath.passes.size());
  CHECK(j["passes"][6]["uv"][0][1].is_number_float());  // -0.0 stays a double
  CHECK(j["passes"][6]["cc"][14][2].is_null());         // NaN: null, as dump() writes it
  CHECK(j["passes"][8]["uv"] == nlohmann::json::array());
  CHECK(j["unreachable"].size() == 2);
  CHECK(!j["unreachable"][0].contains("cl"));
  // Tool sides by file index: faces[1] = 1 and faces[4] = 4 flipped.
  REQUIRE(j["tool_sides"].size() == 7);
  CHECK(j["tool_sides"][4]["surface"] == 4);
  CHECK(j["tool_sides"][4]["flipped"] == true);
  CHECK(j["tool_sides"][6]["surface"] == 7);
  CHECK(j["tool_sides"][6]["flipped"] == false);
  CHECK(j["tool_sides"][6]["basis"] == "reachable");
}

TEST_CASE("toolpath json: no passes and no unreachable pieces", "[io][toolpath_json]") {
  const MillResult r;
  const ToolpathReportInfo info = sample_info();
  const std::string text = write_toolpath_json(r, info);
  CHECK(text == dom_toolpath_json(r, info));
  CHECK(text.find("\n \"passes\": [],\n") != std::string::npos);
  CHECK(text.find("\n \"unreachable\": [],\n") != std::string::npos);
}

TEST_CASE("toolpath json: a mostly unreachable plan has no ratio to ball-only",
          "[io][toolpath_json]") {
  MillResult r;
  r.summary.ball_passes = 3;
  r.summary.unreachable_passes = 4;
  r.summary.ball_length = 10;
  r.summary.ball_only_length = 100;
  r.summary.cc_length = 9;
  r.summary.ball_only_cc_length = 100;
  r.summary.unreachable_cc_length = 40;
  const nlohmann::json j = nlohmann::json::parse(write_toolpath_json(r, sample_info()));
  CHECK(j["summary"]["ratio_to_ball_only"].is_null());
  CHECK(j["summary"]["planned_ratio_to_ball_only"].is_null());
  CHECK(j["summary"]["unreachable_share"] == Approx(4.0 / 7));
  r.summary.ball_passes = 5;  // 4 of 9: many, not most
  CHECK(r.summary.many_unreachable());
  const nlohmann::json k = nlohmann::json::parse(write_toolpath_json(r, sample_info()));
  // CC lengths over the area reached: 9 / (100 - 40).
  CHECK(k["summary"]["ratio_to_ball_only"] == Approx(0.15));
}
