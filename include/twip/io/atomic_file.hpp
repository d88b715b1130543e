#pragma once
/// @file Atomic file output: a result file is either absent, the old version, or complete.
///
/// Output goes to a temporary file in the destination's directory (so the final rename never
/// crosses a file system), is flushed and fsync'ed, then renamed over the destination. A crash
/// or exception at any point leaves at most the old file, never a truncated one.
/// Only regular files are written: a symlink is written through (its target, a regular file,
/// is replaced and the link kept); a directory, device node, FIFO or socket at `path` (or as
/// a symlink's target) and a dangling symlink are refused before anything is written, so
/// `-o /dev/null` can never replace the system's /dev/null. The new file gets the default mode
/// (0666 & ~umask), not the mode of the file it replaces.
#include <memory>
#include <ostream>
#include <string>

namespace twip {

/// The one output-path check of every writer (AtomicFile, `twip animate`'s script, Python):
/// the regular file that writing `path` replaces — `path` itself, or the regular file a
/// symlink at `path` names. Throws InputError for an empty path, a directory, a device node,
/// FIFO or socket (or a symlink to one) and a dangling symlink; a new file is fine.
std::string check_output_path(const std::string& path);

/// The output folder of `twip run`, `twip merge` and twip.run_experiment: refused (InputError
/// "source: key: <empty>: ...") when empty — an empty folder would put the study's files at
/// "/experiment.json", "/runs.csv", ... — or holding a NUL.
void check_output_folder(const std::string& dir, const std::string& source, const std::string& key);

/// Writes `content` to `path` atomically. Throws InputError naming the path and the system's
/// reason (missing or unwritable directory, path is a directory, disk full, ...); on failure
/// no temporary file is left behind and an existing `path` is untouched.
void write_file_atomically(const std::string& path, const std::string& content);

/// Streaming variant for large output: write to stream(), then commit(). Destroying an
/// uncommitted AtomicFile (e.g. during exception unwinding) removes the temporary file and
/// leaves `path` untouched.
class AtomicFile {
 public:
  /// Opens the temporary file `target + ".tmp." + pid + "." + counter` (target: `path`, or the
  /// file a symlink at `path` names). Throws InputError.
  explicit AtomicFile(const std::string& path);
  ~AtomicFile();
  AtomicFile(AtomicFile&& other) noexcept;
  /// Discards this object's uncommitted temporary file, then takes over `other`'s.
  AtomicFile& operator=(AtomicFile&& other) noexcept;
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  /// The stream writing into the temporary file. Write errors are reported by commit().
  std::ostream& stream();
  /// Flushes, fsyncs, closes and renames onto the destination. Throws InputError on any
  /// failure (after removing the temporary file); std::logic_error if called twice or on a
  /// moved-from object.
  void commit();

  const std::string& path() const;       ///< the destination
  const std::string& temp_path() const;  ///< where the data is until commit()

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Creates `dir` and its missing parents; succeeds if it already is a directory. An empty
/// string means the current directory (a no-op). Throws InputError naming `dir` and the reason.
void ensure_directory(const std::string& dir);

}  // namespace twip
