#pragma once
// The CLI's commands. Each parses nothing itself (cli_args did), calls the
// libraries, and writes its result to `out`; errors are thrown (InputError for
// bad input, UsageError for wrong use) and turned into exit codes by main.
#include <iosfwd>
#include <string>
#include <vector>

#include <regionmill/io/loaded_model.h>
#include "cli_args.h"

namespace regionmill::cli {

/// Reads SURFACE (the first positional; io/surface_reader.h) and applies --faces.
/// @throws InputError from the reader; UsageError for a bad --faces list or an index
///         the file does not have.
LoadedModel load_model(const ParsedArgs& args);

/// The --faces option, for every command that reads a surface file.
OptionSpec faces_option();

/// A command: its spec (name, arguments, options, help) and what runs it.
struct Command {
  CommandSpec spec;
  /// Returns the exit status (0); `out` is stdout, `err` is for notes (never
  /// needed for correctness, silenced by --quiet).
  int (*run)(const ParsedArgs& args, std::ostream& out, std::ostream& err);
};

/// All commands, in the order --help lists them.
const std::vector<Command>& commands();
/// Options every command takes: --help, --version, --flip-normals, --quiet.
const std::vector<OptionSpec>& common_options();

/// `info SURFACE`: JSON summary of the model.
int run_info(const ParsedArgs& args, std::ostream& out, std::ostream& err);
/// `classify SURFACE --points CSV`: certified labels of parameter points, as CSV.
int run_classify(const ParsedArgs& args, std::ostream& out, std::ostream& err);
/// `example NAME`: an exact analytic surface as surface JSON.
int run_example(const ParsedArgs& args, std::ostream& out, std::ostream& err);

/// The names `example` accepts, in --help order.
const std::vector<std::string>& example_names();

}  // namespace regionmill::cli
