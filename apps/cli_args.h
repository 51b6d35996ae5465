#pragma once
// A small command-line parser for "regionmill COMMAND [options] ARGS".
//
// Hand-written rather than Boost.Program_options so that every input has a
// defined, tested outcome: any argv (empty, huge, odd bytes) yields either a
// ParsedArgs or a UsageError, never undefined behaviour.
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <regionmill/kernel/error.h>

namespace regionmill::cli {

/// Wrong use of the command line (unknown option or command, missing value,
/// wrong number of arguments). The CLI exits with status 2.
class UsageError : public Error {
 public:
  /// @param command the command whose usage was wrong, empty if none was recognised
  UsageError(const std::string& message, std::string command)
      : Error(message), command_(std::move(command)) {}
  const std::string& command() const noexcept { return command_; }

 private:
  std::string command_;
};

/// One option: "--name" (a flag) or "--name VALUE" / "--name=VALUE".
struct OptionSpec {
  std::string name;        ///< with the leading "--"
  std::string value_name;  ///< empty for a flag
  std::string help;
};

struct CommandSpec {
  std::string name;
  std::vector<std::string> positionals;  ///< names of the required positional arguments
  std::vector<OptionSpec> options;       ///< in addition to the common options
  std::string summary;                   ///< one line
  std::string description;               ///< a paragraph for --help
};

/// The result: the command (nullptr if none was given), its positional arguments,
/// the values of value options and the flags that were given.
struct ParsedArgs {
  const CommandSpec* command = nullptr;
  std::vector<std::string> positionals;
  std::map<std::string, std::string, std::less<>> values;
  std::set<std::string, std::less<>> flags;

  bool has(std::string_view flag) const { return flags.count(flag) != 0; }
  /// The value of a value option, or nullptr when it was not given.
  const std::string* value(std::string_view option) const;
};

/// Parses `args` (argv without the program name). The command is the first
/// argument that does not start with '-'; options may come before or after it.
/// "-h" means "--help"; "--" ends the options; a lone "-" is a positional.
/// When "--help" or "--version" is given, the positional count is not checked.
/// @throws UsageError for an unknown command or option, a flag given a value, a
///         value option without a value or given twice, or a positional count that
///         differs from the command's.
ParsedArgs parse_args(const std::vector<std::string>& args,
                      const std::vector<CommandSpec>& commands,
                      const std::vector<OptionSpec>& common);

/// argv[1 .. argc-1] as strings; tolerates argc <= 0 and null entries (skipped).
std::vector<std::string> arguments(int argc, const char* const* argv);

/// One item of a face list: the inclusive index range [first, last].
struct FaceRange {
  std::size_t first = 0, last = 0;
};

/// Parses a --faces LIST: comma-separated face indices and inclusive ranges, e.g.
/// "0,3,5-9". Indices are decimal, without signs or blanks.
/// @throws UsageError (for `command`) naming the item that is empty, not an index,
///         too large, or a range that runs backwards.
std::vector<FaceRange> parse_face_list(std::string_view text, const std::string& command);

/// The distinct indices the ranges name, ascending (the model's own order).
/// @param count how many faces the file has
/// @throws UsageError when an index is >= count (the message names `file` and count).
std::vector<std::size_t> select_faces(const std::vector<FaceRange>& ranges, std::size_t count,
                                      const std::string& file, const std::string& command);

}  // namespace regionmill::cli
