#pragma once
// mesh.ply: the tagged mesh as ASCII PLY (MeshLab, Blender, CloudCompare read it):
// per vertex x y z, unit normal, K; per face the vertex indices, the region colour
// (region_colour, as in regions.svg) and the region index (RegionLabel's value:
// 0 convex, 1 concave, 2 saddle, 3 developable, 4 flat, 5 undecided).
#include <string>

#include "algorithms/tessellation.h"

namespace regionmill {

/// The PLY text (write it with write_file_atomically).
std::string write_mesh_ply(const TaggedMesh& mesh);

}  // namespace regionmill
