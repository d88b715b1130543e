// `twip animate`: validates the command line and runs src/io/animate.py, which checks the
// trajectory files, draws the robot and writes the GIF (temporary name + rename, so a failed
// run never leaves a partial GIF). The script's exit status is forwarded (2 stays 2).
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "args.hpp"
#include "command_flags.hpp"
#include "commands.hpp"
#include "twip/errors.hpp"
#include "twip/format.hpp"
#include "twip/io/script_path.hpp"
#include "twip/input_file.hpp"
#include "twip/io/atomic_file.hpp"
#include "twip/models/robot_params.hpp"

// twip::script_path: animate.py in the source tree or the installed package (as for report.cpp).

namespace fs = std::filesystem;

namespace {

constexpr int kMaxFrames = 5000;
constexpr const char* kPython = "/usr/bin/python3";

/// What the script reads, checked by the one input opener (a FIFO refused, not blocking the
/// script's open()).
constexpr twip::InputFileKind kTrajectoryFile{"trajectory CSV", std::size_t{1} << 31,
                                              "a trajectory has at most 1e6 samples"};
constexpr twip::InputFileKind kParamsFile{"model file", std::size_t{1} << 20,
                                          "a model file is a few dozen lines"};

double positive(const std::string& text, const std::string& flag) {
  const double v = twip::parse_number(text, "command line", flag);
  if (!(std::isfinite(v) && v > 0.0))
    throw twip::input_error("command line", flag, twip::shorten_for_message(text), "must be > 0");
  return v;
}

/// The validated flags of one `twip animate` call.
struct AnimateRequest {
  std::vector<std::string> inputs;
  std::string out, params, labels, fps, speed;
  bool has_labels = false;
  bool quiet = false;  ///< --quiet: the script prints only errors
  int max_frames = 400;
};

/// Checks every flag and path before the script runs (animate.py only reserves its file).
AnimateRequest read_request(int argc, char** argv) {
  using twip::input_error;
  const twip::cli::Args a = twip::cli::parse_command(argc, argv, "animate");
  AnimateRequest r{a.positional, a.get("-o"), a.get("--params"), a.get("--labels"),
                   a.get("--fps", "25"), a.get("--speed", "1"), a.has("--labels")};
  const std::vector<std::string>& inputs = r.inputs;
  const std::string &out = r.out, &params = r.params, &labels = r.labels;
  const std::string max_frames = a.get("--max-frames", "400");
  if (inputs.empty() || inputs.size() > 2)
    throw input_error("command line", "trajectories", std::to_string(inputs.size()) + " given",
                      "give one or two trajectory CSV files");
  if (out.empty()) throw input_error("command line", "-o", "", "the output GIF is required");
  if (fs::path(out).extension() != ".gif")
    throw input_error("command line", "-o", twip::shorten_for_message(out), "the output must end in .gif");
  positive(r.fps, "--fps");
  positive(r.speed, "--speed");
  const double frames = twip::parse_number(max_frames, "command line", "--max-frames");
  if (!(frames >= 2 && frames <= kMaxFrames && std::floor(frames) == frames))
    throw input_error("command line", "--max-frames", twip::shorten_for_message(max_frames),
                      "must be an integer from 2 to " + std::to_string(kMaxFrames));
  if (r.has_labels) {
    size_t count = 1;
    for (char c : labels) count += c == ',';
    if (count != inputs.size())
      throw input_error("command line", "--labels", twip::shorten_for_message(labels),
                        "need " + std::to_string(inputs.size()) +
                            " comma-separated label(s), one per trajectory");
  }
  for (const std::string& in : inputs) twip::check_input_file(in, kTrajectoryFile);
  if (!params.empty()) {
    try {
      twip::check_input_file(params, kParamsFile);
    } catch (const twip::InputError& e) {
      throw twip::InputError(std::string("command line: --params: ") + e.what());
    }
  }
  std::error_code ec;
  // The one output-path check of every writer (animate.py relies on it and only reserves
  // its file): the script writes the regular file it names (a symlink's target).
  r.out = twip::check_output_path(out);
  const fs::path out_dir = fs::absolute(r.out, ec).parent_path();
  if (!fs::is_directory(out_dir, ec))
    throw twip::InputError(out + ": output directory " + out_dir.string() +
                           (fs::exists(out_dir, ec) ? " is not a directory" : " does not exist"));
  r.max_frames = static_cast<int>(frames);
  return r;
}

/// Runs the animation script on the request and forwards its verdict: 2 (bad input, the script
/// printed the message), 1 (internal error), 0 (the GIF exists).
int run_script(const AnimateRequest& r) {
  std::error_code ec;
  const std::string script = twip::script_path("animate.py");
  if (!fs::exists(script, ec))
    throw std::runtime_error("animation script " + script + " not found");
  std::vector<std::string> args{kPython, script, "-o", r.out, "--fps", r.fps, "--speed", r.speed,
                                "--max-frames", std::to_string(r.max_frames)};
  if (!r.params.empty()) args.insert(args.end(), {"--params", r.params});
  if (r.has_labels) args.insert(args.end(), {"--labels", r.labels});
  if (r.quiet) args.emplace_back("--quiet");
  args.emplace_back("--");
  args.insert(args.end(), r.inputs.begin(), r.inputs.end());
  std::vector<char*> cargs;
  cargs.reserve(args.size() + 1);
  for (std::string& a : args) cargs.push_back(a.data());
  cargs.push_back(nullptr);

  std::cout.flush();
  std::cerr.flush();
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
  if (pid == 0) {
    ::execv(kPython, cargs.data());
    std::fprintf(stderr, "twip: internal error: cannot run %s: %s\n", kPython, std::strerror(errno));
    ::_exit(127);
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) throw std::runtime_error(std::string("waitpid: ") + std::strerror(errno));
  }
  // A script ended by a signal (Ctrl-C, SIGTERM, kill) was interrupted, not broken: 128 + n,
  // like the shell and `twip run`; the script removes its temporary GIF itself.
  if (WIFSIGNALED(status)) {
    std::cerr << "twip: the animation script was stopped by signal " << WTERMSIG(status) << "\n";
    return 128 + WTERMSIG(status);
  }
  const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 1;
  if (code == 2) return 2;  // bad input: the script has printed the message
  if (code != 0) {
    std::cerr << "twip: internal error: the animation script failed (exit " << code << ")\n";
    return 1;
  }
  if (!fs::is_regular_file(r.out, ec)) {
    std::cerr << "twip: internal error: the animation script did not write " << r.out << "\n";
    return 1;
  }
  return 0;
}

}  // namespace

namespace twip::cli {

int animate_command(int argc, char** argv, std::ostream& info) {
  AnimateRequest request = read_request(argc, argv);
  request.quiet = !info;  // the --quiet stream (commands.hpp)
  return run_script(request);
}

}  // namespace twip::cli
