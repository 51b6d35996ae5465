#pragma once
// Runs the built `regionmill` program (REGIONMILL_CLI) in a shell with
// captured stdout, stderr and exit status, or as a child process to be signalled.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace regionmill::test {

struct CliResult {
  int status = -1;  ///< exit status, or -1 when the program did not exit normally
  std::string out, err;
};

/// A directory for one test binary's temporary files, removed when it goes.
class ScratchDir {
 public:
  ScratchDir()
      : path_(std::filesystem::temp_directory_path() /
              ("regionmill_cli_test_" + std::to_string(::getpid()))) {
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() { std::filesystem::remove_all(path_); }
  std::string file(const std::string& name) const { return (path_ / name).string(); }
  std::string write(const std::string& name, const std::string& content) const {
    std::ofstream(file(name), std::ios::binary) << content;
    return file(name);
  }

 private:
  std::filesystem::path path_;
};

inline std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

inline std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline const ScratchDir& scratch() {
  static const ScratchDir dir;
  return dir;
}

/// Runs `regionmill ARGS...` (each argument passed verbatim), after the shell text `prefix`
/// (e.g. "ulimit -f 100; " or "VAR=value ").
inline CliResult run_cli(const std::vector<std::string>& args, const std::string& prefix = "") {
  static int counter = 0;
  const std::string tag = std::to_string(++counter);
  const std::string out = scratch().file("stdout" + tag), err = scratch().file("stderr" + tag);
  std::string cmd = prefix + shell_quote(REGIONMILL_CLI);
  for (const std::string& a : args) cmd += " " + shell_quote(a);
  cmd += " >" + shell_quote(out) + " 2>" + shell_quote(err) + " </dev/null";
  const int raw = std::system(cmd.c_str());
  CliResult r;
  if (raw != -1 && WIFEXITED(raw)) r.status = WEXITSTATUS(raw);
  r.out = slurp(out);
  r.err = slurp(err);
  std::filesystem::remove(out);
  std::filesystem::remove(err);
  return r;
}

/// The signals `regionmill` removes its temporaries on (io/interrupt_cleanup.h).
inline const std::vector<int>& handled_signals() {
  static const std::vector<int> s = {SIGINT,  SIGTERM, SIGHUP,  SIGQUIT,
                                     SIGUSR1, SIGUSR2, SIGALRM, SIGPIPE};
  return s;
}

/// Starts `regionmill ARGS...` with handled_signals() at their default action (a test
/// runner or a background shell may ignore some), stdout and stderr to `log`, and `env`
/// added to the environment.
inline pid_t spawn_cli(const std::vector<std::string>& args, const std::string& log,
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
  for (const int sig : handled_signals()) sigaddset(&defaults, sig);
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

/// The raw wait status of a spawned child.
inline int wait_for(pid_t pid) {
  int status = 0;
  REQUIRE(::waitpid(pid, &status, 0) == pid);
  return status;
}

/// Surface JSON of the Monge patch z = -x^3 - y^2 on [-1, 1]^2, one polynomial surface
/// of degree (3, 2): with the upward normal convex for x > 0, saddle for x < 0, parabolic
/// along x = 0. Control points from the Bernstein coefficients of x^3 (cubic, x = -1 + 2t)
/// and y^2 (quadratic, y = -1 + 2s), read off their blossoms: (-1, 1, -1, 1), (1, -1, 1).
inline std::string monge_json() {
  const double cx[4] = {-1, 1, -1, 1}, cy[3] = {1, -1, 1};
  nlohmann::json rows = nlohmann::json::array();
  for (int i = 0; i < 4; ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (int j = 0; j < 3; ++j) row.push_back({-1 + 2.0 * i / 3, -1.0 + j, -cx[i] - cy[j]});
    rows.push_back(row);
  }
  const nlohmann::json j = {{"format", "regionmill-surfaces"},
                            {"version", 1},
                            {"units", "mm"},
                            {"surfaces",
                             {{{"name", "monge"},
                               {"degree", {3, 2}},
                               {"knots_u", {0, 0, 0, 0, 1, 1, 1, 1}},
                               {"knots_v", {0, 0, 0, 1, 1, 1}},
                               {"control_points", rows}}}}};
  return j.dump(1);
}

/// A CSV with a header, parsed into rows of named fields.
class Csv {
 public:
  explicit Csv(const std::string& text) {
    std::stringstream in(text);
    std::string line;
    if (!std::getline(in, line)) throw std::runtime_error("empty CSV");
    header_ = split(line);
    while (std::getline(in, line))
      if (!line.empty()) rows_.push_back(split(line));
  }
  std::size_t size() const { return rows_.size(); }
  const std::vector<std::string>& header() const { return header_; }
  const std::string& at(std::size_t row, const std::string& column) const {
    for (std::size_t c = 0; c < header_.size(); ++c)
      if (header_[c] == column) return rows_.at(row).at(c);
    throw std::runtime_error("no column " + column);
  }
  double number(std::size_t row, const std::string& column) const {
    return std::strtod(at(row, column).c_str(), nullptr);
  }

 private:
  static std::vector<std::string> split(const std::string& line) {
    std::vector<std::string> f;
    std::stringstream s(line);
    std::string x;
    while (std::getline(s, x, ',')) f.push_back(x);
    return f;
  }
  std::vector<std::string> header_;
  std::vector<std::vector<std::string>> rows_;
};

}  // namespace regionmill::test
