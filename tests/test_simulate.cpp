// The simulation loop: sampling, exactness against the linear solution, failure paths.
#include <cmath>
#include <cstdio>
#include <sstream>

#include <Eigen/Dense>
#include <unsupported/Eigen/MatrixFunctions>
#include <gtest/gtest.h>

#include "test_support.hpp"

#include "twip/controllers/state_feedback.hpp"
#include "twip/experiment/controller_spec.hpp"
#include "twip/errors.hpp"
#include "twip/design/control_design.hpp"
#include "twip/models/models.hpp"
#include "twip/models/reduced_models.hpp"
#include "twip/sim/metrics.hpp"
#include "twip/sim/simulate.hpp"

namespace twip {
namespace {

GainMatrix lqr_gain(const LinearModel& lin) { return testing::default_lqr_gain(lin); }

TEST(Simulate, SmallMotionEqualsTheLinearClosedLoopSolution) {
  // From 1e-4 rad the neglected terms are quadratic (pitch^2, rate^2): their effect relative
  // to the motion is O(|y|) times small coefficients, ~6e-9 measured here. 1e-6 of the peak
  // state leaves room for the integrator (tolerance 1e-12) yet a 1e-4 relative error in any
  // entry of A or B would exceed it.
  ModelOptions options;
  options.accuracy = 1e-12;
  auto plant = make_reduced_model(RobotParams{}, options);
  const LinearModel lin = plant->linearize();
  const GainMatrix K = lqr_gain(lin);
  const StateFeedback controller("lqr", K);
  Scenario scenario;
  scenario.initial_state[kPitch] = 1e-4;
  scenario.initial_state[kHeadingRate] = 1e-4;
  scenario.duration_s = 2.0;
  scenario.output_period_s = 0.01;
  const Trajectory traj = simulate(*plant, controller, scenario);
  ASSERT_EQ(traj.status, RunStatus::ok);
  const StateMatrix closed = lin.A - lin.B * K;
  double peak = 0.0;
  for (const Observation& o : traj.samples) peak = std::max(peak, o.y.norm());
  double worst = 0.0;
  for (const Observation& o : traj.samples) {
    const State expected = (closed * o.t_s).exp() * scenario.initial_state;
    worst = std::max(worst, (o.y - expected).norm() / peak);
  }
  EXPECT_LT(worst, 1e-6);
  RecordProperty("worst_relative_difference", std::to_string(worst));
  std::printf("nonlinear vs linear closed loop: max |y - y_lin| / max |y| = %.3g\n", worst);
  EXPECT_GT(worst, 0.0);  // the models are different: nonlinear vs linear
}

TEST(Simulate, SampledControlHoldsTheVoltageBetweenInstants) {
  auto plant = make_reduced_model(RobotParams{}, ModelOptions{});
  const GainMatrix K = lqr_gain(plant->linearize());
  ControllerOptions options;
  options.sample_period_s = 0.01;
  const StateFeedback controller("lqr", K, options);
  Scenario scenario;
  scenario.initial_state[kPitch] = 0.1;
  scenario.duration_s = 0.2;
  scenario.output_period_s = 0.001;
  const Trajectory traj = simulate(*plant, controller, scenario);
  ASSERT_EQ(traj.status, RunStatus::ok);
  ASSERT_EQ(traj.samples.size(), 201u);
  for (size_t i = 0; i < traj.samples.size(); ++i) {
    const Observation& o = traj.samples[i];
    const size_t instant = (i / 10) * 10;  // the last control instant at or before o.t_s
    const Input expected = -K * traj.samples[instant].y;
    EXPECT_NEAR((o.voltages - expected).norm(), 0.0, 1e-9 * (1 + expected.norm())) << o.t_s;
  }
}

TEST(Simulate, SampledControlConvergesToContinuousAsThePeriodShrinks) {
  // A zero-order hold perturbs the loop by O(T): the error against continuous control must
  // shrink about tenfold per tenfold smaller T (asserted as at least fivefold).
  auto plant = make_reduced_model(RobotParams{}, ModelOptions{});
  const GainMatrix K = lqr_gain(plant->linearize());
  Scenario scenario;
  scenario.initial_state[kPitch] = 0.1;
  scenario.duration_s = 1.0;
  scenario.output_period_s = 0.01;
  const Trajectory reference = simulate(*plant, StateFeedback("lqr", K), scenario);
  double previous = INFINITY;
  for (double period : {1e-2, 1e-3, 1e-4}) {
    ControllerOptions options;
    options.sample_period_s = period;
    const Trajectory t = simulate(*plant, StateFeedback("lqr", K, options), scenario);
    ASSERT_EQ(t.samples.size(), reference.samples.size());
    double error = 0.0;
    for (size_t i = 0; i < t.samples.size(); ++i)
      error = std::max(error, std::abs(t.samples[i].y[kPitch] - reference.samples[i].y[kPitch]));
    EXPECT_LT(error, previous / 5.0) << "period " << period;
    previous = error;
  }
}

TEST(Simulate, ARobotWithoutControlFallsAndTheRunSaysSo) {
  auto plant = make_reduced_model(RobotParams{}, ModelOptions{});
  Scenario scenario;
  scenario.initial_state[kPitch] = 0.1;
  scenario.stop_pitch_rad = 1.0;
  const Trajectory traj = simulate(*plant, ZeroVoltage(), scenario);
  EXPECT_EQ(traj.status, RunStatus::fell);
  EXPECT_NE(traj.reason.find("fall limit"), std::string::npos);
  EXPECT_GT(std::abs(traj.samples.back().y[kPitch]), 1.0);
  EXPECT_LT(traj.samples.back().t_s, 2.0);  // a 7 cm pendulum falls in well under 2 s
  EXPECT_TRUE(compute_metrics(traj).fell);
}

TEST(Simulate, AnAbsurdGainIsStoppedAsDivergedWithoutNaN) {
  auto plant = make_reduced_model(RobotParams{}, ModelOptions{});
  GainMatrix K = GainMatrix::Zero();
  K(0, kPitch) = K(1, kPitch) = 1e9;  // wrong sign and absurd: a runaway
  Scenario scenario;
  scenario.initial_state[kPitch] = 0.1;
  const Trajectory traj = simulate(*plant, StateFeedback("absurd", K), scenario);
  EXPECT_NE(traj.status, RunStatus::ok);
  for (const Observation& o : traj.samples) {
    EXPECT_TRUE(o.y.allFinite());
    EXPECT_TRUE(o.voltages.allFinite());
  }
}

TEST(Simulate, AVoltageOffsetActsFromItsTimeOn) {
  auto plant = make_reduced_model(RobotParams{}, ModelOptions{});
  Scenario scenario;
  scenario.duration_s = 2.0;
  scenario.output_period_s = 0.05;
  scenario.voltage_offset_V = Input(1.0, -1.0);
  scenario.voltage_offset_from_s = 1.0;
  const Trajectory traj = simulate(*plant, ZeroVoltage(), scenario);
  ASSERT_EQ(traj.status, RunStatus::ok);
  for (const Observation& o : traj.samples) {
    if (o.t_s < 1.0) {
      EXPECT_EQ(o.y[kHeading], 0.0);
      EXPECT_EQ(o.voltages, Input::Zero());
    } else {
      EXPECT_EQ(o.voltages, Input(1.0, -1.0));
      if (o.t_s > 1.0) EXPECT_GT(o.y[kHeading], 0.0);  // V_R > V_L turns left
    }
  }
}

TEST(Simulate, AZeroOffsetStepChangesNothingForASampledControllerWithState) {
  // A voltage offset of 0 V that "steps in" at a control instant or between two must leave a
  // sampled PISMC run bit-identical: the step-in may re-issue the held command but must not
  // advance the digital integrator z (it did once, integrating twice at that instant).
  auto plant = make_reduced_model(RobotParams{}, ModelOptions{});
  const LinearModel lin = ReducedDynamics{RobotParams{}}.linearization();
  ControllerSpec spec;
  spec.type = "pismc";
  spec.options.sample_period_s = 0.001;
  const auto pismc = build_controller(spec, lin, "test");
  Scenario scenario;
  scenario.duration_s = 0.2;
  scenario.initial_state[kPitch] = 0.1;
  const Trajectory plain = simulate(*plant, *pismc, scenario);
  // At a control instant the run is bit-identical.
  scenario.voltage_offset_from_s = 0.05;  // offset stays 0 V
  const Trajectory at_instant = simulate(*plant, *pismc, scenario);
  ASSERT_EQ(at_instant.samples.size(), plain.samples.size());
  for (size_t k = 0; k < plain.samples.size(); ++k) {
    ASSERT_EQ(at_instant.samples[k].y, plain.samples[k].y) << "sample " << k;
    ASSERT_EQ(at_instant.samples[k].z, plain.samples[k].z) << "sample " << k;
  }
  // Between two instants the extra integration stop changes the adaptive steps, so the runs
  // agree to the integrator's accuracy (1e-8) only; an extra z step would be O(T z') ~ 1e-3.
  scenario.voltage_offset_from_s = 0.0505;
  const Trajectory between = simulate(*plant, *pismc, scenario);
  ASSERT_EQ(between.samples.size(), plain.samples.size());
  for (size_t k = 0; k < plain.samples.size(); ++k) {
    EXPECT_LT((between.samples[k].y - plain.samples[k].y).cwiseAbs().maxCoeff(), 1e-6) << k;
    EXPECT_LT((between.samples[k].z - plain.samples[k].z).cwiseAbs().maxCoeff(), 1e-6) << k;
  }
}

TEST(Simulate, RejectsImpossibleScenarios) {
  auto plant = make_reduced_model(RobotParams{}, ModelOptions{});
  Scenario bad;
  bad.duration_s = -1.0;
  EXPECT_THROW(simulate(*plant, ZeroVoltage(), bad), InputError);
  bad = Scenario{};
  bad.output_period_s = 0.0;
  EXPECT_THROW(simulate(*plant, ZeroVoltage(), bad), InputError);
  bad = Scenario{};
  bad.stop_pitch_rad = 4.0;
  EXPECT_THROW(simulate(*plant, ZeroVoltage(), bad), InputError);
}

/// Zero volts until `from_s`, then NaN: a controller whose output breaks mid-run.
class NanFrom final : public Controller {
 public:
  NanFrom(double from_s, ControllerOptions options) : Controller(std::move(options)), from_(from_s) {}
  std::string name() const override { return "nan_from"; }
  Input law(double t, const State&, const Eigen::VectorXd&) const override {
    return t >= from_ ? Input::Constant(NAN) : Input::Zero();
  }

 private:
  double from_;
};

TEST(Simulate, ANonFiniteCommandEndsTheRunBeforeAnySampleStoresIt) {
  // Sampled: the first NaN command (control instant t = 0.05) is refused before the plant
  // holds it, on the reduced and the full model alike (the full model's set_voltages would
  // otherwise refuse it as bad input, status error): the trajectory (and so the CSV and
  // rms_voltage_V) ends at the last finite sample.
  ControllerOptions options;
  options.sample_period_s = 0.01;
  Scenario scenario;
  scenario.duration_s = 0.2;
  scenario.output_period_s = 0.01;
  for (const std::string model : {"reduced", "full"}) {
    SCOPED_TRACE(model);
    auto plant = twip::make_plant(model, RobotParams{}, ModelOptions{}, "test");
    const Trajectory traj = simulate(*plant, NanFrom(0.045, options), scenario);
    EXPECT_EQ(traj.status, RunStatus::diverged);
    EXPECT_EQ(traj.reason, "the controller returned non-finite voltages");
    ASSERT_EQ(traj.samples.size(), 5u);  // t = 0 ... 0.04
    for (const Observation& o : traj.samples) EXPECT_TRUE(o.voltages.allFinite()) << o.t_s;
    EXPECT_TRUE(std::isfinite(compute_metrics(traj).rms_voltage_V));
    // A NaN from the start stores nothing at all.
    const Trajectory at_once = simulate(*plant, NanFrom(0.0, options), scenario);
    EXPECT_EQ(at_once.status, RunStatus::diverged);
    EXPECT_EQ(at_once.reason, "the controller returned non-finite voltages");
    EXPECT_TRUE(at_once.samples.empty());
  }
  // Continuous: the law is evaluated inside the plant; the sample that would store a NaN
  // voltage ends the run instead.
  auto plant = make_reduced_model(RobotParams{}, ModelOptions{});
  const Trajectory continuous = simulate(*plant, NanFrom(0.045, ControllerOptions{}), scenario);
  EXPECT_EQ(continuous.status, RunStatus::diverged);
  for (const Observation& o : continuous.samples) EXPECT_TRUE(o.voltages.allFinite()) << o.t_s;
  EXPECT_LE(continuous.samples.size(), 5u) << "no sample at or after the first NaN";
}

TEST(Simulate, PermanentSaturationStopsSampledAndContinuousRunsAlike) {
  // A 0.05 V supply cannot catch a 5 deg tilt: the commands sit at the limit from the first
  // event on (a control instant, sampled: the held command; an output instant, continuous:
  // the law's output), and the run stops max_saturated_s later.
  auto plant = make_reduced_model(RobotParams{}, ModelOptions{});
  const GainMatrix K = lqr_gain(plant->linearize());
  Scenario scenario;
  scenario.initial_state[kPitch] = 0.0873;
  scenario.duration_s = 1.0;
  scenario.max_saturated_s = 0.1;
  const struct {
    double period, first, stop;
  } cases[] = {{0.001, 0.001, 0.101}, {0.0, 0.01, 0.11}};
  for (const auto& c : cases) {
    ControllerOptions options;
    options.saturation_V = 0.05;
    options.sample_period_s = c.period;
    const Trajectory traj = simulate(*plant, StateFeedback("lqr", K, options), scenario);
    ASSERT_EQ(traj.status, RunStatus::saturated) << c.period << ": " << traj.reason;
    std::ostringstream reason;
    reason << "the V_R command stayed at the +0.05 V supply limit from t = " << c.first
           << " s to t = " << c.stop << " s (max_saturated 0.1 s)";
    EXPECT_EQ(traj.reason, reason.str()) << c.period;
    EXPECT_DOUBLE_EQ(traj.samples.back().t_s, c.stop) << c.period;
  }
}

}  // namespace
}  // namespace twip
