#include <regionmill/io/model_documents.h>

#include <utility>
#include <vector>

#include <regionmill/io/toolpath_svg.h>

#ifndef REGIONMILL_VERSION
#define REGIONMILL_VERSION "unknown"
#endif

namespace regionmill {

const char* regionmill_generator() {
  return "regionmill " REGIONMILL_VERSION;
}

ClassificationInfo classification_info(const LoadedModel& m, const std::string& file,
                                       const RegionMapOptions& options) {
  ClassificationInfo info;
  info.file = file;
  info.options = options;
  info.file_index = m.index;
  if (m.selection) info.faces = *m.selection;
  return info;
}

RegionsSvgOptions regions_svg_options(const LoadedModel& m, const std::string& file) {
  RegionsSvgOptions o;
  o.title = file;
  o.file_index = m.index;
  return o;
}

std::string toolpath_svg_text(const LoadedModel& m, const MillResult& r) {
  // The planner numbers passes by file index (plan_toolpath's file_index), the region
  // map and the panels by model surface: both are keyed by the file index here.
  std::vector<ToolpathSvgPanel> panels = toolpath_svg_panels(m.model);
  for (ToolpathSvgPanel& p : panels)
    if (static_cast<std::size_t>(p.surface) < m.index.size())
      p.surface = static_cast<int>(m.index[static_cast<std::size_t>(p.surface)]);
  std::vector<ToolpathSvgRegion> background = toolpath_svg_background(r.regions);
  for (ToolpathSvgRegion& b : background)
    if (b.surface >= 0 && static_cast<std::size_t>(b.surface) < m.index.size())
      b.surface = static_cast<int>(m.index[static_cast<std::size_t>(b.surface)]);
  return write_toolpath_svg(r.toolpath, panels, background);
}

ReportDocuments report_documents(const LoadedModel& m, const std::string& file, bool flip_normals,
                                 std::string classification_json, std::string regions_svg,
                                 const std::string& made_by) {
  ReportDocuments docs;
  docs.model_json = write_report_model_json(m.model, file, m.file_count, m.index, flip_normals,
                                            regionmill_generator());
  docs.classification_json = std::move(classification_json);
  docs.regions_svg = std::move(regions_svg);
  docs.made_by = made_by;
  return docs;
}

}  // namespace regionmill
