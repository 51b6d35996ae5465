#pragma once
// One run at a time in an output folder: an exclusive flock(2) on DIR/.regionmill.lock,
// held from before the first document is written until after the last one is renamed.
// A second run does not wait: it is refused at once, naming the holder's process id,
// which the holder keeps in the file. The holder removes the file before it lets go of
// the lock (a run that locked a file removed meanwhile tries again), so a folder holds it
// only while a run works in it, or after a run was killed by SIGKILL (then the next run
// takes it over). flock locks are per open file: two holders in one process exclude each
// other too. On NFS, Linux maps flock to fcntl locks, which the server keeps.
#include <string>

#include <regionmill/kernel/error.h>

namespace regionmill {

/// The folder is locked by another run. Not a fault of the machine: the caller chose the
/// folder (the CLI: exit 2).
class FolderBusyError : public Error {
 public:
  /// @param holder the holder's process id, 0 when it cannot be read
  FolderBusyError(const std::string& dir, long holder);
  const std::string& dir() const noexcept { return dir_; }
  long holder() const noexcept { return holder_; }

 private:
  std::string dir_;
  long holder_;
};

/// The name of the lock file in a folder.
inline constexpr const char* kFolderLockName = ".regionmill.lock";

class FolderLock {
 public:
  /// Locks the existing folder `dir`; the lock file is registered for removal on an
  /// interrupt (io/interrupt_cleanup.h) while it is held.
  /// @throws FolderBusyError when another run holds it; EnvironmentError when the lock
  ///         file can be neither created nor opened (a folder not writable)
  explicit FolderLock(const std::string& dir);
  /// Removes the lock file, then releases the lock.
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

 private:
  std::string path_;
  int fd_ = -1;
};

}  // namespace regionmill
