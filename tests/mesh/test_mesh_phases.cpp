// The tessellation's phases one at a time (detail/tessellation.h): the chord-error grid
// on a circle, the soup's vertices and labels on a Monge patch with a known parabolic
// line, the mesh built from the soup (a closed torus), the parabolic polylines (the
// torus's two circles).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <set>
#include <string>
#include <vector>

#include <regionmill/kernel/analytic_surfaces.h>
#include <regionmill/mesh/detail/tessellation.h>
#include "test_support.h"

using namespace regionmill;

namespace {

Model model_of(NurbsSurface s) {
  Model m;
  m.surfaces.push_back(ModelSurface{"s", std::move(s), false, {}, ""});
  return m;
}

// The largest distance from the surface's iso curve v = v0 between u0 and u1 to its chord.
double sagitta(const NurbsSurface& s, double u0, double u1, double v0) {
  const Vec3 a = s.evaluate(u0, v0), b = s.evaluate(u1, v0), ab = b - a;
  double worst = 0;
  for (int k = 1; k < 32; ++k) {
    const Vec3 p = s.evaluate(u0 + (u1 - u0) * k / 32, v0);
    const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
    worst = std::max(worst, (p - (a + t * ab)).norm());
  }
  return worst;
}

}  // namespace

TEST_CASE(
    "Mesh phase chordal_grid: every breakpoint, chords within the tolerance on a circle, "
    "not many more than needed",
    "[mesh][phases]") {
  const double R = 10;
  const NurbsSurface s = analytic::cylinder(R, 5);
  TessellationOptions o;
  for (double tol : {1e-1, 1e-2, 1e-3}) {
    CAPTURE(tol);
    const auto [gu, gv] = detail::chordal_grid(s, tol, o);
    for (double b : s.knots_u().breakpoints())
      CHECK(std::find(gu.begin(), gu.end(), b) != gu.end());
    for (double b : s.knots_v().breakpoints())
      CHECK(std::find(gv.begin(), gv.end(), b) != gv.end());
    CHECK(std::is_sorted(gu.begin(), gu.end()));
    // Along the axis the cylinder is straight: the fewest segments per span.
    CHECK(gv.size() == static_cast<std::size_t>(o.min_segments_per_span + 1));
    for (std::size_t k = 0; k + 1 < gu.size(); ++k) CHECK(sagitta(s, gu[k], gu[k + 1], 0.5) <= tol);
    // A circle's sagitta over an angle a is R (1 - cos(a / 2)): the fewest segments
    // for tol, and the grid within 3 times that (the bound is on second derivatives,
    // and the rational arcs' parameter speed varies along them).
    const double fewest = std::ceil(2 * M_PI / (2 * std::acos(1 - tol / R)));
    CHECK(static_cast<double>(gu.size() - 1) <= 3 * fewest + 4 * o.min_segments_per_span);
  }
}

TEST_CASE(
    "Mesh phase tessellate_surfaces: soup vertices on the surface with the analytic "
    "signs, no triangle across the parabolic line",
    "[mesh][phases]") {
  const Model m = model_of(test::monge_dome_saddle());
  TessellationOptions o;
  o.chordal = 0.01;
  TaggedMesh out;
  const detail::MeshSoup soup = detail::tessellate_surfaces(m, o, out);
  CHECK(out.chordal == 0.01);
  REQUIRE(!soup.tris.empty());
  REQUIRE(soup.pos.size() == soup.uv.size());
  REQUIRE(soup.pos.size() == soup.label.size());
  const NurbsSurface& S = m.surfaces[0].surface;
  long parabolic = 0;
  for (std::size_t i = 0; i < soup.pos.size(); ++i) {
    const SurfaceUV& q = soup.uv[i];
    CHECK(q.surface == 0);
    CHECK((soup.pos[i] - S.evaluate(q.u, q.v)).norm() <= 1e-12 * 20);
    const double X = soup.pos[i].x();
    CAPTURE(X, q.u, q.v);
    // The vertices' certified labels are the analytic ones away from X = 0, where the
    // inserted crossings lie (the bracket of 2^-30 of an edge).
    if (X > 1e-6) CHECK(soup.label[i] == SurfaceLabel::Convex);
    if (X < -1e-6) CHECK(soup.label[i] == SurfaceLabel::Saddle);
    if (soup.parabolic[i]) {
      ++parabolic;
      CHECK(std::abs(X) <= 1e-6);
    }
    CHECK((soup.normal[i] - S.derivatives(q.u, q.v).normal().normalized()).norm() <= 1e-9);
  }
  CHECK(parabolic > 10);
  // Split along K = 0: no triangle has vertices on both sides; the region is its side's.
  for (const detail::MeshSoup::Tri& t : soup.tris) {
    bool plus = false, minus = false;
    for (int v : t.v) {
      const double X = soup.pos[static_cast<std::size_t>(v)].x();
      plus = plus || X > 1e-6;
      minus = minus || X < -1e-6;
    }
    CHECK(!(plus && minus));
    if (plus) CHECK(t.region == RegionLabel::Convex);
    if (minus) CHECK(t.region == RegionLabel::Saddle);
  }
}

TEST_CASE(
    "Mesh phase build_surface_mesh: the torus soup becomes a closed mesh of genus one "
    "with the soup's tags",
    "[mesh][phases]") {
  const Model m = model_of(analytic::torus(10, 3));
  TessellationOptions o;
  o.chordal = 0.02;
  TaggedMesh out;
  const detail::MeshSoup soup = detail::tessellate_surfaces(m, o, out);
  detail::build_surface_mesh(soup, out);
  const Mesh& mesh = out.mesh;
  CHECK(out.stats.rejected_faces == 0);
  CHECK(mesh.number_of_faces() == soup.tris.size());
  std::set<int> used;
  for (const detail::MeshSoup::Tri& t : soup.tris) used.insert(t.v.begin(), t.v.end());
  CHECK(mesh.number_of_vertices() == used.size());
  CHECK(CGAL::is_closed(mesh));
  const long V = static_cast<long>(mesh.number_of_vertices()),
             E = static_cast<long>(mesh.number_of_edges()),
             F = static_cast<long>(mesh.number_of_faces());
  CHECK(V - E + F == 0);  // a torus
  // The faces carry the soup triangles' regions in order.
  auto region = mesh.property_map<Mesh::Face_index, RegionLabel>("f:region").first;
  std::size_t k = 0;
  for (Mesh::Face_index f : mesh.faces()) CHECK(region[f] == soup.tris[k++].region);
  // Vertex positions are the soup's.
  auto vuv = mesh.property_map<Mesh::Vertex_index, SurfaceUV>("v:uv").first;
  for (Mesh::Vertex_index v : mesh.vertices()) {
    const MeshPoint& p = mesh.point(v);
    const Vec3 s = m.surfaces[0].surface.evaluate(vuv[v].u, vuv[v].v);
    CHECK((Vec3(p.x(), p.y(), p.z()) - s).norm() <= 1e-9);
  }
}

TEST_CASE(
    "Mesh phase parabolic_edges: the torus's two circles z = +-r at distance R from "
    "the axis",
    "[mesh][phases]") {
  const double R = 10, r = 3;
  const Model m = model_of(analytic::torus(R, r));
  TessellationOptions o;
  o.chordal = 0.02;
  TaggedMesh out;
  const detail::MeshSoup soup = detail::tessellate_surfaces(m, o, out);
  detail::build_surface_mesh(soup, out);
  const std::vector<MeshPolyline> lines = detail::parabolic_edges(m, o, out.mesh, 30);
  REQUIRE(!lines.empty());
  double length_up = 0, length_down = 0;
  for (const MeshPolyline& l : lines) {
    CHECK(l.kind != CurveKind::Discontinuity);
    REQUIRE(l.xyz.size() >= 2);
    const double side = l.xyz.front().z() > 0 ? 1 : -1;
    for (const Vec3& p : l.xyz) {
      CHECK(p.z() == Approx(side * r).margin(1e-9));
      CHECK(std::hypot(p.x(), p.y()) == Approx(R).margin(1e-9));
    }
    const std::size_t n = l.xyz.size();
    double len = 0;
    for (std::size_t i = 0; i + 1 < n; ++i) len += (l.xyz[i + 1] - l.xyz[i]).norm();
    if (l.closed) len += (l.xyz.front() - l.xyz.back()).norm();
    (side > 0 ? length_up : length_down) += len;
  }
  // Each circle whole: its polygon's length within the chord error of 2 pi R.
  CHECK(length_up == Approx(2 * M_PI * R).epsilon(1e-3));
  CHECK(length_down == Approx(2 * M_PI * R).epsilon(1e-3));
}

TEST_CASE("Mesh phase tessellate_surfaces: reports each surface meshed, and the same soup",
          "[mesh][phases][progress]") {
  Model m = model_of(analytic::torus(10, 3));
  m.surfaces.push_back(m.surfaces[0]);
  m.surfaces.push_back(m.surfaces[0]);
  TessellationOptions o;
  o.chordal = 0.05;
  TaggedMesh quiet, reported;
  const detail::MeshSoup a = detail::tessellate_surfaces(m, o, quiet);
  std::vector<long> done;
  o.progress = [&](const char* phase, long d, long total) {
    CHECK(std::string(phase) == "tessellation");
    CHECK(total == 3);
    done.push_back(d);
  };
  const detail::MeshSoup b = detail::tessellate_surfaces(m, o, reported);
  CHECK(done == std::vector<long>{1, 2, 3});
  REQUIRE(a.tris.size() == b.tris.size());
  CHECK(a.pos == b.pos);
}
