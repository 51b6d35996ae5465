#pragma once
// What the command is doing, for the one message that cannot come from the code that
// failed: "out of memory in the region map" (main.cpp catches std::bad_alloc far from
// where it was thrown).
#include <atomic>
#include <exception>

namespace regionmill::cli {

/// Names the phase while it lives. Left standing when an exception leaves it, so that
/// main still finds the phase the exception came from.
class Phase {
 public:
  explicit Phase(const char* name)
      : previous_(current_.exchange(name)), exceptions_(std::uncaught_exceptions()) {}
  ~Phase() {
    if (std::uncaught_exceptions() == exceptions_) current_ = previous_;
  }
  Phase(const Phase&) = delete;
  Phase& operator=(const Phase&) = delete;

  /// The innermost phase ("the region map"), or nullptr outside every phase.
  static const char* current() { return current_.load(); }

 private:
  static inline std::atomic<const char*> current_{nullptr};
  const char* previous_;
  int exceptions_;
};

}  // namespace regionmill::cli
