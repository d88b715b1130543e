// Faults outside the physics of a run: an output file that cannot be written while the worker
// threads run, and a study the runner could only refuse after every run. Each ends with a
// message naming the file and value, exit 2, and no temporary file left behind.
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "test_support.hpp"

namespace fs = std::filesystem;

namespace {

using twip::testing::describe;
using twip::testing::run_cli;
using twip::testing::RunResult;
using twip::testing::source_file;

class ExperimentFaults : public twip::testing::ScratchDirTest {
 protected:
  void write_study(const std::string& extra) {
    write("study.yaml", "name: study\nrobot: " + source_file("models/paper.yaml") +
                            "\nmodels: [reduced]\nscenario: {x0: {pitch: 0.1}, duration: 1}\n"
                            "controllers:\n  - {name: pp, type: pp}\n  - {name: lqr, type: lqr}\n" +
                            extra);
  }
  /// Entries whose name marks a temporary file (AtomicFile: "<name>.tmp.<pid>.<n>").
  std::vector<std::string> temporaries() const {
    std::vector<std::string> found;
    for (const std::string& name : listing())
      if (name.find(".tmp.") != std::string::npos) found.push_back(name);
    return found;
  }
};

TEST_F(ExperimentFaults, ATrajectoryThatCannotBeWrittenEndsTheStudyCleanly) {
  // A directory where the second run's trajectory goes: the rename onto it fails inside a
  // worker thread. Before the fix the exception left the std::thread: std::terminate, exit
  // 134, no message, runs.csv.tmp.* left behind.
  write_study("");
  fs::create_directories(path("out/trajectories/reduced_lqr.csv"));
  const RunResult r = run_cli({"run", "study.yaml", "-o", "out", "--quiet", "--jobs", "2"}, dir_);
  EXPECT_EQ(r.exit_code, 2) << describe(r);
  EXPECT_NE(r.err.find("out/trajectories/reduced_lqr.csv"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("cannot write"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("terminate"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(path("out/runs.csv"))) << "no result table for an incomplete study";
  EXPECT_TRUE(temporaries().empty()) << temporaries().front();
}

TEST_F(ExperimentFaults, APoleSplitStudyOnANoisyScenarioIsRefusedBeforeAnyRun) {
  // The split study simulates continuous pp, which cannot take sensor noise: refused when the
  // file is read, not after every run has been done.
  write("noisy.yaml", "name: noisy\nrobot: " + source_file("models/paper.yaml") +
                          "\nmodels: [reduced]\ncontrollers: [{name: pp, type: pp, control_dt: 0.001}]\n"
                          "scenario: {x0: {pitch: 0.1}, duration: 1,"
                          " measurement: {noise: {pitch: 0.001}}}\npole_split_study: true\n");
  const RunResult r = run_cli({"run", "noisy.yaml", "-o", "out", "--quiet"}, dir_);
  EXPECT_EQ(r.exit_code, 2) << describe(r);
  EXPECT_NE(r.err.find("noisy.yaml: pole_split_study: true:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("needs a sampled controller"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(path("out"))) << "nothing is written for a refused file";
}

}  // namespace
