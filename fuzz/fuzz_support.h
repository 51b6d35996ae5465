#pragma once
// Shared by the libFuzzer targets: a finding is anything other than the typed
// exception an entry point documents, so every other exception aborts with its
// message (libFuzzer then saves the input as a crash).
#include <cstdio>
#include <cstdlib>
#include <exception>

namespace regionmill::fuzz {

[[noreturn]] inline void finding(const char* what) {
  std::fprintf(stderr, "FUZZ FINDING: %s\n", what);
  std::abort();
}

/// Runs `f`; `Allowed` exceptions are the documented outcome of bad input.
template <class Allowed, class F>
void expect_only(F&& f) {
  try {
    f();
  } catch (const Allowed&) {
  } catch (const std::exception& e) {
    finding(e.what());
  } catch (...) {
    finding("unknown exception");
  }
}

}  // namespace regionmill::fuzz
