// Tessellation: one tensor grid per surface whose lines include every breakpoint, so
// each patch edge is subdivided once and shared by both neighbours (conforming seams).
// Grid vertices on the domain boundary that coincide in 3-D (closed surfaces, collapsed
// edges) are welded; quads that lose a corner become triangles, and triangles that
// lose one are dropped, so no face has zero area through a repeated vertex.
#include "algorithms/tessellation.h"

#include <CGAL/Polygon_mesh_processing/measure.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <numeric>
#include <stdexcept>

#include "algorithms/point_classifier.h"

namespace regionmill {
namespace {

int kappa_class(SurfaceLabel l) {
  switch (l) {
    case SurfaceLabel::Convex:
    case SurfaceLabel::Concave:
      return 1;
    case SurfaceLabel::Saddle:
      return -1;
    default:
      return 0;  // parabolic, developable, flat, degenerate: no sign change through them
  }
}

// Grid values along one direction: breakpoints, each span cut into n[k] equal parts.
std::vector<double> grid_values(const std::vector<double>& breaks, const std::vector<int>& n) {
  std::vector<double> g;
  for (std::size_t k = 0; k + 1 < breaks.size(); ++k) {
    for (int i = 0; i < n[k]; ++i) {
      g.push_back(breaks[k] + (breaks[k + 1] - breaks[k]) * (static_cast<double>(i) / n[k]));
    }
  }
  g.push_back(breaks.back());
  return g;
}

struct Builder {
  // Soup vertices.
  std::vector<Vec3> pos;
  std::vector<SurfaceUV> uv;
  std::vector<SurfaceLabel> label;
  std::vector<double> K;
  std::vector<Vec3> normal;
  std::vector<int> kclass;  // -1, 0, +1 for crossing detection
  std::vector<char> parabolic;
  struct Tri {
    std::array<int, 3> v;
    std::array<Vec2, 3> uv;  // corner parameters of grid triangles (welded vertices keep their own)
    RegionLabel region;
    int ksign;
  };
  std::vector<Tri> tris;
  std::map<std::pair<int, int>, int> crossing;
};

Vec3 unit_normal(const NurbsSurface& s, double u, double v, bool flip) {
  Vec3 n = s.derivatives(u, v).normal();
  if (!(n.norm() > 0)) {
    // n = 0 on a collapsed edge: take the normal a little inside the domain, where the
    // surface is regular (the limit normal along the edge).
    const double cu = 0.5 * (s.knots_u().front() + s.knots_u().back());
    const double cv = 0.5 * (s.knots_v().front() + s.knots_v().back());
    const double e = 1e-7;
    n = s.derivatives(u + e * (cu - u), v + e * (cv - v)).normal();
  }
  const double len = n.norm();
  if (!(len > 0) || !std::isfinite(len)) return Vec3::Zero();
  return (flip ? -n : n) / len;
}

}  // namespace

TaggedMesh tessellate(const Model& model, const TessellationOptions& o) {
  if (model.surfaces.empty()) throw std::invalid_argument("tessellate: empty model");
  if (!(o.chordal >= 0) || !(o.chordal_relative > 0) || o.min_segments_per_span < 1 ||
      o.max_segments_per_span < o.min_segments_per_span || o.crossing_steps < 1 ||
      o.crossing_steps > 60) {
    throw std::invalid_argument("tessellate: option out of range");
  }
  const auto t0 = std::chrono::steady_clock::now();
  TaggedMesh out;
  const double diag = model.control_box().diagonal();
  const double tol = o.chordal > 0 ? o.chordal : o.chordal_relative * diag;
  out.chordal = tol;
  Builder b;
  const double weld_eps = 1e-10 * diag;

  for (std::size_t si = 0; si < model.surfaces.size(); ++si) {
    const ModelSurface& ms = model.surfaces[si];
    const NurbsSurface& s = ms.surface;
    const bool flip = ms.flip_normal != o.flip_normals;
    PointClassifier classifier(s, flip);
    const std::vector<double> bu = s.knots_u().breakpoints(), bv = s.knots_v().breakpoints();
    const int pu = static_cast<int>(bu.size()) - 1, pv = static_cast<int>(bv.size()) - 1;
    // Segments per span from sampled second derivatives: a triangle with legs hu, hv
    // deviates from the surface by about (hu^2 Suu + 2 hu hv Suv + hv^2 Svv) / 8; bounding
    // hu^2 (Suu + Suv) / 8 and hv^2 (Svv + Suv) / 8 by tol / 3 each keeps the sum below
    // tol (AM-GM on the cross term). The factor 1.5 covers what a 5 x 5 sample misses.
    std::vector<int> nu(static_cast<std::size_t>(pu), o.min_segments_per_span);
    std::vector<int> nv(static_cast<std::size_t>(pv), o.min_segments_per_span);
    for (int a = 0; a < pu; ++a) {
      for (int c = 0; c < pv; ++c) {
        double muu = 0, muv = 0, mvv = 0;
        for (int i = 0; i <= 4; ++i) {
          for (int j = 0; j <= 4; ++j) {
            const double u = bu[a] + (bu[a + 1] - bu[a]) * i / 4.0;
            const double v = bv[c] + (bv[c + 1] - bv[c]) * j / 4.0;
            const SurfaceDerivatives d = s.derivatives(u, v);
            muu = std::max(muu, d.suu.norm());
            muv = std::max(muv, d.suv.norm());
            mvv = std::max(mvv, d.svv.norm());
          }
        }
        auto count = [&](double width, double m) {
          const double h = std::sqrt(8.0 * tol / (3.0 * 1.5 * std::max(m, 1e-300)));
          const double n = std::ceil(width / h);
          return static_cast<int>(std::clamp(n, static_cast<double>(o.min_segments_per_span),
                                             static_cast<double>(o.max_segments_per_span)));
        };
        nu[a] = std::max(nu[a], count(bu[a + 1] - bu[a], muu + muv));
        nv[c] = std::max(nv[c], count(bv[c + 1] - bv[c], mvv + muv));
      }
    }
    const std::vector<double> gu = grid_values(bu, nu), gv = grid_values(bv, nv);
    const int NU = static_cast<int>(gu.size()), NV = static_cast<int>(gv.size());
    const int base = static_cast<int>(b.pos.size());
    std::vector<int> id(static_cast<std::size_t>(NU * NV));
    for (int i = 0; i < NU; ++i) {
      for (int j = 0; j < NV; ++j) {
        const double u = gu[i], v = gv[j];
        const PointLabel pl = classifier.classify(u, v);
        b.pos.push_back(s.evaluate(u, v));
        b.uv.push_back({static_cast<int>(si), u, v});
        b.label.push_back(pl.label);
        b.K.push_back(pl.K);
        b.normal.push_back(unit_normal(s, u, v, flip));
        b.kclass.push_back(kappa_class(pl.label));
        b.parabolic.push_back(pl.label == SurfaceLabel::Parabolic);
        id[static_cast<std::size_t>(i * NV + j)] = base + i * NV + j;
      }
    }
    out.stats.grid_vertices += NU * NV;
    // Weld boundary vertices that coincide in 3-D: sort by x, compare within weld_eps.
    std::vector<int> bnd;
    for (int i = 0; i < NU; ++i) {
      for (int j = 0; j < NV; ++j) {
        if (i == 0 || j == 0 || i == NU - 1 || j == NV - 1) bnd.push_back(i * NV + j);
      }
    }
    std::sort(bnd.begin(), bnd.end(), [&](int x, int y) {
      return b.pos[static_cast<std::size_t>(base + x)].x() <
             b.pos[static_cast<std::size_t>(base + y)].x();
    });
    std::vector<int> rep(static_cast<std::size_t>(NU * NV));
    std::iota(rep.begin(), rep.end(), 0);
    auto find = [&](int x) {
      while (rep[static_cast<std::size_t>(x)] != x) x = rep[static_cast<std::size_t>(x)];
      return x;
    };
    for (std::size_t k = 0; k < bnd.size(); ++k) {
      const Vec3& p = b.pos[static_cast<std::size_t>(base + bnd[k])];
      for (std::size_t l = k + 1; l < bnd.size(); ++l) {
        const Vec3& q = b.pos[static_cast<std::size_t>(base + bnd[l])];
        if (q.x() - p.x() > weld_eps) break;
        if ((p - q).norm() <= weld_eps) {
          const int rx = find(bnd[k]), ry = find(bnd[l]);
          if (rx != ry) rep[static_cast<std::size_t>(std::max(rx, ry))] = std::min(rx, ry);
        }
      }
    }
    for (int x = 0; x < NU * NV; ++x) {
      const int r = find(x);
      if (r != x) ++out.stats.welded;
      id[static_cast<std::size_t>(x)] = base + r;
    }
    const std::size_t tri_start = b.tris.size();
    // Quads, counter-clockwise in (u, v) so that S_u x S_v is the face normal; reversed
    // when the normal is flipped so that the mesh orientation follows the tool side.
    for (int i = 0; i + 1 < NU; ++i) {
      for (int j = 0; j + 1 < NV; ++j) {
        std::array<int, 4> g = {i * NV + j, (i + 1) * NV + j, (i + 1) * NV + j + 1, i * NV + j + 1};
        if (flip) std::swap(g[1], g[3]);
        std::vector<int> c;  // distinct corners in cyclic order (grid indices)
        for (int k = 0; k < 4; ++k) {
          const int v = id[static_cast<std::size_t>(g[k])];
          if (c.empty() || (id[static_cast<std::size_t>(c.back())] != v &&
                            (k < 3 || id[static_cast<std::size_t>(c.front())] != v))) {
            c.push_back(g[k]);
          }
        }
        auto tri = [&](int x, int y, int z) {
          Builder::Tri t;
          t.v = {id[static_cast<std::size_t>(x)], id[static_cast<std::size_t>(y)],
                 id[static_cast<std::size_t>(z)]};
          for (int k = 0; k < 3; ++k) {
            const int gk = k == 0 ? x : (k == 1 ? y : z);
            t.uv[static_cast<std::size_t>(k)] = Vec2(gu[gk / NV], gv[gk % NV]);
          }
          t.region = RegionLabel::Undecided;
          t.ksign = 0;
          b.tris.push_back(t);
        };
        if (c.size() == 4) {
          // The shorter 3-D diagonal gives the better-shaped pair.
          const double d02 = (b.pos[static_cast<std::size_t>(id[c[0]])] -
                              b.pos[static_cast<std::size_t>(id[c[2]])])
                                 .norm();
          const double d13 = (b.pos[static_cast<std::size_t>(id[c[1]])] -
                              b.pos[static_cast<std::size_t>(id[c[3]])])
                                 .norm();
          if (d02 <= d13) {
            tri(c[0], c[1], c[2]);
            tri(c[0], c[2], c[3]);
          } else {
            tri(c[0], c[1], c[3]);
            tri(c[1], c[2], c[3]);
          }
        } else if (c.size() == 3) {
          tri(c[0], c[1], c[2]);
          ++out.stats.dropped_triangles;
        } else {
          out.stats.dropped_triangles += 2;
        }
      }
    }
    // Split along K = 0 (needs this surface's classifier, so done per surface).
    std::vector<Builder::Tri> mine(b.tris.begin() + static_cast<std::ptrdiff_t>(tri_start),
                                   b.tris.end());
    b.tris.resize(tri_start);
    auto cross = [&](const Builder::Tri& t, int k0, int k1) {
      const int a = t.v[static_cast<std::size_t>(k0)], c = t.v[static_cast<std::size_t>(k1)];
      const auto key = std::make_pair(std::min(a, c), std::max(a, c));
      const auto it = b.crossing.find(key);
      if (it != b.crossing.end()) return it->second;
      // Certified bracket [lo, hi] of a sign change of K along the corner-to-corner segment.
      const Vec2 pa = t.uv[static_cast<std::size_t>(k0)], pc = t.uv[static_cast<std::size_t>(k1)];
      const int sa = b.kclass[static_cast<std::size_t>(a)];
      double lo = 0, hi = 1, root = -1;
      for (int step = 0; step < o.crossing_steps; ++step) {
        const double m = 0.5 * (lo + hi);
        const Vec2 p = pa + m * (pc - pa);
        const int sm = static_cast<int>(classifier.kappa_sign(p.x(), p.y()).sign);
        if (sm == 0) {
          root = m;
          break;
        }
        (sm == sa ? lo : hi) = m;
      }
      const double tm = root >= 0 ? root : 0.5 * (lo + hi);
      int vid;
      // K jumps across C1 seams: the bracket then closes on a corner. A vertex there
      // would make a sliver, so the corner itself stands for the crossing.
      if (tm < 1e-6 || tm > 1 - 1e-6) {
        vid = tm < 1e-6 ? a : c;
        b.parabolic[static_cast<std::size_t>(vid)] = 1;  // on the sign boundary (a jump)
        ++out.stats.snapped;
      } else {
        const Vec2 p = pa + tm * (pc - pa);
        const PointLabel pl = classifier.classify(p.x(), p.y());
        vid = static_cast<int>(b.pos.size());
        b.pos.push_back(s.evaluate(p.x(), p.y()));
        b.uv.push_back({static_cast<int>(si), p.x(), p.y()});
        b.label.push_back(pl.label);
        b.K.push_back(pl.K);
        b.normal.push_back(unit_normal(s, p.x(), p.y(), flip));
        b.kclass.push_back(0);
        b.parabolic.push_back(1);
        ++out.stats.crossings;
      }
      b.crossing.emplace(key, vid);
      return vid;
    };
    auto region_of = [&](const std::vector<int>& corners, int ksign) {
      for (int v : corners) {
        const SurfaceLabel l = b.label[static_cast<std::size_t>(v)];
        if (ksign > 0 && (l == SurfaceLabel::Convex || l == SurfaceLabel::Concave)) {
          return l == SurfaceLabel::Convex ? RegionLabel::Convex : RegionLabel::Concave;
        }
        if (ksign < 0 && l == SurfaceLabel::Saddle) return RegionLabel::Saddle;
        if (ksign == 0 && l == SurfaceLabel::Developable) return RegionLabel::Developable;
        if (ksign == 0 && l == SurfaceLabel::Flat) return RegionLabel::Flat;
      }
      return RegionLabel::Undecided;
    };
    for (const Builder::Tri& t : mine) {
      std::array<int, 3> k;
      for (int i = 0; i < 3; ++i)
        k[static_cast<std::size_t>(i)] =
            b.kclass[static_cast<std::size_t>(t.v[static_cast<std::size_t>(i)])];
      const bool split = o.split_parabolic && std::find(k.begin(), k.end(), 1) != k.end() &&
                         std::find(k.begin(), k.end(), -1) != k.end();
      if (!split) {
        Builder::Tri r = t;
        r.ksign = *std::max_element(k.begin(), k.end()) > 0
                      ? 1
                      : (*std::min_element(k.begin(), k.end()) < 0 ? -1 : 0);
        r.region = region_of({t.v[0], t.v[1], t.v[2]}, r.ksign);
        b.tris.push_back(r);
        continue;
      }
      // Walk the boundary; corners go to their side (zeros to both), crossings to both.
      std::vector<int> pos_poly, neg_poly;
      for (int i = 0; i < 3; ++i) {
        const int j = (i + 1) % 3;
        const int vi = t.v[static_cast<std::size_t>(i)];
        if (k[static_cast<std::size_t>(i)] >= 0) pos_poly.push_back(vi);
        if (k[static_cast<std::size_t>(i)] <= 0) neg_poly.push_back(vi);
        if (k[static_cast<std::size_t>(i)] * k[static_cast<std::size_t>(j)] < 0) {
          const int x = cross(t, i, j);
          pos_poly.push_back(x);
          neg_poly.push_back(x);
        }
      }
      auto emit = [&](const std::vector<int>& poly, int ksign) {
        // Remove repeats (a crossing snapped onto a corner).
        std::vector<int> p;
        for (int x : poly) {
          if (std::find(p.begin(), p.end(), x) == p.end()) p.push_back(x);
        }
        const RegionLabel reg = region_of(p, ksign);
        for (std::size_t i = 1; i + 1 < p.size(); ++i) {
          Builder::Tri r = t;  // corner uv of the parent grid triangle are not used again
          r.v = {p[0], p[i], p[i + 1]};
          r.ksign = ksign;
          r.region = reg;
          b.tris.push_back(r);
        }
        if (p.size() < 3) ++out.stats.dropped_triangles;
      };
      emit(pos_poly, 1);
      emit(neg_poly, -1);
    }
  }

  // Build the Surface_mesh with the vertices that some face uses.
  Mesh& m = out.mesh;
  auto vuv = m.add_property_map<Mesh::Vertex_index, SurfaceUV>("v:uv").first;
  auto vn =
      m.add_property_map<Mesh::Vertex_index, MeshVector>("v:normal", MeshVector(0, 0, 0)).first;
  auto vK = m.add_property_map<Mesh::Vertex_index, double>("v:K", 0.0).first;
  auto vs = m.add_property_map<Mesh::Vertex_index, SurfaceLabel>("v:sign", SurfaceLabel::Degenerate)
                .first;
  auto vp = m.add_property_map<Mesh::Vertex_index, bool>("v:parabolic", false).first;
  auto freg =
      m.add_property_map<Mesh::Face_index, RegionLabel>("f:region", RegionLabel::Undecided).first;
  auto fks = m.add_property_map<Mesh::Face_index, int>("f:ksign", 0).first;
  std::vector<Mesh::Vertex_index> vmap(b.pos.size());
  std::vector<char> used(b.pos.size(), 0);
  for (const Builder::Tri& t : b.tris) {
    for (int v : t.v) used[static_cast<std::size_t>(v)] = 1;
  }
  for (std::size_t i = 0; i < b.pos.size(); ++i) {
    if (!used[i]) continue;
    const Mesh::Vertex_index v = m.add_vertex(MeshPoint(b.pos[i].x(), b.pos[i].y(), b.pos[i].z()));
    vmap[i] = v;
    vuv[v] = b.uv[i];
    vn[v] = MeshVector(b.normal[i].x(), b.normal[i].y(), b.normal[i].z());
    vK[v] = b.K[i];
    vs[v] = b.label[i];
    vp[v] = b.parabolic[i] != 0;
  }
  for (const Builder::Tri& t : b.tris) {
    const Mesh::Face_index f =
        m.add_face(vmap[static_cast<std::size_t>(t.v[0])], vmap[static_cast<std::size_t>(t.v[1])],
                   vmap[static_cast<std::size_t>(t.v[2])]);
    if (f == Mesh::null_face()) {
      ++out.stats.rejected_faces;
      continue;
    }
    freg[f] = t.region;
    fks[f] = t.ksign;
  }

  // Parabolic edges: both ends on the parabolic set, faces on either side of opposite K sign.
  std::map<Mesh::Vertex_index, std::vector<Mesh::Halfedge_index>> adj;
  for (const Mesh::Edge_index e : m.edges()) {
    const Mesh::Halfedge_index h = m.halfedge(e);
    const Mesh::Face_index f0 = m.face(h), f1 = m.face(m.opposite(h));
    if (f0 == Mesh::null_face() || f1 == Mesh::null_face()) continue;
    if (fks[f0] * fks[f1] >= 0) continue;
    if (!vp[m.source(h)] || !vp[m.target(h)]) continue;
    adj[m.source(h)].push_back(h);
    adj[m.target(h)].push_back(m.opposite(h));
  }
  std::map<Mesh::Edge_index, bool> seen;
  auto push = [&](MeshPolyline& pl, Mesh::Vertex_index v) {
    pl.vertices.push_back(v);
    pl.surface.push_back(vuv[v].surface);
    pl.uv.emplace_back(vuv[v].u, vuv[v].v);
    const MeshPoint& p = m.point(v);
    pl.xyz.emplace_back(p.x(), p.y(), p.z());
  };
  auto trace = [&](Mesh::Halfedge_index h) {
    MeshPolyline pl;
    push(pl, m.source(h));
    while (true) {
      seen[m.edge(h)] = true;
      const Mesh::Vertex_index w = m.target(h);
      if (w == pl.vertices.front()) {
        pl.closed = true;
        break;
      }
      push(pl, w);
      const auto& nb = adj[w];
      if (nb.size() != 2) break;  // an end or a junction: the chain stops
      const Mesh::Halfedge_index next = seen.count(m.edge(nb[0])) ? nb[1] : nb[0];
      if (seen.count(m.edge(next))) break;
      h = next;
    }
    out.parabolic.push_back(std::move(pl));
  };
  // Chains from ends and junctions first, then the remaining closed loops.
  for (const auto& [v, hs] : adj) {
    if (hs.size() == 2) continue;
    for (const Mesh::Halfedge_index h : hs) {
      if (!seen.count(m.edge(h))) trace(h);
    }
  }
  for (const auto& [v, hs] : adj) {
    for (const Mesh::Halfedge_index h : hs) {
      if (!seen.count(m.edge(h))) trace(h);
    }
  }
  out.stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

std::vector<std::array<Vec3, 2>> parabolic_segments(const TaggedMesh& m) {
  std::vector<std::array<Vec3, 2>> s;
  for (const MeshPolyline& p : m.parabolic) {
    const std::size_t n = p.xyz.size();
    for (std::size_t i = 0; i + 1 < n; ++i) s.push_back({p.xyz[i], p.xyz[i + 1]});
    if (p.closed && n > 2) s.push_back({p.xyz[n - 1], p.xyz[0]});
  }
  return s;
}

std::vector<std::array<Vec3, 3>> concave_saddle_triangles(const TaggedMesh& tm) {
  const Mesh& m = tm.mesh;
  const auto reg = m.property_map<Mesh::Face_index, RegionLabel>("f:region").first;
  std::vector<std::array<Vec3, 3>> t;
  for (const Mesh::Face_index f : m.faces()) {
    if (reg[f] != RegionLabel::Concave && reg[f] != RegionLabel::Saddle) continue;
    std::array<Vec3, 3> tri;
    int k = 0;
    for (const Mesh::Vertex_index v : m.vertices_around_face(m.halfedge(f))) {
      const MeshPoint& p = m.point(v);
      tri[static_cast<std::size_t>(k++)] = Vec3(p.x(), p.y(), p.z());
    }
    t.push_back(tri);
  }
  return t;
}

RegionTotals mesh_region_areas(const TaggedMesh& tm) {
  const Mesh& m = tm.mesh;
  const auto reg = m.property_map<Mesh::Face_index, RegionLabel>("f:region").first;
  RegionTotals r;
  for (const Mesh::Face_index f : m.faces()) {
    const double a = CGAL::Polygon_mesh_processing::face_area(f, m);
    switch (reg[f]) {
      case RegionLabel::Convex:
        r.convex += a;
        break;
      case RegionLabel::Concave:
        r.concave += a;
        break;
      case RegionLabel::Saddle:
        r.saddle += a;
        break;
      case RegionLabel::Developable:
        r.developable += a;
        break;
      case RegionLabel::Flat:
        r.flat += a;
        break;
      case RegionLabel::Undecided:
        r.undecided += a;
        break;
    }
  }
  return r;
}

}  // namespace regionmill
