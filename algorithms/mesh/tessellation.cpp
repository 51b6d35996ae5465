// Tessellation: one tensor grid per surface whose lines include every breakpoint, so
// each patch edge is subdivided once and shared by both neighbours (conforming seams).
// Grid vertices on the domain boundary that coincide in 3-D (closed surfaces, collapsed
// edges) are welded; quads that lose a corner become triangles, and triangles that
// lose one are dropped, so no face has zero area through a repeated vertex.
#include <regionmill/mesh/tessellation.h>

#include <regionmill/mesh/detail/tessellation.h>

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Constrained_triangulation_face_base_2.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <numeric>
#include <stdexcept>
#include <tuple>

#include <regionmill/classification/curvature_numerators.h>
#include <regionmill/classification/point_classifier.h>
#include <regionmill/kernel/distance.h>
#include <regionmill/kernel/error.h>
#include <regionmill/kernel/trim_loops.h>
#include <regionmill/mesh/chord_sizing.h>

namespace regionmill {

using detail::MeshSoup;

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

// Which sides of the domain (bit 0: u = u_min, 1: u = u_max, 2: v = v_min, 3: v = v_max)
// the parameter point lies on.
int domain_sides(const NurbsSurface& s, double u, double v) {
  return (u == s.knots_u().front() ? 1 : 0) | (u == s.knots_u().back() ? 2 : 0) |
         (v == s.knots_v().front() ? 4 : 0) | (v == s.knots_v().back() ? 8 : 0);
}

// Patch edges on the domain boundary along which kappa vanishes identically (the teapot
// handle's end loop: S_u and S_uu are parallel to the x axis along u = 0, so L' = M' = 0
// there). Their grid vertices are exact zeros, which says nothing about the side of
// K = 0 a face next to them is on, so the crossing search would not see an interior
// K = 0 curve that ends on such an edge between two grid vertices, and the mesh polyline
// would end on a grid vertex up to a grid step away. The one-sided sign of kappa there
// (the sign of its inward derivative, certified) tells the side instead.
class BoundaryZeros {
 public:
  explicit BoundaryZeros(const NurbsSurface& s)
      : s_(std::make_shared<const NurbsSurface>(s)),
        bu_(s.knots_u().breakpoints()),
        bv_(s.knots_v().breakpoints()) {}

  /// +1 / -1: the sign of kappa just inside the domain at a point of a boundary patch
  /// edge on which kappa vanishes identically; 0 anywhere else, and at patch corners and
  /// points where the inward derivative vanishes too (no side then: the old behaviour).
  int one_sided(double u, double v) {
    const int sides = domain_sides(*s_, u, v);
    if (sides != 1 && sides != 2 && sides != 4 && sides != 8) return 0;
    const bool on_u = sides <= 2;  // on u = const: the edge runs along v
    const std::vector<double>& along = on_u ? bv_ : bu_;
    const double x = on_u ? v : u;
    const auto it = std::upper_bound(along.begin(), along.end(), x);
    if (it == along.begin() || it == along.end() || *(it - 1) == x) return 0;  // a patch corner
    const int k = static_cast<int>(it - along.begin()) - 1;
    const int side = sides == 1 ? 0 : sides == 2 ? 1 : sides == 4 ? 2 : 3;
    const int a = on_u ? (side == 0 ? 0 : static_cast<int>(bu_.size()) - 2) : k;
    const int b = on_u ? k : (side == 2 ? 0 : static_cast<int>(bv_.size()) - 2);
    Edge& e = edge(a, b, side);
    if (!e.zero) return 0;
    const double t = (x - along[static_cast<std::size_t>(k)]) /
                     (along[static_cast<std::size_t>(k) + 1] - along[static_cast<std::size_t>(k)]);
    // kappa ~ d * (distance inside) near the edge; inward is -s on s = 1 (t = 1).
    const int inward = (side == 0 || side == 2) ? 1 : -1;
    int sg;
    {
      [[maybe_unused]] RoundingGuard<Interval> guard;
      const Interval d = e.derivative.evaluate(Interval(t));
      sg = d.inf() > 0 ? 1 : (d.sup() < 0 ? -1 : 0);
    }
    if (sg == 0) {
      const Bernstein2<Exact>& k2 = e.pc->exact().kappa;
      const Bernstein2<Exact> dk = on_u ? k2.derivative_u() : k2.derivative_v();
      const Bernstein<Exact> de = side == 0   ? dk.edge_s0()
                                  : side == 1 ? dk.edge_s1()
                                  : side == 2 ? dk.edge_t0()
                                              : dk.edge_t1();
      sg = static_cast<int>(sign_of(de.evaluate(Exact(t))));
    }
    return inward * sg;
  }

 private:
  struct Edge {
    bool zero = false;
    Bernstein<Interval> derivative;  ///< inward-axis derivative of kappa along the edge
    std::shared_ptr<PatchCurvature> pc;
  };
  Edge& edge(int a, int b, int side) {
    const auto key = std::make_tuple(a, b, side);
    const auto it = edges_.find(key);
    if (it != edges_.end()) return it->second;
    Edge e;
    auto pc = patches_.find({a, b});
    if (pc == patches_.end())
      pc = patches_.emplace(std::make_pair(a, b), std::make_shared<PatchCurvature>(s_, a, b)).first;
    e.pc = pc->second;
    [[maybe_unused]] RoundingGuard<Interval> guard;
    const Bernstein2<Interval>& k = e.pc->enclosure().kappa;
    auto of = [side](const auto& f) {
      return side == 0   ? f.edge_s0()
             : side == 1 ? f.edge_s1()
             : side == 2 ? f.edge_t0()
                         : f.edge_t1();
    };
    const Bernstein<Interval> ek = of(k);  // named: a temporary's coefficients() would dangle
    bool may_vanish = true;
    for (const Interval& c : ek.coefficients())
      may_vanish = may_vanish && c.inf() <= 0 && c.sup() >= 0;
    // Interval first; the exact proof only for the few edges the intervals cannot exclude.
    e.zero = may_vanish && of(e.pc->exact().kappa).coefficient_sign() == CoefficientSign::Zero;
    if (e.zero) e.derivative = of(side <= 1 ? k.derivative_u() : k.derivative_v());
    return edges_.emplace(key, std::move(e)).first->second;
  }

  std::shared_ptr<const NurbsSurface> s_;
  std::vector<double> bu_, bv_;
  std::map<std::pair<int, int>, std::shared_ptr<PatchCurvature>> patches_;
  std::map<std::tuple<int, int, int>, Edge> edges_;
};

// ---- Trimmed faces: constrained Delaunay triangulation of the trimmed (u, v) domain ----
//
// The triangulation works in grid-index coordinates (X, Y): u and v mapped piecewise
// linearly so that grid line i is X = i. The grid's spacing comes from the chordal
// tolerance per span and direction, so a unit in (X, Y) is the admissible edge length
// there, and Delaunay triangles of about unit size are as good as the grid's. The map is
// increasing in both directions, so orientation (and hence the face normal) carries over.

struct CdtVertexInfo {
  int id = -1;  ///< index into DomainTriangulation::uv; -1 for a point CGAL constructed
};
struct CdtFaceInfo {
  int component = -1;  ///< connected set of faces between constraints
};
using CdtKernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using CdtVb = CGAL::Triangulation_vertex_base_with_info_2<CdtVertexInfo, CdtKernel>;
using CdtFbInfo = CGAL::Triangulation_face_base_with_info_2<CdtFaceInfo, CdtKernel>;
using CdtFb = CGAL::Constrained_triangulation_face_base_2<CdtKernel, CdtFbInfo>;
using CdtTds = CGAL::Triangulation_data_structure_2<CdtVb, CdtFb>;
// Exact predicates; crossing constraints (bad loops) are split at approximate points.
using Cdt =
    CGAL::Constrained_Delaunay_triangulation_2<CdtKernel, CdtTds, CGAL::Exact_predicates_tag>;
using CdtPoint = CdtKernel::Point_2;

// One grid direction: parameter <-> fractional grid index, piecewise linear.
struct GridAxis {
  const std::vector<double>& g;
  int cells() const { return static_cast<int>(g.size()) - 1; }
  int cell_of(double x) const {
    const auto it = std::upper_bound(g.begin(), g.end(), x);
    return std::clamp(static_cast<int>(it - g.begin()) - 1, 0, cells() - 1);
  }
  double to_index(double x) const {
    const int k = cell_of(x);
    const std::size_t K = static_cast<std::size_t>(k);
    return k + (x - g[K]) / (g[K + 1] - g[K]);
  }
  double from_index(double X) const {
    const int k = std::clamp(static_cast<int>(std::floor(X)), 0, cells() - 1);
    const std::size_t K = static_cast<std::size_t>(k);
    if (X == k) return g[K];
    if (X == k + 1) return g[K + 1];
    return g[K] + (X - k) * (g[K + 1] - g[K]);
  }
  /// Smallest grid step among the cells that [lo, hi] meets, leaving out cells narrower
  /// than 1e-6 of the axis (a Bezier span between two knots a rounding apart:
  /// ec_turbine-A.stp face 19 has one 3.4e-7 wide in 12.4, which made each loop edge
  /// across it a million pieces, 2 million triangles); the widest step met when there is
  /// nothing else.
  double min_step(double lo, double hi) const {
    const int a = cell_of(lo), c = std::max(a, cell_of(hi));
    const double floor = 1e-6 * (g.back() - g.front());
    double h = std::numeric_limits<double>::infinity(), widest = 0;
    for (int k = a; k <= c; ++k) {
      const std::size_t K = static_cast<std::size_t>(k);
      const double step = g[K + 1] - g[K];
      widest = std::max(widest, step);
      if (step >= floor) h = std::min(h, step);
    }
    return std::isfinite(h) ? h : widest;
  }
};

struct DomainTriangulation {
  std::vector<Vec2> uv;                  ///< per vertex (loop points, grid points, others)
  std::vector<char> on_boundary;         ///< on a trim loop or on the domain rectangle
  std::vector<std::array<int, 3>> tris;  ///< counter-clockwise in (u, v)
};

// The triangles of the trimmed domain of a surface whose grid is gu x gv: the loops
// cleaned, resampled to the grid's step, the grid points away from them added, all of
// them triangulated with the loops (and the rectangle, when a loop leaves it) as
// constraints, and the triangles inside the face kept.
class DomainTriangulator {
 public:
  DomainTriangulator(const ModelSurface& ms, const std::vector<double>& gu,
                     const std::vector<double>& gv)
      : ms_(ms),
        gu_(gu),
        gv_(gv),
        au_{gu},
        av_{gv},
        u0_(gu.front()),
        u1_(gu.back()),
        v0_(gv.front()),
        v1_(gv.back()) {}

  DomainTriangulation run() {
    clean_loops();
    if (loops_.empty()) return std::move(d_);
    resample_loops();
    add_grid_points();
    if (outside_) add_rectangle();
    Cdt cdt;
    triangulate(cdt);
    const std::vector<char> inside = components_inside(cdt);
    collect_triangles(cdt, inside);
    return std::move(d_);
  }

 private:
  /// The loops without repeated points, snapped onto the rectangle where they are within
  /// 1e-9 of it, without loops of fewer than 3 points; outside_ when a point leaves it.
  /// @throws ArgumentError for a point that is not finite
  void clean_loops() {
    const double u0 = u0_, u1 = u1_, v0 = v0_, v1 = v1_;
    // Loop points within 1e-9 of the domain's width from its boundary are put on it (CAD
    // pcurves along a surface's edge are rarely exactly on it), so that they do not make
    // slivers against the rectangle.
    const double eu = 1e-9 * (u1 - u0), ev = 1e-9 * (v1 - v0);
    auto snap = [](double x, double lo, double hi, double e) {
      return std::abs(x - lo) <= e ? lo : (std::abs(x - hi) <= e ? hi : x);
    };
    for (const TrimLoop& l : ms_.trims) {
      TrimLoop c;
      c.outer = l.outer;
      for (const Vec2& p : l.uv) {
        if (!std::isfinite(p.x()) || !std::isfinite(p.y()))
          throw ArgumentError("tessellate: trim loop point is not finite");
        const Vec2 q(snap(p.x(), u0, u1, eu), snap(p.y(), v0, v1, ev));
        if (!c.uv.empty() && c.uv.back() == q) continue;
        c.uv.push_back(q);
      }
      while (c.uv.size() > 1 && c.uv.back() == c.uv.front()) c.uv.pop_back();
      if (c.uv.size() < 3) continue;
      for (const Vec2& q : c.uv)
        outside_ = outside_ || q.x() < u0 || q.x() > u1 || q.y() < v0 || q.y() > v1;
      loops_.push_back(std::move(c));
    }
  }

  CdtPoint index_point(const Vec2& p) const {
    return CdtPoint(au_.to_index(p.x()), av_.to_index(p.y()));
  }
  int add(const Vec2& uv, bool boundary) {
    const int id = static_cast<int>(d_.uv.size());
    d_.uv.push_back(uv);
    d_.on_boundary.push_back(boundary ? 1 : 0);
    points_.emplace_back(index_point(uv), CdtVertexInfo{id});
    return id;
  }

  void resample_loops() {
    // Resample each loop edge (straight in (u, v), as the loops define the face) so that
    // no piece is longer than the smallest grid step it meets, in either direction.
    for (const TrimLoop& l : loops_) {
      std::vector<int> chain;
      const std::size_t n = l.uv.size();
      for (std::size_t k = 0; k < n; ++k) {
        const Vec2 a = l.uv[k], b = l.uv[(k + 1) % n];
        const double hu = au_.min_step(std::min(a.x(), b.x()), std::max(a.x(), b.x()));
        const double hv = av_.min_step(std::min(a.y(), b.y()), std::max(a.y(), b.y()));
        const double m = std::max({1.0, std::ceil(std::abs(b.x() - a.x()) / hu),
                                   std::ceil(std::abs(b.y() - a.y()) / hv)});
        const int pieces = static_cast<int>(std::min(m, 1e6));
        chain.push_back(add(a, true));
        for (int i = 1; i < pieces; ++i)
          chain.push_back(add(a + (static_cast<double>(i) / pieces) * (b - a), true));
      }
      chains_.push_back(std::move(chain));
    }
  }

  void add_grid_points() {
    // Grid points inside the loops' box, except those closer than `clearance` (in grid
    // steps) to a loop piece: they would make slivers against the constraints.
    const double clearance = 0.3;
    const int NU = static_cast<int>(gu_.size()), NV = static_cast<int>(gv_.size());
    double xlo = std::numeric_limits<double>::infinity(), xhi = -xlo, ylo = xlo, yhi = -xlo;
    for (const auto& pv : points_) {
      xlo = std::min(xlo, pv.first.x());
      xhi = std::max(xhi, pv.first.x());
      ylo = std::min(ylo, pv.first.y());
      yhi = std::max(yhi, pv.first.y());
    }
    const int i0 = std::clamp(static_cast<int>(std::floor(xlo)), 0, NU - 1);
    const int i1 = std::clamp(static_cast<int>(std::ceil(xhi)), 0, NU - 1);
    const int j0 = std::clamp(static_cast<int>(std::floor(ylo)), 0, NV - 1);
    const int j1 = std::clamp(static_cast<int>(std::ceil(yhi)), 0, NV - 1);
    const int W = i1 - i0 + 1, H = j1 - j0 + 1;
    std::vector<char> near(static_cast<std::size_t>(W) * static_cast<std::size_t>(H), 0);
    for (const std::vector<int>& chain : chains_) {
      for (std::size_t k = 0; k < chain.size(); ++k) {
        const CdtPoint& pa = points_[static_cast<std::size_t>(chain[k])].first;
        const CdtPoint& pb = points_[static_cast<std::size_t>(chain[(k + 1) % chain.size()])].first;
        const Vec2 a(pa.x(), pa.y()), b(pb.x(), pb.y());
        const int ia =
            std::max(i0, static_cast<int>(std::floor(std::min(a.x(), b.x()) - clearance)));
        const int ib =
            std::min(i1, static_cast<int>(std::ceil(std::max(a.x(), b.x()) + clearance)));
        const int ja =
            std::max(j0, static_cast<int>(std::floor(std::min(a.y(), b.y()) - clearance)));
        const int jb =
            std::min(j1, static_cast<int>(std::ceil(std::max(a.y(), b.y()) + clearance)));
        for (int i = ia; i <= ib; ++i)
          for (int j = ja; j <= jb; ++j)
            if (point_segment_distance(Vec2(i, j), a, b) < clearance)
              near[static_cast<std::size_t>(i - i0) * static_cast<std::size_t>(H) +
                   static_cast<std::size_t>(j - j0)] = 1;
      }
    }
    for (int i = i0; i <= i1; ++i)
      for (int j = j0; j <= j1; ++j)
        if (!near[static_cast<std::size_t>(i - i0) * static_cast<std::size_t>(H) +
                  static_cast<std::size_t>(j - j0)])
          add(Vec2(gu_[static_cast<std::size_t>(i)], gv_[static_cast<std::size_t>(j)]), false);
  }

  void add_rectangle() {
    // The rectangle bounds the face too when a loop leaves it.
    corner_ = {add(Vec2(u0_, v0_), true), add(Vec2(u1_, v0_), true), add(Vec2(u1_, v1_), true),
               add(Vec2(u0_, v1_), true)};
  }

  /// Every point inserted, the loops' chains (and the rectangle) as constraints.
  void triangulate(Cdt& cdt) {
    cdt.insert(points_.begin(), points_.end());  // spatially sorted
    // Handles of the constrained points (a repeated point keeps one vertex and one id).
    std::vector<Cdt::Vertex_handle> handle(d_.uv.size());
    for (auto v = cdt.finite_vertices_begin(); v != cdt.finite_vertices_end(); ++v)
      if (v->info().id >= 0) handle[static_cast<std::size_t>(v->info().id)] = v;
    auto vertex = [&](int id) {
      Cdt::Vertex_handle& h = handle[static_cast<std::size_t>(id)];
      if (h == Cdt::Vertex_handle()) h = cdt.insert(points_[static_cast<std::size_t>(id)].first);
      return h;
    };
    auto constrain = [&](int a, int b) {
      const Cdt::Vertex_handle va = vertex(a), vb = vertex(b);
      if (va != vb) cdt.insert_constraint(va, vb);
    };
    for (const std::vector<int>& chain : chains_)
      for (std::size_t k = 0; k < chain.size(); ++k)
        constrain(chain[k], chain[(k + 1) % chain.size()]);
    if (outside_)
      for (int k = 0; k < 4; ++k)
        constrain(corner_[static_cast<std::size_t>(k)],
                  corner_[static_cast<std::size_t>((k + 1) % 4)]);
  }

  /// Per connected set of faces between constraints, whether it is in the face.
  std::vector<char> components_inside(Cdt& cdt) const {
    // Faces in connected sets between constraints; a set is in the face when it is bounded
    // and the winding number of the loops around the centroid of its largest triangle is
    // positive (inside the rectangle too). The nesting of the loops decides, as their
    // orientations say: outer loops counter-clockwise, holes clockwise.
    std::vector<char> inside;
    std::vector<Cdt::Face_handle> stack;
    for (auto f = cdt.all_faces_begin(); f != cdt.all_faces_end(); ++f) {
      if (f->info().component >= 0) continue;
      const int c = static_cast<int>(inside.size());
      bool bounded = true;
      double best_area = -1;
      CdtPoint best;
      f->info().component = c;
      stack.push_back(f);
      while (!stack.empty()) {
        const Cdt::Face_handle g = stack.back();
        stack.pop_back();
        if (cdt.is_infinite(g)) {
          bounded = false;
        } else {
          const CdtKernel::Triangle_2 t = cdt.triangle(g);
          const double a = t.area();
          if (a > best_area) {
            best_area = a;
            best = CGAL::centroid(t);
          }
        }
        for (int i = 0; i < 3; ++i) {
          if (g->is_constrained(i)) continue;
          const Cdt::Face_handle n = g->neighbor(i);
          if (n->info().component >= 0) continue;
          n->info().component = c;
          stack.push_back(n);
        }
      }
      bool in = bounded && best_area > 0;
      if (in) {
        const Vec2 q(au_.from_index(best.x()), av_.from_index(best.y()));
        in = ms_.surface.contains(q.x(), q.y()) && winding_number(loops_, q) > 0;
      }
      inside.push_back(in ? 1 : 0);
    }
    return inside;
  }

  void collect_triangles(Cdt& cdt, const std::vector<char>& inside) {
    for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
      if (!inside[static_cast<std::size_t>(f->info().component)]) continue;
      std::array<int, 3> t;
      for (int k = 0; k < 3; ++k) {
        const Cdt::Vertex_handle v = f->vertex(k);
        if (v->info().id < 0) {
          // A point where constraints cross: on the boundary, put into the rectangle.
          const Vec2 q(std::clamp(au_.from_index(v->point().x()), u0_, u1_),
                       std::clamp(av_.from_index(v->point().y()), v0_, v1_));
          v->info().id = static_cast<int>(d_.uv.size());
          d_.uv.push_back(q);
          d_.on_boundary.push_back(1);
        }
        t[static_cast<std::size_t>(k)] = v->info().id;
      }
      d_.tris.push_back(t);
    }
  }

  const ModelSurface& ms_;
  const std::vector<double>& gu_;
  const std::vector<double>& gv_;
  const GridAxis au_, av_;
  const double u0_, u1_, v0_, v1_;
  std::vector<TrimLoop> loops_;
  bool outside_ = false;  ///< some loop point lies outside the parameter rectangle
  DomainTriangulation d_;
  std::vector<std::pair<CdtPoint, CdtVertexInfo>> points_;
  std::vector<std::vector<int>> chains_;
  std::array<int, 4> corner_{-1, -1, -1, -1};
};

DomainTriangulation triangulate_trimmed(const ModelSurface& ms, const std::vector<double>& gu,
                                        const std::vector<double>& gv) {
  return DomainTriangulator(ms, gu, gv).run();
}

// ---------------------------------------------------------------- per surface

}  // namespace
namespace detail {

// The grid lines of a surface (every breakpoint among them) in u and v, spaced for the
// chord error (chord_sizing.h).
std::pair<std::vector<double>, std::vector<double>> chordal_grid(const NurbsSurface& s, double tol,
                                                                 const TessellationOptions& o) {
  const std::vector<double> bu = s.knots_u().breakpoints(), bv = s.knots_v().breakpoints();
  const int pu = static_cast<int>(bu.size()) - 1, pv = static_cast<int>(bv.size()) - 1;
  std::vector<int> nu(static_cast<std::size_t>(pu), o.min_segments_per_span);
  std::vector<int> nv(static_cast<std::size_t>(pv), o.min_segments_per_span);
  for (int a = 0; a < pu; ++a) {
    for (int c = 0; c < pv; ++c) {
      const SpanSecondDerivatives m =
          span_second_derivatives(s, bu[a], bu[a + 1], bv[c], bv[c + 1]);
      nu[a] = std::max(nu[a], chord_segments(bu[a + 1] - bu[a], m.bound_u(), tol,
                                             o.min_segments_per_span, o.max_segments_per_span));
      nv[c] = std::max(nv[c], chord_segments(bv[c + 1] - bv[c], m.bound_v(), tol,
                                             o.min_segments_per_span, o.max_segments_per_span));
    }
  }
  return {grid_values(bu, nu), grid_values(bv, nv)};
}

}  // namespace detail
namespace {

// Union-find representatives of `count` vertices from `base` on: candidates (soup
// indices) that coincide in 3-D within eps are joined (sorted by x, compared within eps).
// rep[x] is the smallest vertex x is welded to, relative to base.
std::vector<int> weld(const std::vector<Vec3>& pos, std::vector<int> candidates, int base,
                      int count, double eps) {
  std::sort(candidates.begin(), candidates.end(), [&](int x, int y) {
    return pos[static_cast<std::size_t>(x)].x() < pos[static_cast<std::size_t>(y)].x();
  });
  std::vector<int> rep(static_cast<std::size_t>(count));
  std::iota(rep.begin(), rep.end(), 0);
  auto find = [&](int x) {
    while (rep[static_cast<std::size_t>(x)] != x) x = rep[static_cast<std::size_t>(x)];
    return x;
  };
  for (std::size_t k = 0; k < candidates.size(); ++k) {
    const Vec3& p = pos[static_cast<std::size_t>(candidates[k])];
    for (std::size_t l = k + 1; l < candidates.size(); ++l) {
      const Vec3& q = pos[static_cast<std::size_t>(candidates[l])];
      if (q.x() - p.x() > eps) break;
      if ((p - q).norm() <= eps) {
        const int rx = find(candidates[k] - base), ry = find(candidates[l] - base);
        if (rx != ry) rep[static_cast<std::size_t>(std::max(rx, ry))] = std::min(rx, ry);
      }
    }
  }
  for (int x = 0; x < count; ++x) rep[static_cast<std::size_t>(x)] = find(x);
  return rep;
}

// One surface's share of the soup: its vertices (certified labels), triangles, and
// their split along K = 0.
class SurfaceMesher {
 public:
  SurfaceMesher(MeshSoup& b, TessellationStats& stats, const TessellationOptions& o, std::size_t si,
                const ModelSurface& ms, double weld_eps)
      : b_(b),
        stats_(stats),
        o_(o),
        si_(si),
        ms_(ms),
        s_(ms.surface),
        flip_(ms.flip_normal != o.flip_normals),
        classifier_(s_, flip_),
        boundary_zeros_(s_),
        weld_eps_(weld_eps) {}

  void run(double tol) {
    const auto [gu, gv] = detail::chordal_grid(s_, tol, o_);
    const std::size_t tri_start = b_.tris.size();
    if (ms_.trims.empty())
      add_grid(gu, gv);
    else
      add_trimmed(gu, gv);
    if (o_.classify) split_at_parabolic(tri_start);
  }

 private:
  PointLabel label(double u, double v) {
    if (o_.classify) return classifier_.classify(u, v);
    return {SurfaceLabel::Degenerate, Certificate::Interval,
            std::numeric_limits<double>::quiet_NaN()};
  }

  // A vertex with its certified label; an exact zero on a kappa = 0 boundary edge takes
  // the side of the faces next to it.
  int add_vertex(double u, double v, const PointLabel& pl) {
    const int id = static_cast<int>(b_.pos.size());
    b_.pos.push_back(s_.evaluate(u, v));
    b_.uv.push_back({static_cast<int>(si_), u, v});
    b_.label.push_back(pl.label);
    b_.K.push_back(pl.K);
    b_.normal.push_back(unit_normal(s_, u, v, flip_));
    b_.kclass.push_back(pl.label == SurfaceLabel::Parabolic ? boundary_zeros_.one_sided(u, v)
                                                            : kappa_class(pl.label));
    b_.parabolic.push_back(pl.label == SurfaceLabel::Parabolic);
    return id;
  }

  // Untrimmed: the grid, its coinciding boundary vertices welded, quads split along the
  // shorter 3-D diagonal.
  void add_grid(const std::vector<double>& gu, const std::vector<double>& gv) {
    const int NU = static_cast<int>(gu.size()), NV = static_cast<int>(gv.size());
    const int base = static_cast<int>(b_.pos.size());
    for (int i = 0; i < NU; ++i)
      for (int j = 0; j < NV; ++j) add_vertex(gu[i], gv[j], label(gu[i], gv[j]));
    stats_.grid_vertices += NU * NV;
    std::vector<int> bnd;
    for (int i = 0; i < NU; ++i)
      for (int j = 0; j < NV; ++j)
        if (i == 0 || j == 0 || i == NU - 1 || j == NV - 1) bnd.push_back(base + i * NV + j);
    const std::vector<int> rep = weld(b_.pos, std::move(bnd), base, NU * NV, weld_eps_);
    std::vector<int> id(static_cast<std::size_t>(NU * NV));
    for (int x = 0; x < NU * NV; ++x) {
      const int r = rep[static_cast<std::size_t>(x)];
      if (r != x) ++stats_.welded;
      id[static_cast<std::size_t>(x)] = base + r;
    }
    // Quads, counter-clockwise in (u, v) so that S_u x S_v is the face normal; reversed
    // when the normal is flipped so that the mesh orientation follows the tool side.
    for (int i = 0; i + 1 < NU; ++i) {
      for (int j = 0; j + 1 < NV; ++j) {
        std::array<int, 4> g = {i * NV + j, (i + 1) * NV + j, (i + 1) * NV + j + 1, i * NV + j + 1};
        if (flip_) std::swap(g[1], g[3]);
        std::vector<int> c;  // distinct corners in cyclic order (grid indices)
        for (int k = 0; k < 4; ++k) {
          const int v = id[static_cast<std::size_t>(g[k])];
          if (c.empty() || (id[static_cast<std::size_t>(c.back())] != v &&
                            (k < 3 || id[static_cast<std::size_t>(c.front())] != v))) {
            c.push_back(g[k]);
          }
        }
        auto tri = [&](int x, int y, int z) {
          MeshSoup::Tri t;
          t.v = {id[static_cast<std::size_t>(x)], id[static_cast<std::size_t>(y)],
                 id[static_cast<std::size_t>(z)]};
          for (int k = 0; k < 3; ++k) {
            const int gk = k == 0 ? x : (k == 1 ? y : z);
            t.uv[static_cast<std::size_t>(k)] = Vec2(gu[gk / NV], gv[gk % NV]);
          }
          t.region = RegionLabel::Undecided;
          t.ksign = 0;
          b_.tris.push_back(t);
        };
        if (c.size() == 4) {
          // The shorter 3-D diagonal gives the better-shaped pair.
          const double d02 = (b_.pos[static_cast<std::size_t>(id[c[0]])] -
                              b_.pos[static_cast<std::size_t>(id[c[2]])])
                                 .norm();
          const double d13 = (b_.pos[static_cast<std::size_t>(id[c[1]])] -
                              b_.pos[static_cast<std::size_t>(id[c[3]])])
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
          ++stats_.dropped_triangles;
        } else {
          stats_.dropped_triangles += 2;
        }
      }
    }
  }

  // Trimmed: constrained Delaunay triangulation of the trimmed domain; boundary vertices
  // that coincide in 3-D (a loop along both sides of a closed surface's seam, or through
  // a collapsed edge) welded as in the grid.
  void add_trimmed(const std::vector<double>& gu, const std::vector<double>& gv) {
    const DomainTriangulation dom = triangulate_trimmed(ms_, gu, gv);
    std::vector<int> local(dom.uv.size(), -1);
    for (const std::array<int, 3>& t : dom.tris)
      for (int k : t) local[static_cast<std::size_t>(k)] = 0;
    const int base = static_cast<int>(b_.pos.size());
    std::vector<int> candidates;  // builder indices of boundary vertices
    for (std::size_t k = 0; k < dom.uv.size(); ++k) {
      if (local[k] < 0) continue;
      const double u = dom.uv[k].x(), v = dom.uv[k].y();
      const PointLabel pl = label(u, v);
      local[k] = static_cast<int>(b_.pos.size());
      if (dom.on_boundary[k]) {
        candidates.push_back(local[k]);
        ++stats_.trim_vertices;
      }
      add_vertex(u, v, pl);
    }
    const int count = static_cast<int>(b_.pos.size()) - base;
    stats_.grid_vertices += count;
    ++stats_.trimmed_surfaces;
    const std::vector<int> rep = weld(b_.pos, std::move(candidates), base, count, weld_eps_);
    for (int x = 0; x < count; ++x)
      if (rep[static_cast<std::size_t>(x)] != x) ++stats_.welded;
    for (const std::array<int, 3>& t : dom.tris) {
      std::array<int, 3> c = t;
      if (flip_) std::swap(c[1], c[2]);
      MeshSoup::Tri r;
      for (int k = 0; k < 3; ++k) {
        const std::size_t ck = static_cast<std::size_t>(c[static_cast<std::size_t>(k)]);
        r.v[static_cast<std::size_t>(k)] = base + rep[static_cast<std::size_t>(local[ck] - base)];
        r.uv[static_cast<std::size_t>(k)] = dom.uv[ck];
      }
      if (r.v[0] == r.v[1] || r.v[1] == r.v[2] || r.v[0] == r.v[2]) {
        ++stats_.dropped_triangles;
        continue;
      }
      r.region = RegionLabel::Undecided;
      r.ksign = 0;
      b_.tris.push_back(r);
    }
  }

  // The surface's triangles from tri_start on, split along K = 0 where their corners'
  // certified signs differ (a certified bracket of the crossing on each such edge,
  // shared by the triangles on both sides), each piece tagged with its region.
  void split_at_parabolic(std::size_t tri_start) {
    std::vector<MeshSoup::Tri> mine(b_.tris.begin() + static_cast<std::ptrdiff_t>(tri_start),
                                    b_.tris.end());
    b_.tris.resize(tri_start);
    auto cross = [&](const MeshSoup::Tri& t, int k0, int k1) {
      const int a = t.v[static_cast<std::size_t>(k0)], c = t.v[static_cast<std::size_t>(k1)];
      const auto key = std::make_pair(std::min(a, c), std::max(a, c));
      const auto it = b_.crossing.find(key);
      if (it != b_.crossing.end()) return it->second;
      // Certified bracket [lo, hi] of a sign change of K along the corner-to-corner segment.
      const Vec2 pa = t.uv[static_cast<std::size_t>(k0)], pc = t.uv[static_cast<std::size_t>(k1)];
      const int sa = b_.kclass[static_cast<std::size_t>(a)];
      double lo = 0, hi = 1, root = -1;
      for (int step = 0; step < o_.crossing_steps; ++step) {
        const double m = 0.5 * (lo + hi);
        const Vec2 p = pa + m * (pc - pa);
        int sm = static_cast<int>(classifier_.kappa_sign(p.x(), p.y()).sign);
        // Along a kappa = 0 boundary edge the side is the one-sided sign.
        if (sm == 0) sm = boundary_zeros_.one_sided(p.x(), p.y());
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
        b_.parabolic[static_cast<std::size_t>(vid)] = 1;  // on the sign boundary (a jump)
        ++stats_.snapped;
      } else {
        const Vec2 p = pa + tm * (pc - pa);
        const PointLabel pl = classifier_.classify(p.x(), p.y());
        vid = static_cast<int>(b_.pos.size());
        b_.pos.push_back(s_.evaluate(p.x(), p.y()));
        b_.uv.push_back({static_cast<int>(si_), p.x(), p.y()});
        b_.label.push_back(pl.label);
        b_.K.push_back(pl.K);
        b_.normal.push_back(unit_normal(s_, p.x(), p.y(), flip_));
        b_.kclass.push_back(0);
        b_.parabolic.push_back(1);
        ++stats_.crossings;
      }
      b_.crossing.emplace(key, vid);
      return vid;
    };
    auto region_of = [&](const std::vector<int>& corners, int ksign) {
      for (int v : corners) {
        const SurfaceLabel l = b_.label[static_cast<std::size_t>(v)];
        if (ksign > 0 && (l == SurfaceLabel::Convex || l == SurfaceLabel::Concave)) {
          return l == SurfaceLabel::Convex ? RegionLabel::Convex : RegionLabel::Concave;
        }
        if (ksign < 0 && l == SurfaceLabel::Saddle) return RegionLabel::Saddle;
        if (ksign == 0 && l == SurfaceLabel::Developable) return RegionLabel::Developable;
        if (ksign == 0 && l == SurfaceLabel::Flat) return RegionLabel::Flat;
      }
      return RegionLabel::Undecided;
    };
    for (const MeshSoup::Tri& t : mine) {
      std::array<int, 3> k;
      for (int i = 0; i < 3; ++i)
        k[static_cast<std::size_t>(i)] =
            b_.kclass[static_cast<std::size_t>(t.v[static_cast<std::size_t>(i)])];
      const bool split = o_.split_parabolic && std::find(k.begin(), k.end(), 1) != k.end() &&
                         std::find(k.begin(), k.end(), -1) != k.end();
      if (!split) {
        MeshSoup::Tri r = t;
        r.ksign = *std::max_element(k.begin(), k.end()) > 0
                      ? 1
                      : (*std::min_element(k.begin(), k.end()) < 0 ? -1 : 0);
        r.region = region_of({t.v[0], t.v[1], t.v[2]}, r.ksign);
        b_.tris.push_back(r);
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
          MeshSoup::Tri r = t;  // corner uv of the parent grid triangle are not used again
          r.v = {p[0], p[i], p[i + 1]};
          r.ksign = ksign;
          r.region = reg;
          b_.tris.push_back(r);
        }
        if (p.size() < 3) ++stats_.dropped_triangles;
      };
      emit(pos_poly, 1);
      emit(neg_poly, -1);
    }
  }

  MeshSoup& b_;
  TessellationStats& stats_;
  const TessellationOptions& o_;
  std::size_t si_;
  const ModelSurface& ms_;
  const NurbsSurface& s_;
  bool flip_;
  PointClassifier classifier_;
  BoundaryZeros boundary_zeros_;
  double weld_eps_;
};

// ---------------------------------------------------------------- the whole mesh

}  // namespace
namespace detail {

// The Surface_mesh from the soup, with the vertices that some face uses; its property
// maps v:uv, v:normal, v:K, v:sign, v:parabolic, f:region, f:ksign.
void build_surface_mesh(const MeshSoup& b, TaggedMesh& out) {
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
  for (const MeshSoup::Tri& t : b.tris) {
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
  for (const MeshSoup::Tri& t : b.tris) {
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
}

}  // namespace detail
namespace {

// Parabolic edges, three kinds (chained separately, so a chain has one kind):
// 0 "interior": both ends on the parabolic set, faces on either side of opposite K sign.
// 1 "boundary": a boundary edge of a surface (one face) along which K = 0: both ends on
//   the parabolic set and, at the edge's mid point, K certainly 0 or of the sign opposite
//   to the face's (then K = 0 lies between the edge and the face, within the 1e-6 of the
//   edge that made its crossings snap onto the edge's vertices: the teapot body's top
//   circle, where K is -1e-14 on the edge and positive just inside). These curves have no
//   face of the other sign in this surface's mesh, but they are K = 0 all the same, and
//   the symbolic solver reports them ("boundary", or "interior" hugging the edge).
// 2 "discontinuity": a boundary edge of one surface lying along a boundary of another
//   surface whose face there has the opposite K sign: K jumps sign across a seam
//   between separate surfaces (the teapot's body/bottom and spout/tip seams). Not
//   K = 0, but a border of the sign regions all the same, which the gouge check needs
//   (the symbolic solver reports these as "discontinuity" curves).
class ParabolicEdges {
 public:
  ParabolicEdges(const Model& model, const TessellationOptions& o, const Mesh& m)
      : model_(model),
        o_(o),
        m_(m),
        vuv_(m.property_map<Mesh::Vertex_index, SurfaceUV>("v:uv").first),
        vp_(m.property_map<Mesh::Vertex_index, bool>("v:parabolic").first),
        fks_(m.property_map<Mesh::Face_index, int>("f:ksign").first),
        classifiers_(model.surfaces.size()) {}

  std::vector<MeshPolyline> run(double diag) {
    classify_edges();
    if (o_.seam_sign_changes && !open_edges_.empty()) add_seam_sign_changes(diag);
    std::vector<MeshPolyline> out;
    chain(out);
    return out;
  }

 private:
  struct BoundaryEdge {
    Mesh::Halfedge_index h;  ///< the halfedge with the face
    int ksign;               ///< of the face
  };

  PointClassifier& classifier(int surface) {
    auto& cl = classifiers_[static_cast<std::size_t>(surface)];
    const ModelSurface& ms = model_.surfaces[static_cast<std::size_t>(surface)];
    if (!cl) cl = std::make_unique<PointClassifier>(ms.surface, ms.flip_normal != o_.flip_normals);
    return *cl;
  }

  // Kinds 0 and 1; the boundary edges not on K = 0 are kept for the seams.
  void classify_edges() {
    const Mesh& m = m_;
    auto& vp = vp_;
    auto& vuv = vuv_;
    auto& fks = fks_;
    auto& adj = adj_;
    auto& open_edges = open_edges_;
    const Model& model = model_;
    for (const Mesh::Edge_index e : m.edges()) {
      Mesh::Halfedge_index h = m.halfedge(e);
      Mesh::Face_index f0 = m.face(h), f1 = m.face(m.opposite(h));
      int kind = 0;
      if (f0 != Mesh::null_face() && f1 != Mesh::null_face()) {
        if (!vp[m.source(h)] || !vp[m.target(h)]) continue;
        if (fks[f0] * fks[f1] >= 0) continue;
      } else {
        if (f0 == Mesh::null_face()) {
          h = m.opposite(h);
          std::swap(f0, f1);
        }
        if (f0 == Mesh::null_face() || fks[f0] == 0) continue;
        const SurfaceUV a = vuv[m.source(h)], c = vuv[m.target(h)];
        bool zero = false;
        if (vp[m.source(h)] && vp[m.target(h)] && a.surface == c.surface && a.surface >= 0) {
          const ModelSurface& ms = model.surfaces[static_cast<std::size_t>(a.surface)];
          if ((domain_sides(ms.surface, a.u, a.v) & domain_sides(ms.surface, c.u, c.v)) != 0) {
            const int mid = static_cast<int>(
                classifier(a.surface).kappa_sign(0.5 * (a.u + c.u), 0.5 * (a.v + c.v)).sign);
            zero = mid * fks[f0] <= 0;
          }
        }
        if (!zero) {
          open_edges.push_back({h, fks[f0]});
          continue;
        }
        kind = 1;
      }
      adj[kind][m.source(h)].push_back(h);
      adj[kind][m.target(h)].push_back(m.opposite(h));
    }
  }

  // Kind 2: boundary edges of one surface on a seam with another whose K there has the
  // opposite sign.
  void add_seam_sign_changes(double diag) {
    const Mesh& m = m_;
    auto& vuv = vuv_;
    auto& adj = adj_;
    const Model& model = model_;
    // Seams between surfaces, matched as the region map matches them: boundary patch
    // edges of two surfaces that coincide in 3-D at 7 samples, in the same or the
    // reversed direction (so the edge parameter carries over). Nearness of the mesh
    // chords is not enough: the teapot handle's lower end runs close to the body's seam
    // circle without being a seam.
    struct PatchEdge {
      int surface, side;      // side as in domain_sides: 0 u_min, 1 u_max, 2 v_min, 3 v_max
      double lo, hi;          // range of the parameter along the edge
      std::array<Vec3, 7> x;  // at `samples`
    };
    const double samples[7] = {0.0, 0.125, 0.375, 0.5, 0.625, 0.875, 1.0};
    auto edge_uv = [&](int surface, int side, double lo, double hi, double t) {
      const NurbsSurface& sf = model.surfaces[static_cast<std::size_t>(surface)].surface;
      const double a = std::min(lo + t * (hi - lo), hi);  // lo + (hi - lo) can round past hi
      switch (side) {
        case 0:
          return Vec2(sf.knots_u().front(), a);
        case 1:
          return Vec2(sf.knots_u().back(), a);
        case 2:
          return Vec2(a, sf.knots_v().front());
        default:
          return Vec2(a, sf.knots_v().back());
      }
    };
    std::vector<PatchEdge> pes;
    for (std::size_t si = 0; si < model.surfaces.size(); ++si) {
      const NurbsSurface& sf = model.surfaces[si].surface;
      const std::vector<double> bu = sf.knots_u().breakpoints(), bv = sf.knots_v().breakpoints();
      for (int side = 0; side < 4; ++side) {
        const std::vector<double>& along = side < 2 ? bv : bu;
        for (std::size_t k = 0; k + 1 < along.size(); ++k) {
          PatchEdge pe{static_cast<int>(si), side, along[k], along[k + 1], {}};
          for (int q = 0; q < 7; ++q) {
            const Vec2 p = edge_uv(pe.surface, side, pe.lo, pe.hi, samples[q]);
            pe.x[static_cast<std::size_t>(q)] = sf.evaluate(p.x(), p.y());
          }
          pes.push_back(pe);
        }
      }
    }
    const double same = 64e-9 * diag;  // the region map's edge matching tolerance
    std::vector<std::size_t> order(pes.size());
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(),
              [&](std::size_t x, std::size_t y) { return pes[x].x[3].x() < pes[y].x[3].x(); });
    // (surface, side) -> matches: this edge's index, the other's, direction.
    std::map<std::pair<int, int>, std::vector<std::array<std::size_t, 3>>> seams;
    for (std::size_t i = 0; i < order.size(); ++i) {
      const PatchEdge& pa = pes[order[i]];
      for (std::size_t j = i + 1; j < order.size(); ++j) {
        const PatchEdge& pb = pes[order[j]];
        if (pb.x[3].x() - pa.x[3].x() > same) break;
        if (pa.surface == pb.surface || (pa.x[3] - pb.x[3]).norm() > same) continue;
        for (const int d : {1, -1}) {
          bool ok = true;
          for (std::size_t q = 0; q < 7 && ok; ++q)
            ok = (pa.x[q] - pb.x[d > 0 ? q : 6 - q]).norm() <= same;
          if (!ok) continue;
          seams[{pa.surface, pa.side}].push_back({order[i], order[j], d > 0 ? 1u : 0u});
          seams[{pb.surface, pb.side}].push_back({order[j], order[i], d > 0 ? 1u : 0u});
          break;
        }
      }
    }
    for (const BoundaryEdge& be : open_edges_) {
      const SurfaceUV a = vuv[m.source(be.h)], c = vuv[m.target(be.h)];
      if (a.surface != c.surface || a.surface < 0) continue;
      const NurbsSurface& sf = model.surfaces[static_cast<std::size_t>(a.surface)].surface;
      const int sides = domain_sides(sf, a.u, a.v) & domain_sides(sf, c.u, c.v);
      bool matched = false;  // one entry per edge (a corner edge may lie on two seams)
      for (int side = 0; side < 4 && !matched; ++side) {
        if (!(sides & (1 << side))) continue;
        const auto it = seams.find({a.surface, side});
        if (it == seams.end()) continue;
        const double mid = side < 2 ? 0.5 * (a.v + c.v) : 0.5 * (a.u + c.u);
        for (const auto& [mine, theirs, forward] : it->second) {
          const PatchEdge& pe = pes[mine];
          if (mid < pe.lo || mid > pe.hi) continue;
          const double t = (mid - pe.lo) / (pe.hi - pe.lo);
          const PatchEdge& qe = pes[theirs];
          const Vec2 q = edge_uv(qe.surface, qe.side, qe.lo, qe.hi, forward ? t : 1 - t);
          // Certified sign of K on the other side of the seam, where it is not 0.
          const int other = static_cast<int>(classifier(qe.surface).kappa_sign(q.x(), q.y()).sign);
          if (other * be.ksign >= 0) continue;
          adj[2][m.source(be.h)].push_back(be.h);
          adj[2][m.target(be.h)].push_back(m.opposite(be.h));
          matched = true;
          break;
        }
      }
    }
  }

  // Each kind chained into polylines: from ends and junctions first, then the closed loops.
  void chain(std::vector<MeshPolyline>& out) {
    const Mesh& m = m_;
    auto& vuv = vuv_;
    std::map<Mesh::Edge_index, bool> seen;
    auto push = [&](MeshPolyline& pl, Mesh::Vertex_index v) {
      pl.vertices.push_back(v);
      pl.surface.push_back(vuv[v].surface);
      pl.uv.emplace_back(vuv[v].u, vuv[v].v);
      const MeshPoint& p = m.point(v);
      pl.xyz.emplace_back(p.x(), p.y(), p.z());
    };
    for (int kind = 0; kind < 3; ++kind) {
      auto& ad = adj_[kind];
      auto trace = [&](Mesh::Halfedge_index h) {
        MeshPolyline pl;
        pl.kind = kind == 0 ? CurveKind::Interior
                            : (kind == 1 ? CurveKind::Boundary : CurveKind::Discontinuity);
        push(pl, m.source(h));
        while (true) {
          seen[m.edge(h)] = true;
          const Mesh::Vertex_index w = m.target(h);
          if (w == pl.vertices.front()) {
            pl.closed = true;
            break;
          }
          push(pl, w);
          const auto& nb = ad[w];
          if (nb.size() != 2) break;  // an end or a junction: the chain stops
          const Mesh::Halfedge_index next = seen.count(m.edge(nb[0])) ? nb[1] : nb[0];
          if (seen.count(m.edge(next))) break;
          h = next;
        }
        out.push_back(std::move(pl));
      };
      // Chains from ends and junctions first, then the remaining closed loops.
      for (const auto& [v, hs] : ad) {
        if (hs.size() == 2) continue;
        for (const Mesh::Halfedge_index h : hs) {
          if (!seen.count(m.edge(h))) trace(h);
        }
      }
      for (const auto& [v, hs] : ad) {
        for (const Mesh::Halfedge_index h : hs) {
          if (!seen.count(m.edge(h))) trace(h);
        }
      }
    }
  }

  const Model& model_;
  const TessellationOptions& o_;
  const Mesh& m_;
  Mesh::Property_map<Mesh::Vertex_index, SurfaceUV> vuv_;
  Mesh::Property_map<Mesh::Vertex_index, bool> vp_;
  Mesh::Property_map<Mesh::Face_index, int> fks_;
  std::vector<std::unique_ptr<PointClassifier>> classifiers_;
  std::map<Mesh::Vertex_index, std::vector<Mesh::Halfedge_index>> adj_[3];
  std::vector<BoundaryEdge> open_edges_;
};

}  // namespace

namespace detail {

// The soup of every surface (SurfaceMesher), before the mesh is built.
MeshSoup tessellate_surfaces(const Model& model, const TessellationOptions& o, TaggedMesh& out) {
  if (model.surfaces.empty()) throw ArgumentError("tessellate: empty model");
  if (!(o.chordal >= 0) || !(o.chordal_relative > 0) || o.min_segments_per_span < 1 ||
      o.max_segments_per_span < o.min_segments_per_span || o.crossing_steps < 1 ||
      o.crossing_steps > 60) {
    throw ArgumentError("tessellate: option out of range");
  }
  const double diag = model.control_box().diagonal();
  if (!(diag > 0))
    throw ArgumentError("tessellate: the model has size 0 (do its control points all coincide?)");
  const double tol = o.chordal > 0 ? o.chordal : o.chordal_relative * diag;
  out.chordal = tol;
  MeshSoup b;
  ProgressCounter progress(o.progress, "tessellation", static_cast<long>(model.surfaces.size()));
  for (std::size_t si = 0; si < model.surfaces.size(); ++si) {
    SurfaceMesher(b, out.stats, o, si, model.surfaces[si], 1e-10 * diag).run(tol);
    progress.step();
  }
  return b;
}

std::vector<MeshPolyline> parabolic_edges(const Model& model, const TessellationOptions& o,
                                          const Mesh& mesh, double diag) {
  return ParabolicEdges(model, o, mesh).run(diag);
}

}  // namespace detail

std::vector<SoupTriangle> tessellate_soup(const Model& model, const TessellationOptions& o) {
  TaggedMesh unused;
  const MeshSoup b = detail::tessellate_surfaces(model, o, unused);
  std::vector<SoupTriangle> out;
  out.reserve(b.tris.size());
  for (const MeshSoup::Tri& t : b.tris) {
    SoupTriangle s;
    for (int k = 0; k < 3; ++k)
      s.p[static_cast<std::size_t>(k)] =
          b.pos[static_cast<std::size_t>(t.v[static_cast<std::size_t>(k)])];
    s.surface = b.uv[static_cast<std::size_t>(t.v[0])].surface;
    out.push_back(s);
  }
  return out;
}

TaggedMesh tessellate(const Model& model, const TessellationOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  TaggedMesh out;
  const MeshSoup b = detail::tessellate_surfaces(model, o, out);
  const double diag = model.control_box().diagonal();
  detail::build_surface_mesh(b, out);
  if (o.classify) out.parabolic = detail::parabolic_edges(model, o, out.mesh, diag);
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
    r.add(reg[f], CGAL::Polygon_mesh_processing::face_area(f, m));
  }
  return r;
}

std::vector<RegionTotals> mesh_region_areas_by_surface(const TaggedMesh& tm, std::size_t count) {
  // A face belongs to the surface of its first vertex: faces never span two surfaces.
  std::vector<RegionTotals> mesh(count);
  const Mesh& m = tm.mesh;
  const auto vuv = m.property_map<Mesh::Vertex_index, SurfaceUV>("v:uv").first;
  const auto reg = m.property_map<Mesh::Face_index, RegionLabel>("f:region").first;
  for (const Mesh::Face_index f : m.faces()) {
    std::array<Vec3, 3> x;
    int surface = -1, k = 0;
    for (const Mesh::Vertex_index v : m.vertices_around_face(m.halfedge(f))) {
      const MeshPoint& p = m.point(v);
      if (k == 0) surface = vuv[v].surface;
      if (k < 3) x[static_cast<std::size_t>(k)] = Vec3(p.x(), p.y(), p.z());
      ++k;
    }
    if (surface < 0 || static_cast<std::size_t>(surface) >= count || k != 3) continue;
    mesh[static_cast<std::size_t>(surface)].add(reg[f],
                                                0.5 * (x[1] - x[0]).cross(x[2] - x[0]).norm());
  }
  return mesh;
}

}  // namespace regionmill
