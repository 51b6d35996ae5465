#pragma once
// Writing output files so that nothing is ever left half-written: readers see either the
// old file or the complete new one, and an interrupted run (io/interrupt_cleanup.h)
// leaves no temporary file behind.
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>

#include <regionmill/io/interrupt_cleanup.h>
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

/// `path.tmp.<pid>`: the temporary that stands for `path` while it is written, in the same
/// folder (so that the rename stays within one file system).
std::string temporary_name(const std::string& path);

/// The EnvironmentError for a failed step (`step`: "create temporary file", "write",
/// "flush", "rename", ...) of writing `path`, naming it: "no space left writing PATH"
/// (ENOSPC), "disk quota exceeded writing PATH" (EDQUOT), "file size limit exceeded
/// writing PATH" (EFBIG), else "cannot write PATH: STEP: REASON".
EnvironmentError write_error(const std::string& path, const char* step, int err);

/// Creates the file `tmp` (never through one someone else put there), writes `content`
/// and flushes it to disk (fsync), registered for removal on an interrupt
/// (io/interrupt_cleanup.h) before it exists; it stays registered: whoever renames or
/// removes it forgets it in the same CleanupScope.
/// @throws EnvironmentError from write_error(path, ...) when a step fails; `tmp` is
///         removed and forgotten first.
void write_temporary(const std::string& tmp, const std::string& path, std::string_view content);

/// Writes `content` to temporary_name(path) (write_temporary), then renames it over
/// `path`. One file; io/document_set.h writes several all or none.
/// @throws OutputLimitError when content.size() > max_output_bytes(); nothing is
///         created and `path` is untouched.
/// @throws EnvironmentError naming `path` and the system's reason when any step
///         fails; the temporary file is removed first and `path` is untouched.
void write_file_atomically(const std::string& path, std::string_view content);

}  // namespace regionmill
