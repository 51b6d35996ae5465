// Trimmed faces in the tagged mesh: the constrained Delaunay triangulation of the trimmed
// (u, v) domain. Checked against analytic areas (Green's theorem with Gauss-Legendre
// quadrature of the area density), the trim loops themselves (no vertex outside, every
// loop vertex on the mesh boundary, every boundary vertex on a loop), the topology of the
// face, the parabolic line of a Monge patch clipped to the face, and on real CAD faces
// against the region map's trimmed areas.
#include <catch2/catch.hpp>

#include <CGAL/Polygon_mesh_processing/border.h>
#include <CGAL/Polygon_mesh_processing/manifoldness.h>
#include <CGAL/Polygon_mesh_processing/shape_predicates.h>
#include <CGAL/boost/graph/helpers.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include <regionmill/classification/region_map.h>
#include <regionmill/io/surface_reader.h>
#include <regionmill/kernel/analytic_surfaces.h>
#include <regionmill/kernel/trim_loops.h>
#include <regionmill/mesh/tessellation.h>

using namespace regionmill;
namespace PMP = CGAL::Polygon_mesh_processing;

namespace {

/// z = -x^3 - y^2 on [-1, 1]^2 ((u, v) in [0, 1]^2, x = 2u - 1, y = 2v - 1): convex for
/// x > 0, saddle for x < 0 (upward normal), parabolic line x = 0 (u = 1/2).
NurbsSurface monge() {
  const double cx[4] = {-1, 1, -1, 1}, cy[3] = {1, -1, 1};
  std::vector<Vec3> p;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 3; ++j) p.push_back(Vec3(-1 + 2.0 * i / 3, -1.0 + j, -cx[i] - cy[j]));
  return NurbsSurface(3, 2, {0, 0, 0, 0, 1, 1, 1, 1}, {0, 0, 0, 1, 1, 1}, p);
}
/// |S_u x S_v| of monge() at (u, v), from the formula (not from the library).
double monge_density(double u, double v) {
  const double x = 2 * u - 1, y = 2 * v - 1;
  return 4 * std::sqrt(1 + 9 * x * x * x * x + 4 * y * y);
}

/// Non-convex outer loop: the star r(t) = r0 + a cos(5 t) around c, counter-clockwise.
TrimLoop star_loop(Vec2 c, double r0, double a, int n) {
  TrimLoop l;
  l.outer = true;
  for (int k = 0; k < n; ++k) {
    const double t = 2 * M_PI * k / n;
    l.uv.push_back(c + (r0 + a * std::cos(5 * t)) * Vec2(std::cos(t), std::sin(t)));
  }
  return l;
}
/// A circular hole: regular n-gon, clockwise.
TrimLoop hole_loop(Vec2 c, double r, int n) {
  TrimLoop l;
  l.outer = false;
  for (int k = 0; k < n; ++k) {
    const double t = -2 * M_PI * k / n;
    l.uv.push_back(c + r * Vec2(std::cos(t), std::sin(t)));
  }
  return l;
}

/// Integral of f(u, v) over the part u >= u_cut of the face the loops bound (outer
/// counter-clockwise, holes clockwise; u_cut = -inf: all of it), by Green's theorem: the
/// sum over the loop edges of the integral of F(u, v) dv, F(u, v) = the integral of f(s, v)
/// ds from u_cut to max(u, u_cut) (from u_ref when there is no cut). Both integrals by
/// 16-point Gauss-Legendre, each edge split where it crosses u = u_cut (F has a kink
/// there), so with f smooth every edge's share is accurate to rounding.
template <class F>
double face_integral(const std::vector<TrimLoop>& loops, F&& f, double u_ref,
                     double u_cut = -std::numeric_limits<double>::infinity()) {
  static const double x[8] = {0.0950125098376374, 0.2816035507792589, 0.4580167776572274,
                              0.6178762444026438, 0.7554044083550030, 0.8656312023878318,
                              0.9445750230732326, 0.9894009349916499};
  static const double w[8] = {0.1894506104550685, 0.1826034150449236, 0.1691565193950025,
                              0.1495959888165767, 0.1246289712555339, 0.0951585116824928,
                              0.0622535239386479, 0.0271524594117541};
  auto gauss = [&](auto&& g, double a, double b) {
    const double m = 0.5 * (a + b), h = 0.5 * (b - a);
    double s = 0;
    for (int i = 0; i < 8; ++i) s += w[i] * (g(m - h * x[i]) + g(m + h * x[i]));
    return s * h;
  };
  const bool cut = std::isfinite(u_cut);
  const double lower = cut ? u_cut : u_ref;
  auto inner = [&](const Vec2& p) {
    const double u = cut ? std::max(p.x(), u_cut) : p.x();
    return u == lower ? 0.0 : gauss([&](double s) { return f(s, p.y()); }, lower, u);
  };
  double sum = 0;
  for (const TrimLoop& l : loops) {
    for (std::size_t k = 0; k < l.uv.size(); ++k) {
      const Vec2 a = l.uv[k], b = l.uv[(k + 1) % l.uv.size()];
      if (a.y() == b.y()) continue;  // dv = 0
      std::vector<double> ts{0.0, 1.0};
      if (cut && (a.x() - u_cut) * (b.x() - u_cut) < 0)
        ts.insert(ts.begin() + 1, (u_cut - a.x()) / (b.x() - a.x()));
      for (std::size_t i = 0; i + 1 < ts.size(); ++i)
        sum += gauss([&](double t) { return inner(a + t * (b - a)) * (b.y() - a.y()); }, ts[i],
                     ts[i + 1]);
    }
  }
  return sum;
}

double polygon_distance(const std::vector<TrimLoop>& loops, const Vec2& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const TrimLoop& l : loops) {
    for (std::size_t k = 0; k < l.uv.size(); ++k) {
      const Vec2 a = l.uv[k], b = l.uv[(k + 1) % l.uv.size()];
      const Vec2 d = b - a;
      const double t = std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
      best = std::min(best, (p - (a + t * d)).norm());
    }
  }
  return best;
}

double point_segment(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 d = b - a;
  const double l2 = d.squaredNorm();
  const double t = l2 > 0 ? std::clamp((p - a).dot(d) / l2, 0.0, 1.0) : 0.0;
  return (p - (a + t * d)).norm();
}

Vec3 point_of(const Mesh& m, Mesh::Vertex_index v) {
  const MeshPoint& p = m.point(v);
  return Vec3(p.x(), p.y(), p.z());
}

double mesh_area(const Mesh& m) {
  double a = 0;
  for (const Mesh::Face_index f : m.faces()) {
    std::vector<Vec3> x;
    for (const Mesh::Vertex_index v : m.vertices_around_face(m.halfedge(f)))
      x.push_back(point_of(m, v));
    a += 0.5 * (x[1] - x[0]).cross(x[2] - x[0]).norm();
  }
  return a;
}

/// The checks every trimmed single-face mesh must pass: a valid manifold triangle mesh with
/// `cycles` boundary cycles; no vertex outside the loops; every boundary vertex on a loop;
/// every loop vertex (evaluated on the surface) on the mesh boundary.
void check_trimmed_face(const TaggedMesh& tm, const Model& model, int cycles) {
  const ModelSurface& face = model.surfaces.at(0);
  const Mesh& m = tm.mesh;
  const auto vuv = m.property_map<Mesh::Vertex_index, SurfaceUV>("v:uv").first;
  CHECK(tm.stats.trimmed_surfaces == 1);
  CHECK(tm.stats.rejected_faces == 0);
  CHECK(CGAL::is_triangle_mesh(m));
  CHECK(CGAL::is_valid_polygon_mesh(m));
  CHECK(!CGAL::is_closed(m));
  std::vector<Mesh::Halfedge_index> nm;
  PMP::non_manifold_vertices(m, std::back_inserter(nm));
  CHECK(nm.empty());
  std::vector<Mesh::Face_index> deg;
  PMP::degenerate_faces(m, std::back_inserter(deg));
  CHECK(deg.empty());
  std::vector<Mesh::Halfedge_index> bc;
  PMP::extract_boundary_cycles(m, std::back_inserter(bc));
  CHECK(static_cast<int>(bc.size()) == cycles);
  // Euler characteristic of a disk with (cycles - 1) holes: 2 - cycles.
  CHECK(static_cast<long>(m.number_of_vertices()) - static_cast<long>(m.number_of_edges()) +
            static_cast<long>(m.number_of_faces()) ==
        2 - cycles);
  double size = 0;
  for (const TrimLoop& l : face.trims)
    for (const Vec2& q : l.uv) size = std::max(size, (q - face.trims[0].uv[0]).norm());
  const double eps = 1e-9 * size;
  long outside = 0, boundary_off_loop = 0;
  std::vector<Vec3> boundary_xyz;
  std::vector<std::array<Vec3, 2>> boundary_edges;
  for (const Mesh::Vertex_index v : m.vertices()) {
    const Vec2 q(vuv[v].u, vuv[v].v);
    const double d = polygon_distance(face.trims, q);
    if (!inside_trims(face, q) && d > eps) ++outside;
    if (m.is_border(v) && d > eps) ++boundary_off_loop;
  }
  for (const Mesh::Halfedge_index h : m.halfedges())
    if (m.is_border(h))
      boundary_edges.push_back({point_of(m, m.source(h)), point_of(m, m.target(h))});
  CHECK(outside == 0);
  CHECK(boundary_off_loop == 0);
  // Loop vertices lie on the mesh boundary (they are vertices of it).
  const double diag = model.control_box().diagonal();
  double worst = 0;
  for (const TrimLoop& l : face.trims) {
    for (const Vec2& q : l.uv) {
      const Vec3 x = face.surface.evaluate(q.x(), q.y());
      double best = std::numeric_limits<double>::infinity();
      for (const auto& e : boundary_edges) best = std::min(best, point_segment(x, e[0], e[1]));
      worst = std::max(worst, best);
    }
  }
  INFO("largest distance from a loop vertex to the mesh boundary " << worst);
  CHECK(worst <= 1e-9 * diag);
}

/// z = -x^3 - y^2 trimmed by a five-pointed star with a circular hole that the parabolic
/// line u = 1/2 crosses.
ModelSurface monge_face() {
  return {"monge",
          monge(),
          false,
          {star_loop(Vec2(0.5, 0.5), 0.36, 0.08, 500), hole_loop(Vec2(0.42, 0.55), 0.1, 160)},
          ""};
}

}  // namespace

TEST_CASE(
    "Trimmed plane: the mesh is the trimmed face exactly, nothing outside, loops on its "
    "boundary",
    "[algorithms][mesh][trims]") {
  Model model;
  ModelSurface face{
      "plane",
      analytic::plane(),
      false,
      {star_loop(Vec2(0.5, 0.5), 0.36, 0.08, 300), hole_loop(Vec2(0.42, 0.55), 0.1, 96)},
      ""};
  model.surfaces.push_back(face);
  const TaggedMesh tm = tessellate(model);
  check_trimmed_face(tm, model, 2);
  // The plane z = 0 on [0, 3]^2: the mesh is flat, so its area is the polygon's, 9 x its
  // (u, v) area, to rounding.
  const double exact = 9 * trimmed_uv_area(face);
  // The quadrature of the other tests, on a constant density.
  CHECK(face_integral(
            face.trims, [](double, double) { return 9.0; }, 0.0) == Approx(exact).epsilon(1e-12));
  CHECK(mesh_area(tm.mesh) == Approx(exact).epsilon(1e-12));
  const RegionTotals a = mesh_region_areas(tm);
  CHECK(a.flat == Approx(exact).epsilon(1e-12));
  // The untrimmed plane for comparison: the whole square.
  model.surfaces[0].trims.clear();
  CHECK(mesh_area(tessellate(model).mesh) == Approx(9.0).epsilon(1e-12));
  // Loops leaving the parameter rectangle: the face is their part inside it.
  model.surfaces[0].trims = {star_loop(Vec2(0.9, 0.5), 0.36, 0.08, 300)};
  const TaggedMesh clipped = tessellate(model);
  const RegionMap map = compute_region_map(model);
  CHECK(mesh_area(clipped.mesh) == Approx(map.totals.flat).epsilon(1e-9));
  CHECK(map.totals.flat < 9 * signed_area(model.surfaces[0].trims[0].uv) - 0.1);
  const auto vuv = clipped.mesh.property_map<Mesh::Vertex_index, SurfaceUV>("v:uv").first;
  for (const Mesh::Vertex_index v : clipped.mesh.vertices()) REQUIRE(vuv[v].u <= 1.0);
}

TEST_CASE(
    "Trimmed Monge patch: area within the chordal bound of the analytic trimmed area, "
    "regions and the clipped parabolic line",
    "[algorithms][mesh][trims]") {
  Model model;
  model.surfaces.push_back(monge_face());
  const ModelSurface& face = model.surfaces[0];
  TessellationOptions o;
  o.chordal = 2e-4;
  const TaggedMesh tm = tessellate(model, o);
  check_trimmed_face(tm, model, 2);
  const double exact = face_integral(face.trims, monge_density, 0.0);
  // Convex part: x > 0, u > 1/2; the rest is saddle.
  const double convex = face_integral(face.trims, monge_density, 0.0, 0.5);
  const double saddle = exact - convex;
  // An inscribed mesh with deviation delta from the surface loses at most about
  // 2 |H| delta per unit area (first variation) plus the tangential term, which is of the
  // same order (delta ~ kappa h^2 / 8): |dA| <= 6 kappa_max delta A. kappa_max: |z_xx| =
  // 6 |x| <= 6 * 0.88 on the face, z_yy = 2.
  const double bound = 6 * (6 * 0.88) * tm.chordal;
  const RegionTotals a = mesh_region_areas(tm);
  INFO("mesh " << a.total() << " exact " << exact << " convex " << a.convex << " / " << convex
               << " saddle " << a.saddle << " / " << saddle);
  CHECK(std::abs(a.total() - exact) <= bound * exact);
  CHECK(std::abs(a.convex - convex) <= bound * convex);
  CHECK(std::abs(a.saddle - saddle) <= bound * saddle);
  CHECK(a.undecided == 0);
  CHECK(a.concave == 0);
  // The region map clips to the same loops: the mesh's region areas approach its areas.
  const RegionMap map = compute_region_map(model);
  CHECK(map.totals.total() == Approx(exact).epsilon(1e-6));
  CHECK(std::abs(a.convex - map.totals.convex) <= bound * convex + map.totals.undecided);
  CHECK(std::abs(a.saddle - map.totals.saddle) <= bound * saddle + map.totals.undecided);
  // The parabolic line u = 1/2 inside the face: the hole cuts it in two chains, which end
  // on the loops, where the line enters and leaves the face.
  const std::vector<std::pair<double, double>> runs =
      clip_iso_line(face, Direction::V, 0.5, 0.0, 1.0);
  REQUIRE(runs.size() == 2);
  REQUIRE(tm.parabolic.size() == 2);
  double length = 0, expected = 0;
  // (0, y, -y^2): length element sqrt(1 + 4 y^2) dy, y = 2 v - 1.
  auto arc = [](double y) { return 0.5 * y * std::sqrt(1 + 4 * y * y) + 0.25 * std::asinh(2 * y); };
  for (const auto& [lo, hi] : runs) expected += arc(2 * hi - 1) - arc(2 * lo - 1);
  std::multiset<double> ends;
  for (const MeshPolyline& pl : tm.parabolic) {
    CHECK(pl.kind == CurveKind::Interior);
    CHECK(!pl.closed);
    for (const Vec2& q : pl.uv) CHECK(std::abs(q.x() - 0.5) < 1e-8);
    for (std::size_t i = 0; i + 1 < pl.xyz.size(); ++i)
      length += (pl.xyz[i + 1] - pl.xyz[i]).norm();
    ends.insert(std::min(pl.uv.front().y(), pl.uv.back().y()));
    ends.insert(std::max(pl.uv.front().y(), pl.uv.back().y()));
  }
  auto e = ends.begin();
  for (const auto& [lo, hi] : runs) {
    CHECK(*e++ == Approx(lo).margin(1e-8));
    CHECK(*e++ == Approx(hi).margin(1e-8));
  }
  // A chord of a curve of curvature <= 2 with deviation delta is shorter by a relative
  // 8 delta^2 / (3 l^2) ~ (2/3) kappa delta: far below 1e-3 here.
  CHECK(length <= expected * (1 + 1e-12));
  CHECK(length == Approx(expected).epsilon(1e-3));
}

TEST_CASE("Trimmed CAD faces: mesh region areas agree with the region map's trimmed areas",
          "[algorithms][mesh][trims][cad]") {
  // Curved, heavily trimmed faces: a cylinder with two loops and B-spline faces of
  // linkrods.step whose trimmed domain is a third of the rectangle; hammer.iges faces
  // with one and two loops.
  struct Case {
    const char* file;
    std::vector<std::size_t> faces;
  };
  const Case cases[] = {{REGIONMILL_OCCT_DATA "/step/linkrods.step", {1, 6, 12, 13, 17}},
                        {REGIONMILL_OCCT_DATA "/iges/hammer.iges", {9, 13, 19, 27, 33}}};
  for (const Case& c : cases) {
    const Model all = read_model(c.file);
    for (const std::size_t f : c.faces) {
      REQUIRE(f < all.surfaces.size());
      Model model;
      model.units = all.units;
      model.surfaces.push_back(all.surfaces[f]);
      const ModelSurface& face = model.surfaces[0];
      REQUIRE(!face.trims.empty());
      TessellationOptions o;
      o.chordal_relative = 1e-3;
      const TaggedMesh tm = tessellate(model, o);
      const RegionMap map = compute_region_map(model);
      const RegionTotals a = mesh_region_areas(tm);
      const RegionTotals& r = map.totals;
      const double total = r.total();
      INFO(c.file << " face " << f << ": mesh " << a.total() << " (convex " << a.convex
                  << ", concave " << a.concave << ", saddle " << a.saddle << ", developable "
                  << a.developable << ", flat " << a.flat << ", undecided " << a.undecided
                  << "), region map " << total << " (convex " << r.convex << ", concave "
                  << r.concave << ", saddle " << r.saddle << ", developable " << r.developable
                  << ", flat " << r.flat << ", undecided " << r.undecided << "), chordal "
                  << tm.chordal);
      REQUIRE(total > 0);
      // Relative to the face: a few chordal tolerances over the face's own size (the
      // box diagonal the tolerance is relative to).
      const double rel = 4 * o.chordal_relative;
      CHECK(std::abs(a.total() - total) <= rel * total);
      const double regions[][2] = {{a.convex, r.convex},
                                   {a.concave, r.concave},
                                   {a.saddle, r.saddle},
                                   {a.developable, r.developable},
                                   {a.flat, r.flat}};
      for (const auto& x : regions) CHECK(std::abs(x[0] - x[1]) <= rel * total + r.undecided);
      // Every mesh vertex in the trimmed face (or on its loops).
      const auto vuv = tm.mesh.property_map<Mesh::Vertex_index, SurfaceUV>("v:uv").first;
      const NurbsSurface& s = face.surface;
      const double size = std::hypot(s.knots_u().back() - s.knots_u().front(),
                                     s.knots_v().back() - s.knots_v().front());
      long outside = 0;
      for (const Mesh::Vertex_index v : tm.mesh.vertices()) {
        const Vec2 q(vuv[v].u, vuv[v].v);
        if (!inside_trims(face, q) && polygon_distance(face.trims, q) > 1e-9 * size) ++outside;
      }
      CHECK(outside == 0);
      CHECK(tm.stats.rejected_faces == 0);
    }
  }
}

TEST_CASE(
    "Trimmed face with a Bezier span a rounding wide: the loop is not cut into a million pieces",
    "[mesh][trims]") {
  // A bilinear plane [0, 3] x [0, 1] with an extra knot 1e-9 after v = 0.5 (two knots a
  // rounding apart, as in ec_turbine-A.stp), trimmed by its own rectangle. Loop edges are
  // resampled at the smallest grid step they meet: that span's cells made each edge across
  // it a million pieces and the mesh two million triangles. The area stays the plane's.
  NurbsSurface s(1, 1, {0, 0, 1, 1}, {0, 0, 0.5, 0.5 + 1e-9, 1, 1},
                 {Vec3(0, 0, 0), Vec3(0, 1.5, 0), Vec3(0, 1.5 + 3e-9, 0), Vec3(0, 3, 0),
                  Vec3(1, 0, 0), Vec3(1, 1.5, 0), Vec3(1, 1.5 + 3e-9, 0), Vec3(1, 3, 0)});
  TrimLoop loop;
  loop.uv = {Vec2(0, 0), Vec2(1, 0), Vec2(1, 1), Vec2(0, 1)};
  Model model;
  model.surfaces.push_back(ModelSurface{"plane", std::move(s), false, {loop}, ""});
  const TaggedMesh tm = tessellate(model);
  CHECK(tm.stats.trimmed_surfaces == 1);
  CHECK(tm.stats.trim_vertices < 1000);
  CHECK(tm.mesh.number_of_faces() < 2000);
  CHECK(mesh_area(tm.mesh) == Approx(3.0).epsilon(1e-9));
}
