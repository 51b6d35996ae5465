#pragma once
// classification.json (DESIGN 4.3): region areas and fractions, parabolic curves,
// singular points, certificate counts, per-surface breakdown and timing.
#include <string>

#include "algorithms/region_map.h"
#include "kernel/model.h"

namespace regionmill {

struct ClassificationInfo {
  std::string file;  ///< the input, as given
  RegionMapOptions options;
};

/// The region map as classification.json text (format "regionmill-classification", version 1).
std::string write_classification_json(const Model& model, const RegionMap& map, const ClassificationInfo& info);

}  // namespace regionmill
