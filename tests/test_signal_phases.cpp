// Signals after the runs (issue 11 item 8) and the Python scripts' failures (item 11): a
// Ctrl-C (SIGINT to the process group, as a terminal sends it) or SIGTERM during the
// bisections, the figures of `twip run`, the figures of `twip merge` or `twip animate` ends
// the command by that signal (exit 130/143) with nothing half-written, and a --resume or a
// rerun completes; a script that fails prints one line, never a traceback, and leaves no
// temporary file. Each through the built CLI in its own process group.
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <string>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "test_support.hpp"
#include "twip/io/folder_lock.hpp"

namespace {

namespace fs = std::filesystem;
using twip::testing::describe;
using twip::testing::RunResult;
using twip::testing::slurp;
using twip::testing::slurp_existing;
using twip::testing::source_file;

/// The CLI started in a process group of its own (so a group signal reaches it and its
/// scripts, not the test), stdout and stderr to files in `cwd`.
class GroupChild {
 public:
  GroupChild(const std::vector<std::string>& args, const fs::path& cwd,
             const std::function<void()>& before_exec = [] {})
      : cwd_(cwd) {
    std::vector<std::string> text{TWIP_CLI};
    text.insert(text.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& a : text) argv.push_back(a.data());
    argv.push_back(nullptr);
    pid_ = ::fork();
    if (pid_ == 0) {
      ::setpgid(0, 0);
      if (::chdir(cwd.c_str()) != 0 || !std::freopen("child.out", "w", stdout) ||
          !std::freopen("child.err", "w", stderr))
        ::_exit(126);
      before_exec();
      ::alarm(twip::testing::kCliAlarmSeconds);
      ::execv(argv[0], argv.data());
      ::_exit(127);
    }
    ::setpgid(pid_, pid_);  // also here: the signal may be sent before the child ran
  }
  /// Waits (polling every 2 ms, at most `seconds`) for `ready`; false if the child ended first.
  bool wait_for(const std::function<bool()>& ready, double seconds = 60) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (std::chrono::steady_clock::now() < end) {
      if (ready()) return true;
      int status = 0;
      if (::waitpid(pid_, &status, WNOHANG) == pid_) {
        status_ = status;
        return false;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    return false;
  }
  void signal_group(int signal) const { ::kill(-pid_, signal); }
  void signal_process(int signal) const { ::kill(pid_, signal); }
  RunResult finish() {
    if (status_ < 0)
      while (::waitpid(pid_, &status_, 0) < 0 && errno == EINTR) {
      }
    RunResult r;
    if (WIFEXITED(status_)) r.exit_code = WEXITSTATUS(status_);
    if (WIFSIGNALED(status_)) r.signal = WTERMSIG(status_);
    r.out = slurp(cwd_ / "child.out");
    r.err = slurp(cwd_ / "child.err");
    return r;
  }

 private:
  fs::path cwd_;
  pid_t pid_ = -1;
  int status_ = -1;
};

bool any_file(const fs::path& dir, const std::string& fragment) {
  std::error_code ec;
  for (fs::recursive_directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
    if (it->path().filename().string().find(fragment) != std::string::npos) return true;
  return false;
}

/// Waits up to 10 s for no temporary file (a script's cleanup may outlive a killed parent).
bool temporaries_gone(const fs::path& dir) {
  for (int i = 0; i < 1000; ++i) {
    if (!any_file(dir, ".tmp")) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

class SignalPhases : public twip::testing::ScratchDirTest {
 protected:
  void SetUp() override {
    ScratchDirTest::SetUp();
    write("small.yaml", "name: small\nrobot: " + source_file("models/paper.yaml") +
                            "\nmodels: [reduced]\ncontrollers:\n  - {name: lqr, type: lqr}\n"
                            "scenarios:\n  - {name: tilt, x0: {pitch: 0.1}, duration: 1, sample_dt: 0.01}\n"
                            "animations: [{scenario: tilt, controller: lqr, models: [reduced], file: tilt.gif}]\n");
  }
  RunResult run(const std::vector<std::string>& args) { return twip::testing::run_cli(args, dir_); }

  /// `args` in its own group, `signal` to the group once `out/figures.log` exists (the plot
  /// script has been started); expects the exit of that signal and no report.md.
  RunResult signal_in_figures(const std::vector<std::string>& args, const std::string& out, int signal) {
    GroupChild child(args, dir_);
    const bool started = child.wait_for([&] { return fs::exists(path(out + "/figures.log")); });
    child.signal_group(signal);
    const RunResult r = child.finish();
    EXPECT_TRUE(started) << "the figures phase was not reached\n" << describe(r);
    EXPECT_EQ(r.exit_code, 128 + signal) << describe(r);
    EXPECT_NE(r.err.find("interrupted"), std::string::npos) << describe(r);
    EXPECT_FALSE(fs::exists(path(out + "/report.md"))) << "a report without its figures";
    EXPECT_TRUE(temporaries_gone(path(out))) << "a temporary file was left in " << out;
    EXPECT_FALSE(fs::exists(path(out + "/.twip.lock")));
    return r;
  }

  /// `signal` to merge's process alone (a scheduler's, or `kill`) while its plot script runs,
  /// merging the shard folder s1: exit 128 + signal, no report, no lock, no temporaries; a
  /// rerun completes.
  void expect_merge_alone_stopped_by(int signal) {
    GroupChild child({"merge", "s1", "-o", "merged"}, dir_);
    const bool started = child.wait_for([&] { return fs::exists(path("merged/figures.log")); });
    child.signal_process(signal);
    const RunResult r = child.finish();
    ASSERT_TRUE(started) << describe(r);
    EXPECT_EQ(r.exit_code, 128 + signal) << describe(r);
    EXPECT_NE(r.err.find("rerun the merge to finish"), std::string::npos) << describe(r);
    EXPECT_FALSE(fs::exists(path("merged/report.md")));
    EXPECT_FALSE(fs::exists(path("merged/.twip.lock")));
    EXPECT_TRUE(temporaries_gone(path("merged")));
    const RunResult again = run({"merge", "s1", "-o", "merged"});
    ASSERT_EQ(again.exit_code, 0) << describe(again);
    EXPECT_TRUE(fs::exists(path("merged/report.md")));
  }
};

TEST_F(SignalPhases, CtrlCDuringTheFiguresExits130AndResumeWritesTheSameReport) {
  // Before: the killed plot script became "No figures" in report.md, exit 0.
  signal_in_figures({"run", "small.yaml", "-o", "cut", "--quiet"}, "cut", SIGINT);
  const nlohmann::json marker = nlohmann::json::parse(slurp_existing(path("cut/interrupted.json")));
  EXPECT_EQ(marker["phase"], "report");
  EXPECT_EQ(marker["runs_done"], 1);
  const RunResult resumed = run({"run", "small.yaml", "-o", "cut", "--quiet", "--resume"});
  ASSERT_EQ(resumed.exit_code, 0) << describe(resumed);
  ASSERT_EQ(run({"run", "small.yaml", "-o", "whole", "--quiet"}).exit_code, 0);
  EXPECT_EQ(slurp_existing(path("cut/report.md")), slurp_existing(path("whole/report.md")));
  EXPECT_NE(slurp_existing(path("cut/report.md")).find("figures/tilt_lqr.png"), std::string::npos);
  EXPECT_FALSE(fs::exists(path("cut/interrupted.json")));
}

TEST_F(SignalPhases, SigtermDuringTheFiguresExits143) {
  signal_in_figures({"run", "small.yaml", "-o", "cut", "--quiet"}, "cut", SIGTERM);
  ASSERT_EQ(run({"run", "small.yaml", "-o", "cut", "--quiet", "--resume"}).exit_code, 0);
  EXPECT_TRUE(fs::exists(path("cut/report.md")));
}

TEST_F(SignalPhases, CtrlCDuringTheMergesFiguresExits130AndARerunCompletes) {
  ASSERT_EQ(run({"run", "small.yaml", "-o", "s1", "--quiet", "--no-report"}).exit_code, 0);
  signal_in_figures({"merge", "s1", "-o", "merged"}, "merged", SIGINT);
  const RunResult again = run({"merge", "s1", "-o", "merged"});
  ASSERT_EQ(again.exit_code, 0) << describe(again);
  EXPECT_TRUE(fs::exists(path("merged/report.md")));
}

TEST_F(SignalPhases, SigintToTheMergeAloneStopsItsPlotScriptAndExits130) {
  // Before, std::system ignored SIGINT in merge while its plot script ran: the merge went on
  // and wrote its report, exit 0. Now merge stops the script's process group at once.
  ASSERT_EQ(run({"run", "small.yaml", "-o", "s1", "--quiet", "--no-report"}).exit_code, 0);
  expect_merge_alone_stopped_by(SIGINT);
}

TEST_F(SignalPhases, SigtermToTheMergeAloneEndsItWith143AndARerunCompletes) {
  // Before, merge had no SIGTERM handler and died at once, leaving its lock file.
  ASSERT_EQ(run({"run", "small.yaml", "-o", "s1", "--quiet", "--no-report"}).exit_code, 0);
  expect_merge_alone_stopped_by(SIGTERM);
}

TEST_F(SignalPhases, CtrlCDuringTheBisectionsKeepsTheRunsAndResumeFinishesByteIdentical) {
  // 60 groups, each a bisection of about 8 runs of 3 s at a 1 kHz control rate: seconds of
  // work after bisection.csv's temporary file appears (the start of the phase).
  std::string values = "[";
  for (int i = 0; i < 60; ++i) values += (i ? ", " : "") + std::to_string(0.01 * i);
  write("b.yaml", "name: b\nrobot: " + source_file("models/paper.yaml") +
                      "\nmodels: [reduced]\ncontrollers: [{name: lqr, type: lqr, control_dt: 0.001}]\n"
                      "scenario: {x0: {pitch: 0.1}, duration: 3, sample_dt: 0.05,"
                      " disturbances: [{type: impulse, t: 0.1, impulse: 0.1, height: 0.07}]}\n"
                      "sweeps: [{param: payload.mass, values: " + values + "]}]\n"
                      "bisection: {param: \"scenario.disturbances[0].impulse\", low: 0, high: 20, tolerance: 0.01}\n");
  GroupChild child({"run", "b.yaml", "-o", "cut", "--quiet", "--no-report", "--jobs", "2"}, dir_);
  const bool started = child.wait_for([&] { return any_file(path("cut"), "bisection.csv.tmp."); });
  child.signal_group(SIGINT);
  const RunResult r = child.finish();
  ASSERT_TRUE(started) << describe(r);
  EXPECT_EQ(r.exit_code, 130) << describe(r);
  const nlohmann::json marker = nlohmann::json::parse(slurp_existing(path("cut/interrupted.json")));
  EXPECT_EQ(marker["phase"], "bisections");
  EXPECT_LT(marker["runs_done"].get<int>(), 60) << "the bisections ran to the end despite the signal";
  EXPECT_TRUE(temporaries_gone(path("cut")));
  ASSERT_EQ(run({"run", "b.yaml", "-o", "cut", "--quiet", "--no-report", "--resume"}).exit_code, 0);
  ASSERT_EQ(run({"run", "b.yaml", "-o", "whole", "--quiet", "--no-report"}).exit_code, 0);
  EXPECT_EQ(slurp_existing(path("cut/runs.csv")), slurp_existing(path("whole/runs.csv")));
  EXPECT_EQ(slurp_existing(path("cut/bisection.csv")), slurp_existing(path("whole/bisection.csv")));
}

TEST_F(SignalPhases, CtrlCDuringAnimateEndsByTheSignalAndRemovesTheTemporaryGif) {
  ASSERT_EQ(run({"simulate", "--model", "reduced", "--controller", "lqr", "--x0", "pitch=0.2",
                 "--duration", "20", "-o", "t.csv"}).exit_code, 0);
  GroupChild child({"animate", "t.csv", "-o", "t.gif", "--max-frames", "5000", "--fps", "250"}, dir_);
  const bool started = child.wait_for([&] { return any_file(dir_, ".t.gif.tmp-"); });
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // frames being drawn
  child.signal_group(SIGINT);
  const RunResult r = child.finish();
  ASSERT_TRUE(started) << describe(r);
  EXPECT_TRUE(r.signal == SIGINT || r.exit_code == 130) << describe(r);
  EXPECT_TRUE(temporaries_gone(dir_)) << "the temporary GIF was left";
  EXPECT_FALSE(fs::exists(path("t.gif")));
  EXPECT_EQ(r.err.find("Traceback"), std::string::npos) << r.err;
}

TEST_F(SignalPhases, AStaleTemporaryGifOfADeadAnimationIsRemoved) {
  ASSERT_EQ(run({"simulate", "--model", "reduced", "--controller", "lqr", "--x0", "pitch=0.2",
                 "--duration", "0.5", "-o", "t.csv"}).exit_code, 0);
  const pid_t dead = ::fork();
  if (dead == 0) ::_exit(0);
  ::waitpid(dead, nullptr, 0);
  const std::string stale = ".t.gif.tmp-" + std::to_string(dead) + ".gif";
  const std::string live = ".t.gif.tmp-" + std::to_string(::getpid()) + ".gif";
  write(stale, "partial");
  write(live, "partial");
  const RunResult r = run({"animate", "t.csv", "-o", "t.gif"});
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  EXPECT_FALSE(fs::exists(path(stale)));
  EXPECT_TRUE(fs::exists(path(live))) << "a live process's file is kept";
}

TEST_F(SignalPhases, AnAbsurdSpeedIsRefusedNamingSpeedWithoutATraceback) {
  // Before: struct.error (the GIF delay overflowed its 16 bits), a traceback, exit 1.
  ASSERT_EQ(run({"simulate", "--model", "reduced", "--controller", "lqr", "--x0", "pitch=0.2",
                 "--duration", "0.5", "-o", "t.csv"}).exit_code, 0);
  for (const char* speed : {"1e-300", "1e-310", "1e-6"}) {
    const RunResult r = run({"animate", "t.csv", "-o", "t.gif", "--speed", speed});
    EXPECT_EQ(r.exit_code, 2) << describe(r);
    EXPECT_NE(r.err.find("command line: --speed: "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("a GIF frame lasts at most 655.35 s"), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("Traceback"), std::string::npos) << r.err;
    EXPECT_FALSE(any_file(dir_, ".gif")) << speed;
  }
  // 0.5 s at speed 0.001 on 2..5000 frames: 500 s / 499 frames, about 1 s each: accepted.
  EXPECT_EQ(run({"animate", "t.csv", "-o", "t.gif", "--speed", "0.001", "--max-frames", "20"}).exit_code, 0);
}

/// Limits the files the child may write to `bytes` and ignores SIGXFSZ, so a write past the
/// limit fails with EFBIG: the stand-in for a full disk (ENOSPC) that needs no mount.
std::function<void()> file_size_limit(rlim_t bytes) {
  return [bytes] {
    const rlimit limit{bytes, bytes};
    ::setrlimit(RLIMIT_FSIZE, &limit);
    ::signal(SIGXFSZ, SIG_IGN);
  };
}

TEST_F(SignalPhases, AFullDiskIsOneLineAndExitTwoFromAnimate) {
  ASSERT_EQ(run({"simulate", "--model", "reduced", "--controller", "lqr", "--x0", "pitch=0.2",
                 "--duration", "2", "-o", "t.csv"}).exit_code, 0);
  GroupChild child({"animate", "t.csv", "-o", "t.gif"}, dir_, file_size_limit(4096));
  const RunResult r = child.finish();
  EXPECT_EQ(r.exit_code, 2) << describe(r);
  EXPECT_NE(r.err.find("twip: error: t.gif: cannot write: File too large"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(any_file(dir_, ".gif")) << "the temporary GIF was left";
}

TEST_F(SignalPhases, AFullDiskDuringTheRunsLeavesOnlyCompleteFilesAndResumeCompletes) {
  // A per-file limit of 16 KiB (EFBIG, as ENOSPC would) lets experiment.json and
  // linearizations.json through and stops the first trajectory (~200 rows, ~30 KB). The
  // folder is then a resumable partial study: no runs.csv or report claims completeness,
  // no temporary is left, and --resume writes what an uninterrupted run writes.
  write("two.yaml", "name: two\nrobot: " + source_file("models/paper.yaml") +
                        "\nmodels: [reduced]\ncontrollers:\n  - {name: lqr, type: lqr}\n"
                        "  - {name: pp, type: pp}\nscenarios:\n"
                        "  - {name: tilt, x0: {pitch: 0.1}, duration: 2, sample_dt: 0.01}\n");
  GroupChild child({"run", "two.yaml", "-o", "cut", "--quiet", "--no-report"}, dir_,
                   file_size_limit(16384));
  const RunResult r = child.finish();
  EXPECT_EQ(r.exit_code, 2) << describe(r);
  EXPECT_NE(r.err.find("twip: error: cut/trajectories/"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("File too large"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::exists(path("cut/experiment.json")));
  EXPECT_FALSE(fs::exists(path("cut/runs.csv")));
  EXPECT_FALSE(any_file(path("cut"), ".tmp")) << "a temporary file was left";
  const RunResult resumed = run({"run", "two.yaml", "-o", "cut", "--quiet", "--no-report", "--resume"});
  ASSERT_EQ(resumed.exit_code, 0) << describe(resumed);
  ASSERT_EQ(run({"run", "two.yaml", "-o", "whole", "--quiet", "--no-report"}).exit_code, 0);
  EXPECT_EQ(slurp_existing(path("cut/runs.csv")), slurp_existing(path("whole/runs.csv")));
}

TEST_F(SignalPhases, AFullDiskMakesThePlotScriptFailInOneLine) {
  ASSERT_EQ(run({"run", "small.yaml", "-o", "out", "--quiet", "--no-report"}).exit_code, 0);
  // The tables are written; the limit now stops the first PNG (tens of kB).
  GroupChild child({"merge", "out", "-o", "out"}, dir_, file_size_limit(8192));
  const RunResult r = child.finish();
  EXPECT_EQ(r.exit_code, 0) << "figures are optional output\n" << describe(r);
  const std::string log = slurp_existing(path("out/figures.log"));
  EXPECT_EQ(log.find("Traceback"), std::string::npos) << log;
  EXPECT_EQ(log.rfind("twip: error: ", 0), 0u) << log;
  EXPECT_NE(log.find("File too large"), std::string::npos) << log;
  EXPECT_EQ(std::count(log.begin(), log.end(), '\n'), 1) << log;
  EXPECT_FALSE(any_file(path("out"), ".tmp")) << "a temporary PNG was left";
}

}  // namespace
