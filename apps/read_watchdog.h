#pragma once
// A time limit on reading the surface file. OpenCASCADE can spin without end inside its
// readers on a damaged file (a BREP cut short in BRepTools::Read, a STEP coordinate
// written 1.E400 in shape fixing), and no call can interrupt it: the watchdog ends the
// process, exit 2 with a message naming the file, after removing what the run created
// (io/interrupt_cleanup.h).
#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>

namespace regionmill::cli {

/// The default limit: far above the slowest real part's read (the largest shared CAD
/// file reads in about 3 s), far below forever.
constexpr double kDefaultReadSeconds = 300;

/// The limit from REGIONMILL_READ_TIMEOUT (seconds, > 0), else kDefaultReadSeconds.
/// @throws UsageError for a value that is not a positive number
double read_timeout_seconds();

/// While it lives, a thread waits up to `seconds`; if the scope has not ended by then it
/// prints "regionmill: PATH: reading did not finish within S s ..." and ends the process
/// with exit 2.
class ReadWatchdog {
 public:
  ReadWatchdog(std::string path, double seconds);
  ~ReadWatchdog();
  ReadWatchdog(const ReadWatchdog&) = delete;
  ReadWatchdog& operator=(const ReadWatchdog&) = delete;

 private:
  std::string path_;
  std::mutex mutex_;
  std::condition_variable cv_;
  bool done_ = false;
  std::thread thread_;
};

}  // namespace regionmill::cli
