#pragma once
// toolpath.svg: the passes in each surface's parameter domain (u to the right, v up),
// flat-end passes solid and ball-end passes dashed, coloured by tool, optionally over
// the region map (the paper's Figure 7, one panel per surface), with a legend.
#include <string>
#include <vector>

#include <regionmill/classification/region_map.h>
#include <regionmill/kernel/error.h>
#include <regionmill/kernel/model.h>
#include <regionmill/toolpath/toolpath.h>

namespace regionmill {

/// One panel: a surface and the (u, v) rectangle shown.
struct ToolpathSvgPanel {
  int surface = 0;   ///< Pass::surface of the passes drawn in it
  std::string name;  ///< printed above the panel
  double u0 = 0, u1 = 1, v0 = 0, v1 = 1;
};

/// A filled background polygon in a surface's (u, v) domain.
struct ToolpathSvgRegion {
  int surface = 0;
  std::vector<Vec2> uv;
  std::string colour = "#dddddd";  ///< SVG colour text ("#rrggbb")
  std::string label;               ///< legend entry (one per distinct label); empty: none
};

struct ToolpathSvgOptions {
  int panel = 220;                      ///< panel size in px
  int columns = 4;                      ///< panels per row
  std::string title;                    ///< printed above the panels
  double background_opacity = 0.45;     ///< of the region polygons, in [0, 1]
  std::string flat_colour = "#0d47a1";  ///< flat-end passes (solid)
  std::string ball_colour = "#b71c1c";  ///< ball-end passes (dashed)
};

/// Panels for every surface of `model`, each showing its whole knot range.
std::vector<ToolpathSvgPanel> toolpath_svg_panels(const Model& model);
/// Background polygons from a region map, in the colours of regions.svg.
std::vector<ToolpathSvgRegion> toolpath_svg_background(const RegionMap& map);

/// The SVG text. `panels` empty: one panel per surface that has passes, over the box of
/// its passes' (u, v). Passes and regions of surfaces without a panel are not drawn.
/// @throws ArgumentError for panel <= 0, columns <= 0, an empty parameter
///         rectangle, or a colour that is not plain text (quotes, angle brackets).
std::string write_toolpath_svg(const Toolpath& toolpath,
                               const std::vector<ToolpathSvgPanel>& panels = {},
                               const std::vector<ToolpathSvgRegion>& background = {},
                               const ToolpathSvgOptions& options = {});

}  // namespace regionmill
