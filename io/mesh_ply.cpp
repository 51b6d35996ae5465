#include <regionmill/io/mesh_ply.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <stdexcept>

#include <regionmill/io/number_text.h>
#include <regionmill/io/regions_svg.h>
#include <regionmill/kernel/error.h>

namespace regionmill {
namespace {

struct Rgb {
  unsigned char r, g, b;
};

// "#rrggbb" -> its three bytes.
Rgb rgb(const char* hex) {
  const long v = std::strtol(hex + 1, nullptr, 16);
  return {static_cast<unsigned char>((v >> 16) & 255), static_cast<unsigned char>((v >> 8) & 255),
          static_cast<unsigned char>(v & 255)};
}

// The property maps both encodings read, looked up once.
struct PlyMaps {
  Mesh::Property_map<Mesh::Vertex_index, MeshVector> normal;
  Mesh::Property_map<Mesh::Vertex_index, double> K;
  Mesh::Property_map<Mesh::Face_index, RegionLabel> region;
};

PlyMaps maps(const Mesh& m) {
  PlyMaps p;
  bool n = false, k = false, r = false;
  std::tie(p.normal, n) = m.property_map<Mesh::Vertex_index, MeshVector>("v:normal");
  std::tie(p.K, k) = m.property_map<Mesh::Vertex_index, double>("v:K");
  std::tie(p.region, r) = m.property_map<Mesh::Face_index, RegionLabel>("f:region");
  if (!n || !k || !r)
    throw ArgumentError(
        "mesh PLY: the mesh lacks v:normal, v:K or f:region (not made by tessellate())");
  return p;
}

std::string header(const Mesh& m, const char* format) {
  std::ostringstream s;
  s << "ply\nformat " << format
    << " 1.0\ncomment regionmill tagged mesh; region: 0 convex, 1 concave, 2 saddle, "
       "3 developable, 4 flat, 5 undecided\n";
  s << "element vertex " << m.number_of_vertices() << "\n";
  s << "property double x\nproperty double y\nproperty double z\n";
  s << "property double nx\nproperty double ny\nproperty double nz\nproperty double K\n";
  s << "element face " << m.number_of_faces() << "\n";
  s << "property list uchar int vertex_indices\nproperty uchar red\nproperty uchar green\n"
       "property uchar blue\nproperty int region\nend_header\n";
  return s.str();
}

// Dense vertex numbers, indexed by Surface_mesh's (possibly gapped) indices.
std::vector<std::int32_t> dense_index(const Mesh& m) {
  std::vector<std::int32_t> index(m.num_vertices(), -1);
  std::int32_t next = 0;
  for (const Mesh::Vertex_index v : m.vertices()) index[static_cast<std::size_t>(v)] = next++;
  return index;
}

// The PLY list count is a uchar. tessellate() makes triangles only; this guards other meshes.
std::size_t checked_degree(const Mesh& m, Mesh::Face_index f) {
  const std::size_t degree = m.degree(f);
  if (degree > 255) throw ArgumentError("mesh PLY: a face with more than 255 vertices");
  return degree;
}

double finite_K(double k) {
  return std::isfinite(k) ? k : 0.0;
}

// Little-endian bytes whatever the host order: shift out the value's bits.
void put_u64(std::string& out, std::uint64_t bits) {
  for (int i = 0; i < 8; ++i) out.push_back(static_cast<char>((bits >> (8 * i)) & 255));
}
void put_double(std::string& out, double x) {
  std::uint64_t bits;
  std::memcpy(&bits, &x, sizeof bits);
  put_u64(out, bits);
}
void put_i32(std::string& out, std::int32_t x) {
  const std::uint32_t bits = static_cast<std::uint32_t>(x);
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>((bits >> (8 * i)) & 255));
}
void put_u8(std::string& out, unsigned v) {
  out.push_back(static_cast<char>(v & 255));
}

}  // namespace

std::string write_mesh_ply(const TaggedMesh& tm) {
  const Mesh& m = tm.mesh;
  const PlyMaps p = maps(m);
  std::ostringstream s;
  s << header(m, "ascii");
  for (const Mesh::Vertex_index v : m.vertices()) {
    const MeshPoint& q = m.point(v);
    const MeshVector& n = p.normal[v];
    s << format_double(q.x()) << ' ' << format_double(q.y()) << ' ' << format_double(q.z()) << ' '
      << format_double(n.x()) << ' ' << format_double(n.y()) << ' ' << format_double(n.z()) << ' '
      << format_double(finite_K(p.K[v])) << '\n';
  }
  const std::vector<std::int32_t> index = dense_index(m);
  for (const Mesh::Face_index f : m.faces()) {
    s << checked_degree(m, f);
    for (const Mesh::Vertex_index v : m.vertices_around_face(m.halfedge(f)))
      s << ' ' << index[static_cast<std::size_t>(v)];
    const Rgb c = rgb(region_colour(p.region[f]));
    s << ' ' << unsigned(c.r) << ' ' << unsigned(c.g) << ' ' << unsigned(c.b) << ' '
      << static_cast<int>(p.region[f]) << '\n';
  }
  return s.str();
}

std::string write_mesh_ply_binary(const TaggedMesh& tm) {
  const Mesh& m = tm.mesh;
  const PlyMaps p = maps(m);
  std::string out = header(m, "binary_little_endian");
  // 7 doubles per vertex; 1 + 4 * 3 + 3 + 4 bytes per triangle.
  out.reserve(out.size() + 56 * m.number_of_vertices() + 20 * m.number_of_faces());
  for (const Mesh::Vertex_index v : m.vertices()) {
    const MeshPoint& q = m.point(v);
    const MeshVector& n = p.normal[v];
    for (const double x : {q.x(), q.y(), q.z(), n.x(), n.y(), n.z(), finite_K(p.K[v])})
      put_double(out, x);
  }
  const std::vector<std::int32_t> index = dense_index(m);
  for (const Mesh::Face_index f : m.faces()) {
    put_u8(out, static_cast<unsigned>(checked_degree(m, f)));
    for (const Mesh::Vertex_index v : m.vertices_around_face(m.halfedge(f)))
      put_i32(out, index[static_cast<std::size_t>(v)]);
    const Rgb c = rgb(region_colour(p.region[f]));
    put_u8(out, c.r);
    put_u8(out, c.g);
    put_u8(out, c.b);
    put_i32(out, static_cast<std::int32_t>(p.region[f]));
  }
  return out;
}

}  // namespace regionmill
