/// @file Atomic file output: temp file in the same directory, fsync, rename.
#include "twip/io/atomic_file.hpp"

#include "twip/input_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <streambuf>
#include <string>
#include <system_error>
#include <vector>

#include "twip/errors.hpp"
#include "twip/format.hpp"

namespace twip {
namespace {

std::string reason(int error) { return error != 0 ? std::strerror(error) : "unknown I/O error"; }

/// A buffered streambuf over a POSIX file descriptor. std::ofstream would hide the descriptor
/// (needed for fsync) and does not promise a meaningful errno; this keeps the first error.
class FdStreamBuf : public std::streambuf {
 public:
  FdStreamBuf() : buffer_(std::size_t{64} * 1024) { setp(buffer_.data(), buffer_.data() + buffer_.size()); }
  FdStreamBuf(const FdStreamBuf&) = delete;
  FdStreamBuf& operator=(const FdStreamBuf&) = delete;

  void attach(int fd) { fd_ = fd; }
  int error() const { return error_; }

 protected:
  int_type overflow(int_type ch) override {
    if (!drain()) return traits_type::eof();
    if (traits_type::eq_int_type(ch, traits_type::eof())) return traits_type::not_eof(ch);
    *pptr() = traits_type::to_char_type(ch);
    pbump(1);
    return ch;
  }
  int sync() override { return drain() ? 0 : -1; }

 private:
  /// Writes the put area out, retrying short writes and EINTR; remembers the first error.
  bool drain() {
    if (error_ != 0) return false;
    const char* data = pbase();
    std::size_t left = static_cast<std::size_t>(pptr() - pbase());
    while (left > 0) {
      const ssize_t n = ::write(fd_, data, left);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {
        error_ = n < 0 ? errno : EIO;
        return false;
      }
      data += n;
      left -= static_cast<std::size_t>(n);
    }
    setp(buffer_.data(), buffer_.data() + buffer_.size());
    return true;
  }

  std::vector<char> buffer_;
  int fd_ = -1;
  int error_ = 0;
};

/// Creates a fresh temp file next to `path`. O_EXCL guarantees we never write into someone
/// else's file; a stale leftover from a reused pid just moves us to the next counter value.
int create_temp_file(const std::string& path, std::string& temp_path) {
  // Shared by all AtomicFiles of the process (threads included), hence static and atomic.
  static std::atomic<unsigned long> counter{0};
  for (int attempt = 0; attempt < 100; ++attempt) {
    temp_path = path + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter++);
    const int fd = ::open(temp_path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd >= 0) return fd;
    if (errno != EEXIST) break;
  }
  throw InputError(path + ": cannot create temporary file " + temp_path + ": " + reason(errno));
}


/// The file the data is written to: `path` itself, or for a symlink the regular file it
/// points to (written through: the link stays, its target is replaced atomically, and the
/// temporary file lives beside the target so the rename stays on one file system). Refused
/// before any data is streamed (rename() would only fail at the very end, or silently put a
/// regular file where a device node, FIFO or socket was): an empty path, a directory, any
/// file that is not a regular one, a symlink whose target is missing.
}  // namespace

std::string check_output_path(const std::string& path) {
  if (path.empty()) throw InputError("<empty>: cannot write: the output path is empty");
  struct stat info {};
  if (::lstat(path.c_str(), &info) != 0) return path;  // a new file (or a missing directory)
  std::string target = path;
  if (S_ISLNK(info.st_mode)) {
    std::error_code ec;
    target = std::filesystem::canonical(path, ec).string();
    if (ec || ::stat(target.c_str(), &info) != 0)
      throw InputError(path + ": cannot write: a symlink whose target does not exist");
  }
  if (S_ISDIR(info.st_mode)) throw InputError(path + ": cannot write: " + reason(EISDIR));
  if (!S_ISREG(info.st_mode))
    throw InputError(path + ": cannot write: " + (target == path ? "" : "its target " + target + " is ") +
                     file_type_name(info.st_mode) + "; twip writes only regular files");
  return target;
}

void check_output_folder(const std::string& dir, const std::string& source, const std::string& key) {
  if (dir.empty()) throw input_error(source, key, "", "the output folder must not be empty");
  if (dir.find('\0') != std::string::npos)
    throw input_error(source, key, shorten_for_message(dir), "the folder name holds a NUL character");
}

struct AtomicFile::Impl {
  enum class State { open, committed, failed };

  explicit Impl(const std::string& destination)
      : path(destination), target(check_output_path(destination)), stream(&buf) {
    fd = create_temp_file(target, temp_path);
    buf.attach(fd);
  }
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;
  ~Impl() {
    if (state == State::open) discard();
  }

  /// Closes and removes the temp file; used on failure and when abandoned.
  void discard() noexcept {
    if (fd >= 0) ::close(fd);
    fd = -1;
    ::unlink(temp_path.c_str());
    state = State::failed;
  }

  [[noreturn]] void fail(const std::string& what, int error) {
    discard();
    throw InputError(path + ": " + what + ": " + reason(error));
  }

  void commit() {
    if (state != State::open) throw std::logic_error("AtomicFile::commit: " + path + ": not open");
    stream.flush();
    if (buf.error() != 0 || !stream) fail("cannot write " + temp_path, buf.error());
    // fsync before rename: otherwise a power loss can leave the *new* name with no data.
    if (::fsync(fd) != 0) fail("cannot sync " + temp_path, errno);
    const int fd_to_close = fd;
    fd = -1;
    if (::close(fd_to_close) != 0) fail("cannot close " + temp_path, errno);
    if (std::rename(temp_path.c_str(), target.c_str()) != 0)
      fail("cannot rename " + temp_path + " onto it", errno);
    state = State::committed;
  }

  std::string path;       ///< as given (messages)
  std::string target;     ///< what is replaced: path, or the regular file a symlink names
  std::string temp_path;
  int fd = -1;
  FdStreamBuf buf;
  std::ostream stream;  // declared after buf: it writes into buf
  State state = State::open;
};

AtomicFile::AtomicFile(const std::string& path) : impl_(std::make_unique<Impl>(path)) {}
AtomicFile::~AtomicFile() = default;
AtomicFile::AtomicFile(AtomicFile&& other) noexcept = default;
AtomicFile& AtomicFile::operator=(AtomicFile&& other) noexcept = default;

std::ostream& AtomicFile::stream() {
  if (!impl_) throw std::logic_error("AtomicFile::stream: moved-from object");
  return impl_->stream;
}

void AtomicFile::commit() {
  if (!impl_) throw std::logic_error("AtomicFile::commit: moved-from object");
  impl_->commit();
}

const std::string& AtomicFile::path() const {
  if (!impl_) throw std::logic_error("AtomicFile::path: moved-from object");
  return impl_->path;
}

const std::string& AtomicFile::temp_path() const {
  if (!impl_) throw std::logic_error("AtomicFile::temp_path: moved-from object");
  return impl_->temp_path;
}

void write_file_atomically(const std::string& path, const std::string& content) {
  AtomicFile file(path);
  file.stream().write(content.data(), static_cast<std::streamsize>(content.size()));
  file.commit();
}

void ensure_directory(const std::string& dir) {
  if (dir.empty()) return;  // the current directory
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw InputError(dir + ": cannot create directory: " + ec.message());
  // create_directories reports success for an existing non-directory on some libraries.
  if (!std::filesystem::is_directory(dir, ec))
    throw InputError(dir + ": cannot create directory: " + reason(ENOTDIR));
}

}  // namespace twip
