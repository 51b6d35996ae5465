#include <regionmill/io/text_file.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <regionmill/io/input_error.h>

namespace regionmill {

std::string read_text_file(const std::string& path) {
  std::error_code ec;
  // An ifstream opens a directory successfully on Linux and then fails to read;
  // say what is really wrong instead.
  if (std::filesystem::is_directory(path, ec))
    throw InputError(path, "", "is a directory, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    const int err = errno;
    throw InputError(path, "",
                     std::string("cannot open: ") + (err ? std::strerror(err) : "unknown error"));
  }
  std::ostringstream buf;
  buf << in.rdbuf();
  // rdbuf() on an empty file sets failbit on the output stream; only a read error
  // on the input matters.
  if (in.bad()) throw InputError(path, "", "read error");
  return buf.str();
}

}  // namespace regionmill
