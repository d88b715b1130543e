/// @file Folder lock (flock on <dir>/.twip.lock) and removal of dead writers' temporaries.
#include "twip/io/folder_lock.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <string>

#include "twip/errors.hpp"
#include "twip/input_file.hpp"
#include "twip/io/atomic_file.hpp"

namespace twip {
namespace {

namespace fs = std::filesystem;

std::string read_holder(int fd) {
  char text[32] = {};
  const ssize_t n = ::pread(fd, text, sizeof text - 1, 0);
  const std::string pid = n > 0 ? std::string(text, static_cast<size_t>(n)) : "";
  return pid.empty() ? "an unknown process" : "process " + pid.substr(0, pid.find('\n'));
}

/// True when `fd` still is the file at `path`: a holder that unlinked the lock file between
/// our open() and flock() leaves us locking a deleted file, so we start over.
bool still_linked(int fd, const std::string& path) {
  struct stat opened {}, named {};
  return ::fstat(fd, &opened) == 0 && ::stat(path.c_str(), &named) == 0 &&
         opened.st_ino == named.st_ino && opened.st_dev == named.st_dev;
}

bool is_digits(const std::string& s) {
  return !s.empty() && s.size() < 12 && s.find_first_not_of("0123456789") == std::string::npos;
}

bool process_is_dead(long pid) { return ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH; }

/// What stands at `path` when it is not a regular file (lstat, not following a symlink), or
/// "" for a regular file or nothing.
std::string foreign_kind(const std::string& path) {
  struct stat info {};
  if (::lstat(path.c_str(), &info) != 0 || S_ISREG(info.st_mode)) return "";
  return file_type_name(info.st_mode);
}

[[noreturn]] void refuse_foreign(const std::string& dir, const std::string& path, const std::string& kind) {
  throw input_error(dir, "lock", ".twip.lock",
                    "is " + kind + ", not twip's lock file (a regular file); twip neither uses nor "
                    "removes it: remove " + path + " yourself or use another -o");
}

}  // namespace

FolderLock::FolderLock(const std::string& dir) : path_((dir.empty() ? "." : dir) + "/.twip.lock") {
  ensure_directory(dir);
  for (int attempt = 0; attempt < 100; ++attempt) {
    // Never through anything but a regular file: checked before opening (O_NOFOLLOW refuses
    // a symlink, O_NONBLOCK keeps a FIFO from blocking) and again on what was opened.
    if (const std::string kind = foreign_kind(path_); !kind.empty()) refuse_foreign(dir, path_, kind);
    fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW | O_NONBLOCK | O_NOCTTY, 0666);
    if (fd_ < 0) {
      const int error = errno;
      if (const std::string kind = foreign_kind(path_); !kind.empty()) refuse_foreign(dir, path_, kind);
      throw InputError(path_ + ": cannot create the folder lock: " + std::strerror(error));
    }
    struct stat opened {};
    if (::fstat(fd_, &opened) != 0 || !S_ISREG(opened.st_mode)) {
      ::close(fd_);
      fd_ = -1;
      refuse_foreign(dir, path_, foreign_kind(path_).empty() ? "not a regular file" : foreign_kind(path_));
    }
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      const int error = errno;
      const std::string holder = read_holder(fd_);
      ::close(fd_);
      fd_ = -1;
      if (error == EWOULDBLOCK)
        throw input_error(dir, "lock", ".twip.lock", "held by " + holder + " (another twip run, "
                          "--resume or merge is writing this folder; wait for it or use another -o)");
      throw InputError(path_ + ": cannot lock: " + std::strerror(error));
    }
    if (still_linked(fd_, path_)) break;
    ::close(fd_);
    fd_ = -1;
  }
  if (fd_ < 0) throw InputError(path_ + ": cannot lock: the lock file keeps changing");
  // The regular file is ours now (locked, still linked): the pid for a refused second writer.
  const std::string pid = std::to_string(::getpid()) + "\n";
  if (::ftruncate(fd_, 0) != 0 || ::pwrite(fd_, pid.data(), pid.size(), 0) < 0) {
    const int error = errno;
    if (still_linked(fd_, path_)) ::unlink(path_.c_str());
    ::close(fd_);
    throw InputError(path_ + ": cannot write the folder lock: " + std::strerror(error));
  }
}

FolderLock::~FolderLock() {
  // Before the unlock (a waiting writer then re-creates it), and only the file this lock holds.
  if (still_linked(fd_, path_)) ::unlink(path_.c_str());
  ::close(fd_);
}

long temporary_file_pid(const std::string& name) {
  const auto gif = name.rfind(".gif.tmp-");
  if (gif != std::string::npos && name.size() > gif + 13 && name.compare(name.size() - 4, 4, ".gif") == 0) {
    const std::string pid = name.substr(gif + 9, name.size() - 4 - gif - 9);
    return is_digits(pid) ? std::stol(pid) : -1;
  }
  const auto tmp = name.rfind(".tmp.");
  if (tmp == std::string::npos) return -1;
  const std::string rest = name.substr(tmp + 5);  // "<pid>.<n>"
  const auto dot = rest.find('.');
  if (dot == std::string::npos || !is_digits(rest.substr(0, dot)) || !is_digits(rest.substr(dot + 1)))
    return -1;
  return std::stol(rest.substr(0, dot));
}

int remove_stale_temporaries(const std::string& dir) {
  int removed = 0;
  const std::string base = dir.empty() ? "." : dir;
  for (const std::string& folder : {base, base + "/trajectories", base + "/figures"}) {
    std::error_code ec;
    for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
      const long pid = temporary_file_pid(it->path().filename().string());
      std::error_code not_removed;
      if (pid > 0 && it->is_regular_file(not_removed) && process_is_dead(pid) &&
          fs::remove(it->path(), not_removed))
        ++removed;
    }
  }
  return removed;
}

}  // namespace twip
