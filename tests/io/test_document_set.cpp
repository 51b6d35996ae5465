// The documents of a run are written all or none (io/document_set.h): the folder holds
// the old set until the commit and the new set after it; every failure (a full disk, a
// failed rename, an exception, a signal) leaves it exactly as before; a second set on
// the same folder is refused while the first holds its lock.
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <regionmill/io/atomic_file.h>
#include <regionmill/io/document_set.h>
#include <regionmill/io/input_error.h>
#include <regionmill/io/interrupt_cleanup.h>

using namespace regionmill;
namespace fs = std::filesystem;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void put(const fs::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

/// A fresh scratch folder, removed at scope exit.
struct TempDir {
  fs::path path;
  explicit TempDir(const std::string& tag)
      : path(fs::temp_directory_path() /
             ("regionmill_docset_" + tag + "_" + std::to_string(::getpid()))) {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
};

/// Every entry of a folder (hidden ones too) with its content ("<dir>" for folders).
std::map<std::string, std::string> snapshot(const fs::path& dir) {
  std::map<std::string, std::string> m;
  if (!fs::exists(dir)) return m;
  for (const auto& e : fs::directory_iterator(dir))
    m[e.path().filename().string()] = e.is_directory() ? "<dir>" : slurp(e.path());
  return m;
}

/// Sets an environment variable for one scope.
struct ScopedEnv {
  std::string name;
  ScopedEnv(const std::string& n, const std::string& value) : name(n) {
    ::setenv(n.c_str(), value.c_str(), 1);
  }
  ~ScopedEnv() { ::unsetenv(name.c_str()); }
};

const std::vector<std::string> kFamily = {"a.txt", "b.txt", "c.txt", "report.html"};

/// A folder holding an earlier run's a.txt, c.txt and report.html and a file of the user's.
void old_set(const fs::path& dir) {
  put(dir / "a.txt", "old a");
  put(dir / "c.txt", "old c");
  put(dir / "report.html", "old report");
  put(dir / "notes.txt", "the user's");
}

}  // namespace

TEST_CASE("document set: the old set stays until the commit, which puts the new one in place",
          "[io][documents]") {
  TempDir dir("commit");
  old_set(dir.path);
  const auto before = snapshot(dir.path);
  {
    DocumentSet set(dir.path.string(), kFamily);
    // The folder is locked while the set is open.
    CHECK(fs::exists(dir.path / kFolderLockName));
    set.write("a.txt", "new a");
    set.write("b.txt", std::string(1 << 20, 'b'));  // more than one write() may take
    set.write("c.txt", "");
    // Written, not yet committed: the old documents are untouched, the new ones wait under
    // temporary names.
    auto now = snapshot(dir.path);
    for (const auto& [name, text] : before) CHECK(now.at(name) == text);
    const std::string pid = std::to_string(::getpid());
    CHECK(now.count("a.txt.tmp." + pid) == 1);
    CHECK(now.count("b.txt.tmp." + pid) == 1);
    CHECK(now.count("b.txt") == 0);
    set.commit();
  }
  // report.html was not written by this run: the earlier run's is gone with the rest of
  // the old set; the user's file stays; no temporary and no lock file is left.
  const std::map<std::string, std::string> want = {{"a.txt", "new a"},
                                                   {"b.txt", std::string(1 << 20, 'b')},
                                                   {"c.txt", ""},
                                                   {"notes.txt", "the user's"}};
  CHECK(snapshot(dir.path) == want);
}

TEST_CASE("document set: without a commit the folder is exactly as before", "[io][documents]") {
  TempDir dir("abort");
  old_set(dir.path);
  const auto before = snapshot(dir.path);
  SECTION("an exception after some documents were written") {
    try {
      DocumentSet set(dir.path.string(), kFamily);
      set.write("a.txt", "new a");
      set.write("b.txt", "new b");
      throw std::runtime_error("the run failed");
    } catch (const std::runtime_error&) {
    }
    CHECK(snapshot(dir.path) == before);
  }
  SECTION("a folder the set created is removed again, with its parents") {
    const fs::path nested = dir.path / "x" / "y" / "z";
    {
      DocumentSet set(nested.string() + "/", kFamily);
      CHECK(fs::is_directory(nested));
      set.write("a.txt", "new a");
    }
    CHECK_FALSE(fs::exists(dir.path / "x"));
    CHECK(snapshot(dir.path) == before);
    {
      DocumentSet set(nested.string(), kFamily);
      set.write("a.txt", "new a");
      set.commit();
    }
    CHECK(snapshot(nested) == std::map<std::string, std::string>{{"a.txt", "new a"}});
  }
}

TEST_CASE("document set: a full disk (injected) names the document; the folder is as before",
          "[io][documents]") {
  TempDir dir("enospc");
  old_set(dir.path);
  const auto before = snapshot(dir.path);
  const ScopedEnv fail("REGIONMILL_FAIL_WRITE", "b.txt");
  {
    DocumentSet set(dir.path.string(), kFamily);
    set.write("a.txt", "new a");
    try {
      set.write("b.txt", "new b");
      FAIL("no error");
    } catch (const EnvironmentError& e) {
      CHECK(std::string(e.what()) == "no space left writing " + (dir.path / "b.txt").string());
    }
  }
  CHECK(snapshot(dir.path) == before);
}

TEST_CASE("document set: a rename failing in the commit is undone", "[io][documents]") {
  TempDir dir("rename");
  old_set(dir.path);
  const auto before = snapshot(dir.path);
  // a.txt swaps with its old version, b.txt is new, c.txt's rename fails: a.txt and b.txt
  // must go back, and report.html (after it) is never touched.
  const ScopedEnv fail("REGIONMILL_FAIL_WRITE", "rename:c.txt");
  {
    DocumentSet set(dir.path.string(), kFamily);
    set.write("a.txt", "new a");
    set.write("b.txt", "new b");
    set.write("c.txt", "new c");
    try {
      set.commit();
      FAIL("no error");
    } catch (const EnvironmentError& e) {
      CHECK_THAT(e.what(), Catch::Contains("cannot write " + (dir.path / "c.txt").string()) &&
                               Catch::Contains("nothing was changed in"));
    }
  }
  CHECK(snapshot(dir.path) == before);
  SECTION("a removal before the failing rename is undone too") {
    const std::vector<std::string> family = {"report.html", "a.txt"};
    const ScopedEnv fail_a("REGIONMILL_FAIL_WRITE", "rename:a.txt");
    {
      DocumentSet set(dir.path.string(), family);
      set.write("a.txt", "new a");
      CHECK_THROWS_AS(set.commit(), EnvironmentError);
    }
    CHECK(snapshot(dir.path) == before);
  }
}

TEST_CASE("document set: a document that is a folder fails the commit before any rename",
          "[io][documents]") {
  TempDir dir("isdir");
  old_set(dir.path);
  fs::create_directories(dir.path / "b.txt" / "keep");
  const auto before = snapshot(dir.path);
  {
    DocumentSet set(dir.path.string(), kFamily);
    set.write("a.txt", "new a");
    set.write("b.txt", "new b");
    try {
      set.commit();
      FAIL("no error");
    } catch (const EnvironmentError& e) {
      CHECK_THAT(e.what(), Catch::Contains((dir.path / "b.txt").string()));
    }
  }
  CHECK(snapshot(dir.path) == before);
  CHECK(fs::is_directory(dir.path / "b.txt" / "keep"));
}

TEST_CASE("document set: a second set on a locked folder is refused, naming the holder",
          "[io][documents][lock]") {
  TempDir dir("lock");
  old_set(dir.path);
  const auto before = snapshot(dir.path);
  {
    DocumentSet first(dir.path.string(), kFamily);
    try {
      DocumentSet second(dir.path.string(), kFamily);
      FAIL("no error");
    } catch (const FolderBusyError& e) {
      CHECK(e.holder() == static_cast<long>(::getpid()));
      CHECK(e.dir() == dir.path.string());
      CHECK_THAT(e.what(), Catch::Contains(dir.path.string()) &&
                               Catch::Contains("process " + std::to_string(::getpid())));
    }
    first.write("a.txt", "new a");
    first.commit();
  }
  // Released: the next set gets the folder; a lock file a killed run left behind does not
  // stop it either.
  put(dir.path / kFolderLockName, "999999\n");
  {
    DocumentSet again(dir.path.string(), kFamily);
    again.write("a.txt", "again");
    again.commit();
  }
  CHECK(slurp(dir.path / "a.txt") == "again");
  CHECK_FALSE(fs::exists(dir.path / kFolderLockName));
  CHECK(snapshot(dir.path).size() == before.size() - 2);  // c.txt and report.html went
}

TEST_CASE("document set: a killed run's temporaries go, other files stay", "[io][documents]") {
  TempDir dir("stale");
  put(dir.path / "a.txt.tmp.123456", "killed");
  put(dir.path / "a.txt.tmp.x", "not ours");
  put(dir.path / "other.tmp.123456", "not of the family");
  {
    DocumentSet set(dir.path.string(), kFamily);
    CHECK_FALSE(fs::exists(dir.path / "a.txt.tmp.123456"));
  }
  CHECK(snapshot(dir.path) ==
        std::map<std::string, std::string>{{"a.txt.tmp.x", "not ours"},
                                           {"other.tmp.123456", "not of the family"}});
}

TEST_CASE("document set: misuse and bad folders are refused", "[io][documents]") {
  TempDir dir("misuse");
  {
    DocumentSet set(dir.path.string(), kFamily);
    CHECK_THROWS_AS(set.write("d.txt", "x"), ArgumentError);
    set.write("a.txt", "x");
    CHECK_THROWS_AS(set.write("a.txt", "y"), ArgumentError);
    set_max_output_bytes(3);
    CHECK_THROWS_AS(set.write("b.txt", "four"), OutputLimitError);
    set_max_output_bytes(kDefaultMaxOutputBytes);
    set.commit();
    CHECK_THROWS_AS(set.commit(), ArgumentError);
  }
  put(dir.path / "file", "x");
  CHECK_THROWS_AS(DocumentSet((dir.path / "file").string(), kFamily), InputError);
  CHECK_THROWS_AS(DocumentSet((dir.path / "file" / "sub").string(), kFamily), InputError);
  const ScopedEnv fail("REGIONMILL_FAIL_WRITE", "folder");
  try {
    DocumentSet set((dir.path / "new").string(), kFamily);
    FAIL("no error");
  } catch (const EnvironmentError& e) {
    CHECK_THAT(e.what(), Catch::Contains("cannot write in the output folder"));
  }
  CHECK_FALSE(fs::exists(dir.path / "new"));
}

TEST_CASE("document set: an unwritable folder is refused when it is opened",
          "[io][documents][permissions]") {
  if (::geteuid() == 0) {
    // Root writes through the permission bits; the folder check's injection stands in for
    // it above ("misuse and bad folders").
    WARN("skipped: running as root");
    return;
  }
  TempDir dir("readonly");
  put(dir.path / "a.txt", "old a");
  ::chmod(dir.path.c_str(), 0500);
  try {
    DocumentSet set(dir.path.string(), kFamily);
    FAIL("no error");
  } catch (const EnvironmentError& e) {
    CHECK_THAT(e.what(), Catch::Contains("cannot write in the output folder " + dir.path.string()));
  }
  ::chmod(dir.path.c_str(), 0700);
  CHECK(snapshot(dir.path) == std::map<std::string, std::string>{{"a.txt", "old a"}});
}

TEST_CASE("document set: a signal while documents are written leaves the folder as before",
          "[io][documents][signal]") {
  // A child writes three documents of 24 MiB side by side; the parent signals it as soon
  // as a temporary appears. The child must die by the signal and the folder must hold the
  // old set: no temporary, no lock file, nothing half-renamed.
  const int sig = GENERATE(SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGUSR1, SIGUSR2, SIGALRM, SIGPIPE);
  INFO("signal " << sig);
  TempDir dir("signal");
  old_set(dir.path);
  const auto before = snapshot(dir.path);
  bool interrupted = false;
  for (int attempt = 0; attempt < 3 && !interrupted; ++attempt) {
    const pid_t pid = ::fork();
    REQUIRE(pid >= 0);
    if (pid == 0) {
      ::signal(sig, SIG_DFL);  // a test runner may have left it ignored
      const rlimit no_core{0, 0};
      ::setrlimit(RLIMIT_CORE, &no_core);  // SIGQUIT's default action dumps core
      install_interrupt_cleanup();
      try {
        DocumentSet set(dir.path.string(), kFamily);
        const std::string big(std::size_t{24} << 20, 'x');
        std::thread t1([&] { set.write("a.txt", big); });
        std::thread t2([&] { set.write("b.txt", big); });
        set.write("c.txt", big);
        t1.join();
        t2.join();
        set.commit();
      } catch (...) {
        ::_exit(3);
      }
      ::_exit(0);
    }
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    bool seen = false;
    int status = 0;
    while (!seen && std::chrono::steady_clock::now() < deadline) {
      for (const auto& e : fs::directory_iterator(dir.path))
        if (e.path().filename().string().find(".tmp.") != std::string::npos) seen = true;
      if (!seen) std::this_thread::sleep_for(std::chrono::microseconds(100));
    }
    if (seen) ::kill(pid, sig);
    REQUIRE(::waitpid(pid, &status, 0) == pid);
    if (WIFEXITED(status) && WEXITSTATUS(status) == 0) {
      // The commit won the race: the new set, complete.
      CHECK(slurp(dir.path / "a.txt").size() == std::size_t{24} << 20);
      CHECK_FALSE(fs::exists(dir.path / "report.html"));
      fs::remove_all(dir.path);
      fs::create_directories(dir.path);
      old_set(dir.path);
      continue;
    }
    interrupted = true;
    REQUIRE(WIFSIGNALED(status));
    CHECK(WTERMSIG(status) == sig);
    CHECK(snapshot(dir.path) == before);
  }
  CHECK(interrupted);
}
