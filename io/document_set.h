#pragma once
// All the documents of one run in one output folder, or none of them.
//
// A run opens the set before its heavy work (the folder is created if missing, locked
// against other runs (io/folder_lock.h) and checked to be writable), writes each document
// to a temporary in the folder (NAME.tmp.PID, flushed to disk), and commits: only when
// every document is complete are they renamed over the old ones, and the documents of
// the command's family this run did not write (report.html of an earlier --report run)
// are removed, all in one step that catchable signals do not interrupt
// (io/interrupt_cleanup.h). Without a commit (an exception, a failed write) the
// temporaries are removed, the folders the set created are removed again, and the
// folder is exactly as before.
//
// POSIX renames one file at a time, so the commit is a short sequence of renames (one per
// document; an existing document is swapped with its temporary by renameat2's
// RENAME_EXCHANGE, so a failure part way is undone by swapping back). What remains:
// SIGKILL or a crash of the machine during those few system calls can leave a mix of
// the two runs (and temporaries, which the next run in the folder removes), and a reader
// that looks at the folder during them can see one; after the commit the folder is
// flushed to disk (fsync), before it a crash leaves the old set.
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

#include <regionmill/io/folder_lock.h>

namespace regionmill {

class DocumentSet {
 public:
  /// Opens the output folder `dir` for a run whose command writes documents named in
  /// `family` (file names in the folder).
  ///
  /// For tests only, $REGIONMILL_FAIL_WRITE (a comma-separated list) injects failures:
  /// `NAME` fails writing document NAME as a full disk does (ENOSPC, half of it written);
  /// `rename:NAME` fails its rename in the commit (EIO), after the documents before it in
  /// the family were renamed; `folder` fails the writability check (EACCES), which the
  /// permission bits cannot do for root.
  /// @throws FolderBusyError when another run holds the folder; EnvironmentError when it
  ///         cannot be created or written ("cannot write in the output folder DIR: ...");
  ///         InputError when `dir` or a parent of it is an existing file; ArgumentError
  ///         for an empty `dir`
  DocumentSet(const std::string& dir, std::vector<std::string> family);
  /// Without commit(): removes the temporaries and the folders the set created.
  ~DocumentSet();
  DocumentSet(const DocumentSet&) = delete;
  DocumentSet& operator=(const DocumentSet&) = delete;

  const std::string& dir() const noexcept { return dir_; }
  /// DIR/name, as messages name a document.
  std::string path(const std::string& name) const;

  /// Writes `content` as document `name` (one of the family, once) to its temporary.
  /// Different documents may be written from different threads at once.
  /// @throws ArgumentError for a name not in the family or written already;
  ///         OutputLimitError when content.size() > max_output_bytes() (io/atomic_file.h);
  ///         EnvironmentError naming DIR/name ("no space left writing DIR/name")
  void write(const std::string& name, std::string_view content);

  /// Puts the documents written in place of the old ones and removes the family's other
  /// documents, then flushes the folder to disk. Once only.
  /// @throws EnvironmentError when a rename fails (the renames before it are undone and
  ///         the folder is as before, or the message says it could not be) or a document
  ///         is a folder
  void commit();

 private:
  struct Written {
    std::string name, tmp;
  };
  void abort() noexcept;
  bool injected(const std::string& what) const;

  std::string dir_;
  std::vector<std::string> family_;
  std::vector<std::string> created_;  ///< folders this set made, outermost first
  std::vector<std::string> faults_;   ///< $REGIONMILL_FAIL_WRITE
  std::unique_ptr<FolderLock> lock_;
  std::mutex mutex_;
  std::vector<Written> written_;
  bool committed_ = false;
};

}  // namespace regionmill
