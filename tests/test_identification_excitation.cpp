// The identification excitation (twip/sim/excitation.hpp, scenario key `excitation`): bounded,
// seeded and reproducible, the same through YAML, the command line and the struct, and an
// excited closed-loop log identifies the robot.
#include <gtest/gtest.h>

#include <cmath>

#include "identification_support.hpp"
#include "twip/experiment/experiment.hpp"
#include "twip/identification/identify.hpp"
#include "twip/sim/excitation.hpp"

namespace twip {
namespace {

Excitation prbs(long seed) {
  Excitation e;
  e.type = "prbs";
  e.amplitude_V = 1.5;
  e.bit_period_s = 0.02;
  e.seed = seed;
  e.from_s = 0.1;
  return e;
}

// PRBS: exactly +-amplitude, constant within a bit, both signs, different per motor and seed;
// multisine: never beyond the amplitude (the bound holds by construction: amplitude / tones per
// tone), zero before `from`.
TEST(Excitation, IsBoundedSeededAndHeldPerBit) {
  const Excitation e = prbs(7);
  EXPECT_EQ(excitation_at(e, 0.05), Input::Zero());
  int positive = 0, differs = 0, seed_differs = 0;
  for (int j = 0; j < 200; ++j) {
    const double t = 0.1 + 0.02 * j + 0.001;
    const Input u = excitation_at(e, t);
    EXPECT_EQ(u.cwiseAbs(), Input::Constant(1.5));
    EXPECT_EQ(excitation_at(e, t + 0.018), u);  // held within the bit
    positive += u[0] > 0;
    differs += u[0] != u[1];
    seed_differs += excitation_at(prbs(8), t)[0] != u[0];
  }
  // 200 fair bits: a count outside [60, 140] has probability ~1e-8.
  EXPECT_GT(positive, 60);
  EXPECT_LT(positive, 140);
  EXPECT_GT(differs, 60);
  EXPECT_GT(seed_differs, 60);
  Excitation m = e;
  m.type = "multisine";
  double peak = 0.0;
  for (int k = 0; k < 20000; ++k) peak = std::max(peak, excitation_at(m, 0.1 + 1e-3 * k).cwiseAbs().maxCoeff());
  EXPECT_LE(peak, 1.5);
  EXPECT_GT(peak, 0.3);  // it does excite
}

TEST(Excitation, RefusesBadKeysAndContinuousControllers) {
  Scenario s;
  s.excitation = prbs(1);
  s.excitation.amplitude_V = 0.0;
  testing::expect_input_error([&] { validate_scenario(s, "exp.yaml", "scenario."); },
                              {"exp.yaml", "scenario.excitation.amplitude", "must be > 0 V"});
  s.excitation = prbs(1);
  s.excitation.type = "chirp";
  testing::expect_input_error([&] { validate_scenario(s, "exp.yaml", "scenario."); },
                              {"scenario.excitation.type", "chirp", "expected none, prbs or multisine"});
  RunSpecification run;
  run.model = "reduced";
  run.controller.type = "lqr";  // continuous
  run.scenario.scenario.excitation = prbs(1);
  run.scenario.scenario.duration_s = 0.1;
  testing::expect_input_error([&] { run_pipeline(run); }, {"excitation", "needs a sampled controller"});
}

class ExcitedLog : public testing::ScratchDirTest {};

// The YAML key, the simulate flag and the struct give the same run (same CSV bytes), and a
// PRBS-excited log, with no other excitation than its initial tilt, identifies the robot to the
// noise-free accuracy of tests/test_identification.cpp (1e-4).
TEST_F(ExcitedLog, YamlFlagAndStructAgreeAndTheLogIdentifies) {
  const std::string flag = "prbs:amplitude=1.5,bit_period=0.02,seed=7,from=0.1";
  const testing::RunResult cli = testing::run_cli(
      {"simulate", "--model", "exact", "--set", "chassis_mass=1.25", "--controller", "lqr", "--control-dt", "0.005",
       "--sample-dt", "0.005", "--x0", "pitch=0.05", "--duration", "1.5", "--excitation", flag, "-o",
       path("cli.csv").string()},
      dir_);
  ASSERT_EQ(cli.exit_code, 0) << testing::describe(cli);
  // The flag is read through the file's keys: the same names and messages.
  const testing::RunResult typo = testing::run_cli(
      {"simulate", "--model", "exact", "--controller", "lqr", "--control-dt", "0.005", "--excitation",
       "prbs:amplitud=1", "-o", path("never.csv").string()},
      dir_);
  EXPECT_EQ(typo.exit_code, 2);
  EXPECT_NE(typo.err.find("--excitation.amplitud: 1: unknown key; did you mean amplitude?"), std::string::npos)
      << typo.err;
  RunSpecification run;
  run.model = "exact";
  run.robot = paper_robot_params();
  run.robot.chassis_mass = 1.25;
  run.controller.type = "lqr";
  run.controller.design_robot = run.robot;
  run.controller.options.sample_period_s = 0.005;
  Scenario& s = run.scenario.scenario;
  s.duration_s = 1.5;
  s.output_period_s = 0.005;
  s.initial_state[kPitch] = 0.05;
  s.excitation = prbs(7);
  write_trajectory_csv(run_pipeline(run).run.trajectory, path("struct.csv").string());
  EXPECT_EQ(testing::slurp(path("cli.csv")), testing::slurp(path("struct.csv")));
  write("exp.yaml",
        "name: x\nrobot: " + testing::source_file("models/paper.yaml") +
            "\nmodels: [exact]\ncontrollers: [{type: lqr, control_dt: 0.005}]\nscenario:\n  excitation: "
        "{type: prbs, amplitude: 1.5, bit_period: 0.02, seed: 7, from: 0.1}\n");
  const Experiment yaml = load_experiment(path("exp.yaml").string());
  const Excitation& e = yaml.scenarios.front().scenario.excitation;
  EXPECT_EQ(e.type, "prbs");
  for (double t : {0.0, 0.11, 0.5, 1.234}) EXPECT_EQ(excitation_at(e, t), excitation_at(prbs(7), t));
  IdentificationProblem p;
  p.fit_keys = {"chassis_mass", "motor_torque_constant"};
  const IdentificationResult r = identify(p, {read_identification_log(path("cli.csv").string())});
  EXPECT_NEAR(r.estimate[0] / 1.25, 1.0, 1e-4);
  EXPECT_NEAR(r.estimate[1] / paper_robot_params().motor_torque_constant, 1.0, 1e-4);
}

}  // namespace
}  // namespace twip
