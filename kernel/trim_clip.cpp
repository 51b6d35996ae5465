#include <regionmill/kernel/trim_clip.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include <regionmill/kernel/error.h>
#include <regionmill/kernel/number_text.h>
#include <regionmill/kernel/trim_loops.h>

namespace regionmill {

namespace {

double cross(const Vec2& a, const Vec2& b) {
  return a.x() * b.y() - a.y() * b.x();
}

using Polygon = std::vector<Vec2>;  // convex, counter-clockwise

double twice_area(const Polygon& p) {
  double s = 0;
  for (std::size_t k = 1; k + 1 < p.size(); ++k) s += cross(p[k] - p[0], p[k + 1] - p[0]);
  return s;
}

/// Does the segment a-b cross the interior of the convex polygon `p`, with `p`'s
/// vertices strictly on both sides of its line (beyond `eps`)? `s` receives the
/// vertices' signed distances times |b - a|.
bool crosses(const Polygon& p, const Vec2& a, const Vec2& b, double eps, std::vector<double>& s) {
  const Vec2 d = b - a;
  bool plus = false, minus = false;
  s.resize(p.size());
  for (std::size_t k = 0; k < p.size(); ++k) {
    s[k] = cross(d, p[k] - a);
    plus |= s[k] > eps;
    minus |= s[k] < -eps;
  }
  if (!plus || !minus) return false;
  // The line crosses the interior; does the segment? Clip it to p's half-planes
  // (Cyrus-Beck): inside edge (q0, q1) of a counter-clockwise polygon means
  // cross(q1 - q0, x - q0) >= 0.
  double t0 = 0, t1 = 1;
  for (std::size_t k = 0; k < p.size(); ++k) {
    const Vec2& q0 = p[k];
    const Vec2 e = p[(k + 1) % p.size()] - q0;
    const double f0 = cross(e, a - q0), df = cross(e, d);
    if (df == 0) {
      if (f0 < 0) return false;
      continue;
    }
    const double t = -f0 / df;
    if (df > 0)
      t0 = std::max(t0, t);
    else
      t1 = std::min(t1, t);
    if (!(t0 < t1)) return false;
  }
  return t1 - t0 > 1e-12;
}

/// Splits p by the line whose signed values at p's vertices are s (Sutherland-Hodgman
/// for one line, both halves); vertices within eps of the line go to both.
void split(const Polygon& p, const std::vector<double>& s, double eps, Polygon& plus,
           Polygon& minus) {
  plus.clear();
  minus.clear();
  const std::size_t n = p.size();
  auto cls = [&](std::size_t k) { return s[k] > eps ? 1 : (s[k] < -eps ? -1 : 0); };
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t j = (i + 1) % n;
    const int ci = cls(i), cj = cls(j);
    if (ci >= 0) plus.push_back(p[i]);
    if (ci <= 0) minus.push_back(p[i]);
    if (ci * cj < 0) {
      const Vec2 x = p[i] + (p[j] - p[i]) * (s[i] / (s[i] - s[j]));
      plus.push_back(x);
      minus.push_back(x);
    }
  }
}

/// The bounding box of a triangle: low and high corners.
std::pair<Vec2, Vec2> bounds(const UVTriangle& t) {
  return {t[0].cwiseMin(t[1]).cwiseMin(t[2]), t[0].cwiseMax(t[1]).cwiseMax(t[2])};
}

}  // namespace

TrimClipper::TrimClipper(const ModelSurface& surface) : loops_(surface.trims) {
  const NurbsSurface& s = surface.surface;
  u0_ = s.knots_u().front();
  u1_ = s.knots_u().back();
  v0_ = s.knots_v().front();
  v1_ = s.knots_v().back();
  const Vec2 c00(u0_, v0_), c10(u1_, v0_), c11(u1_, v1_), c01(u0_, v1_);
  edges_ = {{c00, c10}, {c10, c11}, {c11, c01}, {c01, c00}};
  for (std::size_t l = 0; l < loops_.size(); ++l) {
    const TrimLoop& loop = loops_[l];
    for (std::size_t k = 0; k < loop.uv.size(); ++k) {
      if (!loop.uv[k].allFinite())
        throw ArgumentError("TrimClipper: point " + std::to_string(k) + " of trim loop " +
                            std::to_string(l) + " is (" + format_double(loop.uv[k].x()) + ", " +
                            format_double(loop.uv[k].y()) + "), not finite");
      edges_.push_back({loop.uv[k], loop.uv[(k + 1) % loop.uv.size()]});
    }
  }
  // Buckets over the parameter rectangle; edges outside it are clamped to the border
  // cells (a triangle is always looked up by its own box, clamped the same way).
  nb_ = std::clamp(static_cast<int>(std::sqrt(static_cast<double>(edges_.size()))), 1, 256);
  buckets_.assign(static_cast<std::size_t>(nb_) * static_cast<std::size_t>(nb_), {});
  for (std::size_t k = 0; k < edges_.size(); ++k) {
    const Edge& e = edges_[k];
    const auto cell = [&](double t, double t0, double t1) {
      if (!(t1 > t0)) return 0;
      return std::clamp(static_cast<int>(std::floor((t - t0) / (t1 - t0) * nb_)), 0, nb_ - 1);
    };
    const int i0 = cell(std::min(e.a.x(), e.b.x()), u0_, u1_);
    const int i1 = cell(std::max(e.a.x(), e.b.x()), u0_, u1_);
    const int j0 = cell(std::min(e.a.y(), e.b.y()), v0_, v1_);
    const int j1 = cell(std::max(e.a.y(), e.b.y()), v0_, v1_);
    for (int i = i0; i <= i1; ++i)
      for (int j = j0; j <= j1; ++j)
        buckets_[static_cast<std::size_t>(i * nb_ + j)].push_back(static_cast<int>(k));
  }
}

std::vector<int> TrimClipper::candidates(const Vec2& lo, const Vec2& hi) const {
  const double ul = lo.x(), uh = hi.x(), vl = lo.y(), vh = hi.y();
  const auto cell = [&](double x, double t0, double t1) {
    if (!(t1 > t0)) return 0;
    return std::clamp(static_cast<int>(std::floor((x - t0) / (t1 - t0) * nb_)), 0, nb_ - 1);
  };
  // One cell of margin: an edge's cells come from rounding the same way, but an edge
  // exactly on a cell border may be filed on either side.
  const int i0 = std::max(0, cell(ul, u0_, u1_) - 1),
            i1 = std::min(nb_ - 1, cell(uh, u0_, u1_) + 1);
  const int j0 = std::max(0, cell(vl, v0_, v1_) - 1),
            j1 = std::min(nb_ - 1, cell(vh, v0_, v1_) + 1);
  std::vector<int> out;
  for (int i = i0; i <= i1; ++i)
    for (int j = j0; j <= j1; ++j) {
      const std::vector<int>& b = buckets_[static_cast<std::size_t>(i * nb_ + j)];
      out.insert(out.end(), b.begin(), b.end());
    }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

bool TrimClipper::inside(const Vec2& p) const {
  if (!(p.x() >= u0_ && p.x() <= u1_ && p.y() >= v0_ && p.y() <= v1_)) return false;
  return loops_.empty() || winding_number(loops_, p) > 0;
}

TrimClipper::Side TrimClipper::side(const UVTriangle& t) const {
  Polygon p{t[0], t[1], t[2]};
  if (twice_area(p) < 0) std::swap(p[1], p[2]);
  const auto [lo, hi] = bounds(t);
  return side_of(p, (t[0] + t[1] + t[2]) / 3, lo, hi);
}

TrimClipper::Side TrimClipper::side(const Vec2& lo, const Vec2& hi) const {
  if (!(lo.x() < hi.x() && lo.y() < hi.y()))
    throw ArgumentError("trim clipper: the rectangle's low corner must be below its high one");
  const Polygon p{lo, {hi.x(), lo.y()}, hi, {lo.x(), hi.y()}};
  return side_of(p, (lo + hi) / 2, lo, hi);
}

TrimClipper::Side TrimClipper::side_of(const Polygon& p, const Vec2& centre, const Vec2& lo,
                                       const Vec2& hi) const {
  double diam = 0;
  for (std::size_t k = 0; k < p.size(); ++k)
    diam = std::max(diam, (p[(k + 1) % p.size()] - p[k]).norm());
  std::vector<double> s;
  for (int k : candidates(lo, hi)) {
    const Edge& e = edges_[static_cast<std::size_t>(k)];
    if (crosses(p, e.a, e.b, 1e-12 * diam * (e.b - e.a).norm(), s)) return Side::crossed;
  }
  return inside(centre) ? Side::inside : Side::outside;
}

std::vector<UVTriangle> TrimClipper::clip(const UVTriangle& t) const {
  Polygon p{t[0], t[1], t[2]};
  const double a2 = twice_area(p);
  if (!(std::abs(a2) > 0)) return {};
  const bool reversed = a2 < 0;
  if (reversed) std::swap(p[1], p[2]);
  const double diam = std::max({(p[1] - p[0]).norm(), (p[2] - p[1]).norm(), (p[0] - p[2]).norm()});
  const double min_area = 1e-24 * diam * diam;
  std::vector<Polygon> pieces{p}, next;
  std::vector<double> s;
  Polygon plus, minus;
  const auto [lo, hi] = bounds(t);
  for (int k : candidates(lo, hi)) {
    const Edge& e = edges_[static_cast<std::size_t>(k)];
    const double eps = 1e-12 * diam * (e.b - e.a).norm();
    next.clear();
    for (Polygon& q : pieces) {
      if (!crosses(q, e.a, e.b, eps, s)) {
        next.push_back(std::move(q));
        continue;
      }
      split(q, s, eps, plus, minus);
      for (Polygon* h : {&plus, &minus})
        if (h->size() >= 3 && twice_area(*h) > min_area) next.push_back(*h);
    }
    pieces.swap(next);
  }
  std::vector<UVTriangle> out;
  for (const Polygon& q : pieces) {
    Vec2 c = Vec2::Zero();
    for (const Vec2& x : q) c += x;
    if (!inside(c / static_cast<double>(q.size()))) continue;
    for (std::size_t k = 1; k + 1 < q.size(); ++k) {
      UVTriangle f{q[0], q[k], q[k + 1]};
      if (!(cross(f[1] - f[0], f[2] - f[0]) > min_area)) continue;
      if (reversed) std::swap(f[1], f[2]);
      out.push_back(f);
    }
  }
  return out;
}

std::vector<UVTriangle> clip_to_trims(const ModelSurface& surface, const UVTriangle& t) {
  return TrimClipper(surface).clip(t);
}

}  // namespace regionmill
