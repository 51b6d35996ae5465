#include <regionmill/io/toolpath_svg.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <map>
#include <stdexcept>
#include <string_view>
#include <type_traits>

#include <regionmill/io/number_text.h>
#include <regionmill/io/regions_svg.h>
#include <regionmill/kernel/error.h>

namespace regionmill {

namespace {

std::string esc(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '&')
      o += "&amp;";
    else if (c == '<')
      o += "&lt;";
    else if (c == '>')
      o += "&gt;";
    else if (c == '"')
      o += "&quot;";
    else
      o += c;
  }
  return o;
}

/// Two decimals, the text of std::to_chars(fixed, 2) (printf's %.2f). Most of the file is
/// such numbers: when x * 100 is clearly off a tie, its rounding is that of the exact
/// value and the digits come from an integer; to_chars does the rest (ties, huge values).
char* put_fixed2(char* b, char* e, double x) {
  const double y = std::fabs(x) * 100;
  if (y < 1e9) {  // |y - 100 |x|| <= ulp(y) / 2 < 1e-7
    const double f = std::floor(y);
    if (std::fabs(y - f - 0.5) > 1e-6) {
      const long long r = static_cast<long long>(f) + (y - f > 0.5 ? 1 : 0);
      if (std::signbit(x)) *b++ = '-';  // as to_chars: "-0.00" for small negatives
      b = std::to_chars(b, e, r / 100).ptr;
      const int c = static_cast<int>(r % 100);
      b[0] = '.';
      b[1] = static_cast<char>('0' + c / 10);
      b[2] = static_cast<char>('0' + c % 10);
      return b + 3;
    }
  }
  return std::to_chars(b, e, x, std::chars_format::fixed, 2).ptr;
}

/// A number printed with two decimals.
struct Fixed2 {
  double x;
};

/// The text being built: appends as an ostream would print, without its overhead (the
/// passes are megabytes of numbers).
struct SvgText {
  std::string s;
};

SvgText& operator<<(SvgText& o, std::string_view v) {
  o.s += v;
  return o;
}
template <typename I, typename = std::enable_if_t<std::is_integral_v<I>>>
SvgText& operator<<(SvgText& o, I v) {
  static_assert(!std::is_same_v<I, bool> && !std::is_same_v<I, char>);
  char b[24];
  o.s.append(b, std::to_chars(b, b + sizeof b, v).ptr);
  return o;
}
SvgText& operator<<(SvgText& o, Fixed2 v) {
  char b[400];  // |x| up to 1.8e308
  o.s.append(b, put_fixed2(b, b + sizeof b, v.x));
  return o;
}

/// "x,y " of a point, two decimals each.
void append_point(SvgText& o, double x, double y) {
  char b[800];
  char* p = put_fixed2(b, b + 400, x);
  *p++ = ',';
  p = put_fixed2(p, b + sizeof b - 1, y);
  *p++ = ' ';
  o.s.append(b, p);
}

void check_colour(const std::string& c) {
  if (c.empty() || c.find_first_of("\"'<>&") != std::string::npos)
    throw ArgumentError("toolpath svg: colour '" + c + "' is not plain SVG colour text");
}

/// The box of the (u, v) of a surface's passes, grown a little so that passes on the
/// boundary stay visible; a unit box when there is nothing.
ToolpathSvgPanel panel_from_passes(const Toolpath& tp, int surface) {
  ToolpathSvgPanel p;
  p.surface = surface;
  p.name = "surface " + std::to_string(surface);
  double u0 = INFINITY, u1 = -INFINITY, v0 = INFINITY, v1 = -INFINITY;
  for (const Pass& q : tp.passes)
    if (q.surface == surface)
      for (const Vec2& w : q.uv) {
        u0 = std::min(u0, w.x()), u1 = std::max(u1, w.x());
        v0 = std::min(v0, w.y()), v1 = std::max(v1, w.y());
      }
  if (!(u0 <= u1)) u0 = 0, u1 = 1;
  if (!(v0 <= v1)) v0 = 0, v1 = 1;
  const double du = std::max(u1 - u0, 1e-9) * 0.02, dv = std::max(v1 - v0, 1e-9) * 0.02;
  p.u0 = u0 - du, p.u1 = u1 + du, p.v0 = v0 - dv, p.v1 = v1 + dv;
  return p;
}

}  // namespace

std::vector<ToolpathSvgPanel> toolpath_svg_panels(const Model& model) {
  std::vector<ToolpathSvgPanel> out;
  for (std::size_t i = 0; i < model.surfaces.size(); ++i) {
    const NurbsSurface& s = model.surfaces[i].surface;
    out.push_back({static_cast<int>(i), model.surfaces[i].name, s.knots_u().front(),
                   s.knots_u().back(), s.knots_v().front(), s.knots_v().back()});
  }
  return out;
}

std::vector<ToolpathSvgRegion> toolpath_svg_background(const RegionMap& map) {
  std::vector<ToolpathSvgRegion> out;
  for (const RegionPiece& p : map.pieces)
    out.push_back({p.surface, p.uv, region_colour(p.label, p.bends_away), to_string(p.label)});
  return out;
}

std::string write_toolpath_svg(const Toolpath& tp, const std::vector<ToolpathSvgPanel>& given,
                               const std::vector<ToolpathSvgRegion>& background,
                               const ToolpathSvgOptions& o) {
  if (o.panel <= 0 || o.columns <= 0)
    throw ArgumentError("toolpath svg: panel and columns must be > 0");
  if (!(o.background_opacity >= 0 && o.background_opacity <= 1))
    throw ArgumentError("toolpath svg: background_opacity must lie in [0, 1]");
  check_colour(o.flat_colour);
  check_colour(o.ball_colour);
  for (const ToolpathSvgRegion& r : background) check_colour(r.colour);
  std::vector<ToolpathSvgPanel> panels = given;
  if (panels.empty()) {
    std::vector<int> seen;
    for (const Pass& p : tp.passes)
      if (std::find(seen.begin(), seen.end(), p.surface) == seen.end()) seen.push_back(p.surface);
    std::sort(seen.begin(), seen.end());
    for (int s : seen) panels.push_back(panel_from_passes(tp, s));
  }
  for (const ToolpathSvgPanel& p : panels)
    if (!(p.u1 > p.u0) || !(p.v1 > p.v0) || !std::isfinite(p.u1 - p.u0) ||
        !std::isfinite(p.v1 - p.v0))
      throw ArgumentError("toolpath svg: panel of surface " + std::to_string(p.surface) +
                          " has an empty parameter rectangle");
  std::map<int, std::size_t> panel_of;  // surface -> panel index (the first one)
  for (std::size_t i = 0; i < panels.size(); ++i) panel_of.emplace(panels[i].surface, i);

  const int n = static_cast<int>(panels.size());
  const int cols = std::max(1, std::min(o.columns, n)), rows = std::max(1, (n + cols - 1) / cols);
  const int pad = 24, head = o.title.empty() ? 0 : 28, legend = 26;
  const int cell = o.panel + pad;
  // The legend needs room for the tool entries and the region labels.
  std::vector<std::pair<std::string, std::string>> labels;  // (label, colour), first colour wins
  for (const ToolpathSvgRegion& r : background)
    if (!r.label.empty() && std::none_of(labels.begin(), labels.end(),
                                         [&](const auto& l) { return l.first == r.label; }))
      labels.emplace_back(r.label, r.colour);
  const int legend_width = pad + 2 * 200 + static_cast<int>(labels.size()) * 110;
  const int width = std::max(cols * cell + pad, legend_width),
            height = head + rows * cell + pad + legend;
  SvgText s;
  {
    // Enough for the usual ~14 characters a point: no reallocation on the way.
    std::size_t points = 0;
    for (const Pass& p : tp.passes) points += p.uv.size() + 1;
    for (const ToolpathSvgRegion& r : background) points += r.uv.size();
    s.s.reserve(4096 +
                300 * (panels.size() + labels.size() + tp.passes.size() + background.size()) +
                16 * points);
  }
  s << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width << "\" height=\"" << height
    << "\" viewBox=\"0 0 " << width << " " << height << "\" font-family=\"sans-serif\">\n"
    << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  if (!o.title.empty())
    s << "<text x=\"" << pad << "\" y=\"20\" font-size=\"16\">" << esc(o.title) << "</text>\n";
  auto origin = [&](std::size_t i) {
    const int k = static_cast<int>(i);
    return std::make_pair(pad + (k % cols) * cell, head + pad + (k / cols) * cell);
  };
  auto map_pt = [&](std::size_t i, const Vec2& q) {
    const ToolpathSvgPanel& p = panels[i];
    const auto [x0, y0] = origin(i);
    return std::make_pair(x0 + (q.x() - p.u0) / (p.u1 - p.u0) * o.panel,
                          y0 + o.panel - (q.y() - p.v0) / (p.v1 - p.v0) * o.panel);
  };
  // Each panel clips what it draws to its rectangle.
  s << "<defs>\n";
  for (std::size_t i = 0; i < panels.size(); ++i) {
    const auto [x0, y0] = origin(i);
    s << "<clipPath id=\"panel" << i << "\"><rect x=\"" << x0 << "\" y=\"" << y0 << "\" width=\""
      << o.panel << "\" height=\"" << o.panel << "\"/></clipPath>\n";
  }
  s << "</defs>\n";
  for (std::size_t i = 0; i < panels.size(); ++i) {
    const auto [x0, y0] = origin(i);
    s << "<text x=\"" << x0 << "\" y=\"" << y0 - 6 << "\" font-size=\"11\">" << panels[i].surface
      << ": " << esc(panels[i].name) << "</text>\n";
  }
  if (!background.empty()) {
    s << "<g stroke-width=\"0.4\" opacity=\"" << Fixed2{o.background_opacity} << "\">\n";
    for (const ToolpathSvgRegion& r : background) {
      const auto it = panel_of.find(r.surface);
      if (it == panel_of.end() || r.uv.size() < 3) continue;
      s << "<polygon clip-path=\"url(#panel" << it->second << ")\" fill=\"" << r.colour
        << "\" stroke=\"" << r.colour << "\" points=\"";
      for (const Vec2& q : r.uv) {
        const auto [x, y] = map_pt(it->second, q);
        append_point(s, x, y);
      }
      s << "\"/>\n";
    }
    s << "</g>\n";
  }
  for (std::size_t i = 0; i < panels.size(); ++i) {
    const auto [x0, y0] = origin(i);
    s << "<rect x=\"" << x0 << "\" y=\"" << y0 << "\" width=\"" << o.panel << "\" height=\""
      << o.panel << "\" fill=\"none\" stroke=\"#444\" stroke-width=\"0.5\"/>\n";
  }
  // Passes: one polyline each, flat solid, ball dashed (Figure 7 of the paper).
  s << "<g fill=\"none\" stroke-width=\"1.2\" stroke-linejoin=\"round\" "
       "stroke-linecap=\"round\">\n";
  for (std::size_t k = 0; k < tp.passes.size(); ++k) {
    const Pass& p = tp.passes[k];
    const auto it = panel_of.find(p.surface);
    if (it == panel_of.end() || p.uv.empty()) continue;
    const bool flat = p.tool == ToolKind::Flat;
    s << "<polyline class=\"" << (flat ? "flat" : "ball") << "\" clip-path=\"url(#panel"
      << it->second << ")\" stroke=\"" << (flat ? o.flat_colour : o.ball_colour) << "\""
      << (flat ? "" : " stroke-dasharray=\"4,2.5\"") << " points=\"";
    for (const Vec2& q : p.uv) {
      const auto [x, y] = map_pt(it->second, q);
      append_point(s, x, y);
    }
    // A one-point pass still shows as a dot.
    if (p.uv.size() == 1) {
      const auto [x, y] = map_pt(it->second, p.uv[0]);
      append_point(s, x + 0.5, y);
    }
    s << "\"><title>pass " << k << ": " << to_string(p.tool) << ", " << to_string(p.reason)
      << "</title></polyline>\n";
  }
  s << "</g>\n";
  // Legend: the two tools, then the region labels.
  const int ly = height - legend + 4;
  auto tool_entry = [&](int lx, const Tool& t, const std::string& colour, bool dashed) {
    s << "<line x1=\"" << lx << "\" y1=\"" << ly + 7 << "\" x2=\"" << lx + 30 << "\" y2=\""
      << ly + 7 << "\" stroke=\"" << colour << "\" stroke-width=\"2\""
      << (dashed ? " stroke-dasharray=\"4,2.5\"" : "") << "/><text x=\"" << lx + 36 << "\" y=\""
      << ly + 12 << "\" font-size=\"12\">" << to_string(t.kind) << " end T" << t.number
      << ", r = " << esc(format_double(t.radius)) << " " << esc(tp.units) << "</text>\n";
  };
  tool_entry(pad, tp.flat, o.flat_colour, false);
  tool_entry(pad + 200, tp.ball, o.ball_colour, true);
  for (std::size_t k = 0; k < labels.size(); ++k) {
    const int lx = pad + 400 + static_cast<int>(k) * 110;
    s << "<rect x=\"" << lx << "\" y=\"" << ly << "\" width=\"14\" height=\"14\" fill=\""
      << labels[k].second << "\" opacity=\"" << Fixed2{o.background_opacity} << "\"/><text x=\""
      << lx + 18 << "\" y=\"" << ly + 12 << "\" font-size=\"12\">" << esc(labels[k].first)
      << "</text>\n";
  }
  s << "</svg>\n";
  return std::move(s.s);
}

}  // namespace regionmill
