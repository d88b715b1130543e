#pragma once
/// @file Opening a user's input file (model, experiment, gain file, trajectory CSV, a study's
/// own files read back): the one opener of every input path.
#include <cstddef>
#include <string>

#include "twip/errors.hpp"

namespace twip {

/// What a file that is not a regular one is, for messages: "a symlink", "a directory", "a
/// character device", "a block device", "a FIFO", "a socket" (st_mode of stat or lstat), else
/// "not a regular file". Used by the input opener, the output-path check and the folder lock.
const char* file_type_name(unsigned mode);

/// What an input file is, for the messages of read_input_file.
struct InputFileKind {
  const char* name;       ///< "model file", "experiment file", "gain file"
  std::size_t max_bytes;  ///< refused beyond this (the wrong file)
  const char* size_hint;  ///< what such a file normally is, e.g. "a model file is ... lines"
};

/// Checks that `path` names a readable regular file of at most kind.max_bytes, without
/// reading it (for a file another program reads, e.g. animate.py's CSV). The file is opened
/// with O_NONBLOCK, so a FIFO never blocks, and judged by fstat of what was opened. Throws
/// InputError "path: file: path: problem" for an empty path, a path holding a NUL (the C
/// library would open the part before it), a directory, anything that is not a regular file
/// (FIFO, device node, socket: "not a regular file"), a file that cannot be opened (with
/// strerror) and a file larger than kind.max_bytes.
void check_input_file(const std::string& path, const InputFileKind& kind);

/// The whole contents of `path`, opened and checked as check_input_file does; a file that
/// grows beyond kind.max_bytes while being read is refused too.
std::string read_input_file(const std::string& path, const InputFileKind& kind);

/// A file of a twip output folder (runs.csv, experiment.json, a trajectory), read back by the
/// report, `twip merge` and --resume: bounded only against the wrong file.
inline constexpr InputFileKind kOutputFile{
    "twip output file", std::size_t{1} << 31,
    "a study has at most 1e6 runs of about 1 KB in runs.csv, a run at most 1e6 samples"};

}  // namespace twip
