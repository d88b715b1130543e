/// @file The one opener of input files: regular files only, bounded size, never blocking.
#include "twip/input_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "twip/format.hpp"

namespace twip {
namespace {


/// A path as messages show it: whole unless absurdly long (a pasted megabyte).
std::string shown_path(const std::string& path) {
  return path.size() <= 1000 ? path : shorten_for_message(path);
}

/// An open descriptor, closed on scope exit.
struct Fd {
  int fd = -1;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

/// Opens `path` for reading without blocking (a FIFO's open() would wait for a writer) and
/// checks what was opened: a regular file of at most kind.max_bytes. Returns the descriptor,
/// switched back to blocking reads.
int open_checked(const std::string& path, const InputFileKind& kind) {
  const std::string kind_name = kind.name;
  if (path.empty()) throw input_error("<empty>", "file", "", "the " + kind_name + " path is empty");
  if (const std::size_t nul = path.find('\0'); nul != std::string::npos) {
    const std::string shown = path.substr(0, nul) + "\\0...";
    throw input_error(shown, "file", shown, "cannot open: the path holds a NUL character");
  }
  const std::string shown = shown_path(path);
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC);
  if (fd < 0)
    throw input_error(shown, "file", shown, "cannot open " + kind_name + ": " + std::strerror(errno));
  Fd guard{fd};
  struct stat info {};
  if (::fstat(fd, &info) != 0)
    throw input_error(shown, "file", shown, "cannot open " + kind_name + ": " + std::strerror(errno));
  if (S_ISDIR(info.st_mode)) throw input_error(shown, "file", shown, "is a directory, not a " + kind_name);
  if (!S_ISREG(info.st_mode))
    throw input_error(shown, "file", shown,
                      std::string("not a regular file (") + file_type_name(info.st_mode) + "); twip reads a " + kind_name +
                          " only from a regular file");
  if (static_cast<std::size_t>(info.st_size) > kind.max_bytes)
    throw input_error(shown, "file", shown,
                      "larger than " + std::to_string(kind.max_bytes) + " bytes; " + kind.size_hint);
  const int flags = ::fcntl(fd, F_GETFL);
  if (flags >= 0) ::fcntl(fd, F_SETFL, flags & ~O_NONBLOCK);
  guard.fd = -1;
  return fd;
}

}  // namespace

const char* file_type_name(unsigned mode) {
  if (S_ISLNK(mode)) return "a symlink";
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

void check_input_file(const std::string& path, const InputFileKind& kind) {
  Fd file{open_checked(path, kind)};
}

std::string read_input_file(const std::string& path, const InputFileKind& kind) {
  Fd file{open_checked(path, kind)};
  std::string text;
  char buffer[8192];
  for (;;) {
    const ssize_t n = ::read(file.fd, buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const std::string shown = shown_path(path);
      throw input_error(shown, "file", shown, std::string("cannot read: ") + std::strerror(errno));
    }
    if (n == 0) break;
    text.append(buffer, static_cast<std::size_t>(n));
    if (text.size() > kind.max_bytes) {  // grew while being read
      const std::string shown = shown_path(path);
      throw input_error(shown, "file", shown,
                        "larger than " + std::to_string(kind.max_bytes) + " bytes; " + kind.size_hint);
    }
  }
  return text;
}

}  // namespace twip
