#pragma once
// `regionmill verify SURFACE --toolpath DIR/report.json`: the independent scallop and
// gouge check of a toolpath. Registered in the command table by commands.cpp;
// this header only declares the runner, with the signature every command has.
#include <iosfwd>

#include "cli_args.h"

namespace regionmill::cli {

/// Exit status of verify when the toolpath fails the check (scallop above h, uncovered
/// samples, or a gouge deeper than the tolerance).
constexpr int kExitCheckFailed = 3;

/// Reads SURFACE (all faces: the report names the milled ones) and the report given by
/// --toolpath, runs check_toolpath (algorithms/verify/toolpath_check.h) and prints a short
/// summary, or with --json a JSON object, on `out`, with the limits used and where each
/// came from. Options: --scallop H (default: the report's), --gouge-tolerance T (default
/// h / 2 of the H used), --samples N (about N samples in all)
/// or --density D (samples per step-over, default 6), --tool-length L (the tool solid
/// ends L above its tip; default the report's), --max-positions N (refuse moves that
/// would be split into more tool positions and swept pieces). --flip-normals may only
/// restate the report's flip_normals.
/// @returns 0 when the check passes, kExitCheckFailed when it does not or when the report
///          was planned for a larger scallop (or h / 2) than the --scallop
///          (--gouge-tolerance) given.
/// @throws UsageError for a missing --toolpath or a bad option value; InputError from
///         the readers, or when the report names a surface the file does not have or
///         points far outside it; LimitError above --max-positions.
int run_verify(const ParsedArgs& args, std::ostream& out, std::ostream& err);

}  // namespace regionmill::cli
