#include <regionmill/io/document_set.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>

#include <regionmill/io/atomic_file.h>
#include <regionmill/io/input_error.h>
#include <regionmill/io/interrupt_cleanup.h>

namespace regionmill {
namespace fs = std::filesystem;

namespace {

std::vector<std::string> split_list(const char* text) {
  std::vector<std::string> v;
  if (text == nullptr) return v;
  std::string item;
  for (const char* c = text;; ++c) {
    if (*c == ',' || *c == '\0') {
      if (!item.empty()) v.push_back(item);
      item.clear();
      if (*c == '\0') break;
    } else {
      item += *c;
    }
  }
  return v;
}

/// `dir` without trailing separators (so that its parents are found by parent_path()).
fs::path folder_path(const std::string& dir) {
  fs::path p = fs::path(dir).lexically_normal();
  while (!p.has_filename() && p.has_relative_path()) p = p.parent_path();
  return p;
}

/// Is `name` NAME.tmp.DIGITS for a NAME of the family?
bool is_temporary_of(const std::string& name, const std::vector<std::string>& family) {
  for (const std::string& f : family) {
    const std::string prefix = f + ".tmp.";
    if (name.size() <= prefix.size() || name.compare(0, prefix.size(), prefix) != 0) continue;
    if (std::all_of(name.begin() + static_cast<std::ptrdiff_t>(prefix.size()), name.end(),
                    [](char c) { return c >= '0' && c <= '9'; }))
      return true;
  }
  return false;
}

void flush_folder(const std::string& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) {
    const int err = errno;
    throw EnvironmentError("cannot flush the output folder " + dir +
                           " to disk: " + std::strerror(err));
  }
  // EINVAL: a file system that cannot flush folders; the renames are as durable as it allows.
  const int rc = ::fsync(fd);
  const int err = errno;
  ::close(fd);
  if (rc != 0 && err != EINVAL)
    throw EnvironmentError("cannot flush the output folder " + dir +
                           " to disk: " + std::strerror(err));
}

}  // namespace

DocumentSet::DocumentSet(const std::string& dir, std::vector<std::string> family)
    : dir_(dir),
      family_(std::move(family)),
      faults_(split_list(std::getenv("REGIONMILL_FAIL_WRITE"))) {
  if (dir.empty()) throw ArgumentError("the output folder's name is empty");
  try {
    // The folders to create, innermost first; each is registered before it is made, so
    // an interrupt removes it again.
    std::vector<std::string> missing;
    for (fs::path q = folder_path(dir); !q.empty(); q = q.parent_path()) {
      struct stat st {};
      if (::stat(q.c_str(), &st) == 0) {
        if (!S_ISDIR(st.st_mode)) {
          if (missing.empty()) throw InputError(dir, "", "is a file, not a folder");
          throw InputError(dir, "",
                           "cannot create the output folder: " + q.string() + " is a file");
        }
        break;
      }
      const int err = errno;
      if (err == ENOTDIR)
        throw InputError(dir, "",
                         "cannot create the output folder: " + std::string(std::strerror(err)));
      if (err != ENOENT)
        throw EnvironmentError("cannot create the output folder " + dir + ": " +
                               std::strerror(err));
      missing.push_back(q.string());
      if (q == q.parent_path()) break;
    }
    for (auto q = missing.rbegin(); q != missing.rend(); ++q) {
      CleanupScope scope;
      scope.add_folder(*q);
      if (::mkdir(q->c_str(), 0777) == 0) {
        created_.push_back(*q);
        continue;
      }
      const int err = errno;
      scope.forget(*q);
      if (err == EEXIST) continue;  // made by someone else meanwhile: not ours
      throw EnvironmentError("cannot create the output folder " + dir + ": " + std::strerror(err));
    }
    lock_ = std::make_unique<FolderLock>(dir_);
    const int err = injected("folder")                                             ? EACCES
                    : ::faccessat(AT_FDCWD, dir_.c_str(), W_OK | X_OK, AT_EACCESS) ? errno
                                                                                   : 0;
    if (err != 0)
      throw EnvironmentError("cannot write in the output folder " + dir_ + ": " +
                             std::strerror(err));
    // Holding the lock, any temporary of ours here is a killed run's (SIGKILL, a crash).
    std::error_code ec;
    for (fs::directory_iterator it(dir_, ec), end; !ec && it != end; it.increment(ec))
      if (is_temporary_of(it->path().filename().string(), family_)) ::unlink(it->path().c_str());
  } catch (...) {
    abort();
    throw;
  }
}

DocumentSet::~DocumentSet() {
  if (!committed_) abort();
  lock_.reset();
}

void DocumentSet::abort() noexcept {
  {
    CleanupScope scope;
    for (const Written& w : written_) {
      ::unlink(w.tmp.c_str());
      scope.forget(w.tmp);
    }
  }
  written_.clear();
  // The lock file goes first: the folders must be empty to go.
  lock_.reset();
  for (auto d = created_.rbegin(); d != created_.rend(); ++d) {
    CleanupScope scope;
    ::rmdir(d->c_str());
    scope.forget(*d);
  }
  created_.clear();
}

bool DocumentSet::injected(const std::string& what) const {
  return std::find(faults_.begin(), faults_.end(), what) != faults_.end();
}

std::string DocumentSet::path(const std::string& name) const {
  return (fs::path(dir_) / name).string();
}

void DocumentSet::write(const std::string& name, std::string_view content) {
  if (std::find(family_.begin(), family_.end(), name) == family_.end())
    throw ArgumentError("DocumentSet: " + name + " is not a document of this set");
  const std::string target = path(name);
  const std::uint64_t limit = max_output_bytes();
  if (content.size() > limit) throw OutputLimitError(target, content.size(), limit);
  const std::string tmp = temporary_name(target);
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (committed_) throw ArgumentError("DocumentSet: " + name + " written after the commit");
    for (const Written& w : written_)
      if (w.name == name) throw ArgumentError("DocumentSet: " + name + " written twice");
    written_.push_back({name, tmp});
  }
  try {
    if (injected(name)) {
      write_temporary(tmp, target, content.substr(0, content.size() / 2));
      throw write_error(target, "write", ENOSPC);
    }
    write_temporary(tmp, target, content);
  } catch (...) {
    {
      CleanupScope scope;
      ::unlink(tmp.c_str());
      scope.forget(tmp);
    }
    const std::lock_guard<std::mutex> lock(mutex_);
    written_.erase(std::find_if(written_.begin(), written_.end(),
                                [&](const Written& w) { return w.name == name; }));
    throw;
  }
}

void DocumentSet::commit() {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (committed_) throw ArgumentError("DocumentSet: committed twice");
  // What the commit does, in the family's order: each document written is put in place,
  // each other one found here goes.
  struct Step {
    enum Kind { Create, Exchange, Replace, Remove } kind;
    std::string target, tmp;
  };
  std::vector<Step> plan;
  for (const std::string& name : family_) {
    const auto w = std::find_if(written_.begin(), written_.end(),
                                [&](const Written& x) { return x.name == name; });
    const std::string target = path(name);
    struct stat st {};
    const bool exists = ::lstat(target.c_str(), &st) == 0;
    if (exists && S_ISDIR(st.st_mode)) {
      if (w == written_.end()) continue;  // not ours to remove
      throw write_error(target, "rename", EISDIR);
    }
    if (w != written_.end())
      plan.push_back({exists ? Step::Exchange : Step::Create, target, w->tmp});
    else if (exists)
      plan.push_back({Step::Remove, target, temporary_name(target)});
  }

  {
    // One scope for every rename: an interrupt waits until the folder holds one set.
    CleanupScope scope;
    std::size_t done = 0;
    int err = 0;
    for (; done < plan.size(); ++done) {
      Step& s = plan[done];
      const std::string name = fs::path(s.target).filename().string();
      if (s.kind != Step::Remove && injected("rename:" + name)) {
        err = EIO;
        break;
      }
      if (s.kind == Step::Remove) {
        scope.add_file(s.tmp);  // holds the old document until the end
        if (std::rename(s.target.c_str(), s.tmp.c_str()) == 0) continue;
        err = errno;
        scope.forget(s.tmp);
        break;
      }
      if (s.kind == Step::Exchange) {
        // The old document moves to the temporary's name, whence it can come back.
        if (::renameat2(AT_FDCWD, s.tmp.c_str(), AT_FDCWD, s.target.c_str(), RENAME_EXCHANGE) == 0)
          continue;
        err = errno;
        if (err != EINVAL && err != ENOSYS && err != ENOTSUP) break;
        s.kind = Step::Replace;  // a file system without the exchange: no way back
      }
      if (std::rename(s.tmp.c_str(), s.target.c_str()) == 0) continue;
      err = errno;
      break;
    }

    if (done < plan.size()) {
      const Step& failed = plan[done];
      bool undone = true;
      while (done-- > 0) {
        const Step& s = plan[done];
        switch (s.kind) {
          case Step::Exchange:
            undone &= ::renameat2(AT_FDCWD, s.tmp.c_str(), AT_FDCWD, s.target.c_str(),
                                  RENAME_EXCHANGE) == 0;
            break;
          case Step::Create:
            undone &= std::rename(s.target.c_str(), s.tmp.c_str()) == 0;
            break;
          case Step::Remove:
            undone &= std::rename(s.tmp.c_str(), s.target.c_str()) == 0;
            scope.forget(s.tmp);
            break;
          case Step::Replace:
            undone = false;
            break;
        }
      }
      const std::string what = write_error(failed.target, "rename", err).what();
      throw EnvironmentError(what + (undone ? " (nothing was changed in " + dir_ + ")"
                                            : " (undoing the renames before it failed: " + dir_ +
                                                  " holds documents of both runs)"));
    }
    // The old documents, kept under the temporaries' names until now, go.
    for (const Step& s : plan) {
      if (s.kind == Step::Exchange || s.kind == Step::Remove) ::unlink(s.tmp.c_str());
      scope.forget(s.tmp);
    }
    for (const std::string& d : created_) scope.forget(d);
    written_.clear();
    committed_ = true;
  }
  // Outside the scope: an interrupt need not wait for the disk.
  flush_folder(dir_);
  for (const std::string& d : created_)
    flush_folder(fs::path(d).parent_path().empty() ? std::string(".")
                                                   : fs::path(d).parent_path().string());
  created_.clear();
}

}  // namespace regionmill
