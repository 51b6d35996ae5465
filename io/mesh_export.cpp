#include <regionmill/io/mesh_export.h>

#include <CGAL/IO/Color.h>
#include <CGAL/Surface_mesh/IO/OFF.h>
#include <CGAL/boost/graph/IO/OBJ.h>
#include <CGAL/boost/graph/IO/OFF.h>

#include <boost/property_map/function_property_map.hpp>

#include <cstdlib>
#include <sstream>

#include <regionmill/io/atomic_file.h>
#include <regionmill/io/mesh_ply.h>
#include <regionmill/io/regions_svg.h>
#include <regionmill/kernel/error.h>

namespace regionmill {
namespace {

CGAL::IO::Color colour(RegionLabel l) {
  const long v = std::strtol(region_colour(l) + 1, nullptr, 16);  // "#rrggbb"
  return CGAL::IO::Color(static_cast<unsigned char>((v >> 16) & 255),
                         static_cast<unsigned char>((v >> 8) & 255),
                         static_cast<unsigned char>(v & 255));
}

// 17 significant digits read back to the same double (the default 6 would not).
constexpr int kPrecision = 17;

std::string off(const TaggedMesh& tm) {
  const Mesh& m = tm.mesh;
  const auto [region, ok] = m.property_map<Mesh::Face_index, RegionLabel>("f:region");
  if (!ok) throw ArgumentError("mesh OFF: the mesh lacks f:region (not made by tessellate())");
  // A computed (read-only) map: the mesh stays const and gets no "f:color" property.
  const auto face_colour = boost::make_function_property_map<Mesh::Face_index>(
      [region = region](Mesh::Face_index f) { return colour(region[f]); });
  std::ostringstream s;
  // Surface_mesh's overload also writes its "v:normal" map (NOFF): the exact-surface normals.
  if (!CGAL::IO::write_OFF(
          s, m, CGAL::parameters::face_color_map(face_colour).stream_precision(kPrecision)))
    throw MeshExportError("mesh OFF: CGAL's writer failed");
  // CGAL 5.5 heads a file with face colours "CNOFF", but in the OFF format "C" announces
  // per-vertex colours, which are not there: readers that follow the format (Geomview,
  // MeshLab) would take the next vertex's coordinates for a colour. Face colours need no
  // keyword, so the "C" goes. (CGAL's own reader then skips them; geometry reads back.)
  std::string text = s.str();
  if (text.rfind("CNOFF", 0) == 0 || text.rfind("COFF", 0) == 0) text.erase(0, 1);
  return text;
}

std::string obj(const TaggedMesh& tm) {
  std::ostringstream s;
  if (!CGAL::IO::write_OBJ(s, tm.mesh, CGAL::parameters::stream_precision(kPrecision)))
    throw MeshExportError("mesh OBJ: CGAL's writer failed");
  return s.str();
}

}  // namespace

std::optional<MeshFormat> parse_mesh_format(std::string_view name) {
  for (const MeshFormat f :
       {MeshFormat::Ply, MeshFormat::PlyBinary, MeshFormat::Off, MeshFormat::Obj})
    if (name == to_string(f)) return f;
  return std::nullopt;
}

const char* to_string(MeshFormat f) {
  switch (f) {
    case MeshFormat::Ply:
      return "ply";
    case MeshFormat::PlyBinary:
      return "ply-binary";
    case MeshFormat::Off:
      return "off";
    case MeshFormat::Obj:
      return "obj";
  }
  return "?";
}

const char* file_extension(MeshFormat f) {
  switch (f) {
    case MeshFormat::Ply:
    case MeshFormat::PlyBinary:
      return "ply";
    case MeshFormat::Off:
      return "off";
    case MeshFormat::Obj:
      return "obj";
  }
  return "?";
}

const char* mesh_format_names() {
  return "ply, ply-binary, off, obj";
}

std::string write_mesh(const TaggedMesh& mesh, MeshFormat f) {
  switch (f) {
    case MeshFormat::Ply:
      return write_mesh_ply(mesh);
    case MeshFormat::PlyBinary:
      return write_mesh_ply_binary(mesh);
    case MeshFormat::Off:
      return off(mesh);
    case MeshFormat::Obj:
      return obj(mesh);
  }
  throw ArgumentError("write_mesh: unknown format");
}

void write_mesh_file(const std::string& path, const TaggedMesh& mesh, MeshFormat f) {
  write_file_atomically(path, write_mesh(mesh, f));
}

}  // namespace regionmill
