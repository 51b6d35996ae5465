// Faults seen from outside: an interrupted `regionmill classify --out DIR` (SIGINT,
// SIGTERM) dies by that signal and leaves no partial or temporary files; the output
// size limit (REGIONMILL_MAX_OUTPUT_MB) refuses oversized outputs with exit 2.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "cli_runner.h"

extern char** environ;

using namespace regionmill::test;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

const std::string kTeapot = REGIONMILL_SOURCE_DIR "/data/teapot.bpt";

/// Starts `regionmill ARGS...` with SIGINT and SIGTERM at their default action (a test
/// runner or a background shell may ignore them), stdout and stderr to files, and
/// `env` added to the environment.
pid_t spawn_cli(const std::vector<std::string>& args, const std::string& log,
                const std::vector<std::string>& env = {}) {
  std::vector<std::string> argv_s{REGIONMILL_CLI};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::vector<std::string> env_s(env);
  for (char** e = environ; *e; ++e) env_s.emplace_back(*e);
  std::vector<char*> envp;
  for (std::string& e : env_s) envp.push_back(e.data());
  envp.push_back(nullptr);

  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t defaults;
  sigemptyset(&defaults);
  sigaddset(&defaults, SIGINT);
  sigaddset(&defaults, SIGTERM);
  sigset_t none;
  sigemptyset(&none);
  posix_spawnattr_setsigdefault(&attr, &defaults);
  posix_spawnattr_setsigmask(&attr, &none);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGDEF | POSIX_SPAWN_SETSIGMASK);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, argv[0], &fa, &attr, argv.data(), envp.data());
  posix_spawn_file_actions_destroy(&fa);
  posix_spawnattr_destroy(&attr);
  REQUIRE(rc == 0);
  return pid;
}

int wait_for(pid_t pid) {
  int status = 0;
  REQUIRE(::waitpid(pid, &status, 0) == pid);
  return status;
}

std::vector<std::string> entries(const fs::path& dir) {
  std::vector<std::string> e;
  if (fs::exists(dir))
    for (const auto& d : fs::directory_iterator(dir)) e.push_back(d.path().filename().string());
  std::sort(e.begin(), e.end());
  return e;
}

std::vector<std::string> classify_args(const std::string& dir) {
  // About a second of quadtree work on this machine before anything is written.
  return {"classify", kTeapot, "--flip-normals", "--tolerance", "1e-7", "--out", dir, "--quiet"};
}

/// Every output file that exists is complete: JSON that parses, an SVG that ends,
/// and the OBJ of an uninterrupted run byte for byte (it has no timing in it).
void check_complete(const fs::path& dir, const std::string& reference_obj) {
  for (const std::string& name : entries(dir)) {
    INFO(name);
    CHECK(name.find(".tmp.") == std::string::npos);
    const std::string text = slurp((dir / name).string());
    if (name == "classification.json")
      CHECK_NOTHROW(nlohmann::json::parse(text));
    else if (name == "regions.svg")
      CHECK(text.rfind("</svg>") != std::string::npos);
    else if (name == "parabolic.obj")
      CHECK(text == reference_obj);
    else
      FAIL("unexpected file " << name);
  }
}

struct Reference {
  double seconds;
  std::string obj;
};

const Reference& reference_run() {
  static const Reference r = [] {
    const fs::path dir = scratch().file("signals_reference");
    fs::remove_all(dir);
    const auto t0 = Clock::now();
    const int st = wait_for(spawn_cli(classify_args(dir.string()), scratch().file("ref.log")));
    const double s = std::chrono::duration<double>(Clock::now() - t0).count();
    REQUIRE(WIFEXITED(st));
    REQUIRE(WEXITSTATUS(st) == 0);
    REQUIRE(entries(dir) ==
            std::vector<std::string>{"classification.json", "parabolic.obj", "regions.svg"});
    Reference ref{s, slurp((dir / "parabolic.obj").string())};
    fs::remove_all(dir);
    return ref;
  }();
  return r;
}

}  // namespace

TEST_CASE("cli signals: SIGINT or SIGTERM mid-run ends the run by that signal, no files left",
          "[apps][signal]") {
  const Reference& ref = reference_run();
  REQUIRE(ref.seconds > 0.2);  // otherwise the job is too short to interrupt reliably
  const int sig = GENERATE(SIGINT, SIGTERM);
  const fs::path dir = scratch().file(sig == SIGINT ? "sigint_out" : "sigterm_out");
  fs::remove_all(dir);
  const pid_t pid = spawn_cli(classify_args(dir.string()), scratch().file("sig.log"));
  std::this_thread::sleep_for(std::chrono::duration<double>(ref.seconds / 4));
  REQUIRE(::kill(pid, sig) == 0);
  const int st = wait_for(pid);
  // Died by the signal, as without a handler: a shell reports 128 + 2 = 130 for SIGINT.
  REQUIRE(WIFSIGNALED(st));
  CHECK(WTERMSIG(st) == sig);
  CHECK(entries(dir).empty());
  fs::remove_all(dir);
}

TEST_CASE("cli signals: a SIGINT at any moment leaves only complete files, never temporaries",
          "[apps][signal]") {
  const Reference& ref = reference_run();
  // Spread over the run, denser near its end where the three files are written.
  std::vector<double> at;
  for (double f : {0.2, 0.5, 0.88, 0.92, 0.96, 1.0}) at.push_back(ref.seconds * f);
  int signalled = 0, finished = 0;
  for (double delay : at) {
    INFO("SIGINT after " << delay << " s of a " << ref.seconds << " s run");
    const fs::path dir = scratch().file("sweep_out");
    fs::remove_all(dir);
    const pid_t pid = spawn_cli(classify_args(dir.string()), scratch().file("sweep.log"));
    std::this_thread::sleep_for(std::chrono::duration<double>(delay));
    ::kill(pid, SIGINT);
    const int st = wait_for(pid);
    if (WIFSIGNALED(st)) {
      ++signalled;
      CHECK(WTERMSIG(st) == SIGINT);
    } else {
      ++finished;
      REQUIRE(WIFEXITED(st));
      CHECK(WEXITSTATUS(st) == 0);
      CHECK(entries(dir).size() == 3);
    }
    check_complete(dir, ref.obj);
    fs::remove_all(dir);
  }
  CHECK(signalled >= 2);  // at least the early ones were interrupted
}

TEST_CASE("cli limits: REGIONMILL_MAX_OUTPUT_MB refuses oversized outputs with exit 2",
          "[apps][limits]") {
  const fs::path dir = scratch().file("limit_out");
  fs::remove_all(dir);
  SECTION("a bad value is a usage error") {
    const std::string log = scratch().file("limit_bad.log");
    for (const char* v : {"abc", "0", "-5", "1.5", "99999999999999999999"}) {
      INFO(v);
      const int st = wait_for(
          spawn_cli({"example", "torus"}, log, {std::string("REGIONMILL_MAX_OUTPUT_MB=") + v}));
      REQUIRE(WIFEXITED(st));
      CHECK(WEXITSTATUS(st) == 2);
      CHECK_THAT(slurp(log), Catch::Contains("REGIONMILL_MAX_OUTPUT_MB must be"));
    }
  }
  SECTION("an output over the limit is not written, and nothing is left behind") {
    // classify at 1e-7 writes a classification.json of several MiB (curve polylines).
    const std::string log = scratch().file("limit.log");
    const int st =
        wait_for(spawn_cli(classify_args(dir.string()), log, {"REGIONMILL_MAX_OUTPUT_MB=1"}));
    REQUIRE(WIFEXITED(st));
    CHECK(WEXITSTATUS(st) == 2);
    const std::string err = slurp(log);
    CHECK_THAT(err, Catch::Contains("classification.json") &&
                        Catch::Contains("more than the output limit of 1048576 bytes") &&
                        Catch::Contains("REGIONMILL_MAX_OUTPUT_MB"));
    for (const std::string& name : entries(dir)) CHECK(name.find(".tmp.") == std::string::npos);
    CHECK(entries(dir).empty());
  }
  SECTION("a large enough limit changes nothing") {
    const std::string log = scratch().file("limit_ok.log");
    const int st =
        wait_for(spawn_cli(classify_args(dir.string()), log, {"REGIONMILL_MAX_OUTPUT_MB=1024"}));
    REQUIRE(WIFEXITED(st));
    CHECK(WEXITSTATUS(st) == 0);
    CHECK(entries(dir).size() == 3);
  }
  fs::remove_all(dir);
}
