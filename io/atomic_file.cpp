#include <regionmill/io/atomic_file.h>

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <climits>
#include <cstdio>
#include <cstring>

namespace regionmill {

namespace {

std::atomic<std::uint64_t> g_max_output_bytes{kDefaultMaxOutputBytes};

// ---- temporaries that a signal handler must remove ----
//
// The handler may run at any instruction of any thread, so it can use neither
// locks nor the heap: a fixed array of path buffers, each guarded by a lock-free
// state word. A slot is published (kLive) only after its path is complete, and
// freed before it is reused, so the handler never reads a half-written path.
constexpr int kSlots = 16;
constexpr int kFree = 0, kFilling = 1, kLive = 2;
static_assert(std::atomic<int>::is_always_lock_free, "the signal handler needs lock-free atomics");

struct TempSlot {
  std::atomic<int> state{kFree};
  char path[PATH_MAX];
};
TempSlot g_slots[kSlots];

/// The slot now holding `path`, or -1 when all are taken or the path does not fit
/// (the open() of such a path fails with ENAMETOOLONG anyway). An unregistered
/// temporary is still removed on every error; only an interrupt can strand it.
int register_temporary(const std::string& path) {
  if (path.size() >= PATH_MAX) return -1;
  for (int k = 0; k < kSlots; ++k) {
    int expected = kFree;
    if (!g_slots[k].state.compare_exchange_strong(expected, kFilling)) continue;
    std::memcpy(g_slots[k].path, path.c_str(), path.size() + 1);
    g_slots[k].state.store(kLive, std::memory_order_release);
    return k;
  }
  return -1;
}

void unregister_temporary(int slot) {
  if (slot >= 0) g_slots[slot].state.store(kFree, std::memory_order_release);
}

/// Releases the slot when the write ends, however it ends.
struct Registration {
  int slot;
  ~Registration() { unregister_temporary(slot); }
};

extern "C" void remove_temporaries_and_reraise(int sig) {
  const int saved = errno;
  for (TempSlot& s : g_slots)
    if (s.state.load(std::memory_order_acquire) == kLive) ::unlink(s.path);
  errno = saved;
  // SA_RESETHAND has restored the default action and the signal stays blocked until
  // this handler returns; then it is delivered again and ends the process as if no
  // handler had been there (exit status 128 + sig in a shell).
  ::raise(sig);
}

[[noreturn]] void fail(const std::string& path, const char* step, int err, const std::string& tmp) {
  if (!tmp.empty()) ::unlink(tmp.c_str());
  throw EnvironmentError("cannot write " + path + ": " + step + ": " + std::strerror(err));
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

void install_interrupt_cleanup() {
  struct sigaction sa {};
  sa.sa_handler = remove_temporaries_and_reraise;
  sa.sa_flags = SA_RESETHAND;
  sigemptyset(&sa.sa_mask);
  const int signals[] = {SIGINT, SIGTERM, SIGHUP};
  // While one of them is being handled the others wait, so the cleanup runs once.
  for (int s : signals) sigaddset(&sa.sa_mask, s);
  for (int s : signals) {
    struct sigaction old {};
    if (::sigaction(s, nullptr, &old) == 0 && old.sa_handler == SIG_IGN) continue;
    ::sigaction(s, &sa, nullptr);
  }
}

void write_file_atomically(const std::string& path, std::string_view content) {
  const std::uint64_t limit = max_output_bytes();
  if (content.size() > limit) throw OutputLimitError(path, content.size(), limit);
  const std::string tmp = path + ".tmp." + std::to_string(static_cast<long>(::getpid()));
  // Registered before the file exists, so no instant between open() and the
  // registration is unprotected; unlinking a name not yet (or no longer) there is harmless.
  const Registration reg{register_temporary(tmp)};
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
