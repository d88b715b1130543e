// Sweeping what controllers are made of (issue 13 part 6) and the supply check (part 9):
// controller.Q[i]/R[i]/poles[i]/eta and scenario.reference[i].* as sweep parameters, validated
// with key paths; a changed controller re-designed per point; motor_supply_voltage recorded.
#include <gtest/gtest.h>

#include <fstream>

#include "test_support.hpp"
#include "twip/experiment/controller_kinds.hpp"
#include "twip/experiment/experiment.hpp"
#include "twip/experiment/run_plan.hpp"
#include "twip/io/table.hpp"

namespace twip {
namespace {

using testing::describe;
using testing::expect_input_error;
using testing::source_file;

class SweepControllers : public testing::ScratchDirTest {
 protected:
  /// A study of one reduced run per point: `controllers`, `sweeps` and `extra` lines spliced in.
  std::string study(const std::string& controllers, const std::string& sweeps,
                    const std::string& extra = "") const {
    const std::string text = "name: s\nrobot: " + source_file("models/paper.yaml") +
                             "\nmodels: [reduced]\ncontrollers: " + controllers +
                             "\nscenarios:\n  - {name: go, x0: {pitch: 0.2}, duration: 1, "
                             "sample_dt: 0.01, reference: [{t: 0}, {t: 0.5, v: 0.3}]}\n" +
                             (sweeps.empty() ? "" : "sweeps: " + sweeps + "\n") + extra;
    write("s.yaml", text);
    return path("s.yaml").string();
  }
  testing::RunResult run(const std::vector<std::string>& args) {
    return testing::run_cli(args, dir_);
  }
};

TEST_F(SweepControllers, ControllerAndReferenceParametersReachThePointsSetup) {
  const Experiment e = load_experiment(study(
      "[{name: lqr, type: lqr}, {name: sm, type: pismc, eta: 50}]",
      "[{param: \"controller.Q[2]\", values: [10, 1000]}, {param: controller.eta, values: [20]}, "
      "{param: \"scenario.reference[1].v\", values: [0.1]}, "
      "{param: \"scenario.reference[1].s\", scale: [2]}]"));
  const RunPlan plan(e);
  ASSERT_EQ(plan.point_count(), 2);
  // Group order (point, scenario, controller): group 2 is point 1, lqr; group 3 point 1, pismc.
  const RunSetup lqr = plan.setup(plan.group(2));
  EXPECT_EQ(lqr.controller.kind<LqrWeights>().Q[2], 1000.0);
  EXPECT_EQ(lqr.controller.options.reference.points[1].v_mps, 0.1);
  // The nominal s at point 1 is its continuation, 0 (rest until t = 0.5): 2 x 0 = 0.
  EXPECT_EQ(lqr.controller.options.reference.points[1].s_m, 0.0);
  EXPECT_EQ(plan.setup(plan.group(3)).controller.kind<PismcOptions>().eta, 20.0);
  // Q changed, so the point's design differs from the nominal one; eta alone also re-designs.
  EXPECT_FALSE(same_design_options(e.controllers[0], lqr.controller));
  EXPECT_TRUE(same_design_options(e.controllers[0], e.controllers[0]));
}

TEST_F(SweepControllers, UnknownIndexOrKindIsAnInputErrorNamingTheKeyPath) {
  const std::string lqr = "[{name: lqr, type: lqr}]";
  expect_input_error([&] { load_experiment(study(lqr, "[{param: \"controller.Q[6]\", values: [1]}]")); },
                     {"sweeps[0].param", "controller.Q[6]", "unknown parameter"});
  expect_input_error([&] { load_experiment(study("[{name: pp, type: pp}]",
                                                 "[{param: \"controller.R[0]\", values: [1]}]")); },
                     {"sweeps[0].param", "controller.R[0]", "no controller of this experiment has it"});
  expect_input_error([&] { load_experiment(study(lqr, "[{param: \"scenario.reference[2].v\", values: [1]}]")); },
                     {"sweeps[0].param", "scenario.reference[2].v", "unknown parameter"});
  expect_input_error([&] { load_experiment(study(lqr, "[{param: \"controller.R[1]\", values: [0]}]")); },
                     {"sweeps[0].values", "R[1]", "must be > 0"});
  expect_input_error([&] { load_experiment(study(lqr, "[{param: \"scenario.reference[1].t\", values: [0]}]")); },
                     {"sweeps[0].values", "reference[1].t", "must increase"});
  expect_input_error([&] { load_experiment(study("[{name: pp, type: pp}]",
                                                 "[{param: \"controller.balance_poles[3]\", values: [2]}]")); },
                     {"sweeps[0].values", "balance_poles", "negative"});
  expect_input_error([&] { load_experiment(study(lqr, "[{param: \"scenario.reference[1].ramp\", values: [0.5]}]")); },
                     {"sweeps[0].values", "0.5", "must be 0 (false) or 1 (true)"});
}

TEST_F(SweepControllers, ASweptWeightRedesignsAsANominalDesignWould) {
  // Point 1 of the sweep (Q[0] = 4000) must be the very run of a study whose nominal Q[0] is
  // 4000: same K, same trajectory, so the same metric cells to the last digit.
  const std::string weights = "Q: [4000, 4, 100, 1, 100, 1]";
  ASSERT_EQ(run({"run", study("[{name: lqr, type: lqr}]", "[{param: \"controller.Q[0]\", values: [400, 4000]}]"),
                 "-o", "swept", "--quiet", "--no-report"}).exit_code, 0);
  const testing::RunResult nominal = run({"run", study("[{name: lqr, type: lqr, " + weights + "}]", ""),
                                          "-o", "nominal", "--quiet", "--no-report"});
  ASSERT_EQ(nominal.exit_code, 0) << describe(nominal);
  const Table swept = read_csv_file(path("swept/runs.csv"));
  const Table fixed = read_csv_file(path("nominal/runs.csv"));
  ASSERT_EQ(swept.rows.size(), 2u);
  for (const char* column : {"max_abs_pitch_rad", "peak_abs_voltage_V", "final_s_error_m"}) {
    EXPECT_EQ(swept.cell(1, column), fixed.cell(0, column)) << column;
    EXPECT_NE(swept.cell(0, column), swept.cell(1, column)) << column;  // the weight matters
  }
}

TEST_F(SweepControllers, TheSupplyRatioIsThePeakDemandOverTheSupplyAndTheReportListsIt) {
  // Sampled LQR without saturation, output on the control instants: the applied voltages are
  // the demands, so ratio x supply equals peak_abs_voltage_V up to the rounding of the CSV
  // cells (format_number keeps 17 digits: relative 1e-15). A 1 V supply is far below the
  // ~10 V that 0.2 rad asks for: the report must flag the run.
  const std::string file = study("[{name: lqr, type: lqr, control_dt: 0.01}]", "",
                                 "set: {motor_supply_voltage: 1}\n");
  const testing::RunResult r = run({"run", file, "-o", "out", "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  const Table runs = read_csv_file(path("out/runs.csv"));
  const double ratio = *runs.number(0, "supply_demand_ratio");
  EXPECT_NEAR(ratio * 1.0, *runs.number(0, "peak_abs_voltage_V"), 1e-12 * ratio);
  EXPECT_GT(ratio, 1.0);
  const std::string report = testing::slurp_existing(path("out/report.md"));
  EXPECT_NE(report.find("**1 runs demanded more than the supply, 0 of them counted as recovered**"),
            std::string::npos) << report;
  // No supply in the robot file: the column stays empty and the report checks the run's peak
  // applied voltage against the default 24 V instead.
  ASSERT_EQ(run({"run", study("[{name: lqr, type: lqr}]", ""), "-o", "free", "--quiet"}).exit_code, 0);
  EXPECT_EQ(read_csv_file(path("free/runs.csv")).cell(0, "supply_demand_ratio"), "");
  const std::string free = testing::slurp_existing(path("free/report.md"));
  EXPECT_NE(free.find("no `motor_supply_voltage`, checked against a default 24 V"), std::string::npos)
      << free;
  const bool over = *read_csv_file(path("free/runs.csv")).number(0, "peak_abs_voltage_V") > 24.0;
  EXPECT_NE(free.find(over ? "**1 runs demanded more than the supply"
                           : "No run demanded more than the supply."),
            std::string::npos) << free;
}

}  // namespace
}  // namespace twip
