#include <regionmill/io/interrupt_cleanup.h>

#include <fcntl.h>
#include <pthread.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <mutex>
#include <system_error>
#include <thread>
#include <vector>

namespace regionmill {
namespace {

struct CleanupList {
  std::recursive_mutex mutex;
  std::vector<std::string> files, folders;
};

// Never destroyed: a signal during exit may still need it.
CleanupList& cleanup_list() {
  static CleanupList* list = new CleanupList;
  return *list;
}

// The handler's only way to the cleanup thread: a pipe (write() is async-signal-safe).
int g_wake[2] = {-1, -1};

extern "C" void on_interrupt(int sig) {
  const unsigned char c = static_cast<unsigned char>(sig);
  while (::write(g_wake[1], &c, 1) < 0 && errno == EINTR) {
  }
  // This thread goes no further: the cleanup thread ends the process. Returning would
  // let it create or rename files while the cleanup runs.
  for (;;) ::pause();
}

[[noreturn]] void clean_up_and_end(int sig) {
  CleanupList& list = cleanup_list();
  // Kept locked: whatever waits to create or rename a path waits until the end. Nothing
  // below allocates (the thread that got the signal may hold the allocator's lock).
  list.mutex.lock();
  for (const std::string& f : list.files) ::unlink(f.c_str());
  for (auto d = list.folders.rbegin(); d != list.folders.rend(); ++d) ::rmdir(d->c_str());
  struct sigaction dfl {};
  dfl.sa_handler = SIG_DFL;
  sigemptyset(&dfl.sa_mask);
  ::sigaction(sig, &dfl, nullptr);
  sigset_t one;
  sigemptyset(&one);
  sigaddset(&one, sig);
  ::pthread_sigmask(SIG_UNBLOCK, &one, nullptr);
  ::raise(sig);
  ::_exit(128 + sig);  // not reached: each of these signals ends the process by default
}

void cleanup_thread() {
  unsigned char c = 0;
  for (;;) {
    const ssize_t n = ::read(g_wake[0], &c, 1);
    if (n == 1) clean_up_and_end(c);
    if (n < 0 && errno == EINTR) continue;
    return;
  }
}

}  // namespace

sigset_t interrupt_signals() {
  sigset_t s;
  sigemptyset(&s);
  for (const int sig : {SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGUSR1, SIGUSR2, SIGALRM, SIGPIPE,
                        SIGXCPU, SIGVTALRM, SIGPROF, SIGIO})
    sigaddset(&s, sig);
#ifdef SIGPWR
  sigaddset(&s, SIGPWR);
#endif
#ifdef SIGSTKFLT
  sigaddset(&s, SIGSTKFLT);
#endif
  return s;
}

void remove_listed_and_exit(int status) {
  CleanupList& list = cleanup_list();
  // Kept locked, as clean_up_and_end: nothing creates or renames a path after this.
  list.mutex.lock();
  for (const std::string& f : list.files) ::unlink(f.c_str());
  for (auto d = list.folders.rbegin(); d != list.folders.rend(); ++d) ::rmdir(d->c_str());
  ::_exit(status);
}

void install_interrupt_cleanup() {
  static std::once_flag once;
  std::call_once(once, [] {
    if (::pipe2(g_wake, O_CLOEXEC) != 0) return;
    const sigset_t all = interrupt_signals();
    // The cleanup thread starts with the signals blocked (threads inherit the mask), so
    // a handler never runs in it.
    sigset_t saved;
    ::pthread_sigmask(SIG_BLOCK, &all, &saved);
    bool started = false;
    try {
      std::thread(cleanup_thread).detach();
      started = true;
    } catch (const std::system_error&) {
    }
    ::pthread_sigmask(SIG_SETMASK, &saved, nullptr);
    if (!started) return;  // the signals keep their default action
    struct sigaction sa {};
    sa.sa_handler = on_interrupt;
    sa.sa_mask = all;  // a second signal waits: one cleanup
    for (int sig = 1; sig < NSIG; ++sig) {
      if (sigismember(&all, sig) != 1) continue;
      struct sigaction old {};
      if (::sigaction(sig, nullptr, &old) != 0) continue;
      const bool is_default = !(old.sa_flags & SA_SIGINFO) && old.sa_handler == SIG_DFL;
      if (is_default) ::sigaction(sig, &sa, nullptr);
    }
    struct sigaction xfsz {};
    if (::sigaction(SIGXFSZ, nullptr, &xfsz) == 0 && !(xfsz.sa_flags & SA_SIGINFO) &&
        xfsz.sa_handler == SIG_DFL)
      ::signal(SIGXFSZ, SIG_IGN);
  });
}

CleanupScope::CleanupScope() {
  const sigset_t all = interrupt_signals();
  ::pthread_sigmask(SIG_BLOCK, &all, &saved_);
  cleanup_list().mutex.lock();
}

CleanupScope::~CleanupScope() {
  cleanup_list().mutex.unlock();
  ::pthread_sigmask(SIG_SETMASK, &saved_, nullptr);
}

void CleanupScope::add_file(const std::string& path) {
  cleanup_list().files.push_back(path);
}

void CleanupScope::add_folder(const std::string& path) {
  cleanup_list().folders.push_back(path);
}

void CleanupScope::forget(const std::string& path) {
  CleanupList& list = cleanup_list();
  for (std::vector<std::string>* v : {&list.files, &list.folders}) {
    const auto it = std::find(v->rbegin(), v->rend(), path);
    if (it != v->rend()) v->erase(std::next(it).base());
  }
}

}  // namespace regionmill
