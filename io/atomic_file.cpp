#include "io/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace regionmill {

namespace {

[[noreturn]] void fail(const std::string& path, const char* step, int err, const std::string& tmp) {
  if (!tmp.empty()) ::unlink(tmp.c_str());
  throw std::runtime_error("cannot write " + path + ": " + step + ": " + std::strerror(err));
}

}  // namespace

void write_file_atomically(const std::string& path, std::string_view content) {
  const std::string tmp = path + ".tmp." + std::to_string(static_cast<long>(::getpid()));
  // O_EXCL: never write through a file (or symlink) that someone else put there.
  // A file already carrying our pid is left over from a crashed run of an earlier
  // process with the same pid (common in containers): remove it and try once more.
  constexpr int kFlags = O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC;
  int fd = ::open(tmp.c_str(), kFlags, 0644);
  if (fd < 0 && errno == EEXIST && ::unlink(tmp.c_str()) == 0)
    fd = ::open(tmp.c_str(), kFlags, 0644);
  if (fd < 0) fail(path, "create temporary file", errno, "");
  const char* p = content.data();
  std::size_t left = content.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int err = n < 0 ? errno : EIO;
      ::close(fd);
      fail(path, "write", err, tmp);
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  // fsync before rename: otherwise a crash can leave the new name with empty content.
  if (::fsync(fd) != 0) {
    const int err = errno;
    ::close(fd);
    fail(path, "flush", err, tmp);
  }
  if (::close(fd) != 0) fail(path, "close", errno, tmp);
  if (std::rename(tmp.c_str(), path.c_str()) != 0) fail(path, "rename", errno, tmp);
}

}  // namespace regionmill
