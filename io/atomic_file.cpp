#include <regionmill/io/atomic_file.h>

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>

namespace regionmill {

namespace {

std::atomic<std::uint64_t> g_max_output_bytes{kDefaultMaxOutputBytes};

/// Removes and forgets `tmp` after a failed step, then throws.
[[noreturn]] void fail(const std::string& path, const char* step, int err, const std::string& tmp,
                       int fd) {
  if (fd >= 0) ::close(fd);
  {
    CleanupScope scope;
    ::unlink(tmp.c_str());
    scope.forget(tmp);
  }
  throw write_error(path, step, err);
}

}  // namespace

OutputLimitError::OutputLimitError(const std::string& path, std::uint64_t size, std::uint64_t limit)
    : LimitError("cannot write " + path + ": " + std::to_string(size) +
                 " bytes is more than the output limit of " + std::to_string(limit) + " bytes"),
      path_(path),
      size_(size),
      limit_(limit) {}

std::uint64_t max_output_bytes() noexcept {
  return g_max_output_bytes.load();
}
void set_max_output_bytes(std::uint64_t bytes) noexcept {
  g_max_output_bytes.store(bytes);
}

std::string temporary_name(const std::string& path) {
  return path + ".tmp." + std::to_string(static_cast<long>(::getpid()));
}

EnvironmentError write_error(const std::string& path, const char* step, int err) {
  switch (err) {
    case ENOSPC:
      return EnvironmentError("no space left writing " + path);
    case EDQUOT:
      return EnvironmentError("disk quota exceeded writing " + path);
    case EFBIG:
      return EnvironmentError("file size limit exceeded writing " + path);
    default:
      return EnvironmentError("cannot write " + path + ": " + step + ": " + std::strerror(err));
  }
}

void write_temporary(const std::string& tmp, const std::string& path, std::string_view content) {
  // O_EXCL: never write through a file (or symlink) that someone else put there.
  // A file already carrying our pid is left over from a crashed run of an earlier
  // process with the same pid (common in containers): remove it and try once more.
  constexpr int kFlags = O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC;
  int fd = -1;
  {
    // Registered before it exists, in one scope with its creation: an interrupt either
    // comes before both or finds it listed.
    CleanupScope scope;
    scope.add_file(tmp);
    fd = ::open(tmp.c_str(), kFlags, 0644);
    if (fd < 0 && errno == EEXIST && ::unlink(tmp.c_str()) == 0)
      fd = ::open(tmp.c_str(), kFlags, 0644);
    if (fd < 0) {
      const int err = errno;
      scope.forget(tmp);
      throw write_error(path, "create temporary file", err);
    }
  }
  const char* p = content.data();
  std::size_t left = content.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) fail(path, "write", n < 0 ? errno : EIO, tmp, fd);
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  // fsync before rename: otherwise a crash can leave the new name with empty content.
  if (::fsync(fd) != 0) fail(path, "flush", errno, tmp, fd);
  if (::close(fd) != 0) fail(path, "close", errno, tmp, -1);
}

void write_file_atomically(const std::string& path, std::string_view content) {
  const std::uint64_t limit = max_output_bytes();
  if (content.size() > limit) throw OutputLimitError(path, content.size(), limit);
  const std::string tmp = temporary_name(path);
  write_temporary(tmp, path, content);
  CleanupScope scope;
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    scope.forget(tmp);
    throw write_error(path, "rename", err);
  }
  scope.forget(tmp);
}

}  // namespace regionmill
