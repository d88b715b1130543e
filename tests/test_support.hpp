#pragma once
// Helpers shared by the test files.
#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

#include <stdlib.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>
#include <iostream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "twip/errors.hpp"
#include "twip/experiment/controller_spec.hpp"

namespace twip::testing {

/// A file of the source tree, e.g. "models/paper.yaml".
inline std::string source_file(const std::string& relative) {
  return std::string(TWIP_SOURCE_DIR) + "/" + relative;
}

/// Runs `action`, expects InputError whose message holds every fragment, and prints the
/// message so a test log doubles as a catalogue of what users see.
inline void expect_input_error(const std::function<void()>& action,
                               const std::vector<std::string>& fragments) {
  try {
    action();
    ADD_FAILURE() << "no InputError thrown";
  } catch (const InputError& e) {
    const std::string message = e.what();
    std::cout << "[  message ] " << message << "\n";
    for (const std::string& fragment : fragments)
      EXPECT_NE(message.find(fragment), std::string::npos)
          << "message lacks \"" << fragment << "\": " << message;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected InputError, got another exception: " << e.what();
  }
}

/// The whole content of a file, byte for byte ("" if it cannot be read).
inline std::string slurp(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

/// slurp() of a file the test expects to exist: a missing file (or a directory) fails the
/// test and yields a text naming the path, so two missing files never compare equal the way
/// "" == "" would.
inline std::string slurp_existing(const std::filesystem::path& path) {
  std::error_code ec;
  std::ifstream in(path, std::ios::binary);
  if (!std::filesystem::is_regular_file(path, ec) || !in) {
    ADD_FAILURE() << "expected file missing or unreadable: " << path.string();
    return "<no file " + path.string() + ">";
  }
  return std::string(std::istreambuf_iterator<char>(in), {});
}

/// A stabilizing LQR gain for the paper robot (Q = diag(10,1,10,1,10,1), R = 0.1 I on the
/// reduced linearization), fixed as numbers so the full-model tests do not depend on the
/// design code; FullModelControl.GainStabilizesTheLinearization verifies it.
inline GainMatrix stabilizing_gain() {
  GainMatrix K;
  K << -7.0710678, -16.12867, -181.25931, -14.983728, 7.0710678, 2.6294849,  //
      -7.0710678, -16.12867, -181.25931, -14.983728, -7.0710678, -2.6294849;
  return K;
}

/// The project's default LQR (Bryson weights of ControllerSpec) designed on `lin`.
inline GainMatrix default_lqr_gain(const LinearModel& lin) {
  ControllerSpec spec;
  spec.type = "lqr";
  return design_gain(spec, lin, "test");
}

/// A fresh temporary directory `dir_` for each test, removed with everything in it afterwards.
/// --controller's text for a kind spelled `flag_form` ("lqr", "gains:FILE"): as it is, or with
/// FILE a gain file (a stabilizing 2 x 6 K) written as dir/K.json.
inline std::string controller_flag_text(const std::string& flag_form, const std::filesystem::path& dir) {
  const size_t colon = flag_form.find(':');
  if (colon == std::string::npos) return flag_form;
  std::ofstream(dir / "K.json") << "{\"K\": [[-10, -12, -60, -6, 3, 0.5], [-10, -12, -60, -6, -3, -0.5]]}";
  return flag_form.substr(0, colon + 1) + (dir / "K.json").string();
}

class ScratchDirTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string pattern = (std::filesystem::temp_directory_path() / "twip_test_XXXXXX").string();
    ASSERT_NE(::mkdtemp(pattern.data()), nullptr) << std::strerror(errno);
    dir_ = pattern;
  }
  void TearDown() override {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  std::filesystem::path path(const std::string& name) const { return dir_ / name; }
  /// Writes `text` byte for byte (embedded NULs included) as `name` in the scratch directory.
  void write(const std::string& name, const std::string& text) const {
    std::ofstream(dir_ / name, std::ios::binary)
        .write(text.data(), static_cast<std::streamsize>(text.size()));
  }
  /// Every entry under the scratch directory, relative, recursively.
  std::set<std::string> listing() const {
    std::set<std::string> names;
    for (const auto& e : std::filesystem::recursive_directory_iterator(dir_))
      names.insert(std::filesystem::relative(e.path(), dir_).string());
    return names;
  }
  std::filesystem::path dir_;
};

/// The built `twip` executable (TWIP_CLI) run as a subprocess.
struct RunResult {
  int exit_code = -1;  ///< -1 when killed by a signal
  int signal = 0;
  std::string out;
  std::string err;
};

/// Seconds a CLI child may live before its alarm (which survives exec) kills it, so a hung
/// CLI ends with its captured stderr instead of hanging the suite. It must stay below the
/// ctest TIMEOUT of the test, or the timeout hits first and the child's stderr is lost:
/// CMake passes that timeout as TWIP_TEST_TIMEOUT (seconds) when it defines it; otherwise
/// the historical 600 s (long enough for the sanitizer build, where the CLI runs several
/// times slower).
#ifdef TWIP_TEST_TIMEOUT
inline constexpr unsigned kCliAlarmSeconds = (TWIP_TEST_TIMEOUT) * 4u / 5u;
#else
inline constexpr unsigned kCliAlarmSeconds = 600;
#endif

/// A CLI child started by spawn_cli: its pid, the read ends of its stdout and stderr pipes
/// (-1 once closed) and what has been read from them so far.
struct CliChild {
  pid_t pid = -1;
  int out_fd = -1;
  int err_fd = -1;
  RunResult result;
};

/// fork + exec of the CLI in `cwd` with stdout and stderr on pipes; read them with
/// pump_cli / finish_cli.
inline CliChild spawn_cli(const std::vector<std::string>& args, const std::filesystem::path& cwd) {
  CliChild c;
  int out_pipe[2], err_pipe[2];
  if (::pipe(out_pipe) != 0) {
    ADD_FAILURE() << "pipe: " << std::strerror(errno);
    return c;
  }
  if (::pipe(err_pipe) != 0) {
    ADD_FAILURE() << "pipe: " << std::strerror(errno);
    ::close(out_pipe[0]);
    ::close(out_pipe[1]);
    return c;
  }
  std::vector<std::string> argv_text{TWIP_CLI};
  argv_text.insert(argv_text.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : argv_text) argv.push_back(a.data());
  argv.push_back(nullptr);

  const pid_t pid = ::fork();
  if (pid == 0) {
    ::dup2(out_pipe[1], STDOUT_FILENO);
    ::dup2(err_pipe[1], STDERR_FILENO);
    ::close(out_pipe[0]);
    ::close(out_pipe[1]);
    ::close(err_pipe[0]);
    ::close(err_pipe[1]);
    if (::chdir(cwd.c_str()) != 0) ::_exit(126);
    ::alarm(kCliAlarmSeconds);  // survives exec: a hung CLI dies of SIGALRM
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  ::close(out_pipe[1]);
  ::close(err_pipe[1]);
  if (pid < 0) {
    ADD_FAILURE() << "fork: " << std::strerror(errno);
    ::close(out_pipe[0]);
    ::close(err_pipe[0]);
    return c;
  }
  c.pid = pid;
  c.out_fd = out_pipe[0];
  c.err_fd = err_pipe[0];
  return c;
}

/// Reads what the child has written to its pipes, waiting at most `timeout_ms` (-1: until
/// something arrives). Returns false once both pipes are closed (the child has exited or
/// closed them), true while it may still write.
inline bool pump_cli(CliChild& c, int timeout_ms) {
  if (c.out_fd < 0 && c.err_fd < 0) return false;
  pollfd fds[2] = {{c.out_fd, POLLIN, 0}, {c.err_fd, POLLIN, 0}};  // poll skips fd -1
  int* owners[2] = {&c.out_fd, &c.err_fd};
  std::string* sinks[2] = {&c.result.out, &c.result.err};
  if (::poll(fds, 2, timeout_ms) < 0) {
    if (errno == EINTR) return true;
    ADD_FAILURE() << "poll: " << std::strerror(errno);
    for (int* fd : owners)
      if (*fd >= 0) {
        ::close(*fd);
        *fd = -1;
      }
    return false;
  }
  char buf[65536];
  for (int i = 0; i < 2; ++i) {
    if (fds[i].fd < 0 || !(fds[i].revents & (POLLIN | POLLHUP | POLLERR))) continue;
    const ssize_t n = ::read(fds[i].fd, buf, sizeof buf);
    if (n > 0) {
      sinks[i]->append(buf, static_cast<size_t>(n));
    } else if (n == 0 || errno != EINTR) {
      ::close(fds[i].fd);
      *owners[i] = -1;
    }
  }
  return c.out_fd >= 0 || c.err_fd >= 0;
}

/// Reads the child's output to the end (poll, so a chatty child cannot deadlock on a full
/// pipe), reaps it and returns its exit status and output.
inline RunResult finish_cli(CliChild& c) {
  while (pump_cli(c, -1)) {
  }
  if (c.pid < 0) return c.result;
  int status = 0;
  while (::waitpid(c.pid, &status, 0) < 0 && errno == EINTR) {
  }
  c.pid = -1;
  if (WIFEXITED(status)) c.result.exit_code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) c.result.signal = WTERMSIG(status);
  EXPECT_NE(c.result.exit_code, 127) << "could not exec " << TWIP_CLI;
  return c.result;
}

/// fork + exec of the CLI in `cwd`, capturing stdout and stderr, until it exits.
inline RunResult run_cli(const std::vector<std::string>& args, const std::filesystem::path& cwd) {
  CliChild c = spawn_cli(args, cwd);
  return finish_cli(c);
}

inline std::string describe(const RunResult& r) {
  std::ostringstream o;
  o << "exit " << r.exit_code << " signal " << r.signal << "\n--- stderr:\n"
    << r.err << "\n--- stdout (first 500 chars):\n"
    << r.out.substr(0, 500);
  return o.str();
}

}  // namespace twip::testing
