#include <regionmill/io/text_file.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <vector>

#include <regionmill/io/input_error.h>

namespace regionmill {

namespace {

std::atomic<std::uint64_t> g_max_input_bytes{kDefaultMaxInputBytes};

std::string too_large(std::uint64_t limit) {
  return "is larger than the input limit of " + std::to_string(limit >> 20) +
         " MiB (REGIONMILL_MAX_INPUT_MB sets another; an endless stream never fits)";
}

}  // namespace

std::uint64_t max_input_bytes() noexcept {
  return g_max_input_bytes.load();
}

void set_max_input_bytes(std::uint64_t bytes) noexcept {
  g_max_input_bytes.store(bytes);
}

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
  const std::uint64_t limit = max_input_bytes();
  std::string out;
  std::vector<char> piece(std::size_t{1} << 20);
  while (in) {
    in.read(piece.data(), static_cast<std::streamsize>(piece.size()));
    const std::size_t got = static_cast<std::size_t>(in.gcount());
    if (out.size() + got > limit) throw InputError(path, "", too_large(limit));
    out.append(piece.data(), got);
  }
  // The last read sets failbit with eofbit at the end of the file; only a read error
  // on the input matters.
  if (in.bad()) throw InputError(path, "", "read error");
  return out;
}

void check_input_file(const std::string& path) {
  std::error_code ec;
  const std::filesystem::file_status st = std::filesystem::status(path, ec);
  if (ec || st.type() == std::filesystem::file_type::not_found) return;
  if (st.type() == std::filesystem::file_type::directory)
    throw InputError(path, "", "is a directory, not a file");
  if (st.type() != std::filesystem::file_type::regular)
    throw InputError(path, "",
                     "is not a regular file (a device or a pipe): the CAD reader needs one");
  const std::uint64_t size = std::filesystem::file_size(path, ec);
  const std::uint64_t limit = max_input_bytes();
  if (!ec && size > limit) throw InputError(path, "", too_large(limit));
}

}  // namespace regionmill
