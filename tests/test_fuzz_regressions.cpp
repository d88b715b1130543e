// Replays the inputs that libFuzzer found (tests/fuzz_regressions/<target>/*, one file each)
// through the loader of that target, exactly as the fuzz target does (fuzz/fuzz_*.cpp):
// every one must be refused with InputError, never another exception, crash, leak or hang.
// The seeds of the fuzz corpus (fuzz/seeds/<target>/*) are replayed too; they may load.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "test_support.hpp"
#include "twip/errors.hpp"
#include "twip/experiment/controller_spec.hpp"
#include "twip/experiment/experiment.hpp"
#include "twip/models/robot_params.hpp"

namespace fs = std::filesystem;

namespace {

using twip::testing::source_file;

std::string read_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

/// The files of a source-tree folder, sorted; none when it does not exist.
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
    write_bytes(name, input);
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

  void write_bytes(const std::string& name, const std::string& bytes) const {
    std::ofstream(path(name), std::ios::binary).write(bytes.data(),
                                                      static_cast<std::streamsize>(bytes.size()));
  }

  /// Replays every regression input of `target` (each must give InputError) and every seed
  /// (InputError or a successful load).
  void replay_target(const std::string& target, const std::string& name,
                     const std::function<void(const std::string&)>& load) {
    for (const fs::path& file : files_in("tests/fuzz_regressions/" + target)) {
      SCOPED_TRACE(file.string());
      std::string message;
      const Outcome outcome = replay(name, read_bytes(file), load, message);
      EXPECT_EQ(outcome, Outcome::input_error) << message;
      std::cout << "[  refused ] " << file.filename().string() << ": " << message.substr(0, 200)
                << "\n";
    }
    for (const fs::path& file : files_in("fuzz/seeds/" + target)) {
      SCOPED_TRACE(file.string());
      std::string message;
      EXPECT_NE(replay(name, read_bytes(file), load, message), Outcome::other_exception)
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
  write_bytes("paper.yaml", read_bytes(source_file("models/paper.yaml")));
  write_bytes("gains.json", R"({"K": [[-1, -2, -30, -3, 4, 0.5], [-1, -2, -30, -3, -4, -0.5]]})");
  replay_target("fuzz_experiment_file", "experiment.yaml",
                [](const std::string& p) { (void)twip::load_experiment(p); });
}

}  // namespace
