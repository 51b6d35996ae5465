#include "read_watchdog.h"

#include <chrono>
#include <cstdio>
#include <cstdlib>

#include <regionmill/io/input_error.h>
#include <regionmill/io/interrupt_cleanup.h>
#include <regionmill/io/number_text.h>
#include <regionmill/kernel/error.h>
#include "cli_args.h"

namespace regionmill::cli {

double read_timeout_seconds() {
  const char* env = std::getenv("REGIONMILL_READ_TIMEOUT");
  if (env == nullptr || *env == '\0') return kDefaultReadSeconds;
  const ParsedDouble d = parse_double(env);
  if (d.status != NumberStatus::Ok || !(d.value > 0) || !(d.value <= 1e6))
    throw UsageError("REGIONMILL_READ_TIMEOUT must be a number of seconds in (0, 1e6], not '" +
                         std::string(env).substr(0, 60) + "'",
                     "");
  return d.value;
}

ReadWatchdog::ReadWatchdog(std::string path, double seconds) : path_(std::move(path)) {
  thread_ = std::thread([this, seconds] {
    std::unique_lock<std::mutex> lock(mutex_);
    if (cv_.wait_for(lock, std::chrono::duration<double>(seconds), [this] { return done_; }))
      return;
    std::fprintf(stderr,
                 "regionmill: %s: reading did not finish within %g s (a damaged file can make "
                 "the CAD reader run without end; REGIONMILL_READ_TIMEOUT=S sets the limit)\n",
                 path_.c_str(), seconds);
    std::fflush(stderr);
    remove_listed_and_exit(2);
  });
}

ReadWatchdog::~ReadWatchdog() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    done_ = true;
  }
  cv_.notify_one();
  thread_.join();
}

}  // namespace regionmill::cli
