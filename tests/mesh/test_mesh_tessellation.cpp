// Tagged mesh: topology (torus closed, manifold, no degenerate faces), parabolic
// polylines against the analytic circles, vertex and face labels against the
// certified cells of the symbolic region map, and area convergence.
#include <catch2/catch.hpp>

#include <CGAL/Polygon_mesh_processing/manifoldness.h>
#include <CGAL/Polygon_mesh_processing/shape_predicates.h>
#include <CGAL/boost/graph/helpers.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include <regionmill/classification/point_curvature.h>
#include <regionmill/classification/region_map.h>
#include <regionmill/gouge/gouge_cross_check.h>
#include <regionmill/io/surface_reader.h>
#include <regionmill/kernel/analytic_surfaces.h>
#include <regionmill/mesh/tessellation.h>

using namespace regionmill;
namespace PMP = CGAL::Polygon_mesh_processing;

namespace {

Model torus_model() {
  Model m;
  ModelSurface s{"torus", analytic::torus(2.0, 1.0), false, {}, ""};
  m.surfaces.push_back(s);
  return m;
}

const Model& teapot() {
  static const Model m = read_model(REGIONMILL_SOURCE_DIR "/data/teapot.bpt");
  return m;
}

// Strictly inside a counter-clockwise convex polygon, by a margin relative to its size.
bool inside(const std::vector<Vec2>& poly, const Vec2& p) {
  double size = 0;
  for (const Vec2& q : poly) size = std::max(size, (q - poly[0]).norm());
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Vec2 a = poly[i], b = poly[(i + 1) % poly.size()];
    const Vec2 e = b - a, w = p - a;
    if (e.x() * w.y() - e.y() * w.x() <= 1e-9 * size * e.norm()) return false;
  }
  return true;
}

bool agrees(RegionLabel piece, SurfaceLabel v) {
  switch (piece) {
    case RegionLabel::Convex:
      return v == SurfaceLabel::Convex;
    case RegionLabel::Concave:
      return v == SurfaceLabel::Concave;
    case RegionLabel::Saddle:
      return v == SurfaceLabel::Saddle;
    default:
      return true;
  }
}

// Every mesh vertex strictly inside a certified convex/concave/saddle piece has that label,
// and so has every face whose three vertices are inside one. Returns the vertices checked.
long check_against_map(const TaggedMesh& tm, const RegionMap& map) {
  const Mesh& m = tm.mesh;
  const auto vuv = m.property_map<Mesh::Vertex_index, SurfaceUV>("v:uv").first;
  const auto vs = m.property_map<Mesh::Vertex_index, SurfaceLabel>("v:sign").first;
  const auto freg = m.property_map<Mesh::Face_index, RegionLabel>("f:region").first;
  std::vector<std::vector<Mesh::Vertex_index>> by_surface;
  for (const Mesh::Vertex_index v : m.vertices()) {
    const std::size_t s = static_cast<std::size_t>(vuv[v].surface);
    if (by_surface.size() <= s) by_surface.resize(s + 1);
    by_surface[s].push_back(v);
  }
  long checked = 0, faces_checked = 0;
  for (const RegionPiece& p : map.pieces) {
    if (p.label != RegionLabel::Convex && p.label != RegionLabel::Concave &&
        p.label != RegionLabel::Saddle)
      continue;
    Vec2 lo = p.uv[0], hi = p.uv[0];
    for (const Vec2& q : p.uv) {
      lo = lo.cwiseMin(q);
      hi = hi.cwiseMax(q);
    }
    if (static_cast<std::size_t>(p.surface) >= by_surface.size()) continue;
    for (const Mesh::Vertex_index v : by_surface[static_cast<std::size_t>(p.surface)]) {
      const Vec2 q(vuv[v].u, vuv[v].v);
      if (q.x() < lo.x() || q.y() < lo.y() || q.x() > hi.x() || q.y() > hi.y() || !inside(p.uv, q))
        continue;
      ++checked;
      INFO("surface " << p.surface << " (" << q.x() << ", " << q.y() << ") piece "
                      << to_string(p.label) << " vertex " << to_string(vs[v]));
      REQUIRE(agrees(p.label, vs[v]));
      for (const Mesh::Face_index f : m.faces_around_target(m.halfedge(v))) {
        if (f == Mesh::null_face()) continue;
        bool all = true;
        for (const Mesh::Vertex_index w : m.vertices_around_face(m.halfedge(f))) {
          all = all && vuv[w].surface == p.surface && inside(p.uv, Vec2(vuv[w].u, vuv[w].v));
        }
        if (!all) continue;
        ++faces_checked;
        REQUIRE(freg[f] == p.label);
      }
    }
  }
  CHECK(faces_checked > 0);
  return checked;
}

double distance_to_circle(const Vec3& p, double R, double z) {
  return std::hypot(std::hypot(p.x(), p.y()) - R, p.z() - z);
}

}  // namespace

TEST_CASE("Torus mesh: closed, manifold, genus 1, no degenerate faces, every face one region",
          "[algorithms][mesh]") {
  const TaggedMesh tm = tessellate(torus_model());
  const Mesh& m = tm.mesh;
  CHECK(tm.stats.rejected_faces == 0);
  CHECK(CGAL::is_triangle_mesh(m));
  CHECK(CGAL::is_closed(m));
  CHECK(CGAL::is_valid_polygon_mesh(m));
  std::vector<Mesh::Halfedge_index> nm;  // one halfedge per non-manifold vertex
  PMP::non_manifold_vertices(m, std::back_inserter(nm));
  CHECK(nm.empty());
  std::vector<Mesh::Face_index> deg;
  PMP::degenerate_faces(m, std::back_inserter(deg));
  CHECK(deg.empty());
  // Euler characteristic 0: the seams u = 0 / 1 and v = 0 / 1 were welded.
  CHECK(static_cast<long>(m.number_of_vertices()) - static_cast<long>(m.number_of_edges()) +
            static_cast<long>(m.number_of_faces()) ==
        0);
  // Outer half convex, inner half saddle: both present, nothing undecided.
  const RegionTotals a = mesh_region_areas(tm);
  CHECK(a.undecided == 0);
  CHECK(a.convex > 0);
  CHECK(a.saddle > 0);
  CHECK(a.concave == 0);
  // Unit normals agree with the face orientation (outward torus normal).
  const auto vn = m.property_map<Mesh::Vertex_index, MeshVector>("v:normal").first;
  for (const Mesh::Vertex_index v : m.vertices()) {
    const MeshPoint& p = m.point(v);
    const double rho = std::hypot(p.x(), p.y());
    const Vec3 outward(p.x() - 2 * p.x() / rho, p.y() - 2 * p.y() / rho, p.z());
    const Vec3 n(vn[v].x(), vn[v].y(), vn[v].z());
    REQUIRE(n.norm() == Approx(1.0).epsilon(1e-9));
    REQUIRE(n.dot(outward.normalized()) > 1 - 1e-6);
  }
}

TEST_CASE(
    "Torus mesh: parabolic polylines are the circles z = +-r, radius R, within the chordal "
    "tolerance",
    "[algorithms][mesh]") {
  for (const double rel : {3e-3, 1e-3}) {
    TessellationOptions o;
    o.chordal_relative = rel;
    const TaggedMesh tm = tessellate(torus_model(), o);
    INFO("chordal " << tm.chordal);
    REQUIRE(tm.parabolic.size() == 2);
    int top = 0;
    for (const MeshPolyline& pl : tm.parabolic) {
      CHECK(pl.closed);
      REQUIRE(pl.xyz.size() >= 8);
      const double z = pl.xyz[0].z() > 0 ? 1.0 : -1.0;
      top += z > 0;
      double length = 0;
      for (std::size_t i = 0; i < pl.xyz.size(); ++i) {
        const Vec3& p = pl.xyz[i];
        const Vec3& q = pl.xyz[(i + 1) % pl.xyz.size()];
        CHECK(distance_to_circle(p, 2.0, z) <= 1e-9);
        CHECK(distance_to_circle(0.5 * (p + q), 2.0, z) <= tm.chordal);
        length += (q - p).norm();
      }
      // A closed polygon inscribed in the circle: length just below 2 pi R.
      CHECK(length <= 4 * M_PI);
      CHECK(length >= 4 * M_PI - 10 * tm.chordal);
    }
    CHECK(top == 1);
  }
}

TEST_CASE("Torus and teapot meshes: labels never contradict a certified cell of the region map",
          "[algorithms][mesh][regions]") {
  {
    const TaggedMesh tm = tessellate(torus_model());
    const RegionMap map = compute_region_map(torus_model());
    CHECK(check_against_map(tm, map) > 1000);
  }
  {
    TessellationOptions o;
    o.flip_normals = true;
    const TaggedMesh tm = tessellate(teapot(), o);
    CHECK(tm.stats.rejected_faces == 0);
    CHECK(tm.stats.crossings > 0);  // the teapot's parabolic curves cross patch interiors
    std::vector<Mesh::Face_index> deg;
    PMP::degenerate_faces(tm.mesh, std::back_inserter(deg));
    CHECK(deg.empty());
    RegionMapOptions ro;
    ro.flip_normals = true;
    const RegionMap map = compute_region_map(teapot(), ro);
    CHECK(check_against_map(tm, map) > 1000);
    // Faces were split: every face's vertices lie on one side of K = 0, except vertices on
    // knot lines, whose label is one side's where K jumps across a C1 seam.
    const Mesh& m = tm.mesh;
    const auto vuv = m.property_map<Mesh::Vertex_index, SurfaceUV>("v:uv").first;
    auto on_knot_line = [&](Mesh::Vertex_index v) {
      const NurbsSurface& s = teapot().surfaces[static_cast<std::size_t>(vuv[v].surface)].surface;
      const auto bu = s.knots_u().breakpoints(), bv = s.knots_v().breakpoints();
      return std::find(bu.begin(), bu.end(), vuv[v].u) != bu.end() ||
             std::find(bv.begin(), bv.end(), vuv[v].v) != bv.end();
    };
    long interior = 0;
    const auto vs = m.property_map<Mesh::Vertex_index, SurfaceLabel>("v:sign").first;
    const auto vp = m.property_map<Mesh::Vertex_index, bool>("v:parabolic").first;
    for (const Mesh::Face_index f : m.faces()) {
      bool pos = false, neg = false;
      for (const Mesh::Vertex_index v : m.vertices_around_face(m.halfedge(f))) {
        if (vp[v] || on_knot_line(v)) continue;
        ++interior;
        pos = pos || vs[v] == SurfaceLabel::Convex || vs[v] == SurfaceLabel::Concave;
        neg = neg || vs[v] == SurfaceLabel::Saddle;
      }
      REQUIRE(!(pos && neg));
    }
    CHECK(interior > 1000);

    // Inserted crossings lie on K = 0 to 2^-30 of their edge: within the chordal tolerance
    // of the symbolic curves (including the sign jumps across C1 seams, where crossings
    // closed on an edge end). Grid vertices where K = 0 exactly are left out: they are
    // certified zeros, but the symbolic polylines need not pass through each of them.
    auto point_segment = [](const Vec3& p, const Vec3& a, const Vec3& c) {
      const Vec3 d = c - a;
      const double l2 = d.squaredNorm();
      const double t = l2 > 0 ? std::clamp((p - a).dot(d) / l2, 0.0, 1.0) : 0.0;
      return (p - (a + t * d)).norm();
    };
    double worst = 0;
    long crossings = 0;
    for (const MeshPolyline& pl : tm.parabolic) {
      for (std::size_t i = 0; i < pl.xyz.size(); ++i) {
        if (vs[pl.vertices[i]] == SurfaceLabel::Parabolic) continue;
        ++crossings;
        double best = std::numeric_limits<double>::infinity();
        for (const ParabolicCurve& c : map.curves) {
          for (std::size_t k = 0; k + 1 < c.xyz.size(); ++k)
            best = std::min(best, point_segment(pl.xyz[i], c.xyz[k], c.xyz[k + 1]));
        }
        worst = std::max(worst, best);
      }
    }
    INFO("worst distance " << worst << ", chordal " << tm.chordal);
    CHECK(crossings > 500);
    CHECK(worst <= tm.chordal);
  }
}

TEST_CASE("Torus mesh: region areas converge to the symbolic ones as the chordal tolerance shrinks",
          "[algorithms][mesh][regions]") {
  const RegionMap map = compute_region_map(torus_model());
  // Analytic: outer half 2 pi r (pi R + 2 r), inner half 2 pi r (pi R - 2 r).
  CHECK(map.totals.convex == Approx(2 * M_PI * (2 * M_PI + 2)).epsilon(1e-6));
  CHECK(map.totals.saddle == Approx(2 * M_PI * (2 * M_PI - 2)).epsilon(1e-6));
  double last = 1e300;
  for (const double rel : {1e-2, 3e-3, 1e-3, 3e-4}) {
    TessellationOptions o;
    o.chordal_relative = rel;
    const TaggedMesh tm = tessellate(torus_model(), o);
    const RegionTotals a = mesh_region_areas(tm);
    const double err =
        std::abs(a.convex - map.totals.convex) + std::abs(a.saddle - map.totals.saddle);
    INFO("chordal " << rel << " error " << err);
    CHECK(err < last);
    // An inscribed mesh loses O(chordal) of the area: a few chordal widths times the total.
    CHECK(err <= 4 * tm.chordal * map.totals.total());
    last = err;
  }
  CHECK(last < 1e-2 * map.totals.total());
}

TEST_CASE(
    "Teapot mesh: an interior K = 0 curve ending on a kappa = 0 boundary edge ends where it "
    "meets it, and the edge is a boundary polyline",
    "[algorithms][mesh]") {
  // Handle surface 13: kappa = u g(u, v) with g(0, v) of the sign of (1 - 2v) times a
  // positive factor (kappa vanishes identically on u = 0), so the interior curve g = 0
  // meets the edge at v = 1/2, between the grid vertices v = 8/17 and 9/17. Exact zeros
  // at grid vertices used to count as "no side", and the mesh polyline ended on a grid
  // vertex 0.0099 from the curve.
  const NurbsSurface& s13 = teapot().surfaces[13].surface;
  REQUIRE(CGAL::sign(point_numerators<Exact>(s13, 0.0, 0.25).kappa) == CGAL::ZERO);
  REQUIRE(CGAL::sign(point_numerators<Exact>(s13, 1e-3, 0.25).kappa) !=
          CGAL::sign(point_numerators<Exact>(s13, 1e-3, 0.75).kappa));
  TessellationOptions o;
  o.flip_normals = true;
  const TaggedMesh tm = tessellate(teapot(), o);
  const Mesh& m = tm.mesh;
  const auto vuv = m.property_map<Mesh::Vertex_index, SurfaceUV>("v:uv").first;
  const auto vp = m.property_map<Mesh::Vertex_index, bool>("v:parabolic").first;
  bool junction = false;
  for (const MeshPolyline& pl : tm.parabolic) {
    if (pl.kind != CurveKind::Interior) continue;
    for (const Mesh::Vertex_index v : {pl.vertices.front(), pl.vertices.back()}) {
      if (vuv[v].surface == 13 && vuv[v].u == 0) {
        INFO("end of the interior polyline at v = " << vuv[v].v);
        CHECK(std::abs(vuv[v].v - 0.5) <= 1e-8);  // 2^-30 of a grid step
        junction = true;
      }
    }
  }
  CHECK(junction);
  // Every mesh vertex on u = 0 of surface 13 is on a "boundary" polyline.
  std::vector<Mesh::Vertex_index> on_boundary;
  for (const MeshPolyline& pl : tm.parabolic)
    if (pl.kind == CurveKind::Boundary)
      on_boundary.insert(on_boundary.end(), pl.vertices.begin(), pl.vertices.end());
  long edge_vertices = 0;
  for (const Mesh::Vertex_index v : m.vertices()) {
    if (vuv[v].surface != 13 || vuv[v].u != 0) continue;
    ++edge_vertices;
    CHECK(vp[v]);
    CHECK(std::find(on_boundary.begin(), on_boundary.end(), v) != on_boundary.end());
  }
  CHECK(edge_vertices > 10);
}

TEST_CASE(
    "Teapot mesh: parabolic polylines and symbolic K = 0 curves within the chordal tolerance, "
    "both ways",
    "[algorithms][mesh][regions]") {
  TessellationOptions o;
  o.flip_normals = true;  // as the CLI's --flip-normals
  const TaggedMesh tm = tessellate(teapot(), o);
  RegionMapOptions ro;
  ro.flip_normals = true;
  const RegionMap map = compute_region_map(teapot(), ro);
  const ParabolicHausdorff h = parabolic_hausdorff(tm, map, 8);
  INFO("chordal " << tm.chordal << ", mesh to symbolic " << h.mesh_to_symbolic
                  << ", symbolic to mesh " << h.symbolic_to_mesh << ", seam sign changes "
                  << h.discontinuity_curves << " at " << h.discontinuity_to_mesh);
  CHECK(h.mesh_to_symbolic <= tm.chordal);
  CHECK(h.symbolic_to_mesh <= tm.chordal);
  // The sign jumps across the seams between separate surfaces (rim/body, body/bottom,
  // spout body/tip), measured apart: the mesh has "discontinuity" polylines for them.
  CHECK(h.discontinuity_curves >= 3);
  CHECK(h.discontinuity_to_mesh <= tm.chordal);
  long jumps = 0;
  for (const MeshPolyline& pl : tm.parabolic) jumps += pl.kind == CurveKind::Discontinuity;
  CHECK(jumps >= 8);  // at least the body/bottom seam: 4 lower-body and 4 bottom surfaces

  // Without them the mesh's sign borders miss those seams (no K = 0 there, and no face of
  // the other sign within one surface): the symbolic jumps are far from every polyline.
  o.seam_sign_changes = false;
  const TaggedMesh without = tessellate(teapot(), o);
  const ParabolicHausdorff hw = parabolic_hausdorff(without, map, 8);
  CHECK(hw.discontinuity_to_mesh > 10 * tm.chordal);
  CHECK(hw.symbolic_to_mesh <= tm.chordal);  // the K = 0 curves do not depend on it
}
