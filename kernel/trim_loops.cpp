#include <regionmill/kernel/trim_loops.h>
#include <regionmill/kernel/trimmed_domain.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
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

namespace {

/// The edge a -> b's part in the winding number around p: the horizontal ray from p
/// towards +u crosses it upwards (+1) or downwards (-1), half-open in v. Zero unless
/// p's v lies in the edge's v range: TrimmedDomain reads only the edges that may.
int crossing(const Vec2& a, const Vec2& b, const Vec2& p) {
  const double side = (b.x() - a.x()) * (p.y() - a.y()) - (p.x() - a.x()) * (b.y() - a.y());
  if (a.y() <= p.y()) {
    if (b.y() > p.y() && side > 0) return 1;  // upward crossing with p on the left
  } else if (b.y() <= p.y() && side < 0) {
    return -1;  // downward crossing with p on the right
  }
  return 0;
}

/// Where the edge a -> b crosses the line x[fixed] = iso, as a running parameter in
/// (lo, hi); false when it does not (an edge on the line does not cross it).
bool line_cut(const Vec2& a, const Vec2& b, int fixed, double iso, double lo, double hi,
              double& x) {
  const int run = 1 - fixed;
  const double da = a[fixed] - iso, db = b[fixed] - iso;
  if ((da < 0 && db < 0) || (da > 0 && db > 0) || da == db) return false;
  const double t = da / (da - db);
  x = a[run] + t * (b[run] - a[run]);
  return x > lo && x < hi;
}

/// The running-parameter interval of the edge a -> b's part inside the band
/// w0 <= x[fixed] <= w1, lo <= x[run] <= hi (Liang-Barsky on s in [0, 1]); false when
/// it is empty or a point. Edges whose fixed range misses [w0, w1] give false: a
/// difference of distinct doubles keeps its sign.
bool band_part(const Vec2& a, const Vec2& b, int fixed, double w0, double w1, double lo, double hi,
               std::pair<double, double>& out) {
  const int run = 1 - fixed;
  double s0 = 0, s1 = 1;
  for (const auto& [axis, l, h] : {std::tuple<int, double, double>{fixed, w0, w1},
                                   std::tuple<int, double, double>{run, lo, hi}}) {
    const double p = a[axis], d = b[axis] - a[axis];
    if (d == 0) {
      if (p < l || p > h) return false;
      continue;
    }
    double x = (l - p) / d, y = (h - p) / d;
    if (x > y) std::swap(x, y);
    s0 = std::max(s0, x);
    s1 = std::min(s1, y);
  }
  if (s0 > s1) return false;
  const double t0 = a[run] + s0 * (b[run] - a[run]), t1 = a[run] + s1 * (b[run] - a[run]);
  const double x = std::max(lo, std::min(t0, t1)), y = std::min(hi, std::max(t0, t1));
  out = {x, y};
  return y > x;
}

}  // namespace

int winding_number(const std::vector<TrimLoop>& loops, const Vec2& p) {
  int w = 0;
  for (const TrimLoop& loop : loops) {
    const std::vector<Vec2>& q = loop.uv;
    const std::size_t n = q.size();
    for (std::size_t k = 0; k < n; ++k) w += crossing(q[k], q[(k + 1) % n], p);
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
  return TrimmedDomain(surface).clip_iso_line(direction, iso, lo, hi);
}

std::vector<std::pair<double, double>> band_shadow(const ModelSurface& surface, Direction direction,
                                                   double w0, double w1, double lo, double hi) {
  if (!(w0 <= w1))
    throw ArgumentError("band_shadow: the band [" + format_double(w0) + ", " + format_double(w1) +
                        "] is not an interval");
  if (surface.trims.empty() || !(lo < hi)) return {{lo, hi}};
  return TrimmedDomain(surface).band_shadow(direction, w0, w1, lo, hi);
}

TrimmedDomain::TrimmedDomain(const ModelSurface& surface) : surface_(&surface) {
  for (std::size_t l = 0; l < surface.trims.size(); ++l) {
    const std::vector<Vec2>& q = surface.trims[l].uv;
    for (std::size_t k = 0; k < q.size(); ++k) {
      if (!q[k].allFinite())
        throw ArgumentError("TrimmedDomain: point " + std::to_string(k) + " of trim loop " +
                            std::to_string(l) + " is (" + format_double(q[k].x()) + ", " +
                            format_double(q[k].y()) + "), not finite");
      edges_.push_back({q[k], q[(k + 1) % q.size()]});
    }
  }
  if (edges_.empty()) return;
  const double edges = static_cast<double>(edges_.size());
  for (int axis = 0; axis < 2; ++axis) {
    Slabs& s = slabs_[axis];
    s.lo = std::numeric_limits<double>::infinity();
    s.hi = -s.lo;
    for (const Edge& e : edges_) {
      s.lo = std::min({s.lo, e.a[axis], e.b[axis]});
      s.hi = std::max({s.hi, e.a[axis], e.b[axis]});
    }
    // About 2 sqrt(edges) cells; fewer where long edges would be listed in too many
    // (the lists stay within 8 entries per edge).
    int n = std::clamp(static_cast<int>(2 * std::sqrt(edges)), 1, 4096);
    s.first.resize(edges_.size());
    std::vector<int> last(edges_.size());
    for (;;) {
      s.n = n;
      s.scale = s.hi > s.lo ? n / (s.hi - s.lo) : 0.0;
      double entries = 0;
      for (std::size_t k = 0; k < edges_.size(); ++k) {
        const Edge& e = edges_[k];
        s.first[k] = s.cell(std::min(e.a[axis], e.b[axis]));
        last[k] = s.cell(std::max(e.a[axis], e.b[axis]));
        entries += last[k] - s.first[k] + 1;
      }
      if (n == 1 || entries <= 8 * edges) break;
      n /= 2;
    }
    // Counting sort of (cell, edge): every cell an edge's range meets lists it.
    std::vector<int> count(static_cast<std::size_t>(n) + 1, 0);
    for (std::size_t k = 0; k < edges_.size(); ++k)
      for (int c = s.first[k]; c <= last[k]; ++c) ++count[static_cast<std::size_t>(c) + 1];
    s.offset.assign(static_cast<std::size_t>(n) + 1, 0);
    for (int c = 0; c < n; ++c)
      s.offset[static_cast<std::size_t>(c) + 1] =
          s.offset[static_cast<std::size_t>(c)] + count[static_cast<std::size_t>(c) + 1];
    s.index.resize(static_cast<std::size_t>(s.offset.back()));
    std::vector<int> fill(s.offset.begin(), s.offset.end() - 1);
    for (std::size_t k = 0; k < edges_.size(); ++k)
      for (int c = s.first[k]; c <= last[k]; ++c)
        s.index[static_cast<std::size_t>(fill[static_cast<std::size_t>(c)]++)] =
            static_cast<int>(k);
  }
}

int TrimmedDomain::Slabs::cell(double w) const {
  // Monotone in w (each operation rounds monotonically): an edge whose range holds w
  // is filed in w's cell.
  return std::clamp(static_cast<int>(std::floor((w - lo) * scale)), 0, n - 1);
}

template <class F>
void TrimmedDomain::edges_over(int axis, double w0, double w1, F&& f) const {
  const Slabs& s = slabs_[axis];
  if (edges_.empty() || !(w1 >= s.lo) || !(w0 <= s.hi)) return;  // no edge's range meets it
  const int c0 = s.cell(std::max(w0, s.lo)), c1 = s.cell(std::min(w1, s.hi));
  for (int c = c0; c <= c1; ++c)
    for (int k = s.offset[static_cast<std::size_t>(c)];
         k < s.offset[static_cast<std::size_t>(c) + 1]; ++k) {
      const int e = s.index[static_cast<std::size_t>(k)];
      // Once per edge: in the first cell of the range that lists it.
      if (c == std::max(s.first[static_cast<std::size_t>(e)], c0))
        f(edges_[static_cast<std::size_t>(e)]);
    }
}

int TrimmedDomain::winding_number(const Vec2& uv) const {
  // Only edges whose v range holds uv's v can cross the ray (crossing() is 0 otherwise).
  int w = 0;
  edges_over(1, uv.y(), uv.y(), [&](const Edge& e) { w += crossing(e.a, e.b, uv); });
  return w;
}

bool TrimmedDomain::contains(const Vec2& uv) const {
  if (!surface_->surface.contains(uv.x(), uv.y())) return false;
  return surface_->trims.empty() || winding_number(uv) > 0;
}

std::vector<std::pair<double, double>> TrimmedDomain::clip_iso_line(Direction direction, double iso,
                                                                    double lo, double hi) const {
  if (surface_->trims.empty() || !(lo < hi)) return {{lo, hi}};
  const int run = direction == Direction::U ? 0 : 1, fixed = 1 - run;
  std::vector<double> cuts{lo, hi};
  // An edge crosses the line only if its fixed-coordinate range holds iso.
  edges_over(fixed, iso, iso, [&](const Edge& e) {
    double x;
    if (line_cut(e.a, e.b, fixed, iso, lo, hi, x)) cuts.push_back(x);
  });
  std::sort(cuts.begin(), cuts.end());
  std::vector<std::pair<double, double>> out;
  for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
    const double a = cuts[k], b = cuts[k + 1];
    if (!(b > a)) continue;
    Vec2 mid;
    mid[run] = 0.5 * (a + b);
    mid[fixed] = iso;
    if (!contains(mid)) continue;
    if (!out.empty() && out.back().second == a)
      out.back().second = b;
    else
      out.emplace_back(a, b);
  }
  return out;
}

std::vector<std::pair<double, double>> TrimmedDomain::band_shadow(Direction direction, double w0,
                                                                  double w1, double lo,
                                                                  double hi) const {
  if (!(w0 <= w1))
    throw ArgumentError("band_shadow: the band [" + format_double(w0) + ", " + format_double(w1) +
                        "] is not an interval");
  if (surface_->trims.empty() || !(lo < hi)) return {{lo, hi}};
  // A point (t, w) of the face in the band: the segment from it to the band's edge at
  // the same t either stays in the face (t is in the edge line's clip) or meets a loop
  // edge inside the band (t is in the shadow of that edge's part in the band).
  std::vector<std::pair<double, double>> parts = clip_iso_line(direction, w0, lo, hi);
  if (w1 > w0)
    for (const auto& p : clip_iso_line(direction, w1, lo, hi)) parts.push_back(p);
  const int fixed = direction == Direction::U ? 1 : 0;
  // Edges whose fixed range misses the band give nothing, but band_part() decides that
  // in rounded arithmetic, which may keep a sliver of an edge missing it by a few ulps
  // of its length: those are read too (a margin of 1e-12 of the loops' extent).
  const double margin = 1e-12 * (slabs_[fixed].hi - slabs_[fixed].lo);
  edges_over(fixed, w0 - margin, w1 + margin, [&](const Edge& e) {
    std::pair<double, double> part;
    if (band_part(e.a, e.b, fixed, w0, w1, lo, hi, part)) parts.push_back(part);
  });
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
