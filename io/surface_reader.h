#pragma once
// One entry point for every surface file format the project reads.
#include <string>

#include <regionmill/io/cad_reader.h>
#include <regionmill/kernel/model.h>

namespace regionmill {

/// The extensions read_model accepts, as ".json, .bpt, .step, ..." (for messages and --help).
const char* supported_surface_extensions();

/// Reads the model in `path`, choosing the reader by the extension (case-insensitive):
/// .json (surface JSON, docs/cli.md), .bpt (Bezier patches), or .step/.stp, .iges/.igs and
/// .brep (through OpenCASCADE: io/cad_reader.h; surface k is face k).
/// @throws InputError with an empty place for an unsupported extension (the detail
///         lists the supported ones) or a file that cannot be read; otherwise as the
///         chosen reader.
Model read_model(const std::string& path);

/// Every surface of `path` in file order, as read_model; for STEP/IGES/BREP files also
/// what the reader knows per face (`faces` is empty for the native formats, `diagonal` 0).
/// @throws InputError as read_model
CadModel read_surface_file(const std::string& path);

}  // namespace regionmill
