#include <regionmill/gouge/gouge_cross_check.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <regionmill/gouge/gouge_classifier.h>
#include <regionmill/gouge/parabolic_proximity.h>
#include <regionmill/kernel/distance.h>
#include <regionmill/kernel/error.h>
#include <regionmill/kernel/number_text.h>

namespace regionmill {
namespace {

// Strictly inside a convex polygon (counter-clockwise), by a margin relative to its size.
bool strictly_inside(const std::vector<Vec2>& poly, const Vec2& p) {
  double size = 0;
  for (const Vec2& q : poly) size = std::max(size, (q - poly[0]).norm());
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Vec2 e = poly[(i + 1) % poly.size()] - poly[i], w = p - poly[i];
    if (e.x() * w.y() - e.y() * w.x() <= 1e-9 * size * e.norm()) return false;
  }
  return true;
}

using Segments = std::vector<std::array<Vec3, 2>>;

double point_segment(const Vec3& p, const std::array<Vec3, 2>& s) {
  return point_segment_distance(p, s[0], s[1]);
}

double distance_to(const Vec3& p, const Segments& segs) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& s : segs) best = std::min(best, point_segment(p, s));
  return best;
}

double one_sided(const Segments& from, const Segments& to) {
  double worst = 0;
  if (to.empty()) return from.empty() ? 0 : std::numeric_limits<double>::infinity();
  for (const auto& s : from)
    for (const Vec3& p : {s[0], Vec3(0.5 * (s[0] + s[1])), s[1]})
      worst = std::max(worst, distance_to(p, to));
  return worst;
}

Segments symbolic_segments(const RegionMap& map) {
  Segments out;
  for (const ParabolicCurve& c : map.curves) {
    const std::size_t n = c.xyz.size();
    for (std::size_t i = 0; i + 1 < n; ++i) out.push_back({c.xyz[i], c.xyz[i + 1]});
    if (c.closed && n > 2) out.push_back({c.xyz[n - 1], c.xyz[0]});
  }
  return out;
}

// Largest distance from the polylines `from` (vertices and `samples` points per
// segment) to the segments `to`; brute force, fine for the few thousand segments of a
// model's parabolic set.
double one_sided_sampled(const Segments& from, const Segments& to, int samples) {
  if (from.empty()) return 0;
  if (to.empty()) return std::numeric_limits<double>::infinity();
  double worst = 0;
  for (const auto& s : from)
    for (int k = 0; k <= samples; ++k) {
      const double t = static_cast<double>(k) / samples;
      worst = std::max(worst, distance_to(Vec3((1 - t) * s[0] + t * s[1]), to));
    }
  return worst;
}

void append_curve(Segments& out, const std::vector<Vec3>& x, bool closed) {
  for (std::size_t i = 0; i + 1 < x.size(); ++i) out.push_back({x[i], x[i + 1]});
  if (closed && x.size() > 2) out.push_back({x.back(), x.front()});
}

}  // namespace

ParabolicHausdorff parabolic_hausdorff(const TaggedMesh& mesh, const RegionMap& map, int samples) {
  if (samples < 1) throw ArgumentError("parabolic_hausdorff: samples must be >= 1");
  ParabolicHausdorff out;
  const Segments ms = parabolic_segments(mesh), all = symbolic_segments(map);
  Segments zero, jumps;
  for (const ParabolicCurve& c : map.curves) {
    if (c.kind == CurveKind::Discontinuity) {
      ++out.discontinuity_curves;
      out.discontinuity_length += c.length;
      append_curve(jumps, c.xyz, c.closed);
    } else {
      append_curve(zero, c.xyz, c.closed);
    }
  }
  out.mesh_to_symbolic = one_sided_sampled(ms, all, samples);
  out.symbolic_to_mesh = one_sided_sampled(zero, ms, samples);
  out.discontinuity_to_mesh = one_sided_sampled(jumps, ms, samples);
  return out;
}

GougeCrossCheck cross_check_gouge(const TaggedMesh& mesh, const RegionMap& map,
                                  const std::vector<Vec3>& points, double r) {
  if (!(r > 0) || !std::isfinite(r))
    throw ArgumentError("cross_check_gouge: r must be a finite number > 0 (it is " +
                        format_double(r) + ")");
  GougeCrossCheck out;
  out.radius = r;
  const Segments ms = parabolic_segments(mesh), ss = symbolic_segments(map);
  out.mesh_to_symbolic = one_sided(ms, ss);
  out.symbolic_to_mesh = one_sided(ss, ms);
  out.band = std::max(out.mesh_to_symbolic, out.symbolic_to_mesh);
  if (ms.empty() && ss.empty()) {
    out.points = out.agree = static_cast<long>(points.size());
    return out;
  }
  const GougeClassifier tree(ms);
  for (const Vec3& p : points) {
    ++out.points;
    const bool aabb = tree.closer_than(p, r);
    // Symbolic: some segment certainly closer; undecided ones are counted apart.
    int sym = -1;
    for (const auto& s : ss) {
      // Box pre-test: a segment whose box is farther than r cannot be closer.
      double gap2 = 0;
      for (int k = 0; k < 3; ++k) {
        const double lo = std::min(s[0][k], s[1][k]), hi = std::max(s[0][k], s[1][k]);
        const double g = std::max({0.0, lo - p[k], p[k] - hi});
        gap2 += g * g;
      }
      if (gap2 > r * r * (1 + 1e-12)) continue;
      const int v = symbolic_point_closer(p, r, s);
      if (v > 0) {
        sym = 1;
        break;
      }
      if (v == 0) sym = 0;
    }
    if (sym == 0) {
      ++out.symbolic_undecided;
      continue;
    }
    if ((sym > 0) == aabb) {
      ++out.agree;
      continue;
    }
    ++out.disagree;
    const double d = distance_to(p, ss);
    if (std::abs(d - r) > out.band * (1 + 1e-9) + 1e-12 * r) ++out.outside_band;
  }
  return out;
}

MeshLabelCheck mesh_label_check(const TaggedMesh& tm, const RegionMap& map) {
  const Mesh& m = tm.mesh;
  const auto vuv = m.property_map<Mesh::Vertex_index, SurfaceUV>("v:uv").first;
  const auto vs = m.property_map<Mesh::Vertex_index, SurfaceLabel>("v:sign").first;
  std::vector<std::vector<Mesh::Vertex_index>> by_surface;
  for (const Mesh::Vertex_index v : m.vertices()) {
    const std::size_t s = static_cast<std::size_t>(vuv[v].surface);
    if (by_surface.size() <= s) by_surface.resize(s + 1);
    by_surface[s].push_back(v);
  }
  long checked = 0, contradictions = 0;
  for (const RegionPiece& p : map.pieces) {
    SurfaceLabel want;
    if (p.label == RegionLabel::Convex)
      want = SurfaceLabel::Convex;
    else if (p.label == RegionLabel::Concave)
      want = SurfaceLabel::Concave;
    else if (p.label == RegionLabel::Saddle)
      want = SurfaceLabel::Saddle;
    else
      continue;
    if (static_cast<std::size_t>(p.surface) >= by_surface.size()) continue;
    Vec2 lo = p.uv[0], hi = p.uv[0];
    for (const Vec2& q : p.uv) {
      lo = lo.cwiseMin(q);
      hi = hi.cwiseMax(q);
    }
    for (const Mesh::Vertex_index v : by_surface[static_cast<std::size_t>(p.surface)]) {
      const Vec2 q(vuv[v].u, vuv[v].v);
      if ((q.array() < lo.array()).any() || (q.array() > hi.array()).any() ||
          !strictly_inside(p.uv, q))
        continue;
      ++checked;
      contradictions += vs[v] != want;
    }
  }
  return {checked, contradictions};
}

double parabolic_vertex_distance(const TaggedMesh& tm, const RegionMap& map) {
  double worst = 0;
  for (const MeshPolyline& pl : tm.parabolic) {
    for (const Vec3& p : pl.xyz) {
      double best = std::numeric_limits<double>::infinity();
      for (const ParabolicCurve& c : map.curves) {
        for (std::size_t i = 0; i + 1 < c.xyz.size(); ++i)
          best = std::min(best, point_segment_distance(p, c.xyz[i], c.xyz[i + 1]));
        if (c.closed && c.xyz.size() > 2)
          best = std::min(best, point_segment_distance(p, c.xyz.back(), c.xyz.front()));
      }
      if (std::isfinite(best)) worst = std::max(worst, best);
    }
  }
  return worst;
}

}  // namespace regionmill
