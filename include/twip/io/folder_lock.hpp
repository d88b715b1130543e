#pragma once
/// @file One writer per output folder: an advisory lock file, and the cleanup of temporaries
/// that a killed writer left behind.
#include <string>

namespace twip {

/// Holds `<dir>/.twip.lock` (flock, exclusive) while a run, --resume or merge writes `dir`.
/// The file holds the holder's pid for the refusal message; it is removed on destruction, so
/// a finished folder holds exactly the results. A SIGKILLed holder leaves the file, but the
/// kernel drops its flock: the next writer takes the lock and rewrites the pid.
/// A regular file named .twip.lock is twip's lock file (taken over, rewritten and removed).
/// Anything else at that path — a symlink, directory, device node, FIFO or socket — is not:
/// the folder is refused (InputError naming what stands there) and it is left exactly as it
/// was, never opened for writing, truncated, written through or deleted.
class FolderLock {
 public:
  /// Creates `dir` if needed and locks it. Throws InputError "<dir>: lock: .twip.lock: held
  /// by process <pid> (...)" when another open lock file (another process, or another
  /// FolderLock of this one) holds it, or naming the reason the lock file cannot be made.
  explicit FolderLock(const std::string& dir);
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

 private:
  std::string path_;
  int fd_ = -1;
};

/// Removes, in `dir` and its `trajectories/` and `figures/` folders, the temporary files of
/// processes that no longer exist: AtomicFile's `<name>.tmp.<pid>.<n>` and animate.py's
/// `<name>.gif.tmp-<pid>.gif`. Call it only under a FolderLock (a live writer's temporaries
/// have a live pid and are kept). Returns the number removed.
int remove_stale_temporaries(const std::string& dir);

/// The pid a temporary file's name carries (see remove_stale_temporaries), or -1 when the
/// name is not one of a temporary file.
long temporary_file_pid(const std::string& file_name);

}  // namespace twip
