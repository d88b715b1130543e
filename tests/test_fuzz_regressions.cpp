// Replays the inputs that libFuzzer found (tests/fuzz_regressions/<target>/*, one file each)
// through the loader of that target, exactly as the fuzz target does (fuzz/fuzz_*.cpp):
// every one must be refused with InputError, never another exception, crash, leak or hang.
// The seeds of the fuzz corpus (fuzz/seeds/<target>/*) are replayed too; they may load.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "../fuzz/trajectory_input.hpp"
#include "test_support.hpp"
#include "twip/errors.hpp"
#include "twip/experiment/experiment.hpp"
#include "twip/identification/log.hpp"
#include "twip/io/gain_file.hpp"
#include "twip/io/robot_file.hpp"

namespace fs = std::filesystem;

namespace {

using twip::testing::slurp_existing;
using twip::testing::source_file;

/// The files of a source-tree folder, sorted; none when it does not exist (the caller
/// asserts there are some, or the replay would check nothing and pass).
std::vector<fs::path> files_in(const std::string& relative) {
  std::vector<fs::path> files;
  const fs::path dir = source_file(relative);
  if (!fs::is_directory(dir)) return files;
  for (const auto& entry : fs::directory_iterator(dir))
    if (entry.is_regular_file()) files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  return files;
}

/// What one replay did.
enum class Outcome { loaded, input_error, other_exception };

class FuzzRegression : public twip::testing::ScratchDirTest {
 protected:
  /// Writes `input` as `name` in the scratch directory, runs `load` on its path.
  Outcome replay(const std::string& name, const std::string& input,
                 const std::function<void(const std::string&)>& load, std::string& message) {
    write(name, input);
    try {
      load(path(name).string());
      return Outcome::loaded;
    } catch (const twip::InputError& e) {
      message = e.what();
      return Outcome::input_error;
    } catch (const std::exception& e) {
      message = e.what();
      return Outcome::other_exception;
    } catch (...) {
      message = "(not a std::exception)";
      return Outcome::other_exception;
    }
  }

  /// Replays every regression input of `target` (each must give InputError) and every seed
  /// (InputError or a successful load).
  void replay_target(const std::string& target, const std::string& name,
                     const std::function<void(const std::string&)>& load) {
    const std::vector<fs::path> regressions = files_in("tests/fuzz_regressions/" + target);
    const std::vector<fs::path> seeds = files_in("fuzz/seeds/" + target);
    ASSERT_FALSE(regressions.empty()) << "no inputs in tests/fuzz_regressions/" << target;
    ASSERT_FALSE(seeds.empty()) << "no inputs in fuzz/seeds/" << target;
    for (const fs::path& file : regressions) {
      SCOPED_TRACE(file.string());
      std::string message;
      const Outcome outcome = replay(name, slurp_existing(file), load, message);
      EXPECT_EQ(outcome, Outcome::input_error) << message;
      std::cout << "[  refused ] " << file.filename().string() << ": " << message.substr(0, 200)
                << "\n";
    }
    for (const fs::path& file : seeds) {
      SCOPED_TRACE(file.string());
      std::string message;
      EXPECT_NE(replay(name, slurp_existing(file), load, message), Outcome::other_exception)
          << message;
    }
  }
};

TEST_F(FuzzRegression, RobotParams) {
  replay_target("fuzz_robot_params", "robot.yaml",
                [](const std::string& p) { (void)twip::load_robot_params(p); });
}

TEST_F(FuzzRegression, GainFile) {
  replay_target("fuzz_gain_file", "gains.json",
                [](const std::string& p) { (void)twip::read_gain_file(p); });
}

TEST_F(FuzzRegression, ExperimentFile) {
  // The fuzz target's directory: paper.yaml and gains.json beside the experiment.
  write("paper.yaml", slurp_existing(source_file("models/paper.yaml")));
  write("gains.json", R"({"K": [[-1, -2, -30, -3, 4, 0.5], [-1, -2, -30, -3, -4, -0.5]]})");
  replay_target("fuzz_experiment_file", "experiment.yaml",
                [](const std::string& p) { (void)twip::load_experiment(p); });
}

TEST_F(FuzzRegression, IdentificationLog) {
  replay_target("fuzz_identification_log", "log.csv",
                [](const std::string& p) { (void)twip::read_identification_log(p); });
}

TEST_F(FuzzRegression, Trajectory) {
  // The input file holds the CSV, a NUL and the sidecar; the target splits it into run.csv
  // and run.csv.json in a folder of their own.
  const fs::path dir = path("trajectory");
  fs::create_directories(dir);
  replay_target("fuzz_trajectory", "input.bin", [&dir](const std::string& p) {
    twip::fuzz::read_trajectory_input(dir, slurp_existing(p));
  });
}

}  // namespace
