#include <regionmill/io/atomic_file.h>

#include <unistd.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <sstream>

using namespace regionmill;
namespace fs = std::filesystem;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// A fresh empty directory, removed at scope exit.
struct TempDir {
  fs::path path;
  explicit TempDir(const std::string& tag)
      : path(fs::temp_directory_path() / ("regionmill_" + tag + "_" + std::to_string(::getpid()))) {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
  std::size_t entries() const {
    return static_cast<std::size_t>(
        std::distance(fs::directory_iterator(path), fs::directory_iterator()));
  }
};

}  // namespace

TEST_CASE("atomic write: creates, then replaces, leaving no temporary file", "[io][atomic]") {
  TempDir dir("atomic");
  const fs::path target = dir.path / "report.json";
  write_file_atomically(target.string(), "first");
  CHECK(slurp(target) == "first");
  const std::string big(1 << 20, 'x');  // more than one write() may take
  write_file_atomically(target.string(), big);
  CHECK(slurp(target) == big);
  write_file_atomically(target.string(), "");
  CHECK(slurp(target).empty());
  std::string with_nul("a\0b", 3);
  write_file_atomically(target.string(), with_nul);
  CHECK(slurp(target) == with_nul);
  CHECK(dir.entries() == 1);  // only report.json
}

TEST_CASE("atomic write: a stale temporary file of our pid does not block the write",
          "[io][atomic]") {
  TempDir dir("atomic_stale");
  const fs::path target = dir.path / "out.txt";
  std::ofstream(target.string() + ".tmp." + std::to_string(::getpid())) << "left over";
  write_file_atomically(target.string(), "new");
  CHECK(slurp(target) == "new");
  CHECK(dir.entries() == 1);
}

TEST_CASE("atomic write: failures throw naming the path and leave nothing behind", "[io][atomic]") {
  TempDir dir("atomic_fail");
  SECTION("missing directory") {
    const std::string target = (dir.path / "no" / "such" / "out.txt").string();
    try {
      write_file_atomically(target, "x");
      FAIL("no error");
    } catch (const std::runtime_error& e) {
      CHECK_THAT(e.what(), Catch::Contains(target));
    }
    CHECK(dir.entries() == 0);
  }
  SECTION("the target is a directory: the rename fails, the temporary is removed") {
    const fs::path target = dir.path / "sub";
    fs::create_directories(target / "keep");
    try {
      write_file_atomically(target.string(), "x");
      FAIL("no error");
    } catch (const std::runtime_error& e) {
      CHECK_THAT(e.what(), Catch::Contains(target.string()));
      CHECK_THAT(e.what(), Catch::Contains("rename"));
    }
    CHECK(dir.entries() == 1);  // only sub
    CHECK(fs::is_directory(target / "keep"));
  }
}
