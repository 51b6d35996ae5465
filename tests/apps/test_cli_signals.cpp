// Faults seen from outside: an interrupted `regionmill classify --out DIR` (SIGINT,
// SIGTERM) dies by that signal and leaves no partial or temporary files; `regionmill mill`
// ended by any handled signal at any moment leaves the folder with the complete old set
// of documents or the complete new one; the output size limit (REGIONMILL_MAX_OUTPUT_MB)
// refuses oversized outputs with exit 2.
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <chrono>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "cli_runner.h"

using namespace regionmill::test;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

const std::string kTeapot = REGIONMILL_SOURCE_DIR "/data/teapot.bpt";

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

namespace {

// ---- mill: the old set or the new set, whatever the signal and the moment ----

std::vector<std::string> mill_args(const std::string& dir, const char* scallop) {
  // About half a second on this machine, a few MB of documents.
  return {"mill", kTeapot,   "--tool-radius", "0.16",  "--scallop", scallop,  "--interference",
          "off",  "--faces", "0-7",           "--out", dir,         "--quiet"};
}

using Files = std::map<std::string, std::string>;

void drop_timings(nlohmann::json& j) {
  if (j.is_object()) {
    j.erase("seconds");
    j.erase("seconds_by_phase");
    for (auto& [k, v] : j.items()) drop_timings(v);
  } else if (j.is_array()) {
    for (auto& v : j) drop_timings(v);
  }
}

/// Every entry of the folder (hidden ones too) with its content; report.json without
/// its timings, which differ from run to run (a half-written one does not parse).
Files documents_of(const fs::path& dir) {
  Files f;
  for (const std::string& name : entries(dir)) {
    std::string text = slurp((dir / name).string());
    if (name == "report.json") {
      nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
      drop_timings(j);
      text = j.is_discarded() ? "(does not parse)" : j.dump();
    }
    f[name] = text;
  }
  return f;
}

struct MillSets {
  fs::path old_dir;  ///< an earlier run's documents (with report.html), to copy
  Files old_set, new_set;
  double seconds;  ///< one run of the new job
};

/// The earlier run: scallop 0.004 with --report; the new one: scallop 0.002 without, so
/// it also removes report.html.
const MillSets& mill_sets() {
  static const MillSets sets = [] {
    MillSets m;
    m.old_dir = scratch().file("mill_old_set");
    const fs::path fresh = scratch().file("mill_new_set");
    fs::remove_all(m.old_dir);
    fs::remove_all(fresh);
    std::vector<std::string> old_args = mill_args(m.old_dir.string(), "0.004");
    old_args.push_back("--report");
    int st = wait_for(spawn_cli(old_args, scratch().file("mill_old.log")));
    REQUIRE(WIFEXITED(st));
    REQUIRE(WEXITSTATUS(st) == 0);
    const auto t0 = Clock::now();
    st = wait_for(spawn_cli(mill_args(fresh.string(), "0.002"), scratch().file("mill_new.log")));
    m.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    REQUIRE(WIFEXITED(st));
    REQUIRE(WEXITSTATUS(st) == 0);
    m.old_set = documents_of(m.old_dir);
    m.new_set = documents_of(fresh);
    REQUIRE(m.old_set.size() == 5);
    REQUIRE(m.new_set.size() == 4);
    fs::remove_all(fresh);
    return m;
  }();
  return sets;
}

/// Runs the new job over a copy of the old set and sends `sig` after `delay` seconds, or
/// (delay < 0) as soon as a temporary appears in the folder. The folder must then hold
/// the old set or the new set, each complete, and nothing else (no temporary, no lock
/// file). Returns whether the signal ended the run.
bool interrupt_mill(int sig, double delay) {
  const MillSets& sets = mill_sets();
  const fs::path dir = scratch().file("mill_signal_out");
  fs::remove_all(dir);
  fs::copy(sets.old_dir, dir);
  const pid_t pid = spawn_cli(mill_args(dir.string(), "0.002"), scratch().file("mill_sig.log"));
  if (delay >= 0) {
    std::this_thread::sleep_for(std::chrono::duration<double>(delay));
  } else {
    const auto deadline = Clock::now() + std::chrono::seconds(15);
    bool seen = false;
    while (!seen && Clock::now() < deadline && ::waitpid(pid, nullptr, WNOHANG) == 0) {
      for (const std::string& name : entries(dir)) seen |= name.find(".tmp.") != std::string::npos;
      if (!seen) std::this_thread::sleep_for(std::chrono::microseconds(100));
    }
  }
  ::kill(pid, sig);  // harmless when it has ended (not yet reaped: the pid is still its)
  const int st = wait_for(pid);
  const Files now = documents_of(dir);
  const bool is_old = now == sets.old_set, is_new = now == sets.new_set;
  CHECK((is_old || is_new));
  if (!is_old && !is_new)
    for (const auto& [name, text] : now) UNSCOPED_INFO("found " << name << ", " << text.size());
  fs::remove_all(dir);
  if (WIFEXITED(st)) {
    CHECK(WEXITSTATUS(st) == 0);
    CHECK(is_new);
    return false;
  }
  REQUIRE(WIFSIGNALED(st));
  CHECK(WTERMSIG(st) == sig);
  return true;
}

/// One signal at several moments: as the first temporary appears (the documents are
/// being written), and spread over the run up to its end (the commit).
void sweep(int sig) {
  // SIGQUIT's default action dumps core: not here.
  const rlimit no_core{0, 0};
  ::setrlimit(RLIMIT_CORE, &no_core);
  const MillSets& sets = mill_sets();
  int ended = 0;
  for (const double at : {-1.0, 0.5, 0.9, 1.0}) {
    INFO("signal " << sig << (at < 0 ? " at the first temporary" : " after ") << at * sets.seconds
                   << " s of a " << sets.seconds << " s run");
    ended += interrupt_mill(sig, at < 0 ? at : at * sets.seconds);
  }
  INFO("signal " << sig);
  CHECK(ended >= 1);
}

}  // namespace

TEST_CASE("cli signals: mill ended by SIGINT, SIGTERM or SIGHUP leaves the old or the new set",
          "[apps][signal][documents]") {
  sweep(GENERATE(SIGINT, SIGTERM, SIGHUP));
}

TEST_CASE("cli signals: mill ended by SIGQUIT, SIGUSR1 or SIGUSR2 leaves the old or the new set",
          "[apps][signal][documents]") {
  sweep(GENERATE(SIGQUIT, SIGUSR1, SIGUSR2));
}

TEST_CASE("cli signals: mill ended by SIGALRM or SIGPIPE leaves the old or the new set",
          "[apps][signal][documents]") {
  sweep(GENERATE(SIGALRM, SIGPIPE));
}

TEST_CASE(
    "cli signals: mill ended by SIGXCPU, SIGVTALRM, SIGPROF or SIGIO leaves the old or the new set",
    "[apps][signal][documents]") {
  sweep(GENERATE(SIGXCPU, SIGVTALRM, SIGPROF, SIGIO));
}

TEST_CASE("cli signals: a shell sees 128 + the signal's number", "[apps][signal]") {
  // Background jobs of sh ignore SIGINT and SIGQUIT; SIGUSR1 (10) is not.
  const fs::path dir = scratch().file("shell_status_out");
  fs::remove_all(dir);
  std::string cmd = shell_quote(REGIONMILL_CLI);
  for (const std::string& a : classify_args(dir.string())) cmd += " " + shell_quote(a);
  const std::string script = cmd + " & pid=$!; sleep 0.2; kill -USR1 $pid; wait $pid; exit $?";
  const int raw = std::system(("sh -c " + shell_quote(script)).c_str());
  REQUIRE(WIFEXITED(raw));
  CHECK(WEXITSTATUS(raw) == 128 + SIGUSR1);
  CHECK(entries(dir).empty());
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
