#pragma once
// Reading a whole input file into memory, with InputError on failure.
#include <string>

namespace regionmill {

/// Contents of the file at `path`, byte for byte.
/// @throws InputError (empty place) when the file does not exist, is a directory
///         or cannot be read.
std::string read_text_file(const std::string& path);

}  // namespace regionmill
