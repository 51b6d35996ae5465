#pragma once
// Writing output files so that nothing is ever left half-written (DESIGN 4.2):
// readers see either the old file or the complete new one.
#include <string>
#include <string_view>

namespace regionmill {

/// Writes `content` to `path.tmp.<pid>` in the same directory (so the rename
/// stays within one file system), flushes it to disk, then renames it over `path`.
/// @throws std::runtime_error naming `path` and the system's reason when any step
///         fails; the temporary file is removed first and `path` is untouched.
void write_file_atomically(const std::string& path, std::string_view content);

}  // namespace regionmill
