#pragma once
// `regionmill mill SURFACE --tool-radius R --scallop H ...`: the toolpath.
#include <iosfwd>

#include "cli_args.h"

namespace regionmill::cli {

/// Plans the toolpath (algorithms/toolpath/toolpath_planner.h), links it, and writes
/// toolpath.apt, toolpath.ngc, report.json and toolpath.svg to --out DIR (atomically);
/// prints a summary (lengths, ratio to ball-only, times, cross-check).
/// @throws UsageError for missing or bad options; InputError from the reader or for an
///         output folder that cannot be created.
int run_mill(const ParsedArgs& args, std::ostream& out, std::ostream& err);

}  // namespace regionmill::cli
