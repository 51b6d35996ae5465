#pragma once
// The tagged mesh in the formats `regionmill mesh --format` offers:
//   ply         ASCII PLY, per-vertex K and normal, per-face region colour and index
//               (io/mesh_ply.h); the default, since every viewer reads it
//   ply-binary  the same elements and properties, binary_little_endian (smaller, faster)
//   off         CGAL's OFF writer: vertex normals (NOFF) and per-face region colours
//               (r g b after each face's indices, as the OFF format allows)
//   obj         CGAL's OBJ writer: geometry only (OBJ has no per-face colour without a
//               material file; use ply or off for the regions)
// Coordinates are written with 17 significant digits (OFF, OBJ) or exactly (PLY), so
// every format reads back to the same doubles.
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

#include <regionmill/kernel/error.h>
#include <regionmill/mesh/tessellation.h>

namespace regionmill {

enum class MeshFormat { Ply, PlyBinary, Off, Obj };

/// A CGAL writer reported failure (it does so only when its stream fails).
class MeshExportError : public EnvironmentError {
 public:
  using EnvironmentError::EnvironmentError;
};

/// "ply", "ply-binary", "off", "obj" -> the format; nullopt for any other text.
std::optional<MeshFormat> parse_mesh_format(std::string_view name);
/// The name parse_mesh_format accepts.
const char* to_string(MeshFormat f);
/// The file name extension without the dot ("ply" for both PLY encodings).
const char* file_extension(MeshFormat f);
/// "ply, ply-binary, off, obj" (for messages and --help).
const char* mesh_format_names();

/// The file's content in format `f` (binary bytes for ply-binary).
/// @throws ArgumentError when the mesh lacks a property map of tessellate()'s that the
///         format writes (PLY: "v:normal", "v:K", "f:region"; OFF: "f:region"; OBJ: none);
///         MeshExportError when CGAL's writer fails
std::string write_mesh(const TaggedMesh& mesh, MeshFormat f);

/// write_mesh, then write_file_atomically(path, ...): a reader never sees half a file.
/// @throws as write_mesh and write_file_atomically
void write_mesh_file(const std::string& path, const TaggedMesh& mesh, MeshFormat f);

}  // namespace regionmill
