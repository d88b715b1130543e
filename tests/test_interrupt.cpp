// SIGINT/SIGTERM during a real `twip run` subprocess: it ends within a second, keeps every
// finished run intact, and `--resume` finishes only the missing runs, byte-identical to an
// uninterrupted run.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "test_support.hpp"
#include "twip/io/table.hpp"

namespace {

namespace fs = std::filesystem;
using twip::testing::slurp;
using twip::testing::describe;
using twip::testing::source_file;

class Interrupt : public twip::testing::ScratchDirTest {
 protected:
  void SetUp() override {
    ScratchDirTest::SetUp();
    // 600 runs of a 1 kHz sampled LQR for 10 s on the reduced model: several seconds of work.
    std::string values = "[";
    for (int i = 0; i < 300; ++i) values += (i ? ", " : "") + std::to_string(0.05 + 0.001 * i);
    write("long.yaml", "name: long\nrobot: " + source_file("models/paper.yaml") +
                           "\nmodels: [reduced]\ncontrollers:\n"
                           "  - {name: lqr, type: lqr, control_dt: 0.001}\n"
                           "  - {name: pp, type: pp, control_dt: 0.001}\n"
                           "scenario: {duration: 10, sample_dt: 0.01}\nsweeps:\n"
                           "  - {param: scenario.x0.pitch, values: " + values + "]}\n");
  }

  /// Starts `twip run long.yaml -o OUT ...` (extra[0..1] = "-o", OUT), sends `signal` `delay`
  /// after the runs started, and returns
  /// (exit status, seconds from the signal to the exit).
  std::pair<int, double> run_and_signal(const std::vector<std::string>& extra, int signal,
                                        std::chrono::milliseconds delay) {
    std::vector<std::string> text{TWIP_CLI, "run", "long.yaml", "--quiet", "--no-report"};
    text.insert(text.end(), extra.begin(), extra.end());
    std::vector<char*> argv;
    for (auto& a : text) argv.push_back(a.data());
    argv.push_back(nullptr);
    const pid_t pid = ::fork();
    if (pid == 0) {
      if (::chdir(dir_.c_str()) != 0) ::_exit(126);
      std::freopen("/dev/null", "w", stderr);
      ::alarm(120);
      ::execv(argv[0], argv.data());
      ::_exit(127);
    }
    // Wait until the study is running (experiment.json is written just before the first run;
    // a sanitizer build starts slowly), then let it run for `delay`.
    const fs::path started = dir_ / extra.at(1) / "experiment.json";
    for (int i = 0; i < 6000 && !fs::exists(started); ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    std::this_thread::sleep_for(delay);
    const auto sent = std::chrono::steady_clock::now();
    ::kill(pid, signal);
    int status = 0;
    ::waitpid(pid, &status, 0);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - sent).count();
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status), seconds};
  }
};

TEST_F(Interrupt, SigintKeepsFinishedRunsAndResumeFinishesByteIdentical) {
  const auto [code, seconds] = run_and_signal({"-o", "cut", "--jobs", "2"}, SIGINT,
                                              std::chrono::milliseconds(1500));
  EXPECT_EQ(code, 130);
  // The spec: within a second. Each run polls the flag at every 1 ms control instant
  // (~1 us of CPU each), so the observed latency is the exit itself.
  EXPECT_LT(seconds, 1.0);
  std::cout << "[  figure  ] SIGINT to exit: " << seconds << " s\n";

  const twip::Table cut = twip::read_csv_file(path("cut/runs.csv"));
  const nlohmann::json marker = nlohmann::json::parse(slurp(path("cut/interrupted.json")));
  EXPECT_EQ(marker["runs_done"].get<size_t>(), cut.rows.size());
  EXPECT_EQ(marker["runs_total"], 600);
  ASSERT_GT(cut.rows.size(), 0u) << "1.5 s should finish some runs";
  ASSERT_LT(cut.rows.size(), 600u) << "the study should still be running at 1.5 s";
  for (const auto& name : listing()) EXPECT_EQ(name.find(".tmp."), std::string::npos) << name;

  const twip::testing::RunResult resumed =
      twip::testing::run_cli({"run", "long.yaml", "-o", "cut", "--resume", "--no-report", "--quiet"}, dir_);
  ASSERT_EQ(resumed.exit_code, 0) << describe(resumed);
  EXPECT_FALSE(fs::exists(path("cut/interrupted.json")));
  const twip::testing::RunResult whole =
      twip::testing::run_cli({"run", "long.yaml", "-o", "whole", "--no-report", "--quiet"}, dir_);
  ASSERT_EQ(whole.exit_code, 0) << describe(whole);
  EXPECT_EQ(slurp(path("cut/runs.csv")), slurp(path("whole/runs.csv")));

  // Every row kept at the interruption is the final row of that run, unchanged.
  const twip::Table final_table = twip::read_csv_file(path("whole/runs.csv"));
  std::set<std::vector<std::string>> final_rows(final_table.rows.begin(), final_table.rows.end());
  for (const auto& row : cut.rows) EXPECT_TRUE(final_rows.count(row));
}

TEST_F(Interrupt, SigtermEndsTheRunTooAndResumeRefusesAnotherExperiment) {
  const auto [code, seconds] = run_and_signal({"-o", "cut", "--jobs", "1"}, SIGTERM,
                                              std::chrono::milliseconds(800));
  EXPECT_EQ(code, 143);
  EXPECT_LT(seconds, 1.0);
  ASSERT_TRUE(fs::exists(path("cut/interrupted.json")));
  const twip::testing::RunResult other = twip::testing::run_cli(
      {"run", "long.yaml", "-o", "cut", "--resume", "--set", "chassis_mass=1.5"}, dir_);
  EXPECT_EQ(other.exit_code, 2) << describe(other);
  EXPECT_NE(other.err.find("another experiment"), std::string::npos) << other.err;
}

}  // namespace
