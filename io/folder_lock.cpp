#include <regionmill/io/folder_lock.h>

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <thread>

#include <regionmill/io/interrupt_cleanup.h>

namespace regionmill {
namespace {

/// The holder's pid from the lock file; it writes it right after it locks, so an empty
/// file gets a moment.
long read_holder(int fd) {
  for (int attempt = 0; attempt < 20; ++attempt) {
    char buf[32];
    const ssize_t n = ::pread(fd, buf, sizeof buf - 1, 0);
    if (n > 0) {
      buf[n] = '\0';
      const long pid = std::strtol(buf, nullptr, 10);
      if (pid > 0) return pid;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return 0;
}

bool same_file(int fd, const std::string& path) {
  struct stat a {
  }, b{};
  return ::fstat(fd, &a) == 0 && ::stat(path.c_str(), &b) == 0 && a.st_dev == b.st_dev &&
         a.st_ino == b.st_ino;
}

EnvironmentError lock_error(const std::string& dir, int err) {
  return EnvironmentError("cannot write in the output folder " + dir + ": " + std::strerror(err));
}

}  // namespace

FolderBusyError::FolderBusyError(const std::string& dir, long holder)
    : Error("the output folder " + dir + " is in use by another regionmill run" +
            (holder > 0 ? " (process " + std::to_string(holder) + ")" : std::string()) +
            ": wait for it to end, or write elsewhere"),
      dir_(dir),
      holder_(holder) {}

FolderLock::FolderLock(const std::string& dir)
    : path_((std::filesystem::path(dir) / kFolderLockName).string()) {
  // A few rounds: the file we opened may be removed by its holder before we lock it.
  for (int attempt = 0;; ++attempt) {
    const bool last = attempt >= 8;
    int fd = -1;
    {
      CleanupScope scope;
      fd = ::open(path_.c_str(), O_RDWR | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
      if (fd < 0 && errno == EEXIST) {
        fd = ::open(path_.c_str(), O_RDWR | O_CLOEXEC);
        // Someone else's lock file: reading is enough to lock it.
        if (fd < 0 && errno == EACCES) fd = ::open(path_.c_str(), O_RDONLY | O_CLOEXEC);
        if (fd < 0 && errno == ENOENT && !last) continue;
      }
      if (fd < 0) throw lock_error(dir, errno);
      if (::flock(fd, LOCK_EX | LOCK_NB) == 0) {
        if (same_file(fd, path_)) {
          scope.add_file(path_);
          fd_ = fd;
          break;
        }
        ::close(fd);
        if (!last) continue;
        throw lock_error(dir, EAGAIN);
      }
      const int err = errno;
      if (err != EWOULDBLOCK) {
        ::close(fd);
        throw lock_error(dir, err);
      }
    }
    const long holder = read_holder(fd);
    ::close(fd);
    throw FolderBusyError(dir, holder);
  }
  const std::string pid = std::to_string(static_cast<long>(::getpid())) + "\n";
  // Only for the message of a run that finds the folder busy: failures do not matter.
  if (::ftruncate(fd_, 0) != 0) return;
  [[maybe_unused]] const ssize_t written = ::pwrite(fd_, pid.data(), pid.size(), 0);
}

FolderLock::~FolderLock() {
  {
    CleanupScope scope;
    ::unlink(path_.c_str());
    scope.forget(path_);
  }
  ::close(fd_);
}

}  // namespace regionmill
