#pragma once
// classification.json: region areas and fractions, parabolic curves,
// singular points, certificate counts, per-surface breakdown and timing.
#include <cstddef>
#include <string>
#include <vector>

#include <regionmill/classification/region_map.h>
#include <regionmill/kernel/error.h>
#include <regionmill/kernel/model.h>

namespace regionmill {

struct ClassificationInfo {
  std::string file;  ///< the input, as given
  RegionMapOptions options;
  /// Per model surface its index in the file (`--faces`): written wherever a surface
  /// index is (surfaces[].index, parabolic_curves[].surface and vertex_surface,
  /// singular_points[].surface). Empty: the model is the whole file (0, 1, 2, ...).
  std::vector<std::size_t> file_index;
  /// The `--faces` list as given, written as "faces"; empty: no selection (no field).
  std::string faces;
};

/// The region map as classification.json text (format "regionmill-classification", version 1).
/// @throws ArgumentError when info.file_index is given but does not have one entry
///         per model surface
std::string write_classification_json(const Model& model, const RegionMap& map,
                                      const ClassificationInfo& info);

}  // namespace regionmill
