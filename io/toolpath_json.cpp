#include "io/toolpath_json.h"

#include <nlohmann/json.hpp>

namespace regionmill {
namespace {

using ordered = nlohmann::ordered_json;

ordered vec(const Vec2& v) {
  return ordered::array({v.x(), v.y()});
}
ordered vec(const Vec3& v) {
  return ordered::array({v.x(), v.y(), v.z()});
}

ordered pass_json(const Pass& p, bool with_cl) {
  ordered j;
  j["surface"] = p.surface;
  j["tool"] = to_string(p.tool);
  j["reason"] = to_string(p.reason);
  j["direction"] = std::string(1, p.direction);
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
                        {"direction", std::string(1, t.direction)},
                        {"iso", t.iso},
                        {"range", ordered::array({t.lo, t.hi})}});
  return a;
}

}  // namespace

std::string write_toolpath_json(const MillResult& r, const ToolpathReportInfo& info) {
  const MillOptions& o = info.options;
  const MillSummary& s = r.summary;
  ordered j;
  j["format"] = "regionmill-toolpath";
  j["version"] = 1;
  j["surface_file"] = info.file;
  j["units"] = r.toolpath.units;
  j["flip_normals"] = o.flip_normals;
  j["faces"] = info.faces;
  j["tools"] = ordered{
      {"flat",
       {{"type", "flat"}, {"radius", r.toolpath.flat.radius}, {"number", r.toolpath.flat.number}}},
      {"ball",
       {{"type", "ball"}, {"radius", r.toolpath.ball.radius}, {"number", r.toolpath.ball.number}}}};
  ordered dirs = ordered::array();
  for (char d : r.directions) dirs.push_back(std::string(1, d));
  j["parameters"] =
      ordered{{"scallop", o.scallop},
              {"strategy", to_string(o.strategy)},
              {"gouge_check", to_string(o.gouge_check)},
              {"ball_axis", to_string(o.ball_axis)},
              {"direction", o.direction == 'a' ? "auto" : std::string(1, o.direction)},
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
      {"ratio_to_ball_only", s.ball_only_length > 0 ? total / s.ball_only_length : 0.0},
      {"planned_ratio_to_ball_only",
       s.ball_only_length > 0 ? (s.planned_flat_length + s.planned_ball_length) / s.ball_only_length
                              : 0.0},
      {"time",
       {{"flat", s.flat_time},
        {"ball", s.ball_time},
        {"total", time},
        {"ball_only", s.ball_only_time}}},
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
        {"interference", r.interference.seconds}}}};
  const GougeReport& g = r.gouge;
  j["gouge"] = ordered{
      {"check", to_string(o.gouge_check)},      {"tool_radius", r.toolpath.flat.radius},
      {"parabolic_segments", g.segments},       {"flat_pieces_checked", g.flat_pieces_checked},
      {"length_moved_to_ball", g.length_moved}, {"symbolic_unresolved", g.symbolic_unresolved},
      {"symbolic", intervals(g.symbolic)},      {"aabb", intervals(g.aabb)},
      {"strict", intervals(g.strict)}};
  const InterferenceReport& x = r.interference;
  j["interference"] = ordered{{"enabled", x.enabled},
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

}  // namespace regionmill
