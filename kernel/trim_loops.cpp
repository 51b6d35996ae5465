#include "kernel/trim_loops.h"

#include <algorithm>

namespace regionmill {

double signed_area(const std::vector<Vec2>& polygon) {
  const std::size_t n = polygon.size();
  if (n < 3) return 0.0;
  // Relative to the first vertex: the cross products then stay small for a loop
  // far from the origin, so the area does not lose digits to cancellation.
  const Vec2 o = polygon[0];
  double twice = 0.0;
  for (std::size_t k = 1; k + 1 < n; ++k) {
    const Vec2 a = polygon[k] - o, b = polygon[k + 1] - o;
    twice += a.x() * b.y() - a.y() * b.x();
  }
  return 0.5 * twice;
}

double trimmed_uv_area(const ModelSurface& surface) {
  if (surface.trims.empty()) {
    const NurbsSurface& s = surface.surface;
    return (s.knots_u().back() - s.knots_u().front()) * (s.knots_v().back() - s.knots_v().front());
  }
  double a = 0.0;
  for (const TrimLoop& loop : surface.trims) a += signed_area(loop.uv);
  return a;
}

int winding_number(const std::vector<TrimLoop>& loops, const Vec2& p) {
  int w = 0;
  for (const TrimLoop& loop : loops) {
    const std::vector<Vec2>& q = loop.uv;
    const std::size_t n = q.size();
    for (std::size_t k = 0; k < n; ++k) {
      const Vec2& a = q[k];
      const Vec2& b = q[(k + 1) % n];
      const double side = (b.x() - a.x()) * (p.y() - a.y()) - (p.x() - a.x()) * (b.y() - a.y());
      if (a.y() <= p.y()) {
        if (b.y() > p.y() && side > 0) ++w;  // upward crossing with p on the left
      } else if (b.y() <= p.y() && side < 0) {
        --w;  // downward crossing with p on the right
      }
    }
  }
  return w;
}

bool inside_trims(const ModelSurface& surface, const Vec2& uv) {
  if (!surface.surface.contains(uv.x(), uv.y())) return false;
  return surface.trims.empty() || winding_number(surface.trims, uv) > 0;
}

}  // namespace regionmill

namespace regionmill {

std::vector<std::pair<double, double>> clip_iso_line(const ModelSurface& surface, char direction,
                                                     double iso, double lo, double hi) {
  if (surface.trims.empty() || !(lo < hi)) return {{lo, hi}};
  const int run = direction == 'u' ? 0 : 1, fixed = 1 - run;
  std::vector<double> cuts{lo, hi};
  for (const TrimLoop& loop : surface.trims) {
    const std::size_t n = loop.uv.size();
    for (std::size_t i = 0; i < n; ++i) {
      const Vec2& a = loop.uv[i];
      const Vec2& b = loop.uv[(i + 1) % n];
      const double da = a[fixed] - iso, db = b[fixed] - iso;
      if ((da < 0 && db < 0) || (da > 0 && db > 0) || da == db) continue;
      const double t = da / (da - db);
      const double x = a[run] + t * (b[run] - a[run]);
      if (x > lo && x < hi) cuts.push_back(x);
    }
  }
  std::sort(cuts.begin(), cuts.end());
  std::vector<std::pair<double, double>> out;
  for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
    const double a = cuts[k], b = cuts[k + 1];
    if (!(b > a)) continue;
    Vec2 mid;
    mid[run] = 0.5 * (a + b);
    mid[fixed] = iso;
    if (!inside_trims(surface, mid)) continue;
    if (!out.empty() && out.back().second == a)
      out.back().second = b;
    else
      out.emplace_back(a, b);
  }
  return out;
}

}  // namespace regionmill
