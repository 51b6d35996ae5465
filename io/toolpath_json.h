#pragma once
// report.json of `regionmill mill` (format "regionmill-toolpath", version 1; the
// contract is docs/toolpath-report.md): tools, parameters, passes with CC and CL
// points, summary lengths and times, the gouge trimming and its cross-check.
#include <string>
#include <vector>

#include <regionmill/toolpath/tool_side.h>
#include <regionmill/toolpath/toolpath_planner.h>

namespace regionmill {

struct ToolpathReportInfo {
  std::string file;                ///< the input, as given
  std::vector<std::size_t> faces;  ///< file index of every model surface
  MillOptions options;
  /// How the tool sides were chosen, and per model surface the side found
  /// (tool_side.h); empty: every surface as its normal points (after flip_normals).
  Orientation orientation = Orientation::AsIs;
  std::vector<ToolSide> sides;
};

std::string write_toolpath_json(const MillResult& result, const ToolpathReportInfo& info);

}  // namespace regionmill
