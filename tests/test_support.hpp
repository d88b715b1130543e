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

/// The project's default LQR (Bryson weights of ControllerSpec) designed on `lin`.
inline GainMatrix default_lqr_gain(const LinearModel& lin) {
  ControllerSpec spec;
  spec.type = "lqr";
  return design_gain(spec, lin, "test");
}

/// A fresh temporary directory `dir_` for each test, removed with everything in it afterwards.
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
  void write(const std::string& name, const std::string& text) const {
    std::ofstream(dir_ / name) << text;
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

/// fork + exec of the CLI in `cwd`, capturing stdout and stderr through pipes (poll, so a
/// chatty child cannot deadlock on a full pipe). A 600 s alarm kills a hung child
/// (long enough for the sanitizer build, where the CLI runs several times slower).
inline RunResult run_cli(const std::vector<std::string>& args, const std::filesystem::path& cwd) {
  int out_pipe[2], err_pipe[2];
  if (::pipe(out_pipe) != 0 || ::pipe(err_pipe) != 0) {
    ADD_FAILURE() << "pipe: " << std::strerror(errno);
    return {};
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
    ::alarm(600);  // survives exec: a hung CLI dies of SIGALRM instead of hanging the suite
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  ::close(out_pipe[1]);
  ::close(err_pipe[1]);
  RunResult r;
  pollfd fds[2] = {{out_pipe[0], POLLIN, 0}, {err_pipe[0], POLLIN, 0}};
  std::string* sinks[2] = {&r.out, &r.err};
  int open_count = 2;
  char buf[65536];
  while (open_count > 0) {
    if (::poll(fds, 2, -1) < 0) {
      if (errno == EINTR) continue;
      break;
    }
    for (int i = 0; i < 2; ++i) {
      if (fds[i].fd < 0 || !(fds[i].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      const ssize_t n = ::read(fds[i].fd, buf, sizeof buf);
      if (n > 0) {
        sinks[i]->append(buf, static_cast<size_t>(n));
      } else if (n == 0 || errno != EINTR) {
        ::close(fds[i].fd);
        fds[i].fd = -1;
        --open_count;
      }
    }
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFEXITED(status)) r.exit_code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) r.signal = WTERMSIG(status);
  EXPECT_NE(r.exit_code, 127) << "could not exec " << TWIP_CLI;
  return r;
}

inline std::string describe(const RunResult& r) {
  std::ostringstream o;
  o << "exit " << r.exit_code << " signal " << r.signal << "\n--- stderr:\n"
    << r.err << "\n--- stdout (first 500 chars):\n"
    << r.out.substr(0, 500);
  return o.str();
}

}  // namespace twip::testing
