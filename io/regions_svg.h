#pragma once
// regions.svg: the parameter domain of every surface, coloured by region, with the
// parabolic curves drawn thick and the singular points marked (the paper's
// Figures 1 and 6, one panel per surface).
#include <cstddef>
#include <string>
#include <vector>

#include <regionmill/classification/region_map.h>
#include <regionmill/kernel/model.h>

namespace regionmill {

struct RegionsSvgOptions {
  int panel = 180;    ///< panel size in px
  int columns = 8;    ///< panels per row
  std::string title;  ///< printed above the panels
  /// Per model surface its index in the file (`--faces`), shown in the panel labels
  /// "INDEX: name"; empty (or not one entry per surface): 0, 1, 2, ...
  std::vector<std::size_t> file_index;
};

std::string write_regions_svg(const Model& model, const RegionMap& map,
                              const RegionsSvgOptions& options = {});

/// Fill colour of a label ("#rrggbb"), shared by the SVG and the later mesh/PLY colours.
const char* region_colour(RegionLabel l, bool bends_away = false);

}  // namespace regionmill
