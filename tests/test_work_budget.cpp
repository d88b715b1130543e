// The work budget of a run (issue 11): integration ends with a clear reason after a bounded
// number of steps, whatever the wall clock; options that cannot finish are refused up front.
#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <fstream>

#include "test_support.hpp"
#include "twip/errors.hpp"
#include "twip/format.hpp"
#include "twip/controllers/state_feedback.hpp"
#include "twip/models/models.hpp"
#include "twip/sim/simulate.hpp"

namespace {

using twip::testing::describe;
using twip::testing::expect_input_error;
using twip::testing::run_cli;

/// A plant whose steps are capped at 1 ms by max_step, so reaching t needs >= t / 1 ms steps:
/// a budget of 500 steps must stop it between 0.5 s and 0.6 s (the budget is checked per step
/// on the ODE plants, per 1000 internal steps at most on the full model's Simbody integrator).
void expect_budget_stops(const std::string& model, double latest_stop_s) {
  twip::ModelOptions options;
  options.max_step_s = 1e-3;
  options.max_steps_per_run = 500;
  auto plant = twip::make_plant(model, twip::paper_robot_params(), options);
  twip::State y0 = twip::State::Zero();
  plant->reset(y0);
  try {
    for (int k = 1; k <= 100; ++k) plant->advance_to(0.1 * k);
    FAIL() << model << ": 10 s at 1 ms steps passed a 500-step budget";
  } catch (const twip::SimulationError& e) {
    EXPECT_NE(std::string(e.what()).find("work budget of 500 integration steps is used up"),
              std::string::npos)
        << e.what();
  }
  const twip::IntegratorStats s = plant->stats();
  EXPECT_GE(s.steps + s.failed_steps, 500) << model;
  EXPECT_LE(plant->observe().t_s, latest_stop_s) << model;
}

TEST(WorkBudget, EveryModelStopsOnceItsStepBudgetIsUsedUp) {
  expect_budget_stops("paper", 0.6);
  expect_budget_stops("reduced", 0.6);
  // The full model checks every <= 1000 internal steps: at most 1.5 s of 1 ms steps.
  expect_budget_stops("full", 1.6);
}

TEST(WorkBudget, ABudgetBelowOneStepIsRefused) {
  twip::ModelOptions options;
  options.max_steps_per_run = 0;
  expect_input_error([&] { twip::make_plant("reduced", twip::paper_robot_params(), options); },
                     {"max_steps_per_run", "0", "must be >= 1"});
}

TEST(WorkBudget, AFullModelTooStiffToIntegrateIsRefusedNamingTheLimit) {
  twip::RobotParams p = twip::paper_robot_params();
  p.motor_inductance = 1e-15;  // L/R = 3.3e-16 s: this hung for minutes before
  expect_input_error([&] { twip::make_plant("full", p, {}); },
                     {"motor_inductance: 1e-15", "L/R = " + twip::format_number(1e-15 / 3.0) + " s is below 1e-06 s",
                      "use 0", "at least 3e-06 H"});
  p.motor_inductance = 1e-5;  // L/R = 3.3e-6 s: integrable (0.2 s of CPU per 10 ms)
  EXPECT_NO_THROW(twip::make_plant("full", p, {}));
}

TEST(WorkBudget, TheOdeModelsRefuseAnInductanceTheyWouldIgnore) {
  twip::RobotParams p = twip::paper_robot_params();
  p.motor_inductance = 1e-3;
  for (const std::string model : {"paper", "reduced"})
    expect_input_error([&] { twip::make_plant(model, p, {}); },
                       {model + " model: motor_inductance: 0.001", "no armature inductance"});
  EXPECT_NO_THROW(twip::make_plant("full", p, {}));
}

TEST(WorkBudget, TheCliRefusesATinyInductanceAtOnceWithExitTwo) {
  const auto r = run_cli({"simulate", "--model", "full", "--set", "motor_inductance=1e-15", "--x0",
                          "pitch=0.1", "--controller", "lqr", "--duration", "0.001", "-o",
                          "/tmp/twip_work_budget_never.csv"},
                         std::filesystem::temp_directory_path());
  EXPECT_EQ(r.exit_code, 2) << describe(r);
  EXPECT_NE(r.err.find("motor_inductance: 1e-15"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists("/tmp/twip_work_budget_never.csv"));
}

/// With the stop flag already set, advance_to over a long interval (10 s at <= 1 ms steps)
/// must give up within the polling period of 1000 steps instead of finishing the interval.
void expect_stop_flag_ends_a_long_interval(const std::string& model) {
  twip::ModelOptions options;
  options.max_step_s = 1e-3;
  auto plant = twip::make_plant(model, twip::paper_robot_params(), options);
  plant->reset(twip::State::Zero());
  std::atomic<bool> stop{true};
  plant->set_stop_flag(&stop);
  EXPECT_THROW(plant->advance_to(10.0), twip::Interrupted) << model;
  const twip::IntegratorStats s = plant->stats();
  EXPECT_LE(s.steps + s.failed_steps, 1000) << model;
  EXPECT_LT(plant->observe().t_s, 1.01) << model;  // 1000 steps of <= 1 ms
  plant->set_stop_flag(nullptr);
  EXPECT_NO_THROW(plant->advance_to(plant->observe().t_s + 0.01)) << model;
}

TEST(WorkBudget, TheStopFlagEndsALongIntervalOnEveryModel) {
  for (const std::string model : {"paper", "reduced", "full"}) expect_stop_flag_ends_a_long_interval(model);
}

TEST(WorkBudget, ARunWithMoreControlStepsThanTheBudgetIsRefusedUpFront) {
  const auto r = run_cli({"simulate", "--model", "reduced", "--controller", "lqr", "--control-dt",
                          "1e-9", "--duration", "10", "-o", "/tmp/twip_work_budget_never.csv"},
                         std::filesystem::temp_directory_path());
  EXPECT_EQ(r.exit_code, 2) << describe(r);
  EXPECT_NE(r.err.find("control_dt: 1e-09: more than 2000000 control steps in 10 s"), std::string::npos)
      << r.err;
}

TEST(WorkBudget, TheUpFrontControlStepLimitIsThePlantsOwnBudget) {
  // 10 s at 1 ms = 10,000 control steps: within the default budget (2e6), beyond a plant
  // whose budget was lowered to 5,000; the refusal must come from the plant's own figure.
  for (const std::string model : {"reduced", "full"}) {
    twip::ModelOptions options;
    options.max_steps_per_run = 5000;
    auto plant = twip::make_plant(model, twip::paper_robot_params(), options);
    EXPECT_EQ(plant->max_steps_per_run(), 5000) << model;
    twip::ControllerOptions sampled;
    sampled.sample_period_s = 1e-3;
    const twip::StateFeedback lqr("lqr", twip::testing::default_lqr_gain(plant->linearize()),
                                  sampled);
    twip::Scenario scenario;
    scenario.duration_s = 10.0;
    expect_input_error([&] { twip::simulate(*plant, lqr, scenario, "scenario"); },
                       {"control_dt", "more than 5000 control steps in 10 s"});
    EXPECT_EQ(plant->stats().steps, 0) << model << ": refused before any integration";
  }
}

TEST(WorkBudget, TheBudgetIsAnExperimentKeyAndASimulateFlag) {
  // 1 s at 1 kHz = 1000 control steps, each needing an integration step: a budget of 100
  // set by the flag or the file reaches the plant, and simulate refuses the run up front
  // with that figure (the default budget, 2e6, would run it).
  const auto dir = std::filesystem::temp_directory_path() / "twip_work_budget_key";
  std::filesystem::create_directories(dir);
  const std::string refusal = "control_dt: 0.001: more than 100 control steps in 1 s";
  const auto r = run_cli({"simulate", "--model", "reduced", "--controller", "lqr", "--control-dt",
                          "0.001", "--duration", "1", "--x0", "pitch=0.1", "--max-steps-per-run",
                          "100", "-o", "flag.csv"},
                         dir);
  EXPECT_EQ(r.exit_code, 2) << describe(r);
  EXPECT_NE(r.err.find(refusal), std::string::npos) << r.err;
  const auto bad = run_cli({"simulate", "--model", "reduced", "--max-steps-per-run", "0", "-o", "x.csv"}, dir);
  EXPECT_EQ(bad.exit_code, 2) << describe(bad);
  EXPECT_NE(bad.err.find("--max-steps-per-run: 0"), std::string::npos) << bad.err;
  {
    std::ofstream f(dir / "budget.yaml");
    f << "name: budget\nrobot: " << twip::testing::source_file("models/paper.yaml")
      << "\nmodels: [reduced]\nmodel_options: {max_steps_per_run: 100}\n"
         "controllers:\n  - {name: lqr, type: lqr, control_dt: 0.001}\n"
         "scenarios:\n  - {name: tilt, x0: {pitch: 0.1}, duration: 1}\n";
  }
  const auto study = run_cli({"run", "budget.yaml", "-o", "out", "--quiet", "--no-report"}, dir);
  EXPECT_EQ(study.exit_code, 0) << describe(study);
  const std::string runs = twip::testing::slurp_existing(dir / "out" / "runs.csv");
  EXPECT_NE(runs.find(",error,run scenario: " + refusal), std::string::npos) << runs;
  std::filesystem::remove_all(dir);
}

TEST(WorkBudget, AStartBeyondThePhysicalRangeDivergesAtOnce) {
  // heading_rate 1e6 rad/s > the 1e3 divergence limit: before, the full model integrated its
  // first 10 ms interval for about a minute before saying so.
  const auto path = std::filesystem::temp_directory_path() / "twip_work_budget_start.csv";
  const auto r = run_cli({"simulate", "--model", "full", "--controller", "none", "--x0",
                          "heading_rate=1e6", "--duration", "0.2", "-o", path.string()},
                         std::filesystem::temp_directory_path());
  EXPECT_EQ(r.exit_code, 3) << describe(r);
  EXPECT_NE(r.err.find("left the physical range at t = 0 s"), std::string::npos) << r.err;
  std::filesystem::remove(path);
}

}  // namespace
