#pragma once
// Writing output files so that nothing is ever left half-written:
// readers see either the old file or the complete new one, and an interrupted run
// (SIGINT, SIGTERM, SIGHUP) leaves no temporary file behind.
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>

#include <regionmill/kernel/error.h>

namespace regionmill {

/// The default largest file write_file_atomically writes: 1 GiB. Larger output
/// means a setting asked for far more detail than any use needs (a toolpath or mesh
/// of billions of segments), and refusing it keeps a run from filling the disk.
inline constexpr std::uint64_t kDefaultMaxOutputBytes = std::uint64_t{1} << 30;

/// Thrown by write_file_atomically, before anything is created, for content larger
/// than max_output_bytes(). `what()` names the path, the size and the limit.
class OutputLimitError : public LimitError {
 public:
  OutputLimitError(const std::string& path, std::uint64_t size, std::uint64_t limit);
  const std::string& path() const noexcept { return path_; }
  std::uint64_t size() const noexcept { return size_; }
  std::uint64_t limit() const noexcept { return limit_; }

 private:
  std::string path_;
  std::uint64_t size_, limit_;
};

/// The size limit for one output file, process-wide (the CLI sets it from
/// REGIONMILL_MAX_OUTPUT_MB); kDefaultMaxOutputBytes until set.
std::uint64_t max_output_bytes() noexcept;
void set_max_output_bytes(std::uint64_t bytes) noexcept;

/// Writes `content` to `path.tmp.<pid>` in the same directory (so the rename
/// stays within one file system), flushes it to disk, then renames it over `path`.
/// While it exists, the temporary is registered for install_interrupt_cleanup().
/// @throws OutputLimitError when content.size() > max_output_bytes(); nothing is
///         created and `path` is untouched.
/// @throws EnvironmentError naming `path` and the system's reason when any step
///         fails; the temporary file is removed first and `path` is untouched.
void write_file_atomically(const std::string& path, std::string_view content);

/// Installs handlers for SIGINT, SIGTERM and SIGHUP that remove the temporaries of
/// write_file_atomically calls in progress, then let the signal take its default
/// action (the process ends by that signal: a shell reports 130 for SIGINT). A signal
/// the process ignores (nohup, background jobs) stays ignored. Programs call this
/// once at start; a library never installs handlers by itself. Async-signal-safe
/// by construction: the handler only reads a fixed array of path buffers (at most
/// 16 writes in progress at once are covered) and calls unlink() and raise().
void install_interrupt_cleanup();

}  // namespace regionmill
