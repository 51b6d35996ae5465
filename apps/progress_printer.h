#pragma once
// A long command's progress on stderr: "regionmill: PHASE DONE/TOTAL" lines, at most one a
// second and none in the first second (a quick command prints nothing more than before),
// and a phase's end (DONE == TOTAL) once any of its lines was printed.
#include <chrono>
#include <mutex>
#include <ostream>
#include <string>

#include <regionmill/kernel/progress.h>

namespace regionmill::cli {

class ProgressPrinter {
 public:
  explicit ProgressPrinter(std::ostream& err) : err_(err), last_(Clock::now()) {}

  /// The function to put in the options; it refers to this printer, which must outlive it.
  ProgressFn fn() {
    return [this](const char* phase, long done, long total) { report(phase, done, total); };
  }

 private:
  using Clock = std::chrono::steady_clock;
  void report(const char* phase, long done, long total) {
    const std::lock_guard<std::mutex> lock(mutex_);
    const Clock::time_point now = Clock::now();
    const bool end = done == total && printed_ == phase;
    if (!end && now - last_ < std::chrono::seconds(1)) return;
    err_ << "regionmill: " << phase << " " << done << "/" << total << "\n" << std::flush;
    last_ = now;
    printed_ = end ? std::string() : std::string(phase);
  }

  std::ostream& err_;
  std::mutex mutex_;
  Clock::time_point last_;
  std::string printed_;  ///< the phase a line was printed for and whose end is still due
};

}  // namespace regionmill::cli
