// Trims of the mujoco plant: its soft contact's own steady motions (docs/models.md, "mujoco:
// trim"), not the rigid-rolling ones.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "test_support.hpp"
#include "twip/controllers/trim_offset.hpp"
#include "twip/design/control_design.hpp"
#include "twip/design/trim.hpp"
#include "twip/experiment/controller_kinds.hpp"
#include "twip/experiment/run_plan.hpp"
#include "twip/models/models.hpp"
#include "twip/models/mujoco_model.hpp"
#include "twip/sim/simulate.hpp"

namespace twip {
namespace {

using testing::expect_input_error;

OperatingPoint point_of(double v, double w, double slope = 0.0) {
  OperatingPoint p;
  p.v_mps = v;
  p.heading_rate_radps = w;
  p.slope_rad = slope;
  return p;
}

Trim trim_of(const Plant& plant, const OperatingPoint& point) {
  TrimRequest request;
  request.point = point;
  return find_trim(plant, request);
}

void print_motion(const char* label, const MujocoSteadyMotion& m) {
  std::printf("[ figures  ] %s: pitch %.6g rad, V %.6g / %.6g V, roll %.4g rad, side slip %.4g "
              "m/s, creep %.4g / %.4g rad/s, penetration %.5g / %.5g m, residual %.2g (%d steps)\n",
              label, m.pitch_rad, m.u[0], m.u[1], m.roll_rad, m.lateral_speed_mps,
              m.creep_R_radps, m.creep_L_radps, m.penetration_R_m, m.penetration_L_m,
              m.residual, m.iterations);
}

// At flat rest the steady contact is reset()'s by symmetry: upright, zero volts, nothing to
// iterate (the bisected static height already has zero vertical acceleration to 1e-9 m/s^2),
// and the trim's linearization is linearize() bit for bit.
TEST(MujocoTrim, AtFlatRestTheTrimIsUprightWithZeroVolts) {
  const auto plant = make_plant("mujoco", RobotParams{});
  const Trim trim = trim_of(*plant, point_of(0.0, 0.0));
  EXPECT_EQ(trim.y[kPitch], 0.0);
  EXPECT_EQ(trim.u[0], 0.0);
  EXPECT_EQ(trim.u[1], 0.0);
  EXPECT_EQ(trim.iterations, 0);
  EXPECT_LE(trim.residual, 1e-9);
  const LinearModel at_trim = linearize_at_trim(*plant, trim), at_rest = plant->linearize();
  EXPECT_EQ(at_trim.A, at_rest.A);
  EXPECT_EQ(at_trim.B, at_rest.B);
}

/// Largest |deviation| from the steady motion over 1 s open loop, sampled every 50 ms, from
/// its full contact state with voltages u held: {v (m/s), pitch (rad), heading_rate (rad/s)}.
Eigen::Vector3d open_loop_drift(MujocoModel& model, const MujocoSteadyMotion& motion,
                                const Input& u) {
  model.reset_to(motion);
  model.set_voltages(u);
  Eigen::Vector3d drift = Eigen::Vector3d::Zero();
  for (int k = 1; k <= 20; ++k) {
    model.advance_to(0.05 * k);
    const State y = model.observe().y;
    drift = drift.cwiseMax(Eigen::Vector3d(std::abs(y[kV] - motion.v_mps),
                                           std::abs(y[kPitch] - motion.pitch_rad),
                                           std::abs(y[kHeadingRate] - motion.heading_rate_radps)));
  }
  return drift;
}

// The trim is a fixed point of the stepped plant: from its contact state with its voltages
// the state stays put for 1 s open loop. The upright balance is unstable (pole
// sqrt(172) ~ 13 1/s), so a residual acceleration eps grows to ~eps (cosh(13) - 1) / 13^2 ~
// 1300 eps in 1 s: the residual <= 1e-9 bounds the drift by ~1e-6; measured <= 5e-10. The
// rigid trim's voltages (`full`'s) from the same state leave it by > 0.1 in every case.
TEST(MujocoTrim, TheTrimIsAFixedPointOfTheSteppedPlant) {
  MujocoModel model(RobotParams{}, ModelOptions{});
  const auto rigid = make_plant("full", RobotParams{});
  for (const OperatingPoint& point :
       {point_of(0.5, 0.0), point_of(0.5, 2.0), point_of(0.0, 0.0, 3.0 * M_PI / 180.0)}) {
    const Trim trim = trim_of(model, point);
    const MujocoSteadyMotion motion =
        model.steady_motion(point.v_mps, point.heading_rate_radps, trim.load);
    EXPECT_EQ(motion.u, trim.u);
    EXPECT_EQ(motion.pitch_rad, trim.y[kPitch]);
    EXPECT_LE(trim.residual, 1e-9);
    const Eigen::Vector3d drift = open_loop_drift(model, motion, trim.u);
    EXPECT_LT(drift.maxCoeff(), 1e-6) << operating_point_text(point);
    const Eigen::Vector3d rigid_drift = open_loop_drift(model, motion, trim_of(*rigid, point).u);
    EXPECT_GT(rigid_drift.maxCoeff(), 0.1) << operating_point_text(point);
    print_motion(operating_point_text(point).c_str(), motion);
    std::printf("[ figures  ] open-loop drift in 1 s: %.3g (rigid trim's voltages: %.3g)\n",
                drift.maxCoeff(), rigid_drift.maxCoeff());
  }
}

// rk4 follows the continuous dynamics to O(h^4), so its trim (w x v) is its fixed point up to
// that truncation, which the unstable balance amplifies ~1300x in 1 s: measured 1.6e-7, bound
// 1e-6. The euler trim differs from it by the step's O(h) stretch of the turning velocity,
// w^2 h v / 2 = 1e-3 m/s^2 of apparent thrust: 0.016 V (bounds 0.005-0.05 V).
TEST(MujocoTrim, Rk4sTrimIsItsFixedPointAndDiffersFromEulersByTheStep) {
  ModelOptions options;
  options.mujoco.integrator = "rk4";
  MujocoModel rk4(RobotParams{}, options), euler(RobotParams{}, ModelOptions{});
  const MujocoSteadyMotion motion = rk4.steady_motion(0.5, 2.0);
  const double drift = open_loop_drift(rk4, motion, motion.u).maxCoeff();
  EXPECT_LT(drift, 1e-6);
  const MujocoSteadyMotion stepped = euler.steady_motion(0.5, 2.0);
  const double gap_V = (motion.u - stepped.u).cwiseAbs().maxCoeff();
  EXPECT_GT(gap_V, 0.005);
  EXPECT_LT(gap_V, 0.05);
  print_motion("rk4 turn", motion);
  std::printf("[ figures  ] rk4 open-loop drift in 1 s %.3g; rk4 - euler trim %.4g V\n", drift,
              gap_V);
}

// Straight on flat ground nothing needs a ground force, so the soft contact neither creeps nor
// slips: the trim is rigid rolling about MuJoCo's contact point, r - penetration/2 below the
// axle, V = k_e v / (r - p/2) (to rounding, 1e-12 V).
TEST(MujocoTrim, StraightDrivingIsRigidRollingAboutTheContactPoint) {
  const RobotParams p;
  MujocoModel model(p, ModelOptions{});
  const MujocoSteadyMotion m = model.steady_motion(0.5, 0.0);
  const double rolling_radius = p.wheel_radius - 0.5 * model.static_penetration_m();
  EXPECT_NEAR(m.u[0], p.motor_back_emf_constant * 0.5 / rolling_radius, 1e-12);
  EXPECT_EQ(m.u[0], m.u[1]);
  EXPECT_EQ(m.pitch_rad, 0.0);
  EXPECT_EQ(m.lateral_speed_mps, 0.0);
  EXPECT_EQ(m.creep_R_radps, 0.0);
}

// In the 0.5 m/s, 2 rad/s turn the centripetal force (M + 2 m) v w = 1.19 N comes from the
// soft lateral friction, which passes a steady force only while slipping: O slides outward
// (side slip < 0, about 13.6 mm/s), so the friction has a component against the motion that
// the motors must push through, and the chassis leans forward; the figures are the plant's
// own, far from the rigid trim (0.0842 / 0.0361 V, pitch 0).
TEST(MujocoTrim, TheTurnNeedsTheVoltagesOfTheSoftContactsSideSlip) {
  MujocoModel model(RobotParams{}, ModelOptions{});
  const MujocoSteadyMotion m = model.steady_motion(0.5, 2.0);
  print_motion("turn", m);
  EXPECT_LT(m.lateral_speed_mps, -0.01);
  EXPECT_GT(m.pitch_rad, 0.004);
  EXPECT_GT(m.u[0], 0.45);
  EXPECT_GT(m.u[1], 0.3);
  EXPECT_GT(m.penetration_R_m, m.penetration_L_m);  // the outer wheel carries more
  EXPECT_GT(m.roll_rad, 0.0);
}

/// LQR (Bryson weights) designed on the mujoco plant about the trim of `point`, run 20 s from
/// the trim's canonical state (reset()'s static contact: a transient of the hidden state).
Trajectory closed_loop_about(Plant& plant, const OperatingPoint& point, Trim& trim) {
  ControllerSpec spec;
  spec.type = spec.label = "lqr";
  spec.design_point = DesignPoint{point.v_mps, point.heading_rate_radps, point.slope_rad};
  trim = trim_of(plant, point);
  follow_steady_motion(spec, point);
  const auto controller =
      about_trim(build_controller(spec, linearize_at_trim(plant, trim), "test"), trim);
  Scenario scenario;
  scenario.initial_state = trim.y;
  scenario.duration_s = 20.0;
  scenario.output_period_s = 0.5;
  return simulate(plant, *controller, scenario);
}

// The closed loop about the trim settles at the trim's voltages. Not to rounding: the plant
// integrates s with the mid-step heading, which counts the side slip's -v_lat sin(w h / 2) =
// 1.36e-5 m/s as forward progress, so holding s = v t the loop drives 1.33e-5 m/s slower than
// the trim and needs ~1.4e-5 V less; 5e-5 V bounds it, 1/8000 of the 0.41 V to the rigid trim.
TEST(MujocoTrim, TheClosedLoopAboutTheTurnsTrimSettlesAtItsVoltages) {
  const auto plant = make_plant("mujoco", RobotParams{});
  Trim trim;
  const Trajectory run = closed_loop_about(*plant, point_of(0.5, 2.0), trim);
  ASSERT_EQ(run.status, RunStatus::ok) << run.reason;
  const Observation& end = run.samples.back();
  const Observation& before = run.samples[run.samples.size() - 21];  // 10 s earlier
  EXPECT_LT((end.voltages - before.voltages).cwiseAbs().maxCoeff(), 1e-8);  // settled
  EXPECT_LT((end.voltages - trim.u).cwiseAbs().maxCoeff(), 5e-5);
  EXPECT_NEAR(end.y[kPitch], trim.y[kPitch], 1e-6);
  std::printf("[ figures  ] closed loop at 20 s: %.7f / %.7f V, pitch %.7f rad; trim %.7f / "
              "%.7f V, pitch %.7f rad\n",
              end.voltages[0], end.voltages[1], end.y[kPitch], trim.u[0], trim.u[1],
              trim.y[kPitch]);
}

// Where no steady motion exists the trim is refused, not replaced by the rigid one: a turn
// whose centripetal force exceeds what friction passes (v w = 12 m/s^2 > mu g), which the
// rigid-rolling `full` trims (infinite friction); and with the linearization about it.
TEST(MujocoTrim, ATurnBeyondFrictionIsRefused) {
  const auto plant = make_plant("mujoco", RobotParams{});
  const OperatingPoint tight = point_of(2.0, 6.0);
  expect_input_error([&] { trim_of(*plant, tight); },
                     {"beyond what friction passes", "mujoco_friction"});
  State y = State::Zero();
  y[kV] = 2.0;
  y[kHeadingRate] = 6.0;
  EXPECT_THROW(plant->linearize_about(y, Input::Zero()), SimulationError);
  EXPECT_NO_THROW(trim_of(*make_plant("full", RobotParams{}), tight));
}

}  // namespace
}  // namespace twip
