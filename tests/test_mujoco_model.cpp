// The mujoco plant: the robot in MuJoCo with soft wheel-ground contact, behind Plant.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "test_support.hpp"
#include "twip/controllers/state_feedback.hpp"
#include "twip/design/control_design.hpp"
#include "twip/models/models.hpp"
#include "twip/models/mujoco_model.hpp"
#include "twip/sim/metrics.hpp"
#include "twip/sim/simulate.hpp"

namespace twip {
namespace {

using testing::expect_input_error;

double total_mass(const RobotParams& p) { return p.chassis_mass + 2 * p.wheel_mass; }

/// LQR (Q = diag(10,1,10,1,10,1), R = 0.1 I) designed on the reduced model's linearization.
GainMatrix lqr_on_reduced() {
  const LinearModel lin = make_plant("reduced", RobotParams{})->linearize();
  Eigen::MatrixXd Q = Eigen::VectorXd::Map(std::vector<double>{10, 1, 10, 1, 10, 1}.data(), 6).asDiagonal();
  return lqr(lin.A, lin.B, Q, 0.1 * Eigen::Matrix2d::Identity()).K;
}

Trajectory tilt_recovery(const std::string& model, double control_dt, const ModelOptions& o = {}) {
  const auto plant = make_plant(model, RobotParams{}, o);
  ControllerOptions options;
  options.sample_period_s = control_dt;
  const StateFeedback controller("lqr", lqr_on_reduced(), options);
  Scenario scenario;
  scenario.initial_state[kPitch] = 0.1;
  scenario.duration_s = 3.0;
  return simulate(*plant, controller, scenario);
}

/// RMS over the samples of the pitch difference of two runs on the same output grid.
double rms_pitch_difference(const Trajectory& a, const Trajectory& b) {
  double sum = 0.0;
  for (size_t i = 0; i < a.samples.size(); ++i)
    sum += std::pow(a.samples[i].y[kPitch] - b.samples[i].y[kPitch], 2);
  return std::sqrt(sum / a.samples.size());
}

TEST(MujocoModel, RegisteredByName) {
  const auto plant = make_plant("mujoco", RobotParams{});
  EXPECT_EQ(plant->name(), "mujoco");
  EXPECT_NE(std::find(model_names().begin(), model_names().end(), "mujoco"), model_names().end());
}

// At rest the contact carries the weight: Newton's law with zero acceleration, so the normal
// forces sum to m_total g up to the bisection of the static height (rounding: 1e-15 m of
// depth changes the force by k 1e-15 ~ 1e-10 N) and the solver's tolerance (1e-8 relative).
TEST(MujocoModel, RestIsTheStaticContactEquilibrium) {
  const RobotParams p;
  MujocoModel model(p, ModelOptions{});
  model.reset(State::Zero());
  model.advance_to(0.5);
  const Observation o = model.observe();
  const double weight = total_mass(p) * p.gravity;
  EXPECT_NEAR(model.contact_normal_force_N(), weight, 1e-6 * weight);
  // Settled at reset: the depth does not move (a transient would change it by ~1e-4 m).
  EXPECT_GT(model.static_penetration_m(), 1e-6);
  EXPECT_LT(model.static_penetration_m(), 1e-3);
  EXPECT_NEAR(o.penetration_m, model.static_penetration_m(), 1e-9);
  // The upright rest is unstable (pole ~8 1/s): rounding 1e-16 grows to ~1e-14 in 0.5 s.
  EXPECT_LT(std::abs(o.y[kPitch]), 1e-10);
  EXPECT_LT(o.slip_speed_mps, 1e-10);
  std::printf("[ figures  ] static penetration %.4g m, normal force %.10g N (weight %.10g N)\n",
              model.static_penetration_m(), model.contact_normal_force_N(), weight);
}

// Motors disconnected (k_m = 0) and upright: rolling at constant speed is an equilibrium of
// rigid rolling, and MuJoCo's contact has no rolling resistance (condim 3), so the speed is
// kept and s = x = v t; a wrong s integration, a lost contact or a braking contact shows.
TEST(MujocoModel, FreeRollKeepsItsSpeedAndIntegratesThePath) {
  RobotParams p;
  p.motor_torque_constant = 0.0;
  MujocoModel model(p, ModelOptions{});
  State y0 = State::Zero();
  y0[kV] = 0.2;
  model.reset(y0);
  model.advance_to(0.5);
  const Observation o = model.observe();
  EXPECT_NEAR(o.y[kV], 0.2, 1e-9);
  EXPECT_NEAR(o.y[kS], 0.1, 1e-9);
  EXPECT_NEAR(o.x_m, 0.1, 1e-9);
  // Rolling about MuJoCo's contact point, midway into the penetration.
  EXPECT_NEAR(o.wheel_angle_R_rad, 0.1 / (p.wheel_radius - 0.5 * model.static_penetration_m()), 1e-6);
  EXPECT_LT(std::abs(o.y[kPitch]), 1e-9);
}

// An observation computes MuJoCo's position and velocity stages, and the next Euler step
// continues from them (mj_step1 + mj_step2) instead of repeating them: observing must not
// change the run. The slope changes after an observation, so a step that continued from
// stages of the old gravity would differ by ~g sin(0.1) h^2 = 1e-6 m per step. Tolerance:
// the two runs differ only in how often MuJoCo renormalizes the chassis quaternion (once per
// observation), a rounding change of ~1e-16 in the orientation that the unstable upright
// (pole ~8 1/s) grows to at most ~1e-14 in 0.2 s; 1e-12 is far below the 1e-6 of the bug.
TEST(MujocoModel, ObservingDoesNotChangeTheRunEvenWhenTheSlopeChangesBetween) {
  for (const std::string integrator : {"euler", "rk4"}) {
    ModelOptions o;
    o.mujoco.integrator = integrator;
    MujocoModel observed(RobotParams{}, o), unobserved(RobotParams{}, o);
    State y0 = State::Zero();
    y0[kPitch] = 0.05;
    y0[kHeadingRate] = 0.5;
    for (MujocoModel* m : {&observed, &unobserved}) {
      m->reset(y0);
      m->set_voltages(Input(1.0, -0.5));
    }
    for (int k = 1; k <= 200; ++k) {
      const double t = 1e-3 * k;
      if (k == 50 || k == 120) {  // a new slope right after an observation at the same instant
        (void)observed.observe();
        for (MujocoModel* m : {&observed, &unobserved}) {
          ExternalLoad load;
          load.ground_slope_rad = k == 50 ? 0.1 : -0.05;
          m->set_external_load(load);
        }
      }
      (void)observed.observe();
      observed.advance_to(t);
      unobserved.advance_to(t);
    }
    const State a = observed.observe().y, b = unobserved.observe().y;
    for (int i = 0; i < 6; ++i) EXPECT_NEAR(a[i], b[i], 1e-12) << integrator << " " << state_names()[i];
    // The slope acted: a run on the flat ends elsewhere by far more than the tolerance.
    MujocoModel flat(RobotParams{}, o);
    flat.reset(y0);
    flat.set_voltages(Input(1.0, -0.5));
    flat.advance_to(0.2);
    EXPECT_GT(std::abs(flat.observe().y[kV] - b[kV]), 1e-4) << integrator;
  }
}

TEST(MujocoModel, LqrDesignedOnReducedRecoversWithSmallNonzeroSlipAndPenetration) {
  for (const double control_dt : {0.0, 1e-3}) {
    const Trajectory run = tilt_recovery("mujoco", control_dt);
    const Trajectory reference = tilt_recovery("reduced", control_dt);
    ASSERT_EQ(run.status, RunStatus::ok) << run.reason;
    const RunMetrics m = compute_metrics(run);
    EXPECT_LT(std::abs(run.samples.back().y[kPitch]), 1e-3);
    EXPECT_GT(m.max_slip_mps, 0.0);
    EXPECT_LT(m.max_slip_mps, 1e-2);
    EXPECT_GT(m.max_penetration_m, 0.0);
    EXPECT_LT(m.max_penetration_m, 1e-3);
    const double rms = rms_pitch_difference(run, reference);
    EXPECT_LT(rms, 1e-3);
    std::printf("[ figures  ] control_dt %g: max slip %.3g m/s, max penetration %.3g m, "
                "rms pitch vs reduced %.3g rad, %ld steps\n",
                control_dt, m.max_slip_mps, m.max_penetration_m, rms, run.stats.steps);
  }
}

TEST(MujocoModel, Rk4RecoversToo) {
  ModelOptions o;
  o.mujoco.integrator = "rk4";
  const Trajectory run = tilt_recovery("mujoco", 0.0, o);
  ASSERT_EQ(run.status, RunStatus::ok) << run.reason;
  EXPECT_LT(std::abs(run.samples.back().y[kPitch]), 1e-3);
  EXPECT_EQ(run.stats.rhs_evaluations, 4 * run.stats.steps);
}

// linearize() differentiates mj_forward at the settled contact with zero slip: rigid rolling
// with rolling radius r - penetration/2 (0.8 % below r at the defaults) and the contact
// acceleration enforced through MuJoCo's impedance. So every entry is within 1.5 % of the
// rigid-rolling one (the reduced model) and none of the decoupled ones appears (1e-9).
TEST(MujocoModel, LinearizationIsNearRigidRolling) {
  const LinearModel soft = make_plant("mujoco", RobotParams{})->linearize();
  const LinearModel rigid = make_plant("reduced", RobotParams{})->linearize();
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < 6; ++j)
      EXPECT_NEAR(soft.A(i, j), rigid.A(i, j), 0.015 * std::abs(rigid.A(i, j)) + 1e-9) << i << j;
    for (int j = 0; j < 2; ++j)
      EXPECT_NEAR(soft.B(i, j), rigid.B(i, j), 0.015 * std::abs(rigid.B(i, j)) + 1e-9) << i << j;
  }
  std::printf("[ figures  ] pitch'' per pitch %.6g vs %.6g; per volt %.6g vs %.6g\n",
              soft.A(kPitchRate, kPitch), rigid.A(kPitchRate, kPitch), soft.B(kPitchRate, 0),
              rigid.B(kPitchRate, 0));
}

TEST(MujocoModel, BadOptionsAreInputErrors) {
  const auto build = [](const std::function<void(MujocoOptions&)>& change) {
    return [change] {
      ModelOptions o;
      change(o.mujoco);
      make_plant("mujoco", RobotParams{}, o);
    };
  };
  expect_input_error(build([](MujocoOptions& o) { o.timestep_s = 0.0; }),
                     {"mujoco model", "mujoco_timestep", "0", "(0, 0.01]"});
  expect_input_error(build([](MujocoOptions& o) { o.integrator = "rk3"; }),
                     {"mujoco_integrator", "rk3", "euler or rk4"});
  expect_input_error(build([](MujocoOptions& o) { o.contact = "box"; }),
                     {"mujoco_contact", "box", "sphere or cylinder"});
  expect_input_error(build([](MujocoOptions& o) { o.friction = -1; }),
                     {"mujoco_friction", "-1"});
  expect_input_error(build([](MujocoOptions& o) { o.solref = {0.001, 1}; }),
                     {"mujoco_solref", "[0.001 1]", "2 timesteps = 0.002"});
  expect_input_error(build([](MujocoOptions& o) { o.solimp = {0.99, 0.9, 0.001}; }),
                     {"mujoco_solimp", "[0.99 0.9 0.001]", "d_min <= d_max"});
  expect_input_error(build([](MujocoOptions& o) { o.solimp = {0.9, 0.95}; }),
                     {"mujoco_solimp", "[0.9 0.95]"});
  // Valid one by one, but too soft together to hold the robot up: bad input, not an internal
  // error (before: "twip: internal error: ... no static contact equilibrium", exit 1).
  expect_input_error(build([](MujocoOptions& o) { o.friction = 10; }),
                     {"mujoco model", "mujoco_friction", "10, [0.02 1]", "no static contact equilibrium"});
  RobotParams inductive;
  inductive.motor_inductance = 1e-3;
  expect_input_error([&] { make_plant("mujoco", inductive); },
                     {"mujoco model", "motor_inductance", "no armature inductance"});
}

}  // namespace
}  // namespace twip
