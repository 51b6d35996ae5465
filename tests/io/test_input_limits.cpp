// The input size limit every reader keeps to (io/text_file.h): files above it and endless
// streams are refused with an InputError naming the file, files within it are read whole.
#include <catch2/catch.hpp>

#include <unistd.h>
#include <filesystem>
#include <fstream>
#include <string>

#include <regionmill/io/input_error.h>
#include <regionmill/io/surface_reader.h>
#include <regionmill/io/text_file.h>

using namespace regionmill;
namespace fs = std::filesystem;

namespace {

// Sets the process-wide limit for one test and puts the old one back.
struct InputLimit {
  std::uint64_t old = max_input_bytes();
  explicit InputLimit(std::uint64_t bytes) { set_max_input_bytes(bytes); }
  ~InputLimit() { set_max_input_bytes(old); }
};

std::string scratch_file(const std::string& name, std::size_t bytes) {
  const fs::path p = fs::temp_directory_path() / (name + "." + std::to_string(::getpid()));
  std::ofstream(p, std::ios::binary) << std::string(bytes, 'x');
  return p.string();
}

}  // namespace

TEST_CASE("Input limit: a file within it is read whole, one byte over is refused", "[io][limits]") {
  CHECK(max_input_bytes() == kDefaultMaxInputBytes);
  const InputLimit limit(std::uint64_t{3} << 20);  // 3 MiB: more than one read piece
  const std::string at = scratch_file("rm_at_limit", std::size_t{3} << 20);
  const std::string over = scratch_file("rm_over_limit", (std::size_t{3} << 20) + 1);
  CHECK(read_text_file(at).size() == (std::size_t{3} << 20));
  CHECK_THROWS_WITH(
      read_text_file(over),
      Catch::Contains(over) && Catch::Contains("larger than the input limit of 3 MiB"));
  CHECK_NOTHROW(check_input_file(at));
  CHECK_THROWS_AS(check_input_file(over), InputError);
  fs::remove(at);
  fs::remove(over);
}

TEST_CASE("Input limit: an endless stream is refused at the limit, for every reader",
          "[io][limits]") {
  const InputLimit limit(std::uint64_t{2} << 20);
  CHECK_THROWS_WITH(read_text_file("/dev/zero"),
                    Catch::Contains("/dev/zero") && Catch::Contains("larger than the input limit"));
  // The readers by extension, through a link named as their format.
  for (const char* ext : {".json", ".bpt"}) {
    const fs::path link =
        fs::temp_directory_path() / ("rm_zero_" + std::to_string(::getpid()) + std::string(ext));
    fs::remove(link);
    fs::create_symlink("/dev/zero", link);
    CHECK_THROWS_AS(read_model(link.string()), InputError);
    // The CAD reader opens files itself: a device is refused before it is opened.
    CHECK_THROWS_WITH(check_input_file(link.string()), Catch::Contains("not a regular file"));
    fs::remove(link);
  }
  // A missing file is the reader's to report (it names what it tried).
  CHECK_NOTHROW(check_input_file("/nonexistent/regionmill/part.step"));
}
