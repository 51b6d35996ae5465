#pragma once
// `regionmill report SURFACE [--tool-radius R --scallop H] --out DIR`: the certified
// classification report (docs/report.md), and the pieces `classify --report`
// and `mill --report` share with it: the region-map outputs numbered by file index and
// report.html made from documents a command has already generated.
#include <iosfwd>
#include <string>

#include <regionmill/classification/region_map.h>
#include <regionmill/io/classification_json.h>
#include <regionmill/io/regions_svg.h>
#include <regionmill/io/report_html.h>
#include <regionmill/toolpath/toolpath_planner.h>
#include "cli_args.h"
#include "commands.h"

namespace regionmill::cli {

/// Computes the region map (as `classify --out`), a coarse tessellation for the 3-D
/// views (as `mesh`), and with --tool-radius and --scallop the toolpath (as `mill`, other
/// options at mill's defaults), then writes DIR/report.html (io/report_html.h) atomically
/// after everything is generated. Prints the path and a one-line summary.
/// @throws UsageError for a missing --out, a bad option, or only one of --tool-radius and
///         --scallop; InputError from the reader or for an output folder that cannot be
///         created.
int run_report(const ParsedArgs& args, std::ostream& out, std::ostream& err);

/// classification.json's info for a loaded model: the file as given, the options, each
/// surface's file index and the --faces text (so surface indices are the file's).
ClassificationInfo classification_info(const LoadedModel& m, const std::string& file,
                                       const RegionMapOptions& options);
/// regions.svg's options (panel labels show the file indices).
RegionsSvgOptions regions_svg_options(const LoadedModel& m, const std::string& file);
/// toolpath.svg of a plan over the loaded model: one panel per selected surface, keyed
/// like the passes by file index, over the plan's region map.
std::string toolpath_svg_text(const LoadedModel& m, const MillResult& r);

/// The documents of a report made from outputs a command has generated already
/// (classification.json and regions.svg text, verbatim): the model summary is added;
/// the mesh and toolpath documents are left empty for the caller.
/// @param made_by the command, as the report names it ("regionmill classify --report")
ReportDocuments report_documents(const LoadedModel& m, const std::string& file, bool flip_normals,
                                 std::string classification_json, std::string regions_svg,
                                 const std::string& made_by);

/// The options --report takes nothing else: it needs --out DIR (the report goes there).
/// @throws UsageError naming the command when --report is given without --out
bool report_requested(const ParsedArgs& args, const char* command);

}  // namespace regionmill::cli
