#pragma once
// The mill pipeline as one call, as `regionmill mill` runs it: plan the toolpath
// (algorithms/toolpath/toolpath_planner.h), link its passes into moves, generate the
// documents (APT CLDATA, G-code, toolpath.svg, report.json, optionally report.html),
// and write them into a folder, all or none (io/document_set.h), only after all of them
// are generated.
#include <optional>
#include <string>

#include <regionmill/io/document_set.h>
#include <regionmill/io/gcode_writer.h>
#include <regionmill/io/loaded_model.h>
#include <regionmill/toolpath/tool_side.h>
#include <regionmill/toolpath/toolpath_planner.h>

namespace regionmill {

struct MillJobOptions {
  MillOptions plan;
  /// The side each surface is milled from (toolpath/tool_side.h). Auto: found from the
  /// whole part's geometry (with a selection, the whole file's) on top of
  /// plan.flip_normals; Flip: as plan.flip_normals = true; AsIs: the normals as given.
  Orientation orientation = Orientation::Auto;
  /// The surface file as the documents name it (report.json's "file", report.html).
  std::string source;
  /// The G-code machine; empty: Kinematics::Xyz when every tool axis of the plan is +z
  /// (ball axis z and no flat end), else Kinematics::AcTable. `gcode.kinematics` is
  /// replaced by this choice.
  std::optional<Kinematics> machine;
  /// G-code settings. The default A travel is [-180, 180] degrees, a generic table-table
  /// machine that may turn the part fully over (a teapot's base normals point down).
  GcodeOptions gcode = default_gcode_options();
  /// Generate the documents; false: plan only (MillJob::documents stays empty).
  bool documents = true;
  /// Also report.html (the plan's region map, report.json and toolpath.svg).
  bool report_html = false;

  static GcodeOptions default_gcode_options();
};

/// The documents of a plan, generated in memory.
struct MillDocuments {
  std::string apt;          ///< toolpath.apt
  std::string ngc;          ///< toolpath.ngc
  std::string svg;          ///< toolpath.svg
  std::string report_json;  ///< report.json
  std::string report_html;  ///< report.html; empty unless MillJobOptions::report_html
};

struct MillJob {
  MillResult result;
  MillDocuments documents;
  /// Per model surface the side it was milled from (flip: the other side of its normal
  /// after plan.flip_normals, for Orientation::Auto).
  std::vector<ToolSide> sides;
};

/// Why the G-code of a plan cannot be written: the machine cannot follow the toolpath
/// (an "xyz" machine and a tilted axis, an A travel it would leave, ...). The plan is
/// fine; another machine may follow it.
class MachineError : public ArgumentError {
 public:
  enum class Problem {
    AxisNotVertical,  ///< an "xyz" machine was asked for and some tool axis is not +z
    CannotFollow,     ///< the G-code writer refused the toolpath (the message says why)
  };
  MachineError(Problem problem, const std::string& what) : ArgumentError(what), problem_(problem) {}
  Problem problem() const { return problem_; }

 private:
  Problem problem_;
};

/// Plans `m.model` (with a selection: the whole file is the part the tool must clear),
/// links the passes with the plan's feeds, and generates every document (unless
/// options.documents is false).
/// @throws ArgumentError from the planner for options out of range; ToolpathLimitError
///         when the interference check would exceed plan.max_check_positions;
///         MachineError when the G-code machine cannot follow the toolpath.
MillJob run_mill_job(const LoadedModel& m, const MillJobOptions& options);

/// The documents `mill` writes, in the order they are committed: toolpath.apt,
/// toolpath.ngc, toolpath.svg, report.json, report.html. A run that does not write one of
/// them (report.html without --report) removes an earlier run's.
const std::vector<std::string>& mill_document_names();

/// Writes toolpath.apt, toolpath.ngc, toolpath.svg, report.json and (when not empty)
/// report.html into `set` (opened with mill_document_names()), side by side, and commits
/// it: the folder then holds this run's documents and no report.html unless this run
/// wrote one; on any failure it is as before.
/// @throws as DocumentSet::write and DocumentSet::commit (the first failed write, in the
///         order above, after every write has ended)
void write_mill_documents(const MillDocuments& documents, DocumentSet& set);

/// As above into a DocumentSet opened here on `dir` (created if missing).
/// @throws as DocumentSet's constructor, DocumentSet::write and DocumentSet::commit
void write_mill_documents(const MillDocuments& documents, const std::string& dir);

}  // namespace regionmill
