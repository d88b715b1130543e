// The front ends against the one run pipeline (twip/experiment/run_pipeline.hpp): every kind of
// the kind table has a command-line form, and `twip simulate` of it writes the bytes
// run_pipeline gives the same specification in process; the study worker's stages are the
// pipeline's (the whole YAML x CLI x Python matrix: tests/python/test_equivalence.py).
#include <map>
#include <string>

#include <gtest/gtest.h>

#include "test_support.hpp"
#include "../src/experiment/controller_kinds/kind.hpp"
#include "twip/experiment/run_pipeline.hpp"
#include "twip/io/results.hpp"

namespace twip {
namespace {

constexpr double kControlDt = 0.005;  // every kind takes it (lqg, complementary need a sampled law)

/// The command line's key flags: --control-dt given, the rest absent (their defaults).
std::map<std::string, std::string> flags_with_control_dt() { return {{"--control-dt", "0.005"}}; }

class FrontEndEquivalence : public testing::ScratchDirTest {
 protected:
  std::string controller_text(const ControllerKind& kind) {
    return testing::controller_flag_text(kind.flag_form, dir_);
  }
};

TEST_F(FrontEndEquivalence, EveryKindHasACommandLineForm) {
  ASSERT_EQ(controller_kinds().size(), 8u);
  for (const ControllerKind& kind : controller_kinds()) {
    const ControllerSpec spec = controller_from_command_line(controller_text(kind), flags_with_control_dt());
    EXPECT_EQ(spec.type, kind.name) << "--controller " << kind.flag_form << " makes another kind";
    EXPECT_EQ(spec.options.sample_period_s, kControlDt) << kind.name;
  }
}

// The CLI reads its flags into the same specification run_pipeline is given here: the bytes
// must match exactly (the same code runs on the same numbers; any difference is a flag read
// differently).
TEST_F(FrontEndEquivalence, TwipSimulateIsTheRunPipelineForEveryKind) {
  for (const ControllerKind& kind : controller_kinds()) {
    const std::string text = controller_text(kind);
    RunSpecification run;
    run.model = "exact";
    run.controller = controller_from_command_line(text, flags_with_control_dt());
    run.controller.design_model = "exact";
    run.scenario.scenario.initial_state[kPitch] = 0.05;
    run.scenario.scenario.duration_s = 0.3;
    const PipelineRun done = run_pipeline(run);
    write_trajectory_csv(done.run.trajectory, path("pipeline.csv").string());
    const testing::RunResult cli = testing::run_cli({"simulate", "--model", "exact", "--controller", text,
                                   "--control-dt", "0.005", "--x0", "pitch=0.05", "--duration",
                                   "0.3", "-o", path("cli.csv").string()},
                                  dir_);
    ASSERT_TRUE(cli.exit_code == 0 || cli.exit_code == 3) << testing::describe(cli);
    EXPECT_EQ(testing::slurp(path("cli.csv")), testing::slurp(path("pipeline.csv"))) << kind.name;
    EXPECT_EQ(done.run.trajectory.samples.size(), 31u) << kind.name;  // 0.3 s at 0.01 s
  }
}

// The recorded peak demand is the metric the worker and Python report: an unsaturated LQR
// sampled at the output period demands at each sample exactly the voltage the sample shows (no
// offset, no saturation), so the supply ratio times the supply is the peak |V| of the samples.
TEST_F(FrontEndEquivalence, PipelineMetricsSeeTheDemandRecorder) {
  RunSpecification run;
  run.model = "reduced";
  run.controller.type = "lqr";
  run.controller.options.sample_period_s = 0.01;  // = the output period
  run.robot.motor_supply_voltage = 12.0;
  run.scenario.scenario.initial_state[kPitch] = 0.05;
  run.scenario.scenario.duration_s = 0.5;
  const PipelineRun done = run_pipeline(run);
  ASSERT_TRUE(done.run.metrics.supply_demand_ratio.has_value());
  EXPECT_NEAR(*done.run.metrics.supply_demand_ratio * 12.0, done.run.metrics.peak_abs_voltage_V,
              1e-12 * done.run.metrics.peak_abs_voltage_V);
}

}  // namespace
}  // namespace twip
