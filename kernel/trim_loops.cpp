#include <regionmill/kernel/trim_loops.h>

#include <algorithm>
#include <tuple>

#include <regionmill/kernel/error.h>
#include <regionmill/kernel/number_text.h>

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

std::vector<std::pair<double, double>> clip_iso_line(const ModelSurface& surface,
                                                     Direction direction, double iso, double lo,
                                                     double hi) {
  if (surface.trims.empty() || !(lo < hi)) return {{lo, hi}};
  const int run = direction == Direction::U ? 0 : 1, fixed = 1 - run;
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

std::vector<std::pair<double, double>> band_shadow(const ModelSurface& surface, Direction direction,
                                                   double w0, double w1, double lo, double hi) {
  if (!(w0 <= w1))
    throw ArgumentError("band_shadow: the band [" + format_double(w0) + ", " + format_double(w1) +
                        "] is not an interval");
  if (surface.trims.empty() || !(lo < hi)) return {{lo, hi}};
  // A point (t, w) of the face in the band: the segment from it to the band's edge at
  // the same t either stays in the face (t is in the edge line's clip) or meets a loop
  // edge inside the band (t is in the shadow of that edge's part in the band).
  std::vector<std::pair<double, double>> parts = clip_iso_line(surface, direction, w0, lo, hi);
  if (w1 > w0)
    for (const auto& p : clip_iso_line(surface, direction, w1, lo, hi)) parts.push_back(p);
  const int run = direction == Direction::U ? 0 : 1, fixed = 1 - run;
  for (const TrimLoop& loop : surface.trims) {
    const std::size_t n = loop.uv.size();
    for (std::size_t i = 0; i < n; ++i) {
      const Vec2& a = loop.uv[i];
      const Vec2& b = loop.uv[(i + 1) % n];
      // The edge's part with w in [w0, w1] and t in [lo, hi] (Liang-Barsky on s in [0, 1]).
      double s0 = 0, s1 = 1;
      bool empty = false;
      for (const auto& [axis, l, h] : {std::tuple<int, double, double>{fixed, w0, w1},
                                       std::tuple<int, double, double>{run, lo, hi}}) {
        const double p = a[axis], d = b[axis] - a[axis];
        if (d == 0) {
          if (p < l || p > h) empty = true;
          continue;
        }
        double x = (l - p) / d, y = (h - p) / d;
        if (x > y) std::swap(x, y);
        s0 = std::max(s0, x);
        s1 = std::min(s1, y);
      }
      if (empty || s0 > s1) continue;
      const double t0 = a[run] + s0 * (b[run] - a[run]), t1 = a[run] + s1 * (b[run] - a[run]);
      const double x = std::max(lo, std::min(t0, t1)), y = std::min(hi, std::max(t0, t1));
      if (y > x) parts.emplace_back(x, y);
    }
  }
  std::sort(parts.begin(), parts.end());
  std::vector<std::pair<double, double>> out;
  for (const auto& [a, b] : parts) {
    if (!out.empty() && a <= out.back().second)
      out.back().second = std::max(out.back().second, b);
    else
      out.emplace_back(a, b);
  }
  return out;
}

}  // namespace regionmill
