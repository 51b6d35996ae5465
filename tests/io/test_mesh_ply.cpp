// mesh.ply: the header declares what follows; every face's colour is its region's colour
// and its index a valid vertex; K reads back exactly.
#include <catch2/catch.hpp>

#include <sstream>

#include <regionmill/io/mesh_ply.h>
#include <regionmill/io/regions_svg.h>
#include <regionmill/kernel/analytic_surfaces.h>
#include <regionmill/mesh/tessellation.h>

using namespace regionmill;

TEST_CASE("mesh.ply: counts, per-face region colour and index, per-vertex K", "[io][mesh]") {
  Model model;
  model.surfaces.push_back(ModelSurface{"torus", analytic::torus(2.0, 1.0), false, {}, ""});
  TessellationOptions o;
  o.chordal_relative = 1e-2;
  const TaggedMesh tm = tessellate(model, o);
  const std::string ply = write_mesh_ply(tm);
  std::istringstream in(ply);
  std::string line;
  std::getline(in, line);
  REQUIRE(line == "ply");
  long nv = -1, nf = -1;
  while (std::getline(in, line) && line != "end_header") {
    std::istringstream l(line);
    std::string w, what;
    l >> w;
    if (w == "element") {
      l >> what;
      (what == "vertex" ? nv : nf) = 0;
      l >> (what == "vertex" ? nv : nf);
    }
  }
  REQUIRE(nv == static_cast<long>(tm.mesh.number_of_vertices()));
  REQUIRE(nf == static_cast<long>(tm.mesh.number_of_faces()));
  const auto vK = tm.mesh.property_map<Mesh::Vertex_index, double>("v:K").first;
  auto vit = tm.mesh.vertices().begin();
  for (long i = 0; i < nv; ++i, ++vit) {
    REQUIRE(std::getline(in, line));
    std::istringstream l(line);
    double x, y, z, nx, ny, nz, K;
    l >> x >> y >> z >> nx >> ny >> nz >> K;
    REQUIRE(K == vK[*vit]);
    REQUIRE(nx * nx + ny * ny + nz * nz == Approx(1.0));
  }
  long convex = 0, saddle = 0;
  for (long i = 0; i < nf; ++i) {
    REQUIRE(std::getline(in, line));
    std::istringstream l(line);
    int n, a, b, c, r, g, bl, region;
    l >> n >> a >> b >> c >> r >> g >> bl >> region;
    REQUIRE(n == 3);
    for (int v : {a, b, c}) REQUIRE((v >= 0 && v < nv));
    REQUIRE((region >= 0 && region <= 5));
    char hex[8];
    std::snprintf(hex, sizeof hex, "#%02x%02x%02x", r, g, bl);
    REQUIRE(std::string(hex) == region_colour(static_cast<RegionLabel>(region)));
    convex += region == static_cast<int>(RegionLabel::Convex);
    saddle += region == static_cast<int>(RegionLabel::Saddle);
  }
  CHECK(convex > 0);
  CHECK(saddle > 0);
  CHECK_FALSE(std::getline(in, line));
}
