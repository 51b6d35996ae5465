#pragma once
// The CLI's commands. Each parses nothing itself (cli_args did), calls the
// libraries, and writes its result to `out`; errors are thrown (InputError for
// bad input, UsageError for wrong use) and turned into exit codes by main.
#include <iosfwd>
#include <string>
#include <vector>

#include <regionmill/io/cad_reader.h>
#include <regionmill/kernel/model.h>
#include "cli_args.h"

namespace regionmill::cli {

/// The model a command works on: the file's surfaces, or the faces --faces selects,
/// each with its index in the file (outputs show that index, never a renumbering).
struct LoadedModel {
  Model model;                             ///< the selected surfaces, in file order
  std::vector<std::size_t> index;          ///< index[k]: file index of model.surfaces[k]
  std::size_t file_count = 0;              ///< surfaces (faces) in the file
  const std::string* selection = nullptr;  ///< the --faces text, if given
  /// For STEP/IGES/BREP files: what the reader knows per selected face (cad[k]
  /// describes model.surfaces[k]); empty for the native formats.
  std::vector<CadFace> cad;
  /// With --faces: every surface of the file (the part the tool must clear while it mills
  /// the selected faces); empty otherwise (then `model` is the whole file).
  Model whole;
};

/// Every surface of `path` in file order; for STEP/IGES/BREP files also what the reader
/// knows per face (`faces` is empty for the native formats, `diagonal` 0).
/// @throws InputError from the reader
CadModel read_surface_file(const std::string& path);

/// Reads SURFACE (the first positional) and applies --faces.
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
