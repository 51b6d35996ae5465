#pragma once
// The faces of a surface file that a job works on: all of them, or a selection, each
// with its index in the file (outputs show that index, never a renumbering).
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <regionmill/io/cad_reader.h>
#include <regionmill/kernel/model.h>

namespace regionmill {

struct LoadedModel {
  Model model;                     ///< the selected surfaces, in file order
  std::vector<std::size_t> index;  ///< index[k]: file index of model.surfaces[k]
  std::size_t file_count = 0;      ///< surfaces (faces) in the file
  /// The selection as the user wrote it (e.g. "0,3,5-9"); empty when every face is taken.
  std::optional<std::string> selection;
  /// For STEP/IGES/BREP files: what the reader knows per selected face (cad[k]
  /// describes model.surfaces[k]); empty for the native formats.
  std::vector<CadFace> cad;
  /// With a selection: every surface of the file (the part the tool must clear while it
  /// mills the selected faces); empty otherwise (then `model` is the whole file).
  Model whole;
};

/// The whole file as a LoadedModel (index 0, 1, ..., no selection).
LoadedModel take_all_surfaces(CadModel file);

/// The faces `index` names (file indices, strictly ascending) of a file read by
/// read_surface_file; `selection` is how the user wrote them, for the outputs.
/// @throws ArgumentError when `index` is empty, not strictly ascending or names a face
///         the file does not have
LoadedModel select_surfaces(CadModel file, const std::vector<std::size_t>& index,
                            std::string selection);

}  // namespace regionmill
