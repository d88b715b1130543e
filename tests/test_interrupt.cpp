// SIGINT/SIGTERM during a real `twip run` subprocess: it stops before the study ends, keeps
// every finished run intact, and `--resume` finishes only the missing runs, byte-identical to an
// uninterrupted run.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "test_support.hpp"
#include "twip/io/table.hpp"

namespace {

namespace fs = std::filesystem;
using twip::testing::RunResult;
using twip::testing::slurp;
using twip::testing::slurp_existing;
using twip::testing::describe;
using twip::testing::source_file;

class Interrupt : public twip::testing::ScratchDirTest {
 protected:
  static constexpr int kRuns = 1200;  ///< 2 controllers x 600 pitch values

  void SetUp() override {
    ScratchDirTest::SetUp();
    // kRuns runs of a 1 kHz sampled controller for 4 s on the reduced model: seconds of
    // work, and ~430 kB of runs.csv, so the first flush of the 64 KiB stream buffer (the
    // start signal of run_and_signal) comes about 15% into the study.
    std::string values = "[";
    for (int i = 0; i < kRuns / 2; ++i)
      values += (i ? ", " : "") + std::to_string(0.05 + 0.0005 * i);
    write("long.yaml", "name: long\nrobot: " + source_file("models/paper.yaml") +
                           "\nmodels: [reduced]\ncontrollers:\n"
                           "  - {name: lqr, type: lqr, control_dt: 0.001}\n"
                           "  - {name: pp, type: pp, control_dt: 0.001}\n"
                           "scenario: {duration: 4, sample_dt: 0.01}\nsweeps:\n"
                           "  - {param: scenario.x0.pitch, values: " + values + "]}\n");
  }

  /// What run_and_signal observed.
  struct Stopped {
    RunResult result;          ///< exit status and the child's captured stdout and stderr
    size_t rows_at_signal = 0;  ///< complete data rows visible in the streamed runs.csv
    double seconds = 0;        ///< from the signal to the exit (reported, not asserted)
  };

  /// Complete data rows in the temporary runs.csv that the runner streams into
  /// (AtomicFile: OUT/runs.csv.tmp.<pid>.<n>, renamed to runs.csv at the end): the lines
  /// after the header that end in "\n". The stream is buffered, so this lags the rows
  /// written, never leads them.
  size_t streamed_rows(const fs::path& out) const {
    std::error_code ec;
    size_t rows = 0;
    for (fs::directory_iterator it(out, ec), end; !ec && it != end; it.increment(ec)) {
      if (it->path().filename().string().rfind("runs.csv.tmp.", 0) != 0) continue;
      const std::string text = slurp(it->path());  // "" if renamed meanwhile
      const auto lines = static_cast<size_t>(std::count(text.begin(), text.end(), '\n'));
      rows = std::max(rows, lines > 0 ? lines - 1 : 0);
    }
    return rows;
  }

  /// Starts `twip run long.yaml -o OUT ...` (extra[0..1] = "-o", OUT) and sends `signal` as
  /// soon as a finished run is visible in the streamed runs.csv: an event, not a delay, so
  /// the signal lands at the same point of the study on a fast or a slow machine (the first
  /// flush of the stream, about 15% into the runs). The wait ends without a start
  /// when the child exits (its pipes close) or its alarm kills it.
  Stopped run_and_signal(const std::vector<std::string>& extra, int signal) {
    std::vector<std::string> args{"run", "long.yaml", "--quiet", "--no-report"};
    args.insert(args.end(), extra.begin(), extra.end());
    const fs::path out = dir_ / extra.at(1);
    twip::testing::CliChild child = twip::testing::spawn_cli(args, dir_);
    Stopped s;
    while (s.rows_at_signal == 0 && twip::testing::pump_cli(child, 5))
      s.rows_at_signal = streamed_rows(out);
    const auto sent = std::chrono::steady_clock::now();
    if (child.pid > 0) ::kill(child.pid, signal);
    s.result = twip::testing::finish_cli(child);
    s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - sent).count();
    std::cout << "[  elapsed ] signal " << signal << " at " << s.rows_at_signal
              << " streamed rows, to exit: " << s.seconds << " s\n";
    RecordProperty("signal_to_exit_s", std::to_string(s.seconds));
    RecordProperty("rows_at_signal", static_cast<int>(s.rows_at_signal));
    return s;
  }
};

TEST_F(Interrupt, SigintKeepsFinishedRunsAndResumeFinishesByteIdentical) {
  const Stopped s = run_and_signal({"-o", "cut", "--jobs", "2"}, SIGINT);
  ASSERT_GT(s.rows_at_signal, 0u) << "no finished run was seen before the child ended\n"
                                  << describe(s.result);
  EXPECT_EQ(s.result.exit_code, 130) << describe(s.result);
  // The spec says within a second; each run polls the stop flag at every 1 ms control
  // instant, so the exit is prompt. The latency is printed above, not asserted (speed
  // belongs in the benchmarks); a child that ignored the signal would run to the end
  // (caught below: fewer than kRuns rows) or hang (its alarm, the ctest timeout).

  const twip::Table cut = twip::read_csv_file(path("cut/runs.csv"));
  const nlohmann::json marker = nlohmann::json::parse(slurp_existing(path("cut/interrupted.json")));
  EXPECT_EQ(marker["runs_done"].get<size_t>(), cut.rows.size());
  EXPECT_EQ(marker["runs_total"], kRuns);
  // Every run seen finished at the signal is kept; the signal came about 15% into the
  // study, so it must still have been running.
  ASSERT_GE(cut.rows.size(), s.rows_at_signal) << "finished runs were lost";
  ASSERT_LT(cut.rows.size(), static_cast<size_t>(kRuns))
      << "the study ran to the end despite the signal";
  for (const auto& name : listing()) EXPECT_EQ(name.find(".tmp."), std::string::npos) << name;

  const twip::testing::RunResult resumed =
      twip::testing::run_cli({"run", "long.yaml", "-o", "cut", "--resume", "--no-report", "--quiet"}, dir_);
  ASSERT_EQ(resumed.exit_code, 0) << describe(resumed);
  EXPECT_FALSE(fs::exists(path("cut/interrupted.json")));
  const twip::testing::RunResult whole =
      twip::testing::run_cli({"run", "long.yaml", "-o", "whole", "--no-report", "--quiet"}, dir_);
  ASSERT_EQ(whole.exit_code, 0) << describe(whole);
  EXPECT_EQ(slurp_existing(path("cut/runs.csv")), slurp_existing(path("whole/runs.csv")));

  // Every row kept at the interruption is the final row of that run, unchanged.
  const twip::Table final_table = twip::read_csv_file(path("whole/runs.csv"));
  ASSERT_EQ(final_table.rows.size(), static_cast<size_t>(kRuns));
  std::set<std::vector<std::string>> final_rows(final_table.rows.begin(), final_table.rows.end());
  for (const auto& row : cut.rows) EXPECT_TRUE(final_rows.count(row));
}

TEST_F(Interrupt, SigtermEndsTheRunTooAndResumeRefusesAnotherExperiment) {
  const Stopped s = run_and_signal({"-o", "cut", "--jobs", "1"}, SIGTERM);
  ASSERT_GT(s.rows_at_signal, 0u) << "no finished run was seen before the child ended\n"
                                  << describe(s.result);
  EXPECT_EQ(s.result.exit_code, 143) << describe(s.result);
  ASSERT_TRUE(fs::exists(path("cut/interrupted.json")));
  const twip::testing::RunResult other = twip::testing::run_cli(
      {"run", "long.yaml", "-o", "cut", "--resume", "--set", "chassis_mass=1.5"}, dir_);
  EXPECT_EQ(other.exit_code, 2) << describe(other);
  EXPECT_NE(other.err.find("another experiment"), std::string::npos) << other.err;
}

}  // namespace
