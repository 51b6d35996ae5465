// regionmill: the command-line program. It parses the arguments, runs one
// command and maps the outcome to an exit status:
//   0 success, 2 bad input or usage (message names file, place and problem; also an
//   output folder another run holds), 3 verify: the check failed, 4 the environment
//   failed (a write, no space, out of memory), 1 internal failure.
#include <malloc.h>

#include <cerrno>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <iostream>
#include <new>
#include <optional>
#include <sstream>
#include <string>
#include <system_error>

#include <regionmill/io/atomic_file.h>
#include <regionmill/io/folder_lock.h>
#include <regionmill/io/input_error.h>
#include <regionmill/io/number_text.h>
#include <regionmill/io/text_file.h>
#include "cli_args.h"
#include "commands.h"
#include "phase.h"

#ifndef REGIONMILL_VERSION
#error "REGIONMILL_VERSION must be defined by the build"
#endif

namespace regionmill::cli {
namespace {

constexpr int kExitOk = 0;
constexpr int kExitInternal = 1;
constexpr int kExitBadInput = 2;
// 3 is verify's "the check failed" (verify.h).
constexpr int kExitEnvironment = 4;

void print_options(std::ostream& o, const std::vector<OptionSpec>& options) {
  for (const OptionSpec& opt : options) {
    std::string lhs = "  " + opt.name + (opt.value_name.empty() ? "" : " " + opt.value_name);
    if (lhs.size() < 22)
      lhs.resize(22, ' ');
    else
      lhs += "\n" + std::string(22, ' ');
    // Continuation lines of the help text line up under its first line.
    for (char ch : opt.help) lhs += ch == '\n' ? "\n" + std::string(22, ' ') : std::string(1, ch);
    o << lhs << '\n';
  }
}

std::string general_help() {
  std::ostringstream o;
  o << "regionmill " REGIONMILL_VERSION
       " - certified curvature classification of NURBS surfaces for CAM\n\n"
       "Usage: regionmill COMMAND [options] ARGS\n\nCommands:\n";
  for (const Command& c : commands()) {
    std::string name = "  " + c.spec.name;
    name.resize(22, ' ');
    o << name << c.spec.summary << '\n';
  }
  o << "\nCommon options:\n";
  print_options(o, common_options());
  o << "\nSurface files: .json (regionmill-surfaces), .bpt (Bezier patches), and through\n"
       "OpenCASCADE .step/.stp, .iges/.igs, .brep (surface k = face k in OCCT's order;\n"
       "--faces LIST picks faces).\n"
       "Run 'regionmill COMMAND --help' for a command's arguments and options.\n"
       "Exit status: 0 success, 2 bad input or usage (or the output folder is in use by\n"
       "another run), 3 verify failed, 4 the environment failed (cannot write, no space,\n"
       "out of memory), 1 internal failure.\n";
  return o.str();
}

std::string command_help(const CommandSpec& c) {
  std::ostringstream o;
  o << "Usage: regionmill " << c.name;
  for (const std::string& p : c.positionals) o << ' ' << p;
  for (const OptionSpec& opt : c.options) o << " [" << opt.name << ' ' << opt.value_name << ']';
  o << " [common options]\n\nregionmill " << c.name << ": " << c.summary << ".\n\n"
    << c.description << "\n";
  if (!c.options.empty()) {
    o << "\nOptions:\n";
    print_options(o, c.options);
  }
  o << "\nCommon options:\n";
  print_options(o, common_options());
  return o.str();
}

std::vector<CommandSpec> specs() {
  std::vector<CommandSpec> s;
  for (const Command& c : commands()) s.push_back(c.spec);
  return s;
}

/// The size limit in bytes from the environment variable `name` (a whole number of MiB),
/// if set. An environment variable rather than an option, so that every command and every
/// script calling them honours it without each command knowing about it.
std::optional<std::uint64_t> mib_limit(const char* name) {
  const char* env = std::getenv(name);
  if (env == nullptr || *env == '\0') return std::nullopt;
  const ParsedInteger mb = parse_integer(env);
  // 2^40 MiB = 1 EiB: anything larger is a typo, and the product stays within 64 bits.
  if (mb.status != NumberStatus::Ok || mb.value < 1 || mb.value > (1LL << 40))
    throw UsageError(std::string(name) + " must be a whole number of MiB >= 1, not '" +
                         std::string(env).substr(0, 60) + "'",
                     "");
  return static_cast<std::uint64_t>(mb.value) << 20;
}

/// REGIONMILL_MAX_OUTPUT_MB and REGIONMILL_MAX_INPUT_MB: the largest output and input file
/// (docs/limits.md).
void apply_size_limits() {
  if (const auto bytes = mib_limit("REGIONMILL_MAX_OUTPUT_MB")) set_max_output_bytes(*bytes);
  if (const auto bytes = mib_limit("REGIONMILL_MAX_INPUT_MB")) set_max_input_bytes(*bytes);
}

/// " in the region map", or nothing outside the commands' phases.
std::string in_phase() {
  const char* phase = Phase::current();
  return phase ? std::string(" in ") + phase : std::string();
}

int run(int argc, const char* const* argv) {
  const std::vector<CommandSpec> all = specs();
  try {
    apply_size_limits();
    const ParsedArgs args = parse_args(arguments(argc, argv), all, common_options());
    if (args.has("--help")) {
      std::cout << (args.command ? command_help(*args.command) : general_help());
      return kExitOk;
    }
    if (args.has("--version")) {
      std::cout << "regionmill " REGIONMILL_VERSION "\n";
      return kExitOk;
    }
    for (const Command& c : commands())
      if (c.spec.name == args.command->name) return c.run(args, std::cout, std::cerr);
    return kExitInternal;  // parse_args only returns known commands
  } catch (const UsageError& e) {
    std::cerr << "regionmill: " << e.what() << "\n(run 'regionmill"
              << (e.command().empty() ? "" : " " + e.command()) << " --help' for usage)\n";
    return kExitBadInput;
  } catch (const OutputLimitError& e) {
    // Asked-for detail, not a fault: the user can coarsen the settings or raise the limit.
    std::cerr << "regionmill: " << e.what() << " (coarsen the settings, or set "
              << "REGIONMILL_MAX_OUTPUT_MB, now " << (e.limit() >> 20) << ")\n";
    return kExitBadInput;
  } catch (const EnvironmentError& e) {
    std::cerr << "regionmill: " << e.what() << '\n';
    return kExitEnvironment;
  } catch (const FolderBusyError& e) {
    // Two runs on one --out: the user's to sort out, like a usage error.
    std::cerr << "regionmill: " << e.what() << '\n';
    return kExitBadInput;
  } catch (const Error& e) {
    // InputError, and the library's own refusals of what the user gave (ArgumentError:
    // values out of range; LimitError: a bound on the work the options would exceed).
    std::cerr << "regionmill: " << e.what() << '\n';
    return kExitBadInput;
  } catch (const std::bad_alloc&) {
    std::cerr << "regionmill: out of memory" << in_phase() << '\n';
    return kExitEnvironment;
  } catch (const std::system_error& e) {
    // Threads that cannot be started (a process or memory limit): the machine, not a bug.
    if (e.code() != std::errc::resource_unavailable_try_again &&
        e.code() != std::errc::not_enough_memory)
      throw;
    std::cerr << "regionmill: out of resources" << in_phase() << ": " << e.what() << '\n';
    return kExitEnvironment;
  }
}

}  // namespace
}  // namespace regionmill::cli

int main(int argc, char** argv) {
  // The commands allocate and free many blocks of a megabyte and more (meshes, plans,
  // documents), which glibc maps and unmaps one by one, so every reuse faults the pages
  // in again (costly in a virtual machine). Keep freed memory in the heap for reuse
  // instead (it is returned at exit): on the teapot `mill` about a fifth fewer page
  // faults. (With tcmalloc, the program's allocator where it is installed, these only
  // tune glibc's unused heap.) A process-wide policy: set here, not by a library.
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  // Ctrl-C or a kill during a write must not leave DIR/file.tmp.PID behind, nor half of a
  // set of documents (io/interrupt_cleanup.h).
  regionmill::install_interrupt_cleanup();
  int status = 1;
  try {
    status = regionmill::cli::run(argc, argv);
    // Output goes to a pipe or file as often as to a terminal: a failed write
    // (disk full, closed pipe) must not look like success.
    errno = 0;
    std::cout.flush();
    if (!std::cout) {
      const int err = errno;
      std::cerr << "regionmill: cannot write standard output"
                << (err == ENOSPC ? std::string(": no space left")
                    : err != 0    ? std::string(": ") + std::strerror(err)
                                  : std::string())
                << '\n';
      return regionmill::cli::kExitEnvironment;
    }
  } catch (const std::exception& e) {
    std::cerr << "regionmill: internal error: " << e.what() << '\n';
    return 1;
  } catch (...) {
    std::cerr << "regionmill: internal error (unknown exception)\n";
    return 1;
  }
  return status;
}
