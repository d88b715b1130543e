// Windup under the 12 V supply limit: a position step that saturates the motors winds up an
// integrator that keeps integrating (anti_windup: none); the anti-windup versions (LQI's
// conditional integration, PISMC's back-calculation, twip/controllers/) recover as the
// unsaturated loop does. Reduced model, paper robot.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "twip/controllers/lqi.hpp"
#include "twip/controllers/pismc.hpp"
#include "twip/design/control_design.hpp"
#include "twip/models/models.hpp"
#include "twip/sim/simulate.hpp"
#include "integral_action_support.hpp"

namespace twip {
namespace {

constexpr double kSupply_V = 12.0;

/// What a step response shows of windup.
struct StepResponse {
  RunStatus status = RunStatus::ok;
  double overshoot_m = 0.0;  ///< max (s - step), beyond the target
  double saturated_s = 0.0;  ///< time with some motor at the supply limit
};

/// The response of `controller` to a step of the s reference to step_m at t = 0 (15 s).
StepResponse step_response(const Controller& controller, double step_m) {
  const auto plant = make_plant("reduced", RobotParams{});
  Scenario scenario;
  scenario.duration_s = 15.0;
  scenario.output_period_s = 0.005;
  const Trajectory t = simulate(*plant, controller, scenario);
  StepResponse r{t.status};
  for (const Observation& o : t.samples) {
    r.overshoot_m = std::max(r.overshoot_m, o.y[kS] - step_m);
    if (o.voltages.cwiseAbs().maxCoeff() >= kSupply_V - 1e-9) r.saturated_s += 0.005;
  }
  return r;
}

/// Options with the s reference stepped to step_m at t = 0, the supply limit (0 = none) and
/// the sample period.
ControllerOptions stepped(double step_m, double limit_V, double period_s) {
  ControllerOptions o;
  o.saturation_V = limit_V;
  o.sample_period_s = period_s;
  ReferencePoint p;
  p.s_m = step_m;
  o.reference.points = {p};
  return o;
}

TEST(Windup, LqiConditionalIntegrationRecoversAsTheUnsaturatedLoopWhereNoneWindsUp) {
  // A 4 cm step with a stiff integrator (q_i = 1e4): the command saturates at once (K_s 4 cm
  // is ~14 V) and the s error, integrating at 4 cm s per second while saturated, adds k_i ~850
  // V/(m s) times it. Plain integration stays saturated about twice as long and overshoots
  // more; conditional integration holds xi while saturated, so after the short saturated
  // interval the loop is the linear one: its overshoot is the unsaturated loop's (the linear
  // LQI's own step overshoot, from its integrator zero) within 5 %.
  const LinearModel lin = make_plant("reduced", RobotParams{})->linearize();
  const LqiGain gain = lqi_gain(lin, testing::bryson_Q(), 1e4, testing::bryson_R());
  const double step = 0.04;
  const StepResponse linear = step_response(Lqi("lqi", gain, true, stepped(step, 0.0, 0.0)), step);
  const StepResponse none =
      step_response(Lqi("lqi", gain, false, stepped(step, kSupply_V, 0.0)), step);
  const StepResponse held =
      step_response(Lqi("lqi", gain, true, stepped(step, kSupply_V, 0.0)), step);
  std::printf("LQI 4 cm step: unsaturated overshoot %.4g m; none %.4g m, saturated %.3g s; "
              "conditional %.4g m, saturated %.3g s\n",
              linear.overshoot_m, none.overshoot_m, none.saturated_s, held.overshoot_m,
              held.saturated_s);
  ASSERT_EQ(none.status, RunStatus::ok);
  ASSERT_EQ(held.status, RunStatus::ok);
  EXPECT_GT(held.saturated_s, 0.0);  // the scenario does saturate
  EXPECT_GT(none.saturated_s, 1.5 * held.saturated_s);
  EXPECT_GT(none.overshoot_m, held.overshoot_m + 5e-4);
  EXPECT_LT(held.overshoot_m, 1.05 * linear.overshoot_m);
}

TEST(Windup, PismcBackCalculationRecoversAStepThatPlainIntegrationLosesTheRobotOn) {
  // The paper's PISMC (eta 100, its C, the decoupled pole placement, sgn switching, 1 kHz) at
  // 12 V: its switching term alone asks (C B)^-1 eta^2 ~ hundreds of volts, so the motors are
  // saturated whenever sigma != 0. With z' = C (A - B K) e regardless, z integrates a motion the
  // saturated robot does not make, sigma grows and the switching keeps the wrong sign: after a
  // 2 cm step the robot falls. Back-calculation keeps sigma' = -eta^2 sgn(sigma) with the
  // applied input, so sigma stays bounded and the robot settles; its overshoot is bounded by
  // a quarter of the step (the sliding motion e' = (A - B K) e has real poles -1 ... -80, so
  // what overshoot there is comes from the switching's chattering).
  const LinearModel lin = make_plant("reduced", RobotParams{})->linearize();
  Eigen::VectorXcd balance(4), heading(2);
  balance << -1, -9, -50, -80;
  heading << -100, -150;
  const GainMatrix K = place_decoupled(lin.A, lin.B, balance, heading);
  const double step = 0.02;
  const auto pismc = [&](bool back_calculation) {
    return Pismc(PismcDesign{lin.A, lin.B, K, paper_sliding_surface(), 100.0, 0.0,
                             back_calculation},
                 stepped(step, kSupply_V, 0.001));
  };
  const StepResponse none = step_response(pismc(false), step);
  const StepResponse back = step_response(pismc(true), step);
  std::printf("PISMC 2 cm step: none %s after %.3g s saturated; back-calculation %s, "
              "overshoot %.4g m\n",
              to_string(none.status), none.saturated_s, to_string(back.status), back.overshoot_m);
  EXPECT_EQ(none.status, RunStatus::fell);
  EXPECT_EQ(back.status, RunStatus::ok);
  EXPECT_LT(back.overshoot_m, 0.25 * step);
}

}  // namespace
}  // namespace twip
