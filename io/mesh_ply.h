#pragma once
// mesh.ply: the tagged mesh as PLY (MeshLab, Blender, CloudCompare read it), in ASCII or
// binary_little_endian with the same elements and properties:
//   vertex: double x y z, double nx ny nz (unit normal of the exact surface), double K;
//   face:   list uchar int vertex_indices, uchar red green blue (region_colour, as in
//           regions.svg), int region (RegionLabel's value: 0 convex, 1 concave, 2 saddle,
//           3 developable, 4 flat, 5 undecided).
// Vertices are numbered densely in Surface_mesh iteration order (indices may have gaps
// after removals). K is NaN where n = 0; PLY readers disagree on NaN, so 0 is written there.
#include <string>

#include <regionmill/kernel/error.h>
#include <regionmill/mesh/tessellation.h>

namespace regionmill {

/// The ASCII PLY text (write it with write_file_atomically). Numbers are written as the
/// shortest decimal text that reads back to the same double.
/// @throws ArgumentError when the mesh lacks the property maps tessellate() creates
///         ("v:normal", "v:K", "f:region")
std::string write_mesh_ply(const TaggedMesh& mesh);

/// The same file as binary_little_endian 1.0 (bytes in a string; little-endian on any host).
/// @throws as write_mesh_ply
std::string write_mesh_ply_binary(const TaggedMesh& mesh);

}  // namespace regionmill
