#pragma once
// `regionmill mill SURFACE --tool-radius R --scallop H ...`: the toolpath.
#include <iosfwd>

#include "cli_args.h"

namespace regionmill::cli {

/// Runs the mill job (io/mill_job.h: plan, link, documents) and with --out DIR writes
/// toolpath.apt, toolpath.ngc, report.json and toolpath.svg there (all or none,
/// io/document_set.h; the folder is opened before the work starts); prints a
/// summary (lengths, ratio to ball-only, times, cross-check).
/// @throws UsageError for missing or bad options; InputError from the reader;
///         FolderBusyError and EnvironmentError from DocumentSet for the output folder.
int run_mill(const ParsedArgs& args, std::ostream& out, std::ostream& err);

}  // namespace regionmill::cli
