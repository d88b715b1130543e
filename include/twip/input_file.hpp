#pragma once
/// @file Reading a user's input file (model, experiment, gain file) whole, with bounded size.
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>

#include <sys/stat.h>

#include "twip/errors.hpp"

namespace twip {

/// What an input file is, for the messages of read_input_file.
struct InputFileKind {
  const char* name;       ///< "model file", "experiment file", "gain file"
  std::size_t max_bytes;  ///< refused while reading beyond this (/dev/zero, the wrong file)
  const char* size_hint;  ///< what such a file normally is, e.g. "a model file is ... lines"
};

/// The whole contents of `path`. Throws InputError "path: file: path: problem" for a path
/// holding a NUL (fopen would open the part before it), a directory, a file that cannot be
/// opened or read (with strerror: fopen/fread keep errno meaningful, ifstream does not promise
/// it) and a file larger than kind.max_bytes, refused before it costs time or memory.
inline std::string read_input_file(const std::string& path, const InputFileKind& kind) {
  const std::string kind_name = kind.name;
  if (path.empty()) throw input_error("<empty>", "file", "", "the " + kind_name + " path is empty");
  if (const std::size_t nul = path.find('\0'); nul != std::string::npos) {
    const std::string shown = path.substr(0, nul) + "\\0...";
    throw input_error(shown, "file", shown, "cannot open: the path holds a NUL character");
  }
  struct stat info {};
  if (::stat(path.c_str(), &info) == 0 && S_ISDIR(info.st_mode))
    throw input_error(path, "file", path, "is a directory, not a " + kind_name);
  errno = 0;
  const std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path.c_str(), "rb"),
                                                             &std::fclose);
  if (!file)
    throw input_error(path, "file", path, "cannot open " + kind_name + ": " + std::strerror(errno));
  std::string text;
  char buffer[8192];
  std::size_t n = 0;
  while ((n = std::fread(buffer, 1, sizeof buffer, file.get())) > 0) {
    text.append(buffer, n);
    if (text.size() > kind.max_bytes)
      throw input_error(path, "file", path,
                        "larger than " + std::to_string(kind.max_bytes) + " bytes; " +
                            kind.size_hint);
  }
  if (std::ferror(file.get()))
    throw input_error(path, "file", path, std::string("cannot read: ") + std::strerror(errno));
  return text;
}

/// A file of a twip output folder (runs.csv, experiment.json, a trajectory), read back by the
/// report, `twip merge` and --resume: bounded only against the wrong file (or /dev/zero).
inline constexpr InputFileKind kOutputFile{
    "twip output file", std::size_t{1} << 31,
    "a study has at most 1e6 runs of about 1 KB in runs.csv, a run at most 1e6 samples"};

}  // namespace twip
