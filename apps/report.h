#pragma once
// `regionmill report SURFACE [--tool-radius R --scallop H] --out DIR`: the certified
// classification report (issue 7, docs/report.md).
#include <iosfwd>

#include "apps/cli_args.h"

namespace regionmill::cli {

/// Computes the region map (as `classify --out`), a coarse tessellation for the 3-D
/// views (as `mesh`), and with --tool-radius and --scallop the toolpath (as `mill`, other
/// options at mill's defaults), then writes DIR/report.html (io/report_html.h) atomically
/// after everything is generated. Prints the path and a one-line summary.
/// @throws UsageError for a missing --out, a bad option, or only one of --tool-radius and
///         --scallop; InputError from the reader or for an output folder that cannot be
///         created.
int run_report(const ParsedArgs& args, std::ostream& out, std::ostream& err);

}  // namespace regionmill::cli
