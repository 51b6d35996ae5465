// Mesh exports (regionmill mesh --format): every format reads back, with CGAL's own
// readers, to the same vertex and face counts, the same coordinates (exactly) and the
// same triangles; binary PLY carries exactly the ASCII PLY's K, normals, colours and
// regions (checked by an independent byte-level parse and by CGAL's PLY reader); OFF
// carries the region colours; files are written atomically.
#include <catch2/catch.hpp>

#include <CGAL/IO/Color.h>
#include <CGAL/Surface_mesh/IO/OFF.h>
#include <CGAL/Surface_mesh/IO/PLY.h>
#include <CGAL/boost/graph/IO/polygon_mesh_io.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <regionmill/io/mesh_export.h>
#include <regionmill/io/mesh_ply.h>
#include <regionmill/io/regions_svg.h>
#include <regionmill/kernel/analytic_surfaces.h>
#include <regionmill/mesh/tessellation.h>

using namespace regionmill;
namespace fs = std::filesystem;

namespace {

// A closed mesh (torus: convex and saddle, two parabolic circles) and an open one
// (saddle patch: boundary edges), coarse so the tests stay fast.
const TaggedMesh& mesh(int which) {
  static const TaggedMesh meshes[2] = {
      [] {
        Model m;
        m.surfaces.push_back(ModelSurface{"torus", analytic::torus(2.0, 1.0), false, {}, ""});
        TessellationOptions o;
        o.chordal_relative = 1e-2;
        return tessellate(m, o);
      }(),
      [] {
        Model m;
        m.surfaces.push_back(ModelSurface{"saddle", analytic::saddle(), false, {}, ""});
        TessellationOptions o;
        o.chordal_relative = 1e-2;
        return tessellate(m, o);
      }()};
  return meshes[which];
}

struct Scratch {
  fs::path dir =
      fs::temp_directory_path() / ("regionmill_mesh_export_" + std::to_string(::getpid()));
  Scratch() {
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  ~Scratch() { fs::remove_all(dir); }
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Face i as its vertex numbers (dense, in iteration order), rotated to start at the
// smallest: a reader may start a face at another of its halfedges.
std::vector<std::array<std::size_t, 3>> triangles(const Mesh& m) {
  std::vector<std::size_t> index(m.num_vertices());
  std::size_t next = 0;
  for (const Mesh::Vertex_index v : m.vertices()) index[static_cast<std::size_t>(v)] = next++;
  std::vector<std::array<std::size_t, 3>> out;
  for (const Mesh::Face_index f : m.faces()) {
    std::array<std::size_t, 3> t{};
    int k = 0;
    for (const Mesh::Vertex_index v : m.vertices_around_face(m.halfedge(f)))
      t[static_cast<std::size_t>(k++ % 3)] = index[static_cast<std::size_t>(v)];
    REQUIRE(k == 3);
    std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
    out.push_back(t);
  }
  return out;
}

std::vector<MeshPoint> points(const Mesh& m) {
  std::vector<MeshPoint> p;
  for (const Mesh::Vertex_index v : m.vertices()) p.push_back(m.point(v));
  return p;
}

CGAL::IO::Color colour_of(RegionLabel l) {
  const long v = std::strtol(region_colour(l) + 1, nullptr, 16);
  return CGAL::IO::Color(static_cast<unsigned char>(v >> 16),
                         static_cast<unsigned char>((v >> 8) & 255),
                         static_cast<unsigned char>(v & 255));
}

// The ASCII and the binary PLY parsed into the same records (independently of CGAL).
struct PlyData {
  std::vector<std::array<double, 7>> vertices;  // x y z nx ny nz K
  std::vector<std::array<int, 7>> faces;        // a b c red green blue region
};

std::size_t end_of_header(const std::string& ply) {
  const std::size_t at = ply.find("end_header\n");
  REQUIRE(at != std::string::npos);
  return at + 11;
}

long element_count(const std::string& ply, const std::string& element) {
  const std::size_t at = ply.find("element " + element + " ");
  REQUIRE(at != std::string::npos);
  return std::strtol(ply.c_str() + at + 9 + element.size(), nullptr, 10);
}

PlyData parse_ascii(const std::string& ply) {
  REQUIRE(ply.rfind("ply\nformat ascii 1.0\n", 0) == 0);
  PlyData d;
  std::istringstream in(ply.substr(end_of_header(ply)));
  for (long i = element_count(ply, "vertex"); i > 0; --i) {
    std::array<double, 7> v{};
    for (double& x : v) REQUIRE(in >> x);
    d.vertices.push_back(v);
  }
  for (long i = element_count(ply, "face"); i > 0; --i) {
    int n;
    REQUIRE(in >> n);
    REQUIRE(n == 3);
    std::array<int, 7> f{};
    for (int& x : f) REQUIRE(in >> x);
    d.faces.push_back(f);
  }
  std::string rest;
  CHECK_FALSE(in >> rest);
  return d;
}

// Little-endian reads byte by byte, so the test does not depend on the host's order.
struct Bytes {
  const std::string& s;
  std::size_t at;
  std::uint64_t u(int n) {
    REQUIRE(at + static_cast<std::size_t>(n) <= s.size());
    std::uint64_t v = 0;
    for (int i = 0; i < n; ++i) v |= std::uint64_t(static_cast<unsigned char>(s[at++])) << (8 * i);
    return v;
  }
  double f64() {
    const std::uint64_t b = u(8);
    double x;
    std::memcpy(&x, &b, 8);
    return x;
  }
  int i32() { return static_cast<std::int32_t>(static_cast<std::uint32_t>(u(4))); }
};

PlyData parse_binary(const std::string& ply) {
  REQUIRE(ply.rfind("ply\nformat binary_little_endian 1.0\n", 0) == 0);
  PlyData d;
  Bytes b{ply, end_of_header(ply)};
  for (long i = element_count(ply, "vertex"); i > 0; --i) {
    std::array<double, 7> v{};
    for (double& x : v) x = b.f64();
    d.vertices.push_back(v);
  }
  for (long i = element_count(ply, "face"); i > 0; --i) {
    REQUIRE(b.u(1) == 3);
    std::array<int, 7> f{};
    for (int k = 0; k < 3; ++k) f[static_cast<std::size_t>(k)] = b.i32();
    for (int k = 3; k < 6; ++k) f[static_cast<std::size_t>(k)] = static_cast<int>(b.u(1));
    f[6] = b.i32();
    d.faces.push_back(f);
  }
  CHECK(b.at == ply.size());
  return d;
}

}  // namespace

TEST_CASE("mesh export: format names", "[io][mesh][export]") {
  for (const MeshFormat f :
       {MeshFormat::Ply, MeshFormat::PlyBinary, MeshFormat::Off, MeshFormat::Obj})
    CHECK(parse_mesh_format(to_string(f)) == f);
  CHECK(parse_mesh_format("ply") == MeshFormat::Ply);
  CHECK(parse_mesh_format("ply-binary") == MeshFormat::PlyBinary);
  CHECK_FALSE(parse_mesh_format("PLY"));
  CHECK_FALSE(parse_mesh_format("stl"));
  CHECK_FALSE(parse_mesh_format(""));
  CHECK(std::string(file_extension(MeshFormat::PlyBinary)) == "ply");
  CHECK(std::string(file_extension(MeshFormat::Off)) == "off");
  CHECK(std::string(file_extension(MeshFormat::Obj)) == "obj");
}

TEST_CASE("mesh export: every format reads back (CGAL) to the same vertices and triangles",
          "[io][mesh][export]") {
  Scratch scratch;
  for (int which = 0; which < 2; ++which) {
    const TaggedMesh& tm = mesh(which);
    const std::vector<MeshPoint> want_points = points(tm.mesh);
    const auto want_faces = triangles(tm.mesh);
    REQUIRE(want_points.size() > 100);
    for (const MeshFormat f :
         {MeshFormat::Ply, MeshFormat::PlyBinary, MeshFormat::Off, MeshFormat::Obj}) {
      INFO("mesh " << which << " format " << to_string(f));
      const fs::path path = scratch.dir / (std::string("mesh.") + file_extension(f));
      write_mesh_file(path.string(), tm, f);
      Mesh back;
      REQUIRE(CGAL::IO::read_polygon_mesh(path.string(), back));
      REQUIRE(back.number_of_vertices() == tm.mesh.number_of_vertices());
      REQUIRE(back.number_of_faces() == tm.mesh.number_of_faces());
      CHECK(points(back) == want_points);  // exact: shortest round-trip text, 17 digits, or bytes
      CHECK(triangles(back) == want_faces);
      CHECK(back.is_valid(false));
      fs::remove(path);
    }
  }
}

TEST_CASE("mesh export: binary PLY holds exactly the ASCII PLY records and the mesh properties",
          "[io][mesh][export]") {
  for (int which = 0; which < 2; ++which) {
    INFO("mesh " << which);
    const TaggedMesh& tm = mesh(which);
    const std::string ascii = write_mesh(tm, MeshFormat::Ply),
                      binary = write_mesh(tm, MeshFormat::PlyBinary);
    CHECK(ascii == write_mesh_ply(tm));
    // Same header except the format line.
    const std::string ha = ascii.substr(0, end_of_header(ascii)),
                      hb = binary.substr(0, end_of_header(binary));
    CHECK(hb == std::string(ha).replace(ha.find("ascii"), 5, "binary_little_endian"));
    CHECK(binary.size() ==
          hb.size() + 56 * tm.mesh.number_of_vertices() + 20 * tm.mesh.number_of_faces());
    const PlyData a = parse_ascii(ascii), b = parse_binary(binary);
    REQUIRE(a.vertices.size() == tm.mesh.number_of_vertices());
    REQUIRE(a.faces.size() == tm.mesh.number_of_faces());
    CHECK(a.vertices == b.vertices);  // bit-equal doubles: the ASCII text is round-trip exact
    CHECK(a.faces == b.faces);
    // And both are the mesh's own values: K (finite here), region index and colour per face.
    const auto vK = tm.mesh.property_map<Mesh::Vertex_index, double>("v:K").first;
    const auto freg = tm.mesh.property_map<Mesh::Face_index, RegionLabel>("f:region").first;
    std::size_t i = 0;
    for (const Mesh::Vertex_index v : tm.mesh.vertices()) {
      REQUIRE(std::isfinite(vK[v]));
      CHECK(b.vertices[i++][6] == vK[v]);
    }
    i = 0;
    long regions[6] = {};
    for (const Mesh::Face_index f : tm.mesh.faces()) {
      const std::array<int, 7>& r = b.faces[i++];
      CHECK(r[6] == static_cast<int>(freg[f]));
      const CGAL::IO::Color c = colour_of(freg[f]);
      CHECK((r[3] == c.red() && r[4] == c.green() && r[5] == c.blue()));
      ++regions[r[6]];
    }
    CHECK(regions[static_cast<int>(RegionLabel::Saddle)] > 0);
    if (which == 0) CHECK(regions[static_cast<int>(RegionLabel::Convex)] > 0);
  }
}

TEST_CASE(
    "mesh export: CGAL reads K and region and colour from both PLYs and OFF has normals and "
    "colours",
    "[io][mesh][export]") {
  const TaggedMesh& tm = mesh(0);
  const auto vK = tm.mesh.property_map<Mesh::Vertex_index, double>("v:K").first;
  const auto freg = tm.mesh.property_map<Mesh::Face_index, RegionLabel>("f:region").first;
  for (const MeshFormat f : {MeshFormat::Ply, MeshFormat::PlyBinary}) {
    INFO(to_string(f));
    std::istringstream in(write_mesh(tm, f), std::ios::binary);
    Mesh back;
    REQUIRE(CGAL::IO::read_PLY(in, back));
    const auto [K, hasK] = back.property_map<Mesh::Vertex_index, double>("v:K");
    const auto [region, hasRegion] = back.property_map<Mesh::Face_index, std::int32_t>("f:region");
    const auto [colour, hasColour] =
        back.property_map<Mesh::Face_index, CGAL::IO::Color>("f:color");
    REQUIRE(hasK);
    REQUIRE(hasRegion);
    REQUIRE(hasColour);
    auto v = back.vertices().begin();
    for (const Mesh::Vertex_index w : tm.mesh.vertices()) CHECK(K[*v++] == vK[w]);
    auto g = back.faces().begin();
    for (const Mesh::Face_index h : tm.mesh.faces()) {
      CHECK(region[*g] == static_cast<int>(freg[h]));
      CHECK(colour[*g] == colour_of(freg[h]));
      ++g;
    }
  }
  // OFF: CGAL's reader gives back the exact-surface normals (NOFF) ...
  const std::string off = write_mesh(tm, MeshFormat::Off);
  std::istringstream in(off);
  Mesh back;
  REQUIRE(CGAL::IO::read_OFF(in, back));
  const auto [normal, hasNormal] = back.property_map<Mesh::Vertex_index, MeshVector>("v:normal");
  REQUIRE(hasNormal);
  const auto vn = tm.mesh.property_map<Mesh::Vertex_index, MeshVector>("v:normal").first;
  auto v = back.vertices().begin();
  for (const Mesh::Vertex_index w : tm.mesh.vertices()) CHECK(normal[*v++] == vn[w]);
  // ... and each face line is "3 a b c red green blue" with its region's colour. The header
  // keyword has no "C" (that would announce per-vertex colours, which are not there).
  std::istringstream text(off);
  std::string keyword;
  std::size_t nv = 0, nf = 0, ne = 0;
  REQUIRE(text >> keyword >> nv >> nf >> ne);
  CHECK(keyword == "NOFF");
  REQUIRE(nv == tm.mesh.number_of_vertices());
  REQUIRE(nf == tm.mesh.number_of_faces());
  for (std::size_t i = 0; i < 6 * nv; ++i) {
    double x;
    REQUIRE(text >> x);
  }
  for (const Mesh::Face_index h : tm.mesh.faces()) {
    int n, a, b, c, red, green, blue;
    REQUIRE(text >> n >> a >> b >> c >> red >> green >> blue);
    REQUIRE(n == 3);
    const CGAL::IO::Color want = colour_of(freg[h]);
    CHECK((red == want.red() && green == want.green() && blue == want.blue()));
  }
}

TEST_CASE("mesh export: files are replaced atomically and a failed write leaves nothing",
          "[io][mesh][export]") {
  Scratch scratch;
  const TaggedMesh& tm = mesh(1);
  const fs::path path = scratch.dir / "mesh.off";
  { std::ofstream(path) << "old"; }
  write_mesh_file(path.string(), tm, MeshFormat::Off);
  CHECK(slurp(path) == write_mesh(tm, MeshFormat::Off));
  long files = 0;
  for (const auto& e : fs::directory_iterator(scratch.dir)) files += e.is_regular_file();
  CHECK(files == 1);  // no temporary left beside it
  const fs::path missing = scratch.dir / "no-such-folder" / "mesh.ply";
  CHECK_THROWS_AS(write_mesh_file(missing.string(), tm, MeshFormat::PlyBinary), std::runtime_error);
  CHECK_FALSE(fs::exists(missing.parent_path()));
}
