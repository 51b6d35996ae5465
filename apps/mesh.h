#pragma once
// `regionmill mesh SURFACE [--chordal T] [--format F] [--faces LIST] [--out DIR]`: the tagged
// mesh (trimmed faces by constrained Delaunay).
// Registered in the command table by commands.cpp (owned elsewhere); this header only
// declares the runner, with the signature every command has.
#include <iosfwd>

#include "cli_args.h"

namespace regionmill::cli {

/// Tessellates SURFACE (chordal tolerance --chordal T, relative to the control-box
/// diagonal, default 1e-3), tags and splits it along K = 0, computes the symbolic
/// region map for the cross-check, and prints a summary; with --out DIR writes
/// mesh.EXT in the --format F (ply, the default: ASCII PLY; ply-binary; off; obj:
/// io/mesh_export.h), parabolic.obj (the mesh's parabolic polylines) and mesh.json
/// (counts, the mesh file and format, region areas from the mesh and from the symbolic
/// solver, in all and per surface, cross-check figures), all or none (io/document_set.h;
/// a mesh file of another format an earlier run left is removed). Honours
/// --flip-normals and --quiet. SURFACE is read by load_model: with --faces LIST only the
/// selected faces are meshed, and every surface index written (mesh.json `surfaces[].index`)
/// is the face's index in the file.
/// @throws UsageError for a bad --chordal, --format or --faces; InputError from the reader;
///         FolderBusyError and EnvironmentError from DocumentSet for the output folder.
int run_mesh(const ParsedArgs& args, std::ostream& out, std::ostream& err);

}  // namespace regionmill::cli
