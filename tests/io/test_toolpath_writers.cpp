#include <catch2/catch.hpp>
#include <charconv>
#include <cmath>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <regionmill/io/apt_writer.h>
#include <regionmill/io/gcode_writer.h>
#include <regionmill/io/number_text.h>
#include <regionmill/io/toolpath_svg.h>
#include <regionmill/toolpath/toolpath_linking.h>
#include "toolpath_fixtures.h"

using namespace regionmill;

namespace {

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream s(text);
  for (std::string l; std::getline(s, l);) out.push_back(l);
  return out;
}

std::vector<double> numbers_after(const std::string& line, std::size_t from) {
  std::vector<double> v;
  std::string rest = line.substr(from);
  std::size_t p = 0;
  while (p <= rest.size()) {
    const std::size_t q = std::min(rest.find(',', p), rest.size());
    const ParsedDouble d = parse_double(rest.substr(p, q - p));
    REQUIRE(d.status == NumberStatus::Ok);
    v.push_back(d.value);
    p = q + 1;
  }
  return v;
}

bool starts_with(const std::string& s, const std::string& p) {
  return s.compare(0, p.size(), p) == 0;
}

std::size_t count(const std::string& s, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
  return n;
}

/// Machine poses of the G0/G1 lines of a program we wrote (modal axis words).
struct ParsedMotion {
  bool rapid;
  MachinePose pose;
  double f;
};
std::vector<ParsedMotion> parse_gcode(const std::string& text) {
  std::vector<ParsedMotion> out;
  std::map<char, double> at;
  int mode = -1;
  double f = 0;
  for (std::string line : lines_of(text)) {
    const std::size_t c = line.find('(');
    if (c != std::string::npos) line = line.substr(0, c);
    std::istringstream s(line);
    bool motion = false;
    for (std::string w; s >> w;) {
      const char letter = w[0];
      const ParsedDouble d = parse_double(w.substr(1));
      REQUIRE(d.status == NumberStatus::Ok);
      if (letter == 'G' && (d.value == 0 || d.value == 1))
        mode = static_cast<int>(d.value);
      else if (std::string("XYZAC").find(letter) != std::string::npos)
        at[letter] = d.value, motion = true;
      else if (letter == 'F')
        f = d.value;
    }
    if (motion) {
      REQUIRE(mode >= 0);
      out.push_back({mode == 0, {at['X'], at['Y'], at['Z'], at['A'], at['C']}, f});
    }
  }
  return out;
}

/// Minimal XML well-formedness: tags balance, attributes are quoted, one root.
bool well_formed(const std::string& x, std::string& why) {
  std::vector<std::string> stack;
  std::size_t p = 0;
  int roots = 0;
  while ((p = x.find('<', p)) != std::string::npos) {
    const std::size_t e = x.find('>', p);
    if (e == std::string::npos) return why = "unterminated tag", false;
    std::string tag = x.substr(p + 1, e - p - 1);
    p = e + 1;
    if (tag[0] == '?' || tag[0] == '!') continue;
    if (count(tag, "\"") % 2 != 0) return why = "odd quotes in <" + tag + ">", false;
    if (tag[0] == '/') {
      if (stack.empty() || stack.back() != tag.substr(1))
        return why = "unbalanced </" + tag + ">", false;
      stack.pop_back();
      continue;
    }
    const std::string name = tag.substr(0, tag.find_first_of(" \n/"));
    if (stack.empty()) ++roots;
    if (tag.back() != '/') stack.push_back(name);
  }
  if (!stack.empty()) return why = "unclosed <" + stack.back() + ">", false;
  if (roots != 1) return why = "not one root", false;
  return true;
}

}  // namespace

TEST_CASE("APT: structure, one CUTTER and LOADTL per tool group, GOTO per move", "[apt]") {
  const Toolpath tp = test::sphere_toolpath(true);
  const std::vector<Move> moves = link_toolpath(tp);
  const std::string apt = write_apt(tp, moves);
  const std::vector<std::string> lines = lines_of(apt);
  REQUIRE(lines.size() > 4);
  CHECK(lines[0] == "PARTNO/REGIONMILL");
  CHECK(lines[1] == "UNITS/MM");
  CHECK(lines[2] == "MULTAX/ON");
  CHECK(lines[lines.size() - 2] == "END");
  CHECK(lines.back() == "FINI");
  std::size_t changes = 0;
  for (const Move& m : moves) changes += m.kind == MoveKind::ToolChange;
  CHECK(changes == 2);
  CHECK(count(apt, "\nCUTTER/") == changes);
  CHECK(count(apt, "\nLOADTL/") == changes);
  CHECK(count(apt, "CUTTER/3,0\nLOADTL/1\n") == 1);    // flat end: diameter 3, corner 0
  CHECK(count(apt, "CUTTER/1,0.5\nLOADTL/2\n") == 1);  // ball end: diameter 1, corner 0.5
  // GOTOs in move order, numbers reading back exactly; RAPID before every rapid.
  std::size_t k = 0;
  bool rapid_next = false;
  double feed = -1;
  for (const std::string& l : lines) {
    if (l == "RAPID") rapid_next = true;
    if (starts_with(l, "FEDRAT/")) feed = numbers_after(l, 7).at(0);
    if (starts_with(l, "LOADTL/")) feed = -1;
    if (!starts_with(l, "GOTO/")) continue;
    while (k < moves.size() && moves[k].kind == MoveKind::ToolChange) ++k;
    REQUIRE(k < moves.size());
    const Move& m = moves[k++];
    const std::vector<double> v = numbers_after(l, 5);
    REQUIRE(v.size() == 6);
    CHECK(Vec3(v[0], v[1], v[2]) == m.tip);
    CHECK(Vec3(v[3], v[4], v[5]) == m.axis);
    const bool rapid = m.kind == MoveKind::Rapid || m.kind == MoveKind::Retract;
    CHECK(rapid_next == rapid);
    if (!rapid) CHECK(feed == m.feed);
    rapid_next = false;
  }
  CHECK(k == moves.size());
  CHECK(count(apt, "PPRINT/PASS ") == tp.passes.size());
}

TEST_CASE("APT: options and refusals", "[apt]") {
  Toolpath tp = test::sphere_toolpath(false);
  const std::vector<Move> moves = link_toolpath(tp);
  AptOptions o;
  o.comments = false;
  o.partno = "TEST PART 7";
  tp.units = "inch";
  const std::string apt = write_apt(tp, moves, o);
  CHECK(starts_with(apt, "PARTNO/TEST PART 7\nUNITS/INCHES\nMULTAX/ON\n"));
  CHECK(count(apt, "PPRINT") == 0);
  tp.units = "furlong";
  CHECK_THROWS_AS(write_apt(tp, moves), regionmill::ArgumentError);
  tp.units = "mm";
  o.partno = "bad\npartno";
  CHECK_THROWS_AS(write_apt(tp, moves, o), regionmill::ArgumentError);
  std::vector<Move> headless(moves.begin() + 1, moves.end());
  CHECK_THROWS_AS(write_apt(tp, headless), regionmill::ArgumentError);
  std::vector<Move> nan_move = moves;
  nan_move.back().tip.y() = std::nan("");
  CHECK_THROWS_AS(write_apt(tp, nan_move), regionmill::ArgumentError);
}

TEST_CASE("ac-table kinematics: both directions, continuity, travel", "[gcode]") {
  AcTableKinematics k;
  k.c_axis = Vec2(12.5, -3);
  k.a_axis = Vec2(4, -20);
  const MachinePose zero;
  for (const Vec3& axis :
       {Vec3(0.3, -0.4, 0.866), Vec3(-1, 0, 0.2), Vec3(0, 1, 1), Vec3(0.01, 0, 1)}) {
    const ClPoint cl{Vec3(3, -7, 11), axis.normalized()};
    const MachinePose m = ac_table_pose(k, cl, zero);
    const ClPoint back = ac_table_part_point(k, m);
    CHECK((back.tip - cl.tip).norm() <= 1e-12 * 20);
    CHECK((back.axis - cl.axis).norm() <= 1e-14);
    // The spindle axis and the tilt agree: cos A = t_z.
    CHECK(std::cos(m.a * M_PI / 180) == Approx(cl.axis.z()).margin(1e-14));
  }
  // Vertical: A = 0 and C stays where it was; at the same place the tip is exact.
  MachinePose prev;
  prev.c = 725;
  const MachinePose v = ac_table_pose(k, {Vec3(1, 2, 3), Vec3::UnitZ()}, prev);
  CHECK(v.a == 0);
  CHECK(v.c == 725);
  CHECK((ac_table_part_point(k, v).tip - Vec3(1, 2, 3)).norm() < 1e-12);
  // C is unwrapped to the nearest turn of the previous value.
  prev = ac_table_pose(k, {Vec3::Zero(), Vec3(0.1, 0.1, 1).normalized()}, prev);
  CHECK(std::abs(prev.c - 725) <= 180);
  // Outside the A travel: refused.
  k.a_min = -30;
  k.a_max = 30;
  CHECK_THROWS_AS(ac_table_pose(k, {Vec3::Zero(), Vec3(1, 0, 0.5).normalized()}, zero),
                  regionmill::ArgumentError);
}

TEST_CASE("G-code ac-table: parse back, inverse kinematics reproduces every CL point", "[gcode]") {
  const Toolpath tp = test::sphere_toolpath(true);
  const std::vector<Move> moves = link_toolpath(tp);
  GcodeOptions o;
  o.kinematics = Kinematics::AcTable;
  o.ac.c_axis = Vec2(2, -1);
  o.ac.a_axis = Vec2(0.5, -30);
  const GcodeProgram prog = generate_gcode(tp, moves, o);
  CHECK(prog.text == write_gcode(tp, moves, o));
  CHECK(starts_with(lines_of(prog.text).at(3), "G21 G90 G93 G17"));
  CHECK(count(prog.text, "T1 M6\nG43 H1\nS10000 M3\n") == 1);
  CHECK(count(prog.text, "T2 M6\nG43 H2\nS10000 M3\n") == 1);
  CHECK(lines_of(prog.text).back() == "M2");
  for (const std::string& l : lines_of(prog.text))  // no exponents, no stray words
    if (l[0] != '(') CHECK(l.find_first_of("eE") == std::string::npos);
  const std::vector<ParsedMotion> parsed = parse_gcode(prog.text);
  REQUIRE(parsed.size() == prog.motions.size());
  const double scale = 1 + tp.safe_radius + 30;
  std::size_t cut_moves = 0;
  for (std::size_t i = 0; i < parsed.size(); ++i) {
    const GcodeMotion& g = prog.motions[i];
    const Move& m = moves[g.move];
    CHECK(parsed[i].rapid == g.rapid);
    CHECK(parsed[i].rapid == (m.kind == MoveKind::Rapid || m.kind == MoveKind::Retract));
    const ClPoint back = ac_table_part_point(o.ac, parsed[i].pose);
    if (!g.inserted) CHECK(g.cl.tip == m.tip);
    if (!g.inserted) CHECK(g.cl.axis == m.axis);
    CHECK((back.tip - g.cl.tip).norm() <= 1e-9 * scale);
    CHECK((back.axis - g.cl.axis).norm() <= 1e-9);
    if (!g.rapid) {
      // Inverse time: F = feed / length of the tip's path over the part.
      const Vec3 prev = moves[g.move - 1].tip;
      const double len = (m.tip - prev).norm();
      if (len > 1e-6) CHECK(parsed[i].f == Approx(m.feed / len).epsilon(1e-9));
      ++cut_moves;
    }
  }
  std::size_t expected = 0;
  for (const Pass& p : tp.passes) expected += p.cl.size();
  CHECK(cut_moves == expected);  // no CL point repeats the previous position here
  // Continuity: within a pass C and A never jump, also over the pole (A changes sign).
  double a_lo = 0, a_hi = 0;
  for (std::size_t i = 1; i < prog.motions.size(); ++i) {
    const GcodeMotion& a = prog.motions[i - 1];
    const GcodeMotion& b = prog.motions[i];
    if (moves[b.move].kind != MoveKind::Cut) continue;
    const int pass = moves[b.move].pass;
    CHECK(std::abs(b.pose.a - a.pose.a) < 10);
    if (pass == 3) CHECK(std::abs(b.pose.c - a.pose.c) < 1e-9);  // exactly over the pole
    if (pass == 3) a_lo = std::min(a_lo, b.pose.a), a_hi = std::max(a_hi, b.pose.a);
  }
  CHECK(a_lo < -20);
  CHECK(a_hi > 20);
}

TEST_CASE("G-code ac-table: rapids interpolated in X Y Z A C stay outside the sphere", "[gcode]") {
  const Toolpath tp = test::sphere_toolpath(true);
  const std::vector<Move> moves = link_toolpath(tp);
  for (const Vec2& pivot : {Vec2(0, 0), Vec2(0.5, -30), Vec2(40, -60)}) {
    GcodeOptions o;
    o.kinematics = Kinematics::AcTable;
    o.ac.c_axis = Vec2(2, -1);
    o.ac.a_axis = pivot;
    const GcodeProgram prog = generate_gcode(tp, moves, o);
    std::size_t inserted = 0, checked = 0;
    for (std::size_t i = 1; i < prog.motions.size(); ++i) {
      const GcodeMotion& a = prog.motions[i - 1];
      const GcodeMotion& b = prog.motions[i];
      inserted += b.inserted;
      const MoveKind before = moves[b.move - 1].kind;
      if (!b.rapid || moves[b.move].kind != MoveKind::Rapid) continue;
      if (!b.inserted && !a.inserted && before != MoveKind::Rapid && before != MoveKind::Retract)
        continue;
      ++checked;
      for (int k = 0; k <= 64; ++k) {
        const double t = k / 64.0;
        const MachinePose& p = a.pose;
        const MachinePose& q = b.pose;
        const MachinePose m{p.x + (q.x - p.x) * t, p.y + (q.y - p.y) * t, p.z + (q.z - p.z) * t,
                            p.a + (q.a - p.a) * t, p.c + (q.c - p.c) * t};
        CHECK((ac_table_part_point(o.ac, m).tip - tp.safe_centre).norm() >=
              tp.safe_radius * (1 - 1e-4));
      }
    }
    CHECK(checked > 40);
    if (pivot.y() != 0) CHECK(inserted > 0);
  }
}

TEST_CASE("G-code xyz: G0/G1 X Y Z only, units, refusals", "[gcode]") {
  Toolpath tp = test::sphere_toolpath(false);
  const std::vector<Move> moves = link_toolpath(tp);
  const GcodeProgram prog = generate_gcode(tp, moves);
  CHECK(prog.text.find(" A") == std::string::npos);
  for (const std::string& l : lines_of(prog.text))
    if (l[0] != '(') CHECK(l.find('C') == std::string::npos);
  CHECK(count(prog.text, "G21 G90 G94 G17 G40 G49 G80\n") == 1);
  const std::vector<ParsedMotion> parsed = parse_gcode(prog.text);
  REQUIRE(parsed.size() == prog.motions.size());
  for (std::size_t i = 0; i < parsed.size(); ++i) {
    const Move& m = moves[prog.motions[i].move];
    CHECK(std::abs(parsed[i].pose.x - m.tip.x()) <= 1e-10);
    CHECK(std::abs(parsed[i].pose.y - m.tip.y()) <= 1e-10);
    CHECK(std::abs(parsed[i].pose.z - m.tip.z()) <= 1e-10);
    if (!parsed[i].rapid) CHECK(parsed[i].f == m.feed);
  }
  tp.units = "inch";
  CHECK(starts_with(lines_of(write_gcode(tp, moves)).at(2), "G20 "));
  tp.units = "parsec";
  CHECK_THROWS_AS(write_gcode(tp, moves), regionmill::ArgumentError);
  tp.units = "mm";
  const Toolpath tilted = test::sphere_toolpath(true);
  CHECK_THROWS_AS(write_gcode(tilted, link_toolpath(tilted)), regionmill::ArgumentError);
  GcodeOptions o;
  o.kinematics = static_cast<Kinematics>(7);  // e.g. from a binding: still refused
  CHECK_THROWS_AS(write_gcode(tp, moves, o), regionmill::ArgumentError);
  o = {};
  o.decimals = 0;
  CHECK_THROWS_AS(write_gcode(tp, moves, o), regionmill::ArgumentError);
  o = {};
  o.ac.a_min = 10;
  o.ac.a_max = -10;
  CHECK_THROWS_AS(write_gcode(tp, moves, o), regionmill::ArgumentError);
}

TEST_CASE("toolpath.svg: points have the digits of to_chars(fixed, 2), ties included", "[svg]") {
  // u = v = j / 1024 - 1/2 over a panel [-1/2, 1/2]^2 of 220 px: exact multiples of 1/256
  // px (the ties .125, .375, ... among them), negative ones too.
  Toolpath tp;
  Pass p;
  p.tool = ToolKind::Flat;
  for (int j = 0; j <= 1024; ++j) p.uv.emplace_back(j / 1024.0 - 0.5, 0.5 - j / 1024.0);
  p.uv.emplace_back(-0.6123456789, 0.61);  // outside the panel: x < 0
  tp.passes.push_back(p);
  const ToolpathSvgPanel panel{0, "s", -0.5, 0.5, -0.5, 0.5};
  const std::string svg = write_toolpath_svg(tp, {panel});
  const std::string key = "<polyline class=\"flat\"";
  const std::size_t at = svg.find("points=\"", svg.find(key));
  REQUIRE(at != std::string::npos);
  std::istringstream points(svg.substr(at + 8, svg.find('"', at + 8) - at - 8));
  auto fixed2 = [](double x) {
    char b[400];
    return std::string(b, std::to_chars(b, b + sizeof b, x, std::chars_format::fixed, 2).ptr);
  };
  const int pad = 24, size = 220;  // the default layout: no title, one panel
  std::size_t k = 0;
  for (std::string xy; points >> xy; ++k) {
    REQUIRE(k < p.uv.size());
    const Vec2& q = p.uv[k];
    const double x = pad + (q.x() - panel.u0) / (panel.u1 - panel.u0) * size,
                 y = pad + size - (q.y() - panel.v0) / (panel.v1 - panel.v0) * size;
    CHECK(xy == fixed2(x) + "," + fixed2(y));
  }
  CHECK(k == p.uv.size());
}

TEST_CASE("toolpath.svg: well-formed, flat solid, ball dashed, background, legend", "[svg]") {
  const Toolpath tp = test::sphere_toolpath(true);
  std::vector<ToolpathSvgRegion> bg = {
      {0, {Vec2(0, 0), Vec2(1, 0), Vec2(1, 0.5)}, "#4caf50", "convex"},
      {0, {Vec2(0, 0.5), Vec2(1, 0.5), Vec2(1, 1)}, "#ff9800", "saddle"},
      {0, {Vec2(0, 0.6), Vec2(1, 0.6), Vec2(1, 1)}, "#ff9800", "saddle"},
      {7, {Vec2(0, 0), Vec2(1, 0), Vec2(1, 1)}, "#ff9800", "saddle"}};
  std::vector<ToolpathSvgPanel> panels = {{0, "sphere <cap> & co", 0, 1, 0, 1}};
  ToolpathSvgOptions o;
  o.title = "toolpath \"test\"";
  const std::string svg = write_toolpath_svg(tp, panels, bg, o);
  std::string why;
  CHECK(well_formed(svg, why));
  INFO(why);
  std::size_t flat = 0, ball = 0;
  for (const Pass& p : tp.passes) (p.tool == ToolKind::Flat ? flat : ball) += 1;
  CHECK(count(svg, "<polyline class=\"flat\"") == flat);
  CHECK(count(svg, "<polyline class=\"ball\"") == ball);
  CHECK(count(svg, "stroke-dasharray") == ball + 1);  // + the legend's ball entry
  CHECK(count(svg, "<polygon") == 3);                 // surface 7 has no panel
  CHECK(count(svg, ">convex</text>") == 1);
  CHECK(count(svg, ">saddle</text>") == 1);
  CHECK(svg.find("sphere &lt;cap&gt; &amp; co") != std::string::npos);
  CHECK(svg.find("flat end T1") != std::string::npos);
  CHECK(svg.find("ball end T2") != std::string::npos);
  // Without panels: one per surface with passes, from the passes' (u, v).
  const std::string plain = write_toolpath_svg(tp);
  CHECK(well_formed(plain, why));
  CHECK(count(plain, "<clipPath") == 1);
  o.columns = 0;
  CHECK_THROWS_AS(write_toolpath_svg(tp, panels, bg, o), regionmill::ArgumentError);
  bg[0].colour = "red\" onload=\"x";
  CHECK_THROWS_AS(write_toolpath_svg(tp, panels, bg), regionmill::ArgumentError);
  panels[0].u1 = 0;
  CHECK_THROWS_AS(write_toolpath_svg(tp, panels), regionmill::ArgumentError);
}
