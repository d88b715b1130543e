// Experiment files (twip::load_experiment): the shipped paper experiment, and every rejection
// naming the file, the key path and the value. Gain files: tests/test_gain_file.cpp.
#include <gtest/gtest.h>

#include "test_support.hpp"
#include <stdlib.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <string>
#include <vector>

#include "twip/errors.hpp"
#include "twip/experiment/controller_spec.hpp"
#include "twip/experiment/controller_kinds.hpp"
#include "twip/experiment/experiment.hpp"
#include "twip/models/robot_params.hpp"

namespace fs = std::filesystem;
using twip::InputError;

namespace {

using twip::testing::expect_input_error;
using twip::testing::source_file;



class ScratchDir : public twip::testing::ScratchDirTest {
 protected:
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(dir_ / name) << text;
    return (dir_ / name).string();
  }
};

// ========================================================================= ExperimentFile

TEST(ExperimentFilePaper, LoadsTheShippedPaperExperiment) {
  const std::string path = source_file("experiments/paper.yaml");
  const twip::Experiment e = twip::load_experiment(path);
  EXPECT_EQ(e.source, path);
  EXPECT_EQ(e.name, "paper");
  EXPECT_EQ(e.models, (std::vector<std::string>{"paper", "reduced", "full"}));

  // Robot: ../models/paper.yaml, resolved relative to the experiment file.
  const twip::RobotParams paper = twip::paper_robot_params();
  for (const twip::ParamField& f : twip::robot_param_fields())
    EXPECT_EQ(e.robot.*(f.member), paper.*(f.member)) << f.key;

  // Exact: strtod of the same literal; it is 30 deg to the last bit.
  EXPECT_EQ(e.scenarios.front().scenario.initial_state[2], 0.5235987755982988);
  EXPECT_EQ(e.scenarios.front().scenario.initial_state[2], M_PI / 6);
  for (int i : {0, 1, 3, 4, 5}) EXPECT_EQ(e.scenarios.front().scenario.initial_state[i], 0.0) << i;
  EXPECT_EQ(e.scenarios.front().scenario.duration_s, 10.0);
  EXPECT_EQ(e.scenarios.front().scenario.output_period_s, 0.001);
  EXPECT_EQ(e.scenarios.front().scenario.stop_pitch_rad, 1.2);

  ASSERT_EQ(e.controllers.size(), 3u);
  const twip::ControllerSpec& pp = e.controllers[0];
  const twip::ControllerSpec& sm = e.controllers[1];
  const twip::ControllerSpec& lqr = e.controllers[2];
  EXPECT_EQ(pp.label, "pp");
  EXPECT_EQ(pp.type, "pp");
  EXPECT_EQ(pp.kind<twip::PolePlacementOptions>().placement, "decoupled");
  EXPECT_EQ(pp.kind<twip::PolePlacementOptions>().balance_poles, (std::vector<double>{-1, -9, -50, -80}));
  EXPECT_EQ(pp.kind<twip::PolePlacementOptions>().heading_poles, (std::vector<double>{-100, -150}));
  EXPECT_EQ(pp.options.sample_period_s, 0.0);

  EXPECT_EQ(sm.label, "pismc");
  EXPECT_EQ(sm.type, "pismc");
  EXPECT_EQ(sm.kind<twip::PismcOptions>().eta, 100.0);
  EXPECT_EQ(sm.options.sample_period_s, 0.001);
  // The paper's C, typed in independently of the library.
  const double C[2][6] = {{7899, 5400, 20, 200, 77, 500}, {81, 1, 600, 91, 150, 13}};
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 6; ++j) EXPECT_EQ(sm.kind<twip::PismcOptions>().sliding_surface(i, j), C[i][j]) << i << "," << j;
  EXPECT_EQ(sm.kind<twip::PismcOptions>().placement.balance_poles, (std::vector<double>{-1, -9, -50, -80}));

  EXPECT_EQ(lqr.label, "lqr");
  EXPECT_EQ(lqr.type, "lqr");
  EXPECT_EQ(lqr.kind<twip::LqrWeights>().Q, (std::vector<double>{400, 4, 100, 1, 100, 1}));
  ASSERT_EQ(lqr.kind<twip::LqrWeights>().R.size(), 2u);
  EXPECT_EQ(lqr.kind<twip::LqrWeights>().R[0], 0.0069444444444444);

  EXPECT_TRUE(e.pole_split_study);
  EXPECT_EQ(e.split_poles, (std::vector<double>{-1, -9, -50, -80, -100, -150}));
  EXPECT_EQ(e.report, "paper");
}

TEST(ExperimentFilePaper, OverridesApplyToTheRobot) {
  const twip::Experiment e =
      twip::load_experiment(source_file("experiments/paper.yaml"), {"chassis_mass=2"});
  EXPECT_EQ(e.robot.chassis_mass, 2.0);
  EXPECT_EQ(e.robot.com_height, 0.07);
  expect_input_error(
      [] { twip::load_experiment(source_file("experiments/paper.yaml"), {"chassis_mass=-2"}); },
      {"chassis_mass", "-2"});
}

/// Everything of valid_experiment() but its controllers.
std::string experiment_head() {
  return "name: small_exp\n"
         "robot: " + source_file("models/paper.yaml") + "\n"
         "models: [reduced]\n"
         "scenario: {duration: 1}\n";
}

/// A small valid experiment; each bad case replaces one line of it.
std::string valid_experiment() {
  return experiment_head() +
         "controllers:\n"
         "  - {name: pp, type: pp}\n"
         "  - {name: sm, type: pismc, eta: 100}\n";
}

std::string replace_line(std::string text, const std::string& line_start,
                         const std::string& replacement) {
  const size_t at = text.find(line_start);
  if (at == std::string::npos) throw std::logic_error("no line " + line_start);
  const size_t end = text.find('\n', at);
  return text.replace(at, end - at, replacement);
}

using ExperimentFile = ScratchDir;

TEST_F(ExperimentFile, SmallValidFileLoads) {
  const std::string path = write("exp.yaml", valid_experiment());
  const twip::Experiment e = twip::load_experiment(path);
  EXPECT_EQ(e.name, "small_exp");
  EXPECT_EQ(e.models, std::vector<std::string>{"reduced"});
  EXPECT_EQ(e.scenarios.front().scenario.duration_s, 1.0);
  ASSERT_EQ(e.controllers.size(), 2u);
  EXPECT_EQ(e.controllers[1].type, "pismc");
  EXPECT_EQ(e.controllers[1].label, "sm");
  EXPECT_FALSE(e.pole_split_study);
}

TEST_F(ExperimentFile, InitialStateAsAListInCanonicalOrderEqualsTheMapping) {
  // Python's x0=[...] is read by this reader (src/python/scenario.cpp): both forms, one state.
  const auto x0_of = [&](const std::string& x0) {
    const std::string path =
        write("exp.yaml", replace_line(valid_experiment(), "scenario:", "scenario: {x0: " + x0 + "}"));
    return twip::load_experiment(path).scenarios.front().scenario.initial_state;
  };
  const twip::State listed = x0_of("[0.5, -0.25, 0.1, 2, 3, -1]");
  const twip::State mapped = x0_of("{s: 0.5, v: -0.25, pitch: 0.1, pitch_rate: 2, heading: 3, heading_rate: -1}");
  EXPECT_EQ(listed, mapped);
  EXPECT_EQ(listed[twip::kPitch], 0.1);
}

struct BadExperiment {
  std::string name;
  std::string line_start;   ///< line of valid_experiment() to replace ("" = whole text)
  std::string replacement;  ///< the new line(s), or the whole text
  std::vector<std::string> fragments;  ///< besides the file path
};

void PrintTo(const BadExperiment& c, std::ostream* os) { *os << c.name; }

class ExperimentFileRejects : public ScratchDir,
                              public ::testing::WithParamInterface<BadExperiment> {};

TEST_P(ExperimentFileRejects, NamesFileKeyPathAndValue) {
  const BadExperiment& c = GetParam();
  const std::string text = c.line_start.empty()
                               ? c.replacement
                               : replace_line(valid_experiment(), c.line_start, c.replacement);
  const std::string path = write("exp.yaml", text);
  std::vector<std::string> fragments = c.fragments;
  fragments.push_back(path);
  expect_input_error([&] { twip::load_experiment(path); }, fragments);
}

INSTANTIATE_TEST_SUITE_P(
    ExperimentFile, ExperimentFileRejects,
    ::testing::Values(
        BadExperiment{"UnknownTopLevelKey", "name:", "nmae: small_exp",
                      {"nmae", "small_exp", "did you mean name"}},
        BadExperiment{"UnknownModel", "models:", "models: [bogus_model]",
                      {"models[0]", "bogus_model", "unknown model"}},
        BadExperiment{"UnknownSecondModel", "models:", "models: [reduced, bogus_model]",
                      {"models[1]", "bogus_model"}},
        BadExperiment{"MissingModels", "models:", "", {": models: ", "<missing>"}},
        BadExperiment{"EmptyModels", "models:", "models: []", {"models", "[]"}},
        BadExperiment{"MissingName", "name:", "", {": name: ", "<missing>"}},
        BadExperiment{"MissingControllers", "", experiment_head(),
                      {": controllers: ", "<missing>"}},
        BadExperiment{"EmptyControllers", "", experiment_head() + "controllers: []\n",
                      {": controllers: ", "[]", "at least one"}},
        BadExperiment{"ControllersNotAList", "", experiment_head() + "controllers: pp\n",
                      {": controllers: ", ": pp:", "list"}},
        BadExperiment{"UnknownControllerType", "  - {name: sm",
                      "  - {name: sm, type: bogus_type}",
                      {"controllers[1].type", "bogus_type", "unknown controller"}},
        BadExperiment{"DuplicateControllerNames", "  - {name: sm",
                      "  - {name: pp, type: lqr}",
                      {"controllers[1].name", ": pp:", "duplicate"}},
        BadExperiment{"CRowOfThree", "  - {name: sm",
                      "  - {name: sm, type: pismc, C: [[1, 2, 3], [1, 2, 3, 4, 5, 6]]}",
                      {"controllers[1].C[0]", "[1, 2, 3]", "6 numbers"}},
        BadExperiment{"CThreeRows", "  - {name: sm",
                      "  - {name: sm, type: pismc, C: [[1, 2, 3, 4, 5, 6], [1, 2, 3, 4, 5, 6],"
                      " [1, 2, 3, 4, 5, 6]]}",
                      {"controllers[1].C", "2 rows"}},
        BadExperiment{"CNotANumber", "  - {name: sm",
                      "  - {name: sm, type: pismc, C: [[1, 2, 3, 4, 5, 6], [1, 2, x9, 4, 5, 6]]}",
                      {"controllers[1].C[1][2]", "x9"}},
        BadExperiment{"BalancePolesNotAList", "  - {name: pp",
                      "  - {name: pp, type: pp, balance_poles: -7}",
                      {"controllers[0].balance_poles", "-7", "list"}},
        // Validated at load, not first at run time (after other runs wrote their output).
        BadExperiment{"BalancePolesWrongCount", "  - {name: sm",
                      "  - {name: sm, type: pismc, balance_poles: [-1, -2, -3]}",
                      {"controllers[1].balance_poles", "-3", "4"}},
        BadExperiment{"NegativeEta", "  - {name: sm", "  - {name: sm, type: pismc, eta: -5}",
                      {"controllers[1].eta", "-5", "> 0"}},
        BadExperiment{"ControllerKeyTypo", "  - {name: pp",
                      "  - {name: pp, type: pp, balance_pole: [-1, -9, -50, -80]}",
                      {"controllers[0].balance_pole", "did you mean balance_poles"}},
        BadExperiment{"ControllerMissingType", "  - {name: pp", "  - {name: pp}",
                      {"controllers[0].type", "<missing>"}},
        BadExperiment{"NonNumericDuration", "scenario:", "scenario: {duration: ten}",
                      {"scenario.duration", "ten"}},
        BadExperiment{"NegativeDuration", "scenario:", "scenario: {duration: -1}",
                      {"scenario.duration", "-1"}},
        BadExperiment{"ScenarioKeyTypo", "scenario:", "scenario: {duraton: 1}",
                      {"scenario.duraton", "did you mean duration"}},
        BadExperiment{"UnknownInitialState", "scenario:", "scenario: {x0: {tilt: 0.1}}",
                      {"scenario.x0.tilt", "0.1"}},
        BadExperiment{"InitialStateListOfFive", "scenario:", "scenario: {x0: [0, 0, 0.1, 0, 0]}",
                      {"scenario.x0", "expected 6 numbers", "got 5"}},
        BadExperiment{"InitialStateListNotNumbers", "scenario:",
                      "scenario: {x0: [0, 0, tilt, 0, 0, 0]}", {"scenario.x0[2]", "tilt"}},
        BadExperiment{"SetTypo", "models:", "models: [reduced]\nset: {chasis_mass: 1.5}",
                      {"set", "chasis_mass", "1.5", "did you mean chassis_mass"}},
        BadExperiment{"MalformedYaml", "", "name: [unclosed\nmodels: {\n", {"yaml", "line"}},
        BadExperiment{"EmptyFile", "", "", {"empty"}},
        BadExperiment{"TopLevelList", "", "- a\n- b\n", {"mapping"}},
        // The missing robot file is an error of the experiment file's `robot:` key.
        BadExperiment{"RobotFileMissing", "robot:", "robot: missing_params.yaml",
                      {"missing_params.yaml", "robot"}}),
    [](const ::testing::TestParamInfo<BadExperiment>& info) { return info.param.name; });

TEST_F(ExperimentFile, NonexistentFile) {
  const std::string path = (dir_ / "absent.yaml").string();
  expect_input_error([&] { twip::load_experiment(path); }, {path, "cannot open"});
}

TEST_F(ExperimentFile, RobotPathIsRelativeToTheExperimentFile) {
  fs::create_directories(dir_ / "sub");
  fs::copy_file(source_file("models/paper.yaml"), dir_ / "robot.yaml");
  const std::string path =
      write("sub/exp.yaml", replace_line(valid_experiment(), "robot:", "robot: ../robot.yaml"));
  const twip::Experiment e = twip::load_experiment(path);
  EXPECT_EQ(e.robot.chassis_mass, 1.13);
}

}  // namespace
