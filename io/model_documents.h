#pragma once
// The documents of a LoadedModel with every surface numbered by its file index: the
// region-map outputs (classification.json, regions.svg), toolpath.svg, and the pieces
// of report.html that come from documents already generated.
#include <string>

#include <regionmill/classification/region_map.h>
#include <regionmill/io/classification_json.h>
#include <regionmill/io/loaded_model.h>
#include <regionmill/io/regions_svg.h>
#include <regionmill/io/report_html.h>
#include <regionmill/toolpath/toolpath_planner.h>

namespace regionmill {

/// "regionmill VERSION": the program that wrote a document, as the documents name it.
const char* regionmill_generator();

/// classification.json's info for a loaded model: the file as given, the options, each
/// surface's file index and the selection (so surface indices are the file's).
ClassificationInfo classification_info(const LoadedModel& m, const std::string& file,
                                       const RegionMapOptions& options);
/// regions.svg's options (panel labels show the file indices).
RegionsSvgOptions regions_svg_options(const LoadedModel& m, const std::string& file);
/// toolpath.svg of a plan over the loaded model: one panel per selected surface, keyed
/// like the passes by file index, over the plan's region map.
std::string toolpath_svg_text(const LoadedModel& m, const MillResult& r);

/// The documents of a report made from outputs generated already (classification.json
/// and regions.svg text, verbatim): the model summary is added; the mesh and toolpath
/// documents are left empty for the caller.
/// @param made_by what made the report, as it names it ("regionmill classify --report")
ReportDocuments report_documents(const LoadedModel& m, const std::string& file, bool flip_normals,
                                 std::string classification_json, std::string regions_svg,
                                 const std::string& made_by);

}  // namespace regionmill
