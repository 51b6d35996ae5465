#include <regionmill/io/regions_svg.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <vector>

namespace regionmill {

const char* region_colour(RegionLabel l, bool bends_away) {
  switch (l) {
    case RegionLabel::Convex:
      return "#4caf50";
    case RegionLabel::Concave:
      return "#2196f3";
    case RegionLabel::Saddle:
      return "#ff9800";
    case RegionLabel::Developable:
      return bends_away ? "#ba68c8" : "#7b1fa2";
    case RegionLabel::Flat:
      return "#bdbdbd";
    case RegionLabel::Undecided:
      return "#e53935";
  }
  return "#e53935";
}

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

std::string num(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.2f", x);
  return b;
}

}  // namespace

// One document written top to bottom (layout, per surface its pieces, curves and points,
// the legend): split up, its drawing order would be harder to follow.
std::string write_regions_svg(const Model& model, const RegionMap& map,
                              const RegionsSvgOptions& o) {
  const int n = static_cast<int>(model.surfaces.size());
  const int cols = std::max(1, std::min(o.columns, n)), rows = (n + cols - 1) / cols;
  const int pad = 24, head = o.title.empty() ? 0 : 28, legend = 26;
  const int cell = o.panel + pad;
  const int width = cols * cell + pad, height = head + rows * cell + pad + legend;
  std::ostringstream s;
  s << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width << "\" height=\"" << height
    << "\" viewBox=\"0 0 " << width << " " << height << "\" font-family=\"sans-serif\">\n"
    << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  if (!o.title.empty())
    s << "<text x=\"" << pad << "\" y=\"20\" font-size=\"16\">" << esc(o.title) << "</text>\n";
  // Panel transform: u to the right, v up, the whole (u, v) domain in the panel.
  auto origin = [&](int i) {
    return std::make_pair(pad + (i % cols) * cell, head + pad + (i / cols) * cell);
  };
  auto map_pt = [&](int i, const Vec2& p) {
    const NurbsSurface& sf = model.surfaces[static_cast<std::size_t>(i)].surface;
    const double u0 = sf.knots_u().front(), u1 = sf.knots_u().back(), v0 = sf.knots_v().front(),
                 v1 = sf.knots_v().back();
    const auto [x0, y0] = origin(i);
    return std::make_pair(x0 + (p.x() - u0) / (u1 - u0) * o.panel,
                          y0 + o.panel - (p.y() - v0) / (v1 - v0) * o.panel);
  };
  for (int i = 0; i < n; ++i) {
    const auto [x0, y0] = origin(i);
    const std::size_t label = o.file_index.size() == model.surfaces.size()
                                  ? o.file_index[static_cast<std::size_t>(i)]
                                  : static_cast<std::size_t>(i);
    s << "<text x=\"" << x0 << "\" y=\"" << y0 - 6 << "\" font-size=\"11\">" << label << ": "
      << esc(model.surfaces[static_cast<std::size_t>(i)].name) << "</text>\n";
  }
  // Pieces per surface. Pieces smaller than a pixel (the quadtree's cells along the
  // curves; a CAD part has millions) are painted into a per-panel pixel grid instead,
  // each pixel taking the label with the most area there, and emitted as runs of
  // rectangles: the file stays viewable and is exact to the pixel.
  std::vector<std::vector<const RegionPiece*>> by_surface(static_cast<std::size_t>(n));
  for (const RegionPiece& p : map.pieces)
    if (p.surface >= 0 && p.surface < n)
      by_surface[static_cast<std::size_t>(p.surface)].push_back(&p);
  const int px = std::max(1, o.panel);
  for (int i = 0; i < n; ++i) {
    const ModelSurface& ms = model.surfaces[static_cast<std::size_t>(i)];
    const auto [x0, y0] = origin(i);
    // Trimmed faces: the pieces are clipped to the trim loops (outer counter-clockwise,
    // holes clockwise: the nonzero rule), the loops drawn grey.
    std::string loops;
    for (const TrimLoop& l : ms.trims) {
      if (l.uv.size() < 3) continue;
      loops += "M";
      for (const Vec2& q : l.uv) {
        const auto [x, y] = map_pt(i, q);
        loops += num(x) + "," + num(y) + " ";
      }
      loops += "Z ";
    }
    if (!loops.empty())
      s << "<clipPath id=\"trim" << i << "\"><path clip-rule=\"nonzero\" d=\"" << loops
        << "\"/></clipPath>\n";
    // A hairline stroke in the fill colour hides anti-aliasing seams between pieces.
    s << "<g stroke-width=\"0.4\""
      << (loops.empty() ? "" : " clip-path=\"url(#trim" + std::to_string(i) + ")\"") << ">\n";
    std::vector<std::array<double, 6>> grid;  // per pixel: area per label
    for (const RegionPiece* p : by_surface[static_cast<std::size_t>(i)]) {
      double lx = 1e300, ly = 1e300, hx = -1e300, hy = -1e300;
      for (const Vec2& q : p->uv) {
        const auto [x, y] = map_pt(i, q);
        lx = std::min(lx, x), ly = std::min(ly, y), hx = std::max(hx, x), hy = std::max(hy, y);
      }
      if (hx - lx >= 1 || hy - ly >= 1) {
        const char* c = region_colour(p->label, p->bends_away);
        s << "<polygon fill=\"" << c << "\" stroke=\"" << c << "\" points=\"";
        for (const Vec2& q : p->uv) {
          const auto [x, y] = map_pt(i, q);
          s << num(x) << "," << num(y) << " ";
        }
        s << "\"/>\n";
        continue;
      }
      if (grid.empty()) grid.assign(static_cast<std::size_t>(px * px), {0, 0, 0, 0, 0, 0});
      const int gx = std::clamp(static_cast<int>(0.5 * (lx + hx)) - x0, 0, px - 1);
      const int gy = std::clamp(static_cast<int>(0.5 * (ly + hy)) - y0, 0, px - 1);
      grid[static_cast<std::size_t>(gy * px + gx)][static_cast<std::size_t>(p->label)] +=
          std::max((hx - lx) * (hy - ly), 1e-12);
    }
    if (!grid.empty()) {
      for (int gy = 0; gy < px; ++gy) {
        int run = -1, start = 0;
        auto flush = [&](int end) {
          if (run < 0) return;
          const char* c = region_colour(static_cast<RegionLabel>(run), true);
          s << "<rect x=\"" << x0 + start << "\" y=\"" << y0 + gy << "\" width=\"" << end - start
            << "\" height=\"1\" fill=\"" << c
            << "\" stroke=\"none\" shape-rendering=\"crispEdges\"/>\n";
        };
        for (int gx = 0; gx <= px; ++gx) {
          int label = -1;
          if (gx < px) {
            const auto& a = grid[static_cast<std::size_t>(gy * px + gx)];
            double best = 0;
            for (int k = 0; k < 6; ++k)
              if (a[static_cast<std::size_t>(k)] > best)
                best = a[static_cast<std::size_t>(k)], label = k;
          }
          if (label != run) {
            flush(gx);
            run = label;
            start = gx;
          }
        }
      }
    }
    s << "</g>\n";
    if (!loops.empty())
      s << "<path fill=\"none\" stroke=\"#777\" stroke-width=\"0.8\" d=\"" << loops << "\"/>\n";
  }
  for (int i = 0; i < n; ++i) {
    const auto [x0, y0] = origin(i);
    s << "<rect x=\"" << x0 << "\" y=\"" << y0 << "\" width=\"" << o.panel << "\" height=\""
      << o.panel << "\" fill=\"none\" stroke=\"#444\" stroke-width=\"0.5\"/>\n";
  }
  // Parabolic curves, thick, per surface run.
  s << "<g fill=\"none\" stroke=\"black\" stroke-width=\"2.5\" stroke-linejoin=\"round\">\n";
  for (const ParabolicCurve& c : map.curves) {
    // Sign jumps across seams are not zeros of K: dashed, dark red.
    if (c.kind == CurveKind::Discontinuity)
      s << "<g stroke=\"#8b0000\" stroke-dasharray=\"5,3\">\n";
    std::size_t k = 0;
    while (k < c.uv.size()) {
      std::size_t e = k;
      while (e + 1 < c.uv.size() && c.surface[e + 1] == c.surface[k]) ++e;
      if (e > k) {
        s << "<polyline points=\"";
        for (std::size_t i = k; i <= e; ++i) {
          const auto [x, y] = map_pt(c.surface[i], c.uv[i]);
          s << num(x) << "," << num(y) << " ";
        }
        s << "\"/>\n";
      }
      k = e + 1;
    }
    if (c.kind == CurveKind::Discontinuity) s << "</g>\n";
  }
  s << "</g>\n";
  for (const SingularPoint& p : map.singular_points) {
    const auto [x, y] = map_pt(p.surface, p.uv);
    s << "<circle cx=\"" << num(x) << "\" cy=\"" << num(y) << "\" r=\"3.5\" fill=\""
      << (p.kind == SingularKind::Degenerate ? "white" : "#e53935") << "\" stroke=\"black\"/>\n";
  }
  // Legend.
  const char* names[] = {"convex", "concave", "saddle", "developable", "flat", "undecided"};
  const RegionLabel labels[] = {RegionLabel::Convex, RegionLabel::Concave,
                                RegionLabel::Saddle, RegionLabel::Developable,
                                RegionLabel::Flat,   RegionLabel::Undecided};
  const int ly = height - legend + 4;
  for (int k = 0; k < 6; ++k) {
    const int lx = pad + k * 110;
    s << "<rect x=\"" << lx << "\" y=\"" << ly << "\" width=\"14\" height=\"14\" fill=\""
      << region_colour(labels[k], true) << "\"/><text x=\"" << lx + 18 << "\" y=\"" << ly + 12
      << "\" font-size=\"12\">" << names[k] << "</text>\n";
  }
  s << "<line x1=\"" << pad + 660 << "\" y1=\"" << ly + 7 << "\" x2=\"" << pad + 690 << "\" y2=\""
    << ly + 7 << "\" stroke=\"black\" stroke-width=\"2.5\"/><text x=\"" << pad + 696 << "\" y=\""
    << ly + 12 << "\" font-size=\"12\">parabolic (K = 0)</text>\n";
  s << "<line x1=\"" << pad + 820 << "\" y1=\"" << ly + 7 << "\" x2=\"" << pad + 850 << "\" y2=\""
    << ly + 7 << "\" stroke=\"#8b0000\" stroke-width=\"2.5\" stroke-dasharray=\"5,3\"/><text x=\""
    << pad + 856 << "\" y=\"" << ly + 12
    << "\" font-size=\"12\">K changes sign across a seam</text>\n";
  s << "</svg>\n";
  return s.str();
}

}  // namespace regionmill
