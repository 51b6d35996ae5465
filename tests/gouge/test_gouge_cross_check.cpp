// The mesh path against the symbolic one: the gouge answer (AABB on mesh polylines against
// Bernstein subdivision over the region map's curves) on torus and teapot points, and the
// mesh's vertex labels and polylines against the region map.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include <regionmill/gouge/gouge_cross_check.h>
#include <regionmill/gouge/parabolic_proximity.h>
#include <regionmill/io/surface_reader.h>
#include <regionmill/kernel/analytic_surfaces.h>
#include <regionmill/kernel/error.h>

using namespace regionmill;

namespace {

std::vector<Vec3> probes(const Model& m, int per_surface, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> t(0, 1);
  std::vector<Vec3> out;
  for (const ModelSurface& s : m.surfaces) {
    const KnotVector &ku = s.surface.knots_u(), &kv = s.surface.knots_v();
    for (int i = 0; i < per_surface; ++i)
      out.push_back(s.surface.evaluate(ku.front() + t(rng) * (ku.back() - ku.front()),
                                       kv.front() + t(rng) * (kv.back() - kv.front())));
  }
  return out;
}

}  // namespace

TEST_CASE("Gouge cross-check: torus, disagreements only inside the Hausdorff band",
          "[mesh][gouge]") {
  Model m;
  m.surfaces.push_back(ModelSurface{"torus", analytic::torus(2, 1), false, {}, ""});
  TessellationOptions to;
  to.chordal_relative = 1e-3;
  const TaggedMesh tm = tessellate(m, to);
  const RegionMap map = compute_region_map(m);
  const std::vector<Vec3> pts = probes(m, 3000, 11);
  const GougeCrossCheck c = cross_check_gouge(tm, map, pts, 0.4);
  CHECK(c.points == 3000);
  CHECK(c.outside_band == 0);
  CHECK(c.agree + c.disagree + c.symbolic_undecided == c.points);
  CHECK(c.agree >= 0.98 * c.points);
  // Both curve sets are within the chordal tolerance of the analytic circles.
  CHECK(c.band <= 2 * tm.chordal);
  CHECK(c.band > 0);
  // Points placed at distance 0.4 +- 2 band from the analytic circle z = 1, radius 2,
  // on the outer side: far from the boundary both say the same.
  for (double d : {0.2, 0.6}) {
    const std::vector<Vec3> q{Vec3(2 + d, 0, 1), Vec3(0, -(2 + d), 1)};
    const GougeCrossCheck e = cross_check_gouge(tm, map, q, 0.4);
    CHECK(e.disagree == 0);
  }
}

TEST_CASE("Gouge cross-check: teapot, disagreements only inside the Hausdorff band",
          "[mesh][gouge]") {
  Model m = read_model(std::string(REGIONMILL_SOURCE_DIR) + "/data/teapot.bpt");
  for (ModelSurface& s : m.surfaces) s.flip_normal = true;
  const TaggedMesh tm = tessellate(m);
  const RegionMap map = compute_region_map(m);
  const GougeCrossCheck c = cross_check_gouge(tm, map, probes(m, 60, 5), 0.16);
  CHECK(c.outside_band == 0);
  CHECK(c.agree >= 0.9 * c.points);
  // Every mesh polyline lies near a symbolic curve and conversely, within the chordal
  // tolerance: the K = 0 curves along surface boundaries (the handle's end loop) and the
  // sign jumps across the seams of separate surfaces (body/bottom) have mesh polylines
  // too ("boundary" and "discontinuity"), so the band is narrow.
  CHECK(c.mesh_to_symbolic <= tm.chordal);
  CHECK(c.symbolic_to_mesh <= tm.chordal);
  CHECK(c.band >= c.mesh_to_symbolic);
}

TEST_CASE("Mesh labels against the region map: torus agrees, a relabelled mesh is caught",
          "[mesh][gouge]") {
  Model m;
  m.surfaces.push_back(ModelSurface{"torus", analytic::torus(2, 1), false, {}, ""});
  TessellationOptions to;
  to.chordal_relative = 2e-3;
  TaggedMesh tm = tessellate(m, to);
  const RegionMap map = compute_region_map(m);
  const MeshLabelCheck ok = mesh_label_check(tm, map);
  CHECK(ok.checked > 0.8 * static_cast<double>(tm.mesh.number_of_vertices()));
  CHECK(ok.contradictions == 0);
  // The torus's parabolic circles z = +-1 lie on knot lines: mesh polyline vertices are
  // on the symbolic circles up to the chordal tolerance.
  const double d = parabolic_vertex_distance(tm, map);
  CHECK(d <= tm.chordal);
  // Every convex vertex relabelled saddle: each one inside a certified convex piece counts.
  auto sign = tm.mesh.property_map<Mesh::Vertex_index, SurfaceLabel>("v:sign").first;
  long convex = 0;
  for (const Mesh::Vertex_index v : tm.mesh.vertices())
    if (sign[v] == SurfaceLabel::Convex) {
      sign[v] = SurfaceLabel::Saddle;
      ++convex;
    }
  REQUIRE(convex > 0);
  const MeshLabelCheck bad = mesh_label_check(tm, map);
  CHECK(bad.checked == ok.checked);
  CHECK(bad.contradictions > 0.8 * static_cast<double>(convex));
  CHECK(bad.contradictions <= convex);
}

TEST_CASE("cross_check_gouge and near_intervals refuse a radius <= 0 and a bad range",
          "[gouge][arguments]") {
  const TaggedMesh mesh;
  const RegionMap map;
  CHECK_NOTHROW(cross_check_gouge(mesh, map, {}, 0.1));
  CHECK_THROWS_AS(cross_check_gouge(mesh, map, {}, 0.0), ArgumentError);
  CHECK_THROWS_AS(cross_check_gouge(mesh, map, {}, std::nan("")), ArgumentError);
  // A straight line x = t, w = 1: homogeneous (t, 0, 0, 1) on [0, 1].
  HomogeneousCurve line;
  line[0] = Bernstein<Interval>(std::vector<Interval>{Interval(0), Interval(1)});
  line[1] = line[2] = Bernstein<Interval>(std::vector<Interval>{Interval(0), Interval(0)});
  line[3] = Bernstein<Interval>(std::vector<Interval>{Interval(1), Interval(1)});
  const std::vector<std::array<Vec3, 2>> segs = {{Vec3(0.5, 0.05, 0), Vec3(0.5, 1, 0)}};
  CHECK_FALSE(near_intervals(line, 0, 1, 0, 1, segs, 0.1).near.empty());
  CHECK_THROWS_AS(near_intervals(line, 0, 1, 0, 1, segs, -0.1), ArgumentError);
  CHECK_THROWS_AS(near_intervals(line, 0, 1, 0.5, 0.5, segs, 0.1), ArgumentError);
  CHECK_THROWS_AS(near_intervals(line, 0, 1, 0.5, 1.5, segs, 0.1), ArgumentError);
}
