// The documented limits (README, "Bad input and limits"): degrees above 64, more
// than 10^7 control points, non-finite values and oversized outputs are refused with
// typed errors that say what and where; an interrupted write leaves no temporary.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <string>
#include <thread>
#include <vector>

#include <regionmill/io/atomic_file.h>
#include <regionmill/io/bpt_reader.h>
#include <regionmill/io/input_error.h>
#include <regionmill/io/points_csv.h>
#include <regionmill/io/surface_json.h>
#include <regionmill/kernel/knot_vector.h>
#include <regionmill/kernel/nurbs_error.h>
#include <regionmill/kernel/nurbs_surface.h>

using namespace regionmill;
namespace fs = std::filesystem;

namespace {

NurbsError nurbs_error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const NurbsError& e) {
    return e;
  }
  FAIL("no NurbsError thrown");
  return NurbsError(NurbsRule::Parameter, "");
}

InputError input_error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e;
  }
  FAIL("no InputError thrown");
  return InputError("", "", "");
}

/// 0, 0, 1, 2, ..., n-2, n-2: a clamped degree-1 knot vector with n control points.
std::vector<double> linear_knots(int n) {
  std::vector<double> k{0.0};
  for (int i = 0; i < n; ++i) k.push_back(i);
  k.push_back(n - 1);
  return k;
}

std::string knot_text(int n) {
  std::string s = "[";
  for (double x : linear_knots(n)) s += (s.size() > 1 ? "," : "") + std::to_string(int(x));
  return s + "]";
}

/// A bilinear surface JSON with the given text spliced in for one coordinate.
std::string json_with_coordinate(const std::string& x) {
  return R"({"format": "regionmill-surfaces", "version": 1, "surfaces": [{"degree": [1, 1],
  "knots_u": [0, 0, 1, 1], "knots_v": [0, 0, 1, 1],
  "control_points": [[[0, 0, 0], [0, 1, 0]], [[1, 0, 0], [1, 1, )" +
         x + R"(]]]}]})";
}

struct TempDir {
  fs::path path;
  explicit TempDir(const std::string& tag)
      : path(fs::temp_directory_path() /
             ("regionmill_limits_" + tag + "_" + std::to_string(::getpid()))) {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
  std::vector<std::string> entries() const {
    std::vector<std::string> e;
    for (const auto& d : fs::directory_iterator(path)) e.push_back(d.path().filename().string());
    return e;
  }
};

}  // namespace

TEST_CASE("limits: degrees above 64 are refused everywhere", "[io][limits]") {
  CHECK(kMaxDegree == 64);
  std::vector<double> k(2 * 66, 0.0);
  std::fill(k.begin() + 66, k.end(), 1.0);
  const NurbsError e = nurbs_error_of([&] { KnotVector(65, k); });
  CHECK(e.rule() == NurbsRule::Degree);
  CHECK_THAT(e.what(), Catch::Contains("degree 65") && Catch::Contains("1..64"));
  CHECK_NOTHROW(KnotVector(64, std::vector<double>(k.begin() + 1, k.end() - 1)));

  const InputError j = input_error_of([] {
    parse_surface_json(R"({"format": "regionmill-surfaces", "version": 1, "surfaces": [
      {"degree": [3, 65], "knots_u": [], "knots_v": [], "control_points": []}]})",
                       "deg.json");
  });
  CHECK(j.place() == "surfaces[0].degree[1]");
  CHECK_THAT(j.detail(), Catch::Contains("1..64") && Catch::Contains("65"));

  const InputError b = input_error_of([] { parse_bpt("1\n3 65\n", "deg.bpt"); });
  CHECK(b.place() == "line 2");
  CHECK_THAT(b.detail(), Catch::Contains("v degree of patch 0 must be in 1..64"));
}

TEST_CASE("limits: more than 10^7 control points are refused naming the count", "[io][limits]") {
  CHECK(kMaxControlPoints == 10'000'000);
  // 3163 x 3163 = 10 004 569: the net is never allocated, the knots alone decide.
  const NurbsError s = nurbs_error_of([] {
    NurbsSurface(KnotVector(1, linear_knots(3163)), KnotVector(1, linear_knots(3163)), {});
  });
  CHECK(s.rule() == NurbsRule::Size);
  CHECK_THAT(s.what(),
             Catch::Contains("3163 x 3163 = 10004569") && Catch::Contains("at most 10000000"));
  // 3162 x 3162 = 9 998 244 is allowed: the check comes before the count check.
  const NurbsError ok = nurbs_error_of([] {
    NurbsSurface(KnotVector(1, linear_knots(3162)), KnotVector(1, linear_knots(3162)), {});
  });
  CHECK(ok.rule() == NurbsRule::Count);

  // One direction alone: a knot vector with more than 10^7 control points.
  const NurbsError k = nurbs_error_of([] { KnotVector(1, linear_knots(10'000'001)); });
  CHECK(k.rule() == NurbsRule::Size);
  CHECK_THAT(k.what(), Catch::Contains("10000001 control points"));

  // The JSON reader checks before it reserves memory for the net (a 40 kB file
  // must not make it allocate gigabytes), and says where.
  const std::string text = R"({"format": "regionmill-surfaces", "version": 1, "surfaces": [
    {"degree": [1, 1], "knots_u": )" +
                           knot_text(3163) + ", \"knots_v\": " + knot_text(3163) +
                           R"(, "control_points": []}]})";
  const InputError j = input_error_of([&] { parse_surface_json(text, "big.json"); });
  CHECK(j.place() == "surfaces[0].control_points");
  CHECK_THAT(j.detail(), Catch::Contains("too many control points") &&
                             Catch::Contains("3163 x 3163 = 10004569"));
}

TEST_CASE("limits: non-finite values are refused by the kernel and every reader", "[io][limits]") {
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  CHECK(nurbs_error_of([&] { KnotVector(1, {0, 0, inf, inf}); }).rule() == NurbsRule::NonFinite);
  const std::vector<double> k{0, 0, 1, 1};
  CHECK(nurbs_error_of([&] {
          NurbsSurface(1, 1, k, k, {{0, 0, 0}, {0, 1, 0}, {1, 0, nan}, {1, 1, 0}});
        }).rule() == NurbsRule::NonFinite);
  CHECK(nurbs_error_of([&] {
          NurbsSurface(1, 1, k, k, {{0, 0, 0}, {0, 1, 0}, {1, 0, 0}, {1, 1, 0}}, {1, 1, inf, 1});
        }).rule() == NurbsRule::NonFinite);

  for (const char* x : {"1e999", "-1e400", "NaN", "Infinity", "-Infinity"}) {
    INFO(x);
    const InputError e =
        input_error_of([&] { parse_surface_json(json_with_coordinate(x), "f.json"); });
    CHECK_THAT(e.place(), Catch::StartsWith("line 3, column "));
  }
  CHECK_NOTHROW(parse_surface_json(json_with_coordinate("1e308"), "f.json"));

  for (const char* x : {"inf", "-inf", "nan", "1e999", "-1e400"}) {
    INFO(x);
    const InputError b = input_error_of(
        [&] { parse_bpt(std::string("1\n1 1\n0 0 0\n0 1 0\n1 0 0\n1 1 ") + x + "\n", "f.bpt"); });
    CHECK(b.place() == "line 6");
    CHECK_THAT(b.detail(), Catch::Contains("not finite"));
    const InputError c = input_error_of(
        [&] { parse_points_csv(std::string("surface,u,v\n0,0.5,") + x + "\n", "f.csv"); });
    CHECK(c.place() == "line 2");
    CHECK_THAT(c.detail(), Catch::Contains("column 'v'") && Catch::Contains("not finite"));
  }
}

TEST_CASE("limits: an output over the size limit is refused before anything is written",
          "[io][limits][atomic]") {
  TempDir dir("output");
  CHECK(max_output_bytes() == kDefaultMaxOutputBytes);
  CHECK(kDefaultMaxOutputBytes == 1024ull * 1024 * 1024);
  const std::string target = (dir.path / "out.txt").string();
  set_max_output_bytes(10);
  write_file_atomically(target, "0123456789");  // exactly at the limit: written
  try {
    write_file_atomically(target, "0123456789A");
    FAIL("no OutputLimitError");
  } catch (const OutputLimitError& e) {
    CHECK(e.path() == target);
    CHECK(e.size() == 11);
    CHECK(e.limit() == 10);
    CHECK_THAT(e.what(), Catch::Contains(target) && Catch::Contains("11 bytes") &&
                             Catch::Contains("limit of 10 bytes"));
  }
  set_max_output_bytes(kDefaultMaxOutputBytes);
  // The old content is untouched and no temporary is left.
  std::ifstream in(target);
  std::string content((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  CHECK(content == "0123456789");
  CHECK(dir.entries() == std::vector<std::string>{"out.txt"});
}

TEST_CASE("interrupt: SIGINT or SIGTERM during a write removes the temporary file",
          "[io][limits][atomic][signal]") {
  // A child process writes a file big enough (128 MiB) that the parent can see its
  // temporary appear and signal it mid-write; the child must then die by that
  // signal (the shell's 130 for SIGINT) and leave the directory empty.
  const int sig = GENERATE(SIGINT, SIGTERM);
  TempDir dir(sig == SIGINT ? "sigint" : "sigterm");
  const std::string target = (dir.path / "big.bin").string();
  const std::string tmp = target + ".tmp.";
  bool interrupted_mid_write = false;
  for (int attempt = 0; attempt < 3 && !interrupted_mid_write; ++attempt) {
    const pid_t pid = ::fork();
    REQUIRE(pid >= 0);
    if (pid == 0) {
      ::signal(SIGINT, SIG_DFL);  // a test runner may have left them ignored
      ::signal(SIGTERM, SIG_DFL);
      install_interrupt_cleanup();
      try {
        write_file_atomically(target, std::string(std::size_t{128} << 20, 'x'));
      } catch (...) {
        ::_exit(3);
      }
      ::_exit(0);
    }
    const std::string child_tmp = tmp + std::to_string(pid);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    bool seen = false, reaped = false;
    int status = 0;
    while (!seen && !reaped && std::chrono::steady_clock::now() < deadline) {
      if (fs::exists(child_tmp))
        seen = true;
      else if (::waitpid(pid, &status, WNOHANG) == pid)
        reaped = true;  // finished before we looked
      else
        std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
    if (!seen && !reaped) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
    }
    if (seen) {
      ::kill(pid, sig);
      REQUIRE(::waitpid(pid, &status, 0) == pid);
      if (WIFEXITED(status) && WEXITSTATUS(status) == 0) {
        fs::remove(target);  // the write won the race; try again
        continue;
      }
      interrupted_mid_write = true;
      REQUIRE(WIFSIGNALED(status));
      CHECK(WTERMSIG(status) == sig);
      CHECK(dir.entries().empty());
    } else {
      fs::remove(target);
    }
  }
  CHECK(interrupted_mid_write);
}
