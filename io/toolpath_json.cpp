#include <regionmill/io/toolpath_json.h>

#include <nlohmann/json.hpp>

#include <charconv>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string_view>

namespace regionmill {
namespace {

using ordered = nlohmann::ordered_json;

ordered vec(const Vec3& v) {
  return ordered::array({v.x(), v.y(), v.z()});
}

// The passes are most of the document (megabytes of numbers): building them as a
// DOM and dumping it was most of its time. They are written here straight into the
// text, in exactly the layout of nlohmann's dump(1): one element a line, one space of
// indent per level, "key": value, [] for an empty array.

/// Writes x as nlohmann's serializer does: its Grisu2 text ("1.0" for integral values,
/// "-0.0", "1e-300", "1.5e+20"), null for NaN and infinity. Needs 64 chars at p.
char* put_number(char* p, double x) {
  if (!std::isfinite(x)) {
    std::memcpy(p, "null", 4);
    return p + 4;
  }
  return nlohmann::detail::to_chars(p, p + 64, x);
}

char* put(char* p, std::string_view s) {
  std::memcpy(p, s.data(), s.size());
  return p + s.size();
}

/// A JSON string as dump() writes it: plain text as is, anything else through nlohmann
/// (its escapes, and its exception for invalid UTF-8).
void append_string(std::string& out, std::string_view s) {
  for (const char c : s)
    if (c < 0x20 || c > 0x7e || c == '"' || c == '\\') {
      out += ordered(std::string(s)).dump();
      return;
    }
  out += '"';
  out += s;
  out += '"';
}

void append_int(std::string& out, long long v) {
  char b[24];
  const std::to_chars_result r = std::to_chars(b, b + sizeof b, v);
  out.append(b, r.ptr);
}

/// One element of a point array at depth 4 (its numbers at depth 5), without a comma.
template <typename... D>
void append_point(std::string& out, D... x) {
  constexpr std::size_t n = sizeof...(D);
  char b[16 + n * 80];
  char* p = put(b, "    [\n");
  std::size_t k = 0;
  for (const double v : {static_cast<double>(x)...}) {
    p = put(p, "     ");
    p = put_number(p, v);
    p = put(p, ++k < n ? ",\n" : "\n");
  }
  p = put(p, "    ]");
  out.append(b, p);
}

/// The array of a pass's points (at depth 3): `point(k)` appends element k.
template <typename F>
void append_points(std::string& out, std::size_t n, F&& point) {
  if (n == 0) {
    out += "[]";
    return;
  }
  out += "[\n";
  for (std::size_t k = 0; k < n; ++k) {
    if (k > 0) out += ",\n";
    point(k);
  }
  out += "\n   ]";
}

/// One pass, an element of a top-level array (at depth 2); the same members, in the same
/// order, as the DOM this replaced.
void append_pass(std::string& out, const Pass& p, bool with_cl) {
  out += "{\n   \"surface\": ";
  append_int(out, p.surface);
  out += ",\n   \"tool\": ";
  append_string(out, to_string(p.tool));
  out += ",\n   \"reason\": ";
  append_string(out, to_string(p.reason));
  out += ",\n   \"direction\": ";
  const char direction = to_char(p.direction);
  append_string(out, std::string_view(&direction, 1));
  {
    char b[256];
    char* q = put(b, ",\n   \"iso\": ");
    q = put_number(q, p.iso);
    q = put(q, ",\n   \"range\": [\n    ");
    q = put_number(q, p.t0);
    q = put(q, ",\n    ");
    q = put_number(q, p.t1);
    q = put(q, "\n   ],\n   \"uv\": ");
    out.append(b, q);
  }
  const std::size_t n = p.cc.size();  // uv and cl have as many points
  append_points(out, n, [&](std::size_t k) { append_point(out, p.uv[k].x(), p.uv[k].y()); });
  out += ",\n   \"cc\": ";
  append_points(out, n,
                [&](std::size_t k) { append_point(out, p.cc[k].x(), p.cc[k].y(), p.cc[k].z()); });
  if (with_cl) {
    out += ",\n   \"cl\": ";
    append_points(out, n, [&](std::size_t k) {
      const ClPoint& c = p.cl[k];
      append_point(out, c.tip.x(), c.tip.y(), c.tip.z(), c.axis.x(), c.axis.y(), c.axis.z());
    });
    char b[96];
    char* q = put(b, ",\n   \"length\": ");
    q = put_number(q, p.length());
    out.append(b, q);
  }
  out += "\n  }";
}

/// A top-level array of passes (at depth 1).
void append_passes(std::string& out, const std::vector<Pass>& passes, bool with_cl) {
  if (passes.empty()) {
    out += "[]";
    return;
  }
  out += "[\n";
  for (std::size_t i = 0; i < passes.size(); ++i) {
    out += i > 0 ? ",\n  " : "  ";
    append_pass(out, passes[i], with_cl);
  }
  out += "\n ]";
}

/// An upper bound on the text of the passes, so that it is written without reallocating:
/// at most 24 characters a number (Grisu2's 17 digits, sign, point, exponent), its indent
/// and ",\n"; a few bracket lines a point; the members of a pass.
std::size_t passes_capacity(const std::vector<Pass>& passes, bool with_cl) {
  std::size_t n = 0;
  for (const Pass& p : passes) {
    const std::size_t pts = p.cc.size();
    n += 512 + pts * ((with_cl ? 11 : 5) * 32 + (with_cl ? 3 : 2) * 16);
  }
  return n;
}

/// The position of `"key": "@"` in the dump of the document: a top-level member (its
/// key at one space of indent, after a newline, which no string value can contain).
std::size_t placeholder(const std::string& dom, const char* key) {
  const std::string mark = std::string("\n \"") + key + "\": \"@\"";
  const std::size_t at = dom.find(mark);
  if (at == std::string::npos) throw std::logic_error("toolpath json: no placeholder");
  return at + mark.size() - 3;  // the opening quote of "@"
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

/// The areas of ToolAreaTotals as members of `e`.
void put_areas(ordered& e, const ToolAreaTotals& a) {
  e["total"] = a.total;
  e["flat"] = a.flat;
  e["ball"] = a.ball;
  e["unreachable"] = a.unreachable;
  e["unassigned"] = a.unassigned;
  e["convex"] = a.convex;
  e["convex_certified"] = a.convex_certified;
  e["convex_near_parabolic"] = a.convex_near_parabolic;
  e["eligible_ball"] = a.eligible_ball;
  e["eligible_unreachable"] = a.eligible_unreachable;
}

}  // namespace

// report.json field by field, in the order docs/toolpath-report.md describes it.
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
  j["orientation"] = to_string(info.orientation);
  ordered sides = ordered::array();
  for (std::size_t k = 0; k < info.sides.size(); ++k) {
    const ToolSide& t = info.sides[k];
    sides.push_back(ordered{{"surface", k < info.faces.size() ? info.faces[k] : k},
                            {"flipped", t.flip && info.orientation == Orientation::Auto},
                            {"basis", to_string(t.basis)},
                            {"samples", t.samples}});
  }
  j["tool_sides"] = std::move(sides);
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
  // Placeholders: the passes are written into the dump below.
  j["passes"] = "@";
  j["unreachable"] = "@";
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
        {"ball_only_reached", s.accessible_ball_only_cc_length()}}},
      // null when most planned passes are unreachable: no result to compare.
      {"ratio_to_ball_only",
       s.mostly_unreachable() ? ordered(nullptr) : ordered(s.ratio_to_ball_only())},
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
      {"area", "@"},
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
  ordered area = ordered::object();
  put_areas(area, r.areas.totals);
  area["flat_share"] = r.areas.share(r.areas.totals.flat);
  area["flat_eligible_share"] = r.areas.share(r.areas.totals.flat_eligible());
  area["samples"] = r.areas.samples;
  j["summary"]["area"] = std::move(area);
  ordered per_surface = ordered::array();
  for (const SurfaceToolAreas& a : r.areas.surfaces) {
    ordered e = ordered::object();
    e["surface"] = a.surface;
    put_areas(e, a.areas);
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
  const std::string dom = j.dump(1);
  const std::size_t at_passes = placeholder(dom, "passes"),
                    at_unreachable = placeholder(dom, "unreachable");
  std::string out;
  out.reserve(dom.size() + passes_capacity(r.toolpath.passes, true) +
              passes_capacity(r.unreachable, false) + 1);
  out.append(dom, 0, at_passes);
  append_passes(out, r.toolpath.passes, true);
  out.append(dom, at_passes + 3, at_unreachable - (at_passes + 3));
  append_passes(out, r.unreachable, false);
  out.append(dom, at_unreachable + 3, std::string::npos);
  out += '\n';
  return out;
}

}  // namespace regionmill
