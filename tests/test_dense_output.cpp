// Dense output (issue 12 part 2): output instants are not input changes, so the full model
// interpolates them instead of stopping its integrator there; every input change still stops
// it exactly.
#include <gtest/gtest.h>

#include <cmath>

#include "test_support.hpp"
#include "twip/models/full_model.hpp"
#include "twip/sim/simulate_stages.hpp"

namespace twip {
namespace {

State tilted() {
  State y = State::Zero();
  y[kPitch] = 0.1;
  return y;
}

/// u = -K y with the stabilizing gain of test_support.hpp.
FeedbackLaw lqr_law() {
  const GainMatrix K = twip::testing::stabilizing_gain();
  FeedbackLaw law;
  law.voltages = [K](double, const State& y, const Eigen::VectorXd&) -> Input { return -K * y; };
  return law;
}

TEST(DenseOutput, InterpolatedSamplesEqualExactStopsAndTakeFewerSteps) {
  FullModel exact(RobotParams{}, ModelOptions{}), dense(RobotParams{}, ModelOptions{});
  for (FullModel* model : {&exact, &dense}) {
    model->reset(tilted());
    model->set_feedback(lqr_law());
  }
  double worst = 0.0, worst_slip = 0.0;
  for (int k = 1; k <= 1000; ++k) {  // 1 s at 1 ms output; no input change before 1 s
    exact.advance_to(1e-3 * k);
    dense.advance_to_output(1e-3 * k, 1.0);
    const Observation a = exact.observe(), b = dense.observe();
    ASSERT_EQ(b.t_s, a.t_s);
    worst = std::max(worst, (a.y - b.y).cwiseAbs().maxCoeff());
    worst_slip = std::max(worst_slip, b.slip_speed_mps);
  }
  // Both are error-controlled at accuracy 1e-8 per step; the cubic Hermite interpolant adds
  // O(h^4) with steps h of a few ms on motions of rate <= ~20 1/s: ~1e-7 of the 0.1 rad
  // motion at most. 1e-6 rad / rad/s leaves margin and still fails for an interpolant off by
  // one step (the state changes by ~1e-4 per ms).
  EXPECT_LT(worst, 1e-6);
  EXPECT_LT(worst_slip, 1e-9);  // interpolated states are projected onto the constraints
  // Stopping at every 1 ms sample takes >= 1000 steps; stepping through them far fewer.
  EXPECT_GE(exact.stats().steps, 1000);
  EXPECT_LT(dense.stats().steps, exact.stats().steps / 2);
  std::printf("[ figures  ] dense vs exact 1 ms output over 1 s: max |dy| %.3g, steps %ld vs %ld\n",
              worst, dense.stats().steps, exact.stats().steps);
}

TEST(DenseOutput, InputChangeAfterAnInterpolatedSampleActsAtTheReportedTime) {
  // A caller that breaks the promise (changes the voltages before the limit it gave) gets the
  // change at the reported time: same trajectory as with an exact stop there.
  FullModel exact(RobotParams{}, ModelOptions{}), dense(RobotParams{}, ModelOptions{});
  exact.reset(tilted());
  dense.reset(tilted());
  exact.advance_to(0.2);
  dense.advance_to_output(0.2, 1.0);  // may step past 0.2
  for (FullModel* model : {&exact, &dense}) {
    model->set_voltages(Input(1.0, -0.5));
    model->advance_to(0.4);
  }
  // Same inputs from the same state at 0.2 s (the interpolated one, within ~1e-8): the open
  // loop falls, so differences grow by ~e^(14 * 0.2) ~ 16; 1e-6 leaves margin.
  EXPECT_LT((exact.observe().y - dense.observe().y).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_EQ(dense.observe().t_s, 0.4);
}

TEST(DenseOutput, ScheduleSeparatesOutputsFromInputChanges) {
  Scenario scenario;
  scenario.duration_s = 1.0;
  scenario.output_period_s = 0.01;
  Disturbance push;
  push.t_s = 0.235;
  push.duration_s = 0.1;
  scenario.disturbances.push_back(push);
  EventSchedule continuous(scenario, 0.0, false);
  EXPECT_DOUBLE_EQ(continuous.next_stop(), 0.01);
  EXPECT_DOUBLE_EQ(continuous.next_input_change(), 0.235);  // the push, not an output
  EventSchedule sampled(scenario, 0.001, false);
  EXPECT_DOUBLE_EQ(sampled.next_input_change(), 0.001);  // the next control instant
  Scenario quiet = scenario;
  quiet.disturbances.clear();
  EXPECT_DOUBLE_EQ(EventSchedule(quiet, 0.0, false).next_input_change(), 1.0);  // the end
}

}  // namespace
}  // namespace twip
