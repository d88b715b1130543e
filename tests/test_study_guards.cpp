// Guards of a study's output folder (issue 11 items 7, 9, 10, 13 and the stale temporaries):
// trajectory names that would collide and names over the file system's limit are refused
// before anything is written; one writer per folder (.twip.lock); temporaries of a killed
// writer are removed by the next one; merge and --resume refuse damaged rows naming file,
// row and column. Each through the built CLI, as a subprocess.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "test_support.hpp"
#include "twip/errors.hpp"
#include "twip/io/folder_lock.hpp"
#include "twip/io/table.hpp"

namespace {

namespace fs = std::filesystem;
using twip::testing::describe;
using twip::testing::RunResult;
using twip::testing::source_file;

/// Two controllers on the reduced model, 0.5 s: a study of a fraction of a second.
std::string study(const std::string& name, const std::string& scenarios, const std::string& controllers) {
  return "name: " + name + "\nrobot: " + source_file("models/paper.yaml") +
         "\nmodels: [reduced]\ncontrollers:\n" + controllers + "scenarios:\n" + scenarios;
}
const std::string kControllers = "  - {name: lqr, type: lqr}\n  - {name: pp, type: pp}\n";
const std::string kScenario = "  - {name: tilt, x0: {pitch: 0.1}, duration: 0.5, sample_dt: 0.01}\n";

/// The pid of a process that has exited (forked and reaped): nobody's pid, barring reuse.
pid_t dead_pid() {
  const pid_t pid = ::fork();
  if (pid == 0) ::_exit(0);
  int status = 0;
  ::waitpid(pid, &status, 0);
  return pid;
}

class StudyGuards : public twip::testing::ScratchDirTest {
 protected:
  RunResult run(const std::vector<std::string>& args) { return twip::testing::run_cli(args, dir_); }
  void expect_refused(const RunResult& r, const std::vector<std::string>& fragments) {
    EXPECT_EQ(r.exit_code, 2) << describe(r);
    for (const std::string& f : fragments)
      EXPECT_NE(r.err.find(f), std::string::npos) << "stderr lacks \"" << f << "\"\n" << describe(r);
    const std::string error = r.err.substr(std::min(r.err.find("twip: error: "), r.err.size()));
    EXPECT_EQ(error.find('\n'), error.size() - 1) << "one error line, last, expected\n" << r.err;
  }
};

TEST_F(StudyGuards, CollidingTrajectoryNamesAreRefusedNamingBothRunsBeforeAnyOutput) {
  // Scenario `a` x controller `reduced_c` and scenario `a_reduced` x controller `c` both
  // joined to trajectories/a_reduced_reduced_c.csv: before, run 1's file was overwritten by
  // run 2's, exit 0.
  write("clash.yaml", study("clash",
                            "  - {name: a, x0: {pitch: 0.1}, duration: 0.2}\n"
                            "  - {name: a_reduced, x0: {pitch: 0.05}, duration: 0.2}\n",
                            "  - {name: c, type: lqr}\n  - {name: reduced_c, type: pp}\n"));
  const RunResult r = run({"run", "clash.yaml", "-o", "out", "--quiet"});
  expect_refused(r, {"clash.yaml: trajectories: trajectories/a_reduced_reduced_c.csv: ",
                     "run 1 (scenario a, model reduced, controller reduced_c) and run 2 (scenario "
                     "a_reduced, model reduced, controller c) would write one file"});
  EXPECT_FALSE(fs::exists(path("out"))) << "nothing is written for a refused study";
}

TEST_F(StudyGuards, AThreeHundredCharacterNameIsRefusedBeforeAnythingIsWritten) {
  // The default -o results/<name>: before, ENAMETOOLONG at the first trajectory write after
  // experiment.json, linearizations.json and trajectories/ had been written.
  const std::string name(300, 'n');
  write("long.yaml", study(name, kScenario, kControllers));
  const RunResult r = run({"run", "long.yaml", "--quiet"});
  expect_refused(r, {"command line: -o: " + name.substr(0, 10), "a file name of 300 characters; "
                     "this file system allows 232 (NAME_MAX 255 less the temporary file's suffix)"});
  EXPECT_LT(r.err.size(), 700u) << "the name is shortened in the message";
  EXPECT_FALSE(fs::exists(path("results")));
}

TEST_F(StudyGuards, ALongScenarioNameIsRefusedForItsTrajectoryFile) {
  // 230 + "_reduced_lqr.csv" = 246 characters: a legal name for the scenario, a trajectory
  // file name with no room for ".tmp.<pid>.<n>".
  const std::string scenario(230, 's');
  write("s.yaml", study("s", "  - {name: " + scenario + ", x0: {pitch: 0.1}, duration: 0.2}\n" + kScenario,
                        kControllers));
  const RunResult r = run({"run", "s.yaml", "-o", "out", "--quiet"});
  expect_refused(r, {"s.yaml: trajectories: ", "a file name of 246 characters"});
  EXPECT_FALSE(fs::exists(path("out")));
}

TEST_F(StudyGuards, ASecondWriterIsRefusedWithTheHoldersPid) {
  write("ok.yaml", study("ok", kScenario, kControllers));
  ASSERT_EQ(run({"run", "ok.yaml", "-o", "s1", "--quiet", "--no-report"}).exit_code, 0);
  const std::string holder = std::to_string(::getpid());
  {
    const twip::FolderLock lock(path("out").string());
    EXPECT_EQ(twip::testing::slurp_existing(path("out/.twip.lock")), holder + "\n");
    // The lock is per open file: a second lock in this process is refused like another's.
    twip::testing::expect_input_error([&] { twip::FolderLock again(path("out").string()); },
                                      {"out: lock: .twip.lock: held by process " + holder});
    expect_refused(run({"run", "ok.yaml", "-o", "out", "--quiet"}),
                   {"out: lock: .twip.lock: held by process " + holder + " (another twip run, "
                    "--resume or merge is writing this folder"});
    expect_refused(run({"run", "ok.yaml", "-o", "out", "--quiet", "--resume"}), {"held by process " + holder});
    expect_refused(run({"merge", "s1", "-o", "out"}), {"out: lock: .twip.lock: held by process " + holder});
    EXPECT_EQ(listing().count("out/runs.csv"), 0u) << "the refused writers wrote nothing";
  }
  EXPECT_FALSE(fs::exists(path("out/.twip.lock"))) << "released locks leave no file";
  const RunResult r = run({"run", "ok.yaml", "-o", "out", "--quiet", "--no-report"});
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  EXPECT_FALSE(fs::exists(path("out/.twip.lock"))) << "a finished folder holds only results";
  ASSERT_EQ(run({"merge", "s1", "-o", "merged"}).exit_code, 0);
  EXPECT_FALSE(fs::exists(path("merged/.twip.lock")));
}

TEST(TemporaryFileNames, ThePidIsReadOnlyFromTheTwoTemporaryPatterns) {
  EXPECT_EQ(twip::temporary_file_pid("runs.csv.tmp.4242.17"), 4242);
  EXPECT_EQ(twip::temporary_file_pid(".turn.gif.tmp-99.gif"), 99);
  EXPECT_EQ(twip::temporary_file_pid("tilt.png.tmp.7.0"), 7);
  for (const char* name : {"runs.csv", "a.tmp.x.1", "a.tmp.12", "a.tmp.12.", ".gif.tmp-.gif",
                           "x.gif.tmp-12a.gif", "reduced_lqr.csv", "a.tmp.1.2.csv"})
    EXPECT_EQ(twip::temporary_file_pid(name), -1) << name;
}

TEST_F(StudyGuards, TemporariesOfADeadWriterAreRemovedByTheNextRunAndResume) {
  // What a SIGKILL (or a second Ctrl-C) leaves: before, they stayed for good.
  write("ok.yaml", study("ok", kScenario, kControllers));
  const std::string dead = std::to_string(dead_pid()), live = std::to_string(::getpid());
  fs::create_directories(path("out/trajectories"));
  fs::create_directories(path("out/figures"));
  for (const std::string& name : {"out/runs.csv.tmp." + dead + ".2", "out/trajectories/tilt_reduced_lqr.csv.tmp." +
                                  dead + ".0", "out/figures/tilt_lqr.png.tmp." + dead + ".0",
                                  "out/.turn.gif.tmp-" + dead + ".gif", "out/runs.csv.tmp." + live + ".5"})
    write(name, "partial");
  write("out/.twip.lock", dead + "\n");  // its flock died with it: the file alone locks nothing
  const RunResult r = run({"run", "ok.yaml", "-o", "out", "--quiet", "--no-report"});
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  EXPECT_FALSE(fs::exists(path("out/.twip.lock")));
  for (const std::string& name : listing()) {
    if (name.find(live) != std::string::npos) continue;
    EXPECT_EQ(twip::temporary_file_pid(fs::path(name).filename().string()), -1) << name << " was left";
  }
  EXPECT_TRUE(fs::exists(path("out/runs.csv.tmp." + live + ".5"))) << "a live process's file is kept";
  write("out/bisection.csv.tmp." + dead + ".1", "partial");
  ASSERT_EQ(run({"run", "ok.yaml", "-o", "out", "--quiet", "--no-report", "--resume"}).exit_code, 0);
  EXPECT_FALSE(fs::exists(path("out/bisection.csv.tmp." + dead + ".1")));
}

/// The file names in `dir` (sorted).
std::vector<std::string> names_in(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& f : fs::directory_iterator(dir)) names.push_back(f.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

TEST_F(StudyGuards, MergeCopiesOnlyTheTrajectoriesItsRowsNameAndRefusesAMissingOne) {
  // Before, merge copied every file in a shard's trajectories/, a dead writer's temporaries
  // and strays included, and did not notice a trajectory that runs.csv names but is gone.
  write("ok.yaml", study("ok", kScenario, kControllers));
  ASSERT_EQ(run({"run", "ok.yaml", "-o", "s1", "--quiet", "--no-report"}).exit_code, 0);
  // Each trajectory CSV comes with its sidecar CSV.json (twip/io/results.hpp).
  const std::vector<std::string> files = names_in(path("s1/trajectories"));
  std::vector<std::string> results;
  for (const std::string& name : files)
    if (name.size() > 4 && name.compare(name.size() - 4, 4, ".csv") == 0) results.push_back(name);
  ASSERT_EQ(results.size(), 2u);
  ASSERT_EQ(files.size(), 4u);
  write("s1/trajectories/" + results[0] + ".tmp." + std::to_string(dead_pid()) + ".0", "partial");
  write("s1/trajectories/notes.csv", "not a result");
  const RunResult merged = run({"merge", "s1", "-o", "m"});
  ASSERT_EQ(merged.exit_code, 0) << describe(merged);
  EXPECT_EQ(names_in(path("m/trajectories")), files);
  fs::remove(path("s1/trajectories/" + results[1]));
  expect_refused(run({"merge", "s1", "-o", "m2"}),
                 {"s1/runs.csv: trajectory: trajectories/" + results[1],
                  "names this file but the shard has none"});
  EXPECT_FALSE(fs::exists(path("m2/runs.csv")));
}

/// The table `file` with row `row` (1-based data row), column `column` set to `text`.
void damage(const fs::path& file, int row, const std::string& column, const std::string& text) {
  twip::Table t = twip::read_csv_file(file.string());
  t.rows.at(static_cast<size_t>(row - 1)).at(static_cast<size_t>(t.column(column))) = text;
  std::ofstream(file, std::ios::binary) << twip::to_csv(t);
}

TEST_F(StudyGuards, MergeAndResumeRefuseDamagedRowsNamingFileRowAndColumn) {
  // Before, merge copied a nan metric, an unknown status and a cut last row with exit 0.
  write("ok.yaml", study("ok", kScenario, kControllers));
  struct Damage {
    std::string column, text, message;
  };
  for (const Damage& d : {Damage{"max_abs_pitch_rad", "nan", "s1/runs.csv: row 2, max_abs_pitch_rad: nan: expected a finite number"},
                          Damage{"status", "exploded", "s1/runs.csv: row 2, status: exploded: expected ok, fell"}}) {
    ASSERT_EQ(run({"run", "ok.yaml", "-o", "s1", "--quiet", "--no-report"}).exit_code, 0);
    damage(path("s1/runs.csv"), 2, d.column, d.text);
    expect_refused(run({"merge", "s1", "-o", "merged"}), {d.message});
    EXPECT_FALSE(fs::exists(path("merged/runs.csv"))) << d.text;
    expect_refused(run({"run", "ok.yaml", "-o", "s1", "--quiet", "--no-report", "--resume"}), {d.message});
  }
  ASSERT_EQ(run({"run", "ok.yaml", "-o", "s1", "--quiet", "--no-report"}).exit_code, 0);
  std::string text = twip::testing::slurp_existing(path("s1/runs.csv"));
  text = text.substr(0, text.size() - 6) + "\n";  // cut inside the last row's trajectory cell
  write("s1/runs.csv", text);
  const std::string cut = "s1/runs.csv: row 2, trajectory: trajectories/reduced_p:";
  expect_refused(run({"merge", "s1", "-o", "merged"}), {cut, "expected empty or trajectories/<name>.csv"});
  expect_refused(run({"run", "ok.yaml", "-o", "s1", "--quiet", "--no-report", "--resume"}), {cut});
}

}  // namespace
