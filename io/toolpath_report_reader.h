#pragma once
// Reading `report.json` of `regionmill mill` (format regionmill-toolpath, version 1;
// docs/toolpath-report.md) into the plain description `regionmill verify` checks.
// Only what the check needs is read (tools, flags, faces, scallop height, every pass's
// surface, tool and CL points); the summary, gouge and cross-check sections are the
// planner's own claims and are deliberately ignored.
#include <string>
#include <vector>

#include <regionmill/verify/toolpath_check.h>

namespace regionmill {

/// The report's toolpath, plus what it says about where it came from.
struct ToolpathReport {
  std::string surface_file;  ///< "surface_file" as the planner was given it ("" if absent)
  std::string units = "mm";
  ToolpathDescription toolpath;
  /// Per pass (as toolpath.passes), its "cc" points; empty where the pass has none.
  std::vector<std::vector<Vec3>> cc;
  std::size_t unreachable = 0;  ///< entries of "unreachable" (passes without CL points)
};

/// Parses the text of a report. Required: "format" == "regionmill-toolpath", "version"
/// == 1, "tools" with at least one of "flat" / "ball" ({"radius" > 0}), "parameters"
/// .scallop > 0, "passes" (each: "surface" >= 0, "tool" flat|ball naming a tool of
/// "tools", "cl" of at least one [x, y, z, i, j, k] row, finite, the axis a unit vector
/// to 1e-6, normalised on reading; where given, "cc" of [x, y, z] and "uv" of [u, v]
/// rows, finite, one per CL point). Optional: "flip_normals" (false), "faces" (all
/// surfaces), "units", "surface_file", "unreachable". Whether the points lie near the
/// model is for the caller, which has the model.
/// @param file the file name used in messages
/// @throws InputError naming `file`, the place ("line L, column C" for syntax, the JSON
///         path such as "passes[3].cl[7][4]" for content) and what is wrong.
ToolpathReport parse_toolpath_report(const std::string& text, const std::string& file);

/// Reads and parses the report at `path`.
/// @throws InputError as parse_toolpath_report, or with an empty place when the file
///         cannot be read.
ToolpathReport read_toolpath_report(const std::string& path);

}  // namespace regionmill
