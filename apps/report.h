#pragma once
// `regionmill report SURFACE [--tool-radius R --scallop H] --out DIR`: the certified
// classification report (docs/report.md); `classify --report` and `mill --report` share
// its documents (io/model_documents.h).
#include <iosfwd>
#include <string>

#include <regionmill/io/model_documents.h>
#include "cli_args.h"
#include "commands.h"

namespace regionmill::cli {

/// Computes the region map (as `classify --out`), a coarse tessellation for the 3-D
/// views (as `mesh`), and with --tool-radius and --scallop the toolpath (as `mill`, other
/// options at mill's defaults), then writes DIR/report.html (io/report_html.h) atomically
/// after everything is generated (the folder is opened before the work starts). Prints the path and
/// a one-line summary.
/// @throws UsageError for a missing --out, a bad option, or only one of --tool-radius and
///         --scallop; InputError from the reader; FolderBusyError and EnvironmentError
///         from DocumentSet for the output folder.
int run_report(const ParsedArgs& args, std::ostream& out, std::ostream& err);

/// The options --report takes nothing else: it needs --out DIR (the report goes there).
/// @throws UsageError naming the command when --report is given without --out
bool report_requested(const ParsedArgs& args, const char* command);

}  // namespace regionmill::cli
