// The documents of a command are one set (io/document_set.h), seen from outside: a rerun
// replaces the earlier run's set, also removing what it does not write (report.html
// without --report); a second run on a folder in use exits 2 at once; environment
// failures (no space, a file size limit, an unwritable folder, a full standard output,
// no memory) exit 4 naming the file or the phase, and leave the earlier set as it was.
#include <sys/stat.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <filesystem>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include "cli_runner.h"

using namespace regionmill::test;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

const std::string kTeapot = REGIONMILL_SOURCE_DIR "/data/teapot.bpt";

/// Every entry of a folder, hidden ones too, with its content.
std::map<std::string, std::string> snapshot(const fs::path& dir) {
  std::map<std::string, std::string> m;
  if (!fs::exists(dir)) return m;
  for (const auto& e : fs::directory_iterator(dir))
    m[e.path().filename().string()] = e.is_directory() ? "<dir>" : slurp(e.path().string());
  return m;
}

std::vector<std::string> names(const fs::path& dir) {
  std::vector<std::string> v;
  for (const auto& [name, text] : snapshot(dir)) v.push_back(name);
  return v;
}

std::vector<std::string> mill_args(const std::string& surface, const std::string& dir) {
  return {"mill", surface, "--tool-radius", "0.1", "--scallop", "0.01", "--out", dir, "--quiet"};
}

std::vector<std::string> with(std::vector<std::string> args, const std::string& extra) {
  args.push_back(extra);
  return args;
}

}  // namespace

TEST_CASE("cli documents: a rerun without --report removes the earlier run's report.html",
          "[apps][documents]") {
  const std::string surface = scratch().write("docs-monge.json", monge_json());
  SECTION("classify") {
    const std::string dir = scratch().file("docs-classify");
    fs::remove_all(dir);
    REQUIRE(run_cli({"classify", surface, "--out", dir, "--report", "--quiet"}).status == 0);
    CHECK(names(dir) == std::vector<std::string>{"classification.json", "parabolic.obj",
                                                 "regions.svg", "report.html"});
    REQUIRE(run_cli({"classify", surface, "--out", dir, "--quiet"}).status == 0);
    CHECK(names(dir) ==
          std::vector<std::string>{"classification.json", "parabolic.obj", "regions.svg"});
    fs::remove_all(dir);
  }
  SECTION("mill") {
    const std::string dir = scratch().file("docs-mill");
    fs::remove_all(dir);
    REQUIRE(run_cli(with(mill_args(surface, dir), "--report")).status == 0);
    CHECK(names(dir).size() == 5);
    REQUIRE(run_cli(mill_args(surface, dir)).status == 0);
    CHECK(names(dir) ==
          std::vector<std::string>{"report.json", "toolpath.apt", "toolpath.ngc", "toolpath.svg"});
    fs::remove_all(dir);
  }
  SECTION("mesh: a run in another format removes the earlier mesh file") {
    const std::string dir = scratch().file("docs-mesh");
    fs::remove_all(dir);
    REQUIRE(run_cli({"mesh", surface, "--format", "off", "--out", dir, "--quiet"}).status == 0);
    CHECK(names(dir) == std::vector<std::string>{"mesh.json", "mesh.off", "parabolic.obj"});
    REQUIRE(run_cli({"mesh", surface, "--out", dir, "--quiet"}).status == 0);
    CHECK(names(dir) == std::vector<std::string>{"mesh.json", "mesh.ply", "parabolic.obj"});
    fs::remove_all(dir);
  }
}

TEST_CASE("cli documents: a second run on a folder in use exits 2 at once, naming the holder",
          "[apps][documents][lock]") {
  const std::string surface = scratch().write("docs-lock-monge.json", monge_json());
  const fs::path dir = scratch().file("docs-lock");
  fs::remove_all(dir);
  // A run of a few seconds holds the folder from its start.
  const pid_t first = spawn_cli({"mill", kTeapot, "--tool-radius", "0.16", "--scallop", "0.02",
                                 "--interference", "off", "--out", dir.string(), "--quiet"},
                                scratch().file("docs-lock.log"));
  const auto deadline = Clock::now() + std::chrono::seconds(10);
  while (!fs::exists(dir / ".regionmill.lock") && Clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  REQUIRE(fs::exists(dir / ".regionmill.lock"));
  const auto t0 = Clock::now();
  const CliResult second = run_cli(mill_args(surface, dir.string()));
  const double waited = std::chrono::duration<double>(Clock::now() - t0).count();
  const int st = wait_for(first);
  CHECK(second.status == 2);
  CHECK_THAT(second.err, Catch::Contains("the output folder " + dir.string() +
                                         " is in use by another regionmill run (process " +
                                         std::to_string(first) + ")"));
  CHECK(waited < 2.0);
  // The first run was not disturbed: its set, complete, and nothing else.
  REQUIRE(WIFEXITED(st));
  CHECK(WEXITSTATUS(st) == 0);
  CHECK(names(dir) ==
        std::vector<std::string>{"report.json", "toolpath.apt", "toolpath.ngc", "toolpath.svg"});
  // Once it is done the folder is free again.
  CHECK(run_cli(mill_args(surface, dir.string())).status == 0);
  fs::remove_all(dir);
}

TEST_CASE("cli documents: no space left is exit 4 naming the document; the earlier set stays",
          "[apps][documents][environment]") {
  const std::string surface = scratch().write("docs-nospace-monge.json", monge_json());
  SECTION("mill") {
    const std::string dir = scratch().file("docs-nospace-mill");
    fs::remove_all(dir);
    REQUIRE(run_cli(with(mill_args(surface, dir), "--report")).status == 0);
    const auto before = snapshot(dir);
    // The injection stands in for a full disk (REGIONMILL_FAIL_WRITE, io/document_set.h).
    const CliResult r = run_cli(with(mill_args(surface, dir), "--flip-normals"),
                                "REGIONMILL_FAIL_WRITE=report.json ");
    CHECK(r.status == 4);
    CHECK_THAT(r.err, Catch::Contains("no space left writing " + dir + "/report.json"));
    CHECK_THAT(r.err, !Catch::Contains("internal error"));
    CHECK(snapshot(dir) == before);
    fs::remove_all(dir);
  }
  SECTION("classify, into a folder it would create") {
    const std::string dir = scratch().file("docs-nospace-classify") + "/sub";
    fs::remove_all(fs::path(dir).parent_path());
    const CliResult r = run_cli({"classify", surface, "--out", dir, "--quiet"},
                                "REGIONMILL_FAIL_WRITE=regions.svg ");
    CHECK(r.status == 4);
    CHECK(r.err == "regionmill: no space left writing " + dir + "/regions.svg\n");
    CHECK_FALSE(fs::exists(fs::path(dir).parent_path()));
  }
  SECTION("a rename failing in the commit is undone") {
    const std::string dir = scratch().file("docs-rename-mill");
    fs::remove_all(dir);
    REQUIRE(run_cli(with(mill_args(surface, dir), "--report")).status == 0);
    const auto before = snapshot(dir);
    const CliResult r = run_cli(with(mill_args(surface, dir), "--flip-normals"),
                                "REGIONMILL_FAIL_WRITE=rename:report.json ");
    CHECK(r.status == 4);
    CHECK_THAT(r.err, Catch::Contains(dir + "/report.json") &&
                          Catch::Contains("nothing was changed in " + dir));
    CHECK(snapshot(dir) == before);
    fs::remove_all(dir);
  }
}

TEST_CASE("cli documents: a file size limit is exit 4 naming the file; the earlier set stays",
          "[apps][documents][environment]") {
  // A real failure of write(2): RLIMIT_FSIZE gives EFBIG (SIGXFSZ is ignored for it), for
  // root too.
  const std::string dir = scratch().file("docs-fsize");
  fs::remove_all(dir);
  REQUIRE(run_cli({"classify", kTeapot, "--out", dir, "--report", "--quiet"}).status == 0);
  const auto before = snapshot(dir);
  const CliResult r =
      run_cli({"classify", kTeapot, "--out", dir, "--flip-normals", "--quiet"}, "ulimit -f 64; ");
  CHECK(r.status == 4);
  CHECK_THAT(r.err, Catch::StartsWith("regionmill: file size limit exceeded writing " + dir + "/"));
  CHECK(snapshot(dir) == before);
  fs::remove_all(dir);
}

TEST_CASE("cli documents: an output folder that cannot be written is exit 4 before any work",
          "[apps][documents][environment]") {
  const fs::path dir = scratch().file("docs-readonly");
  fs::remove_all(dir);
  fs::create_directories(dir);
  scratch().write("docs-readonly/report.html", "earlier");
  // The surface file does not exist: the folder is checked first (exit 4, not 2).
  const std::vector<std::string> args = {"report", scratch().file("no-such-surface.json"), "--out",
                                         dir.string()};
  CliResult r;
  if (::geteuid() != 0) {
    ::chmod(dir.c_str(), 0500);
    r = run_cli(args);
    ::chmod(dir.c_str(), 0700);
  } else {
    // Root writes through the permission bits: the document set's injection stands in.
    r = run_cli(args, "REGIONMILL_FAIL_WRITE=folder ");
  }
  CHECK(r.status == 4);
  CHECK_THAT(r.err, Catch::Contains("cannot write in the output folder " + dir.string()));
  CHECK(snapshot(dir) == std::map<std::string, std::string>{{"report.html", "earlier"}});
  // --out naming a file is the user's mistake: exit 2.
  const std::string file = scratch().write("docs-a-file", "x");
  r = run_cli({"report", kTeapot, "--out", file});
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Catch::Contains(file) && Catch::Contains("not a folder"));
  fs::remove_all(dir);
}

TEST_CASE("cli documents: standard output on a full device is exit 4", "[apps][environment]") {
  REQUIRE(fs::exists("/dev/full"));
  const std::string err = scratch().file("docs-full.err");
  const std::string cmd = shell_quote(REGIONMILL_CLI) + " info " + shell_quote(kTeapot) +
                          " >/dev/full 2>" + shell_quote(err);
  const int raw = std::system(cmd.c_str());
  REQUIRE(WIFEXITED(raw));
  CHECK(WEXITSTATUS(raw) == 4);
  CHECK_THAT(slurp(err), Catch::Contains("cannot write standard output"));
}

TEST_CASE("cli documents: out of memory is exit 4 naming the phase", "[apps][environment]") {
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
  WARN("skipped: a sanitizer reserves more address space than the limit");
  return;
#endif
  // 100 MB of address space: the program starts, the region map at 1e-9 does not fit.
  const std::string dir = scratch().file("docs-oom");
  fs::remove_all(dir);
  const CliResult r = run_cli({"classify", kTeapot, "--tolerance", "1e-9", "--out", dir, "--quiet"},
                              "ulimit -v 100000; ");
  CHECK(r.status == 4);
  CHECK_THAT(r.err, Catch::Contains("regionmill: out of memory in the region map"));
  CHECK_FALSE(fs::exists(dir));
}

TEST_CASE(
    "cli documents: a write or rename failing at any document of any command leaves the "
    "folder as it was",
    "[apps][documents][environment]") {
  const std::string surface = scratch().write("docs-each-monge.json", monge_json());
  // Per command: the run that makes the earlier set, and the rerun (other options, so
  // that every document would change) in which one document fails.
  struct Run {
    std::vector<std::string> first, again;
  };
  const std::string dir = scratch().file("docs-each");
  const std::vector<Run> runs = {
      {{"classify", surface, "--out", dir, "--report", "--quiet"},
       {"classify", surface, "--out", dir, "--report", "--flip-normals", "--quiet"}},
      {{"mesh", surface, "--out", dir, "--quiet"},
       {"mesh", surface, "--out", dir, "--chordal", "0.002", "--quiet"}},
      {with(mill_args(surface, dir), "--report"),
       with(with(mill_args(surface, dir), "--report"), "--flip-normals")},
      {{"report", surface, "--out", dir, "--quiet"},
       {"report", surface, "--out", dir, "--flip-normals", "--quiet"}},
  };
  for (const Run& run : runs) {
    fs::remove_all(dir);
    REQUIRE(run_cli(run.first).status == 0);
    const auto before = snapshot(dir);
    std::vector<std::string> documents;
    for (const std::string& n : names(dir))
      if (n[0] != '.') documents.push_back(n);
    REQUIRE(!documents.empty());
    for (const std::string& doc : documents)
      for (const std::string fault : {doc, "rename:" + doc}) {
        INFO(run.first[0] << ", REGIONMILL_FAIL_WRITE=" << fault);
        const CliResult r = run_cli(run.again, "REGIONMILL_FAIL_WRITE=" + fault + " ");
        CHECK(r.status == 4);
        CHECK_THAT(r.err, Catch::Contains(dir + "/" + doc));
        CHECK_THAT(r.err, !Catch::Contains("internal error"));
        CHECK(snapshot(dir) == before);
      }
  }
  fs::remove_all(dir);
}

TEST_CASE("cli documents: a real full disk (a small tmpfs) is exit 4; the earlier set stays",
          "[apps][documents][environment]") {
  // A private mount namespace (unshare -rm) with a 12 MB tmpfs: the coarse toolpath's
  // documents (about 7 MB) fit; the finer one's (about 10 MB) do not beside them. The
  // injected failures above stand in for this where unshare is not allowed.
  const fs::path root = scratch().file("docs-tmpfs");
  fs::remove_all(root);
  fs::create_directories(root / "mnt");
  const std::string script = R"(
mount -t tmpfs -o size=12m tmpfs "$1/mnt" || exit 99
"$2" mill "$3" --tool-radius 0.3 --scallop 0.05 --out "$1/mnt/a" --quiet 2>/dev/null
echo "first $?" > "$1/log"
(cd "$1/mnt/a" && ls -A && md5sum -- *) > "$1/before"
"$2" mill "$3" --tool-radius 0.2 --scallop 0.02 --out "$1/mnt/a" --quiet 2>"$1/err"
echo "second $?" >> "$1/log"
(cd "$1/mnt/a" && ls -A && md5sum -- *) > "$1/after"
)";
  const std::string sh = scratch().write("docs-tmpfs.sh", script);
  const std::string cmd = "unshare -rm sh " + shell_quote(sh) + " " + shell_quote(root.string()) +
                          " " + shell_quote(REGIONMILL_CLI) + " " + shell_quote(kTeapot) +
                          " >/dev/null 2>&1";
  const int raw = std::system(cmd.c_str());
  if (!(raw != -1 && WIFEXITED(raw) && WEXITSTATUS(raw) == 0)) {
    WARN("no private tmpfs here (unshare -rm or mount refused): skipped");
    return;
  }
  CHECK(slurp((root / "log").string()) == "first 0\nsecond 4\n");
  CHECK_THAT(slurp((root / "err").string()),
             Catch::StartsWith("regionmill: no space left writing " + (root / "mnt/a/").string()));
  const std::string before = slurp((root / "before").string());
  CHECK_THAT(before, Catch::Contains("report.json") && Catch::Contains("toolpath.ngc"));
  CHECK(slurp((root / "after").string()) == before);
  fs::remove_all(root);
}

TEST_CASE("cli documents: REGIONMILL_MAX_OUTPUT_MB over an earlier set is exit 2; the set stays",
          "[apps][documents][limits]") {
  const std::string dir = scratch().file("docs-output-limit");
  fs::remove_all(dir);
  REQUIRE(run_cli({"mill", kTeapot, "--tool-radius", "0.3", "--scallop", "0.05", "--out", dir,
                   "--report", "--quiet"})
              .status == 0);
  const auto before = snapshot(dir);
  // report.json of the finer toolpath is about 5 MB.
  const CliResult r = run_cli(
      {"mill", kTeapot, "--tool-radius", "0.2", "--scallop", "0.02", "--out", dir, "--quiet"},
      "REGIONMILL_MAX_OUTPUT_MB=1 ");
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Catch::Contains("REGIONMILL_MAX_OUTPUT_MB") || Catch::Contains("1 MiB"));
  CHECK_THAT(r.err, !Catch::Contains("internal error"));
  CHECK(snapshot(dir) == before);
  fs::remove_all(dir);
}

TEST_CASE("cli documents: two runs started at once on a new folder leave one complete set",
          "[apps][documents]") {
  const std::string surface = scratch().write("docs-race-monge.json", monge_json());
  // Each run's set, made one after the other in the folder (the documents name it); of
  // report.json what does not depend on the clock.
  auto stable = [](std::map<std::string, std::string> m) {
    if (m.count("report.json")) {
      const nlohmann::json j = nlohmann::json::parse(m["report.json"]);
      m["report.json"] = j["flip_normals"].dump() + j["passes"].dump();
    }
    return m;
  };
  const std::string dir = scratch().file("docs-race");
  fs::remove_all(dir);
  REQUIRE(run_cli(mill_args(surface, dir)).status == 0);
  const auto a = stable(snapshot(dir));
  REQUIRE(run_cli(with(mill_args(surface, dir), "--flip-normals")).status == 0);
  const auto b = stable(snapshot(dir));
  REQUIRE(a != b);
  for (int k = 0; k < 4; ++k) {
    INFO("try " << k);
    fs::remove_all(dir);
    const std::string la = scratch().file("docs-race-a.log"),
                      lb = scratch().file("docs-race-b.log");
    const pid_t pa = spawn_cli(mill_args(surface, dir), la);
    const pid_t pb = spawn_cli(with(mill_args(surface, dir), "--flip-normals"), lb);
    const int sa = wait_for(pa), sb = wait_for(pb);
    REQUIRE((WIFEXITED(sa) && WIFEXITED(sb)));
    const int ea = WEXITSTATUS(sa), eb = WEXITSTATUS(sb);
    CHECK(((ea == 0 || ea == 2) && (eb == 0 || eb == 2) && (ea == 0 || eb == 0)));
    if (ea == 2) CHECK_THAT(slurp(la), Catch::Contains("is in use by another regionmill run"));
    if (eb == 2) CHECK_THAT(slurp(lb), Catch::Contains("is in use by another regionmill run"));
    // The folder holds one run's documents, all of them, and nothing else.
    const auto now = stable(snapshot(dir));
    CHECK(now.size() == 4);
    CHECK((now == a || now == b));
    if (ea == 0 && eb == 2) CHECK(now == a);
    if (eb == 0 && ea == 2) CHECK(now == b);
  }
  fs::remove_all(dir);
}
