#pragma once
// How a long computation reports how far it is, for a caller that shows it (the CLI
// prints it on stderr; a library never prints). Called from any worker thread: the
// function must be thread-safe.
#include <atomic>
#include <functional>

namespace regionmill {

/// `phase` (a fixed name: "region map", "iso curves", "interference", ...) has `done` of
/// `total` units (patches, surfaces, passes, sample rows) finished. Empty: no reports.
using ProgressFn = std::function<void(const char* phase, long done, long total)>;

/// Counts finished units from any thread and reports to `fn` about a hundred times over
/// the phase (each time another hundredth is done) and at the end.
class ProgressCounter {
 public:
  ProgressCounter(const ProgressFn& fn, const char* phase, long total)
      : fn_(fn), phase_(phase), total_(total), step_(total > 100 ? (total + 99) / 100 : 1) {}
  void step() {
    if (!fn_) return;
    const long d = done_.fetch_add(1) + 1;
    if (d % step_ == 0 || d == total_) fn_(phase_, d, total_);
  }

 private:
  const ProgressFn& fn_;
  const char* phase_;
  long total_, step_;
  std::atomic<long> done_{0};
};

/// Steps a ProgressCounter when it goes out of scope: for a job with several returns.
class ProgressStep {
 public:
  explicit ProgressStep(ProgressCounter& counter) : counter_(counter) {}
  ~ProgressStep() { counter_.step(); }
  ProgressStep(const ProgressStep&) = delete;
  ProgressStep& operator=(const ProgressStep&) = delete;

 private:
  ProgressCounter& counter_;
};

}  // namespace regionmill
