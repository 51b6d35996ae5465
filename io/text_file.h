#pragma once
// Reading a whole input file into memory, with InputError on failure, and the size limit
// every reader keeps to.
#include <cstdint>
#include <string>

namespace regionmill {

/// The default largest input file: 1 GiB. A surface file, points file or report larger
/// than that is far beyond any real part (the largest shared CAD part is 12 MB); a name
/// that is an endless stream (a link to /dev/zero) would otherwise be read until memory
/// runs out.
constexpr std::uint64_t kDefaultMaxInputBytes = std::uint64_t{1} << 30;

/// The size limit for one input file, process-wide (the CLI sets it from
/// REGIONMILL_MAX_INPUT_MB); kDefaultMaxInputBytes until set.
std::uint64_t max_input_bytes() noexcept;
void set_max_input_bytes(std::uint64_t bytes) noexcept;

/// Contents of the file at `path`, byte for byte, read in pieces up to max_input_bytes().
/// @throws InputError (empty place) when the file does not exist, is a directory, cannot
///         be read, or has more than max_input_bytes() bytes (also an endless stream: the
///         reading stops at the limit)
std::string read_text_file(const std::string& path);

/// For readers that open the file themselves (the CAD reader): an existing `path` must be
/// a regular file (not a device or a pipe, which such a reader may read without end) of
/// at most max_input_bytes(). A missing file is left to the reader to report.
/// @throws InputError naming the path and the reason
void check_input_file(const std::string& path);

}  // namespace regionmill
