#include "io/mesh_ply.h"

#include <cmath>
#include <cstdlib>
#include <sstream>

#include "io/number_text.h"
#include "io/regions_svg.h"

namespace regionmill {
namespace {

// "#rrggbb" -> "r g b" (decimal, as PLY's uchar properties).
std::string rgb(const char* hex) {
  const long v = std::strtol(hex + 1, nullptr, 16);
  return std::to_string((v >> 16) & 255) + " " + std::to_string((v >> 8) & 255) + " " +
         std::to_string(v & 255);
}

}  // namespace

std::string write_mesh_ply(const TaggedMesh& tm) {
  const Mesh& m = tm.mesh;
  const auto vn = m.property_map<Mesh::Vertex_index, MeshVector>("v:normal").first;
  const auto vK = m.property_map<Mesh::Vertex_index, double>("v:K").first;
  const auto freg = m.property_map<Mesh::Face_index, RegionLabel>("f:region").first;
  std::ostringstream s;
  s << "ply\nformat ascii 1.0\ncomment regionmill tagged mesh; region: 0 convex, 1 concave, 2 "
       "saddle, "
       "3 developable, 4 flat, 5 undecided\n";
  s << "element vertex " << m.number_of_vertices() << "\n";
  s << "property double x\nproperty double y\nproperty double z\n";
  s << "property double nx\nproperty double ny\nproperty double nz\nproperty double K\n";
  s << "element face " << m.number_of_faces() << "\n";
  s << "property list uchar int vertex_indices\nproperty uchar red\nproperty uchar green\n"
       "property uchar blue\nproperty int region\nend_header\n";
  // Surface_mesh indices may have gaps after removals; number the vertices densely.
  std::vector<int> index(m.num_vertices(), -1);
  int next = 0;
  for (const Mesh::Vertex_index v : m.vertices()) {
    index[static_cast<std::size_t>(v)] = next++;
    const MeshPoint& p = m.point(v);
    // K is NaN where n = 0; PLY readers disagree on "nan", so 0 is written there.
    const double k = std::isfinite(vK[v]) ? vK[v] : 0.0;
    s << format_double(p.x()) << ' ' << format_double(p.y()) << ' ' << format_double(p.z()) << ' '
      << format_double(vn[v].x()) << ' ' << format_double(vn[v].y()) << ' '
      << format_double(vn[v].z()) << ' ' << format_double(k) << '\n';
  }
  for (const Mesh::Face_index f : m.faces()) {
    s << m.degree(f);
    for (const Mesh::Vertex_index v : m.vertices_around_face(m.halfedge(f))) {
      s << ' ' << index[static_cast<std::size_t>(v)];
    }
    s << ' ' << rgb(region_colour(freg[f])) << ' ' << static_cast<int>(freg[f]) << '\n';
  }
  return s.str();
}

}  // namespace regionmill
