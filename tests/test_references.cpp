// References (issue 13 part 7): s and heading continue across points unless given, v and
// heading_rate step or ramp; a ramp is tracked without the voltage spike of a jump.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "test_support.hpp"
#include "twip/controllers/state_feedback.hpp"
#include "twip/errors.hpp"
#include "twip/experiment/controller_spec.hpp"
#include "twip/models/models.hpp"
#include "twip/sim/metrics.hpp"
#include "twip/sim/simulate.hpp"

namespace twip {
namespace {

ReferencePoint point(double t, double v = 0.0, double rate = 0.0, bool ramp = false) {
  ReferencePoint p;
  p.t_s = t;
  p.v_mps = v;
  p.heading_rate_radps = rate;
  p.ramp = ramp;
  return p;
}

TEST(Reference, PositionAndHeadingContinueAcrossPointsUnlessGiven) {
  // The case: [{t: 0}, {t: 0.5, v: 0.5}, {t: 3, v: 0.5}] used to jump from s = 1.25 m
  // back to 0 at t = 3. Now s = 0.5 (t - 0.5) for t >= 0.5: 1.25 m at t = 3, 1.5 m at 3.5.
  Reference r;
  r.points = {point(0), point(0.5, 0.5), point(3, 0.5)};
  // Tolerance: a few roundings of values <= 2 (2^-53 * 2 * 4 ~ 1e-15).
  EXPECT_NEAR(r.at(3.0)[kS], 1.25, 1e-14);
  EXPECT_NEAR(r.at(3.5)[kS], 1.5, 1e-14);
  EXPECT_EQ(r.at(3.5)[kV], 0.5);
  // A given s or heading still steps to its value.
  ReferencePoint jump = point(4, 0.0, 1.0);
  jump.s_m = 0.0;
  jump.heading_rad = -1.0;
  r.points.push_back(jump);
  EXPECT_EQ(r.at(4.0)[kS], 0.0);
  EXPECT_NEAR(r.at(5.0)[kHeading], 0.0, 1e-15);  // -1 + 1 rad/s * 1 s
}

TEST(Reference, IsContinuousAtEveryPointWithoutGivenValues) {
  // Steps and ramps of v and heading_rate in every combination; s and heading must not jump:
  // over h = 1e-9 s they move at most max|v| h = 2e-9 (speeds <= 2), plus the rounding of
  // values <= 20 (~1e-14). Any jump left from the old semantics is >= 0.1 here.
  Reference r;
  r.points = {point(0.2, 1.0), point(0.7, -2.0, 3.0, true), point(1.1, 0.5, -1.0),
              point(2.0, 0.0, 0.0, true), point(2.5, 1.5, 2.0, false), point(4.0, 2.0, 0.5, true)};
  const double h = 1e-9;
  for (const ReferencePoint& p : r.points) {
    const State before = r.at(p.t_s - h), at = r.at(p.t_s);
    EXPECT_LE(std::abs(at[kS] - before[kS]), 2.0 * h + 1e-13) << p.t_s;
    EXPECT_LE(std::abs(at[kHeading] - before[kHeading]), 3.0 * h + 1e-13) << p.t_s;
    if (p.ramp) {  // a ramp also makes v and heading_rate continuous at its end
      EXPECT_LE(std::abs(at[kV] - before[kV]), 1e-6) << p.t_s;  // slope <= 5 m/s^2 times h
      EXPECT_LE(std::abs(at[kHeadingRate] - before[kHeadingRate]), 1e-6) << p.t_s;
    }
  }
}

TEST(Reference, ARampIsLinearInSpeedAndQuadraticInPosition) {
  // v ramps 0 -> 1 m/s over [0, 2] s (a = 0.5 m/s^2): v(1) = 0.5, s(1) = a/2 = 0.25,
  // s(2) = 1, then constant speed: s(3) = 2. heading_rate ramps -> 2 rad/s the same way.
  Reference r;
  r.points = {point(0), point(2, 1.0, 2.0, true)};
  EXPECT_NEAR(r.at(1.0)[kV], 0.5, 1e-15);
  EXPECT_NEAR(r.at(1.0)[kS], 0.25, 1e-15);
  EXPECT_NEAR(r.at(1.0)[kHeading], 0.5, 1e-15);
  EXPECT_NEAR(r.at(2.0)[kS], 1.0, 1e-15);
  EXPECT_NEAR(r.at(3.0)[kS], 2.0, 1e-15);
  EXPECT_NEAR(r.at(3.0)[kHeading], 4.0, 1e-15);
  // A first point with ramp ramps from rest at t = 0.
  Reference first;
  first.points = {point(2, 1.0, 0.0, true)};
  EXPECT_NEAR(first.at(1.0)[kS], 0.25, 1e-15);
  EXPECT_NEAR(first.position_at_point(0).first, 1.0, 1e-15);
}

TEST(Reference, ValidationNamesThePointAndKey) {
  Reference r;
  r.points = {point(1), point(0.5)};
  testing::expect_input_error([&] { validate_reference(r, "run controller", "reference"); },
                              {"run controller: reference[1].t: 0.5", "must increase"});
  r.points = {point(0, NAN)};
  testing::expect_input_error([&] { validate_reference(r, "src", "reference"); },
                              {"src: reference[0].v: ", "must be finite"});
}

/// Peak |V| of the reduced model with the default LQR (continuous) following `reference`
/// from rest, and that LQR's gain.
std::pair<double, GainMatrix> peak_voltage_following(const Reference& reference) {
  auto plant = make_plant("reduced", paper_robot_params(), ModelOptions{}, "test");
  const GainMatrix K = testing::default_lqr_gain(plant->linearize());
  ControllerOptions options;
  options.reference = reference;
  const StateFeedback controller("lqr", K, options);
  Scenario s;
  s.duration_s = 5.0;
  s.output_period_s = 0.001;
  const Trajectory traj = simulate(*plant, controller, s);
  EXPECT_EQ(traj.status, RunStatus::ok) << traj.reason;
  return {compute_metrics(traj, reference).peak_abs_voltage_V, K};
}

TEST(ReferenceTracking, ARampIsTrackedWithoutAVoltageSpike) {
  // A speed step of dv makes the reference state jump while the robot's cannot: the demand
  // jumps by |K(:, v)| dv at once (the old s reset of the issue added |K(:, s)| 1.25 m: 212 V).
  // A ramp over T leaves no jump: the loop sees the acceleration a = dv / T. Quasi-statically
  // the wheels then need the torque of accelerating the whole robot, M_eff a r, with
  // M_eff = M_p + 2 M_w + 2 I_w / r^2, i.e. V_a = M_eff a r R / (2 k_m) per motor, plus the
  // back-EMF of the final speed, k_e dv / r. The transient lean into the acceleration (the
  // non-minimum-phase start) at most doubles that; the bound is 2 (V_a + V_emf).
  const RobotParams p = paper_robot_params();
  const double dv = 0.5, T = 1.0, a = dv / T;
  Reference ramp, step;
  ramp.points = {point(0), point(T, dv, 0.0, true)};
  step.points = {point(0), point(T, dv)};
  const auto [ramp_peak, K] = peak_voltage_following(ramp);
  const double step_peak = peak_voltage_following(step).first;
  const double r = p.wheel_radius;
  const double m_eff = p.chassis_mass + 2 * p.wheel_mass + 2 * p.wheel_inertia / (r * r);
  const double quasi_static = m_eff * a * r * p.motor_resistance / (2 * p.motor_torque_constant) +
                              p.motor_back_emf_constant * dv / r;
  const double jump = std::abs(K(0, kV)) * dv;
  std::printf("ramp peak %.3g V, step peak %.3g V, |K_v| dv %.3g V, quasi-static %.3g V, "
              "old s reset |K_s| 1.25 m = %.3g V\n",
              ramp_peak, step_peak, jump, quasi_static, std::abs(K(0, kS)) * 1.25);
  EXPECT_LE(ramp_peak, 2.0 * quasi_static);
  // The step's demand includes its jump; 1e-6: the robot at rest has drifted by ~1e-9 by T.
  EXPECT_GE(step_peak, jump * (1 - 1e-6));
  EXPECT_LT(ramp_peak, step_peak);
}

}  // namespace
}  // namespace twip
