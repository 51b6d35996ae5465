#pragma once
// What a run removes when a signal ends it: the temporary files, lock files and new
// folders it created, registered in one process-wide list before they are created.
//
// The signal handler itself does nothing but wake a cleanup thread and stop the thread it
// interrupted; the cleanup thread takes the list's mutex (so it waits for any creation,
// rename or removal in progress, which all run with the list held), removes what is
// listed, keeps the mutex so that nothing is created after it, and ends the process by
// the signal. So no file can be created after the cleanup looked, and a commit of
// several renames (io/document_set.h) is never cut in half by a catchable signal.
#include <signal.h>

#include <string>

namespace regionmill {

/// The signals install_interrupt_cleanup() handles: every catchable one whose default
/// action ends the process (SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGUSR1, SIGUSR2, SIGALRM,
/// SIGPIPE, SIGXCPU, SIGVTALRM, SIGPROF, SIGIO, SIGPWR, SIGSTKFLT; not the real-time
/// ones, which the C library uses itself). SIGXFSZ is ignored instead, so that a write
/// beyond the file size limit fails with EFBIG and is reported like a full disk.
sigset_t interrupt_signals();

/// Installs the handlers for interrupt_signals() and starts the cleanup thread. A signal
/// ignored or handled already when this is called (nohup, a profiler) is left as it is.
/// The process then ends by the signal it received, as without a handler (a shell reports
/// 128 + the signal's number: 130 for SIGINT), after removing every path listed.
/// Programs call this once at start, before any other thread exists; a library never
/// installs handlers by itself. Without it the list is kept all the same, and unused.
void install_interrupt_cleanup();

/// Removes every path listed (as an interrupt would) and ends the process with `status`,
/// from any thread, at once: for a watchdog that gives up on a call that does not return.
[[noreturn]] void remove_listed_and_exit(int status);

/// Holds the list of paths to remove on an interrupt, with interrupt_signals() blocked in
/// this thread, for as long as it lives: create a path and register it inside one scope,
/// and remove it and forget it inside one scope, and no interrupt can fall in between.
/// Keep scopes short (single system calls); they nest.
class CleanupScope {
 public:
  CleanupScope();
  ~CleanupScope();
  CleanupScope(const CleanupScope&) = delete;
  CleanupScope& operator=(const CleanupScope&) = delete;

  /// A file an interrupt unlinks (it need not exist yet).
  void add_file(const std::string& path);
  /// A folder an interrupt removes if it is empty, after the files, the latest first.
  void add_folder(const std::string& path);
  /// Drops `path` from the list (it was renamed, removed, or is to stay).
  void forget(const std::string& path);

 private:
  sigset_t saved_;
};

}  // namespace regionmill
