// The mujoco plant's own steady motions (mujoco_model.hpp; docs/models.md, "mujoco: trim").
//
// The soft contact makes the plant's state more than the canonical six: the chassis may roll,
// the axle height follows the penetration, O may slip sideways and each wheel may turn faster
// than it rolls (creep). A steady motion fixes all of them, so the trim solves for them too.
#include <cmath>
#include <string>

#include <Eigen/Dense>

#include "simulation.hpp"
#include "twip/format.hpp"
#include "twip/models/mujoco_model.hpp"

namespace twip {
namespace {

using Vector8 = Eigen::Matrix<double, 8, 1>;
using Matrix8 = Eigen::Matrix<double, 8, 8>;

/// The unknowns in Newton's order: pitch, roll, axle height, side slip, creeps, voltages.
Vector8 unknowns(const MujocoSteadyMotion& m) {
  Vector8 x;
  x << m.pitch_rad, m.roll_rad, m.axle_height_m, m.lateral_speed_mps, m.creep_R_radps,
      m.creep_L_radps, m.u[0], m.u[1];
  return x;
}

MujocoSteadyMotion with_unknowns(MujocoSteadyMotion m, const Vector8& x) {
  m.pitch_rad = x[0];
  m.roll_rad = x[1];
  m.axle_height_m = x[2];
  m.lateral_speed_mps = x[3];
  m.creep_R_radps = x[4];
  m.creep_L_radps = x[5];
  m.u = Input(x[6], x[7]);
  return m;
}

/// Central-difference steps: ~1e-6 of each unknown's scale (pitch and roll rad, height 1e-8 m
/// of a ~1e-3 m penetration, side slip m/s, creep rad/s, volts), so truncation (h^2) and
/// MuJoCo's rounding (~1e-13 / h) both stay below 1e-6 relative in the Jacobian.
Vector8 jacobian_steps() {
  Vector8 h;
  h << 1e-6, 1e-6, 1e-8, 1e-6, 1e-5, 1e-5, 1e-5, 1e-5;
  return h;
}

}  // namespace

namespace mujoco_detail {

/// Writes the steady motion's contact state into d with canonical y (heading, pitch, rates,
/// v from y; roll, height, side slip and creep from the motion).
void set_contact_state(const RobotParams& p, const MujocoSteadyMotion& motion, const State& y,
                       mjData* d) {
  set_canonical(p, y, motion.axle_height_m, d);
  // R = Rz(heading) Ry(pitch) Rx(roll): roll is the last, body-fixed factor.
  const mjtNum roll[4] = {std::cos(motion.roll_rad / 2), std::sin(motion.roll_rad / 2), 0, 0};
  mjtNum quat[4];
  mju_mulQuat(quat, d->qpos + 3, roll);
  for (int i = 0; i < 4; ++i) d->qpos[3 + i] = quat[i];
  mjtNum mat[9];
  mju_quat2Mat(mat, d->qpos + 3);
  const Eigen::Matrix3d rotation =
      Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(mat);
  const double heading = y[kHeading];
  const Eigen::Vector3d a1(std::cos(heading), std::sin(heading), 0.0);
  const Eigen::Vector3d a2(-std::sin(heading), std::cos(heading), 0.0);
  const Eigen::Vector3d omega = y[kHeadingRate] * Eigen::Vector3d::UnitZ() + y[kPitchRate] * a2;
  const Eigen::Vector3d velocity = y[kV] * a1 + motion.lateral_speed_mps * a2;
  const Eigen::Vector3d omega_local = rotation.transpose() * omega;
  for (int i = 0; i < 3; ++i) {
    d->qvel[i] = velocity[i];
    d->qvel[3 + i] = omega_local[i];
  }
  d->qvel[6] += motion.creep_R_radps;
  d->qvel[7] += motion.creep_L_radps;
}

}  // namespace mujoco_detail

namespace {

State motion_state(const MujocoSteadyMotion& m) {
  State y = State::Zero();
  y[kV] = m.v_mps;
  y[kPitch] = m.pitch_rad;
  y[kHeadingRate] = m.heading_rate_radps;
  return y;
}

/// The 8 steady-motion equations after mj_forward at the motion's state: the world
/// acceleration of O minus the one that keeps its velocity turning at w (3, m/s^2), the chassis
/// angular acceleration in its own frame (3) and the hinges' (2, rad/s^2). With euler the
/// velocity must turn by exactly w h per step, v + h a = Rz(w h) v, so a = (Rz(w h) - I) v / h
/// (w x v would also stretch |v| by sqrt(1 + w^2 h^2) per step: 1e-3 m/s^2 at 0.5 m/s,
/// 2 rad/s, 1 ms); rk4 follows the continuous dynamics to O(h^4), so a = w x v.
Vector8 steady_equations(const RobotParams& p, const MujocoOptions& o,
                         mujoco_detail::Simulation& sim, const MujocoSteadyMotion& m) {
  mjModel* model = sim.model.get();
  mjData* d = sim.scratch.get();
  mj_resetData(model, d);
  mujoco_detail::set_contact_state(p, m, motion_state(m), d);
  d->ctrl[0] = m.u[0];
  d->ctrl[1] = m.u[1];
  mujoco_detail::apply_load(p, m.load, model, d, sim.chassis_body);
  mj_forward(model, d);
  const Eigen::Vector3d velocity(d->qvel[0], d->qvel[1], d->qvel[2]);
  const double w = m.heading_rate_radps, h = o.timestep_s;
  Eigen::Vector3d required = w * Eigen::Vector3d::UnitZ().cross(velocity);
  if (o.integrator == "euler") {
    const double c = std::cos(w * h) - 1.0, s = std::sin(w * h);
    required << (c * velocity.x() - s * velocity.y()) / h,
        (s * velocity.x() + c * velocity.y()) / h, 0.0;
  }
  Vector8 r;
  for (int i = 0; i < 3; ++i) r[i] = d->qacc[i] - required[i];
  for (int i = 3; i < 8; ++i) r[i] = d->qacc[i];
  return r;
}

Matrix8 steady_jacobian(const RobotParams& p, const MujocoOptions& o,
                        mujoco_detail::Simulation& sim, const MujocoSteadyMotion& m) {
  const Vector8 x = unknowns(m), h = jacobian_steps();
  Matrix8 J;
  for (int j = 0; j < 8; ++j) {
    Vector8 plus = x, minus = x;
    plus[j] += h[j];
    minus[j] -= h[j];
    J.col(j) = (steady_equations(p, o, sim, with_unknowns(m, plus)) -
                steady_equations(p, o, sim, with_unknowns(m, minus))) / (2 * h[j]);
  }
  return J;
}

[[noreturn]] void no_steady_motion(const MujocoSteadyMotion& m, const std::string& why) {
  throw SimulationError("mujoco model: no steady motion at v = " + format_number(m.v_mps) +
                        " m/s, heading_rate = " + format_number(m.heading_rate_radps) +
                        " rad/s: " + why);
}

/// Newton with step halving on the residual norm from m; fills residual and iterations.
MujocoSteadyMotion newton_steady(const RobotParams& p, const MujocoOptions& o,
                                 mujoco_detail::Simulation& sim, MujocoSteadyMotion m) {
  constexpr int kMaxIterations = 50;
  // Stop once the accelerations are this small (m/s^2, rad/s^2): the rounding floor is ~1e-11
  // (the 0.05 m axle height's 7e-18 m resolution times the ~1.5e4 1/s^2 contact stiffness,
  // and the constraint solver's own; measured 3.5e-13 at rest, 1.8e-11 in the 2 rad/s turn),
  // so Newton's quadratic steps reach it or stall on it (then the step halving ends).
  constexpr double kTolerance = 1e-9;
  Vector8 x = unknowns(m), f = steady_equations(p, o, sim, m);
  for (m.iterations = 0; m.iterations < kMaxIterations; ++m.iterations) {
    if (!f.allFinite()) break;
    if (f.cwiseAbs().maxCoeff() <= kTolerance) break;
    const Vector8 step = steady_jacobian(p, o, sim, with_unknowns(m, x)).fullPivLu().solve(-f);
    if (!step.allFinite()) break;
    double scale = 1.0;
    Vector8 next = x + step, f_next = steady_equations(p, o, sim, with_unknowns(m, next));
    while ((!f_next.allFinite() || f_next.norm() >= f.norm()) && scale > 1e-4) {
      scale /= 2;
      next = x + scale * step;
      f_next = steady_equations(p, o, sim, with_unknowns(m, next));
    }
    if (scale <= 1e-4) break;  // no descent left: at the floor or no solution
    x = next;
    f = f_next;
  }
  m = with_unknowns(m, x);
  m.residual = f.allFinite() ? f.cwiseAbs().maxCoeff() : INFINITY;
  return m;
}

/// Refuses a Newton result that is not a steady motion of this robot.
void check_steady(const MujocoSteadyMotion& m) {
  // 1e4 times the floor; against the pitch stiffness of ~170 1/s^2 it is a pitch error below
  // 1e-9 rad, and a non-solution leaves residuals of order 1 (a turn beyond friction: ~6).
  constexpr double kAccepted = 1e-7;
  if (!(m.residual <= kAccepted))
    no_steady_motion(m, "Newton on its 8 steady-motion equations (pitch, roll, height, side "
                        "slip, creeps, voltages) did not converge (residual " +
                            format_number(m.residual) + " after " +
                            std::to_string(m.iterations) + " steps)");
  if (!(std::abs(m.pitch_rad) < M_PI / 2))
    no_steady_motion(m, "the only balance found has the chassis below the axle (pitch " +
                            format_number(m.pitch_rad) + " rad)");
  if (!(m.penetration_R_m > 0.0 && m.penetration_L_m > 0.0))
    no_steady_motion(m, "a wheel lifts off the ground");
}

/// Each wheel's contact depth at the motion's state (after steady_equations' mj_forward).
void measure_contacts(const mujoco_detail::Simulation& sim, MujocoSteadyMotion& m) {
  const mjData* d = sim.scratch.get();
  const int right_wheel = mj_name2id(sim.model.get(), mjOBJ_BODY, "wheel_R");
  m.penetration_R_m = m.penetration_L_m = 0.0;
  for (int i = 0; i < d->ncon; ++i) {
    const int body = sim.model->geom_bodyid[d->contact[i].geom1 == 0 ? d->contact[i].geom2
                                                                     : d->contact[i].geom1];
    double& depth = body == right_wheel ? m.penetration_R_m : m.penetration_L_m;
    depth = std::max(depth, -d->contact[i].dist);
  }
}

/// A steady motion needs a horizontal ground force: the centripetal M v w, the weight's pull
/// down a slope and the load's push. No friction cone passes more than mu times the normal
/// force, so beyond that there is none (necessary only: the pyramid and the load transfer
/// between the wheels can end it earlier, and Newton then reports no convergence).
void check_friction(const RobotParams& p, double friction, const MujocoSteadyMotion& m) {
  const double mass_kg = p.chassis_mass + 2.0 * p.wheel_mass, slope = m.load.ground_slope_rad;
  const double demand_N = std::hypot(mass_kg * m.v_mps * m.heading_rate_radps,
                                     mass_kg * p.gravity * std::sin(slope) + m.load.force_N);
  const double limit_N = friction * mass_kg * p.gravity * std::cos(slope);
  if (demand_N > limit_N)
    no_steady_motion(m, "it needs a horizontal ground force of " + format_number(demand_N) +
                            " N, beyond what friction passes (mujoco_friction " +
                            format_number(friction) + " x normal force = " +
                            format_number(limit_N) + " N)");
}

}  // namespace

MujocoSteadyMotion MujocoModel::steady_motion(double v_mps, double heading_rate_radps,
                                              const ExternalLoad& load) const {
  MujocoSteadyMotion m;
  m.v_mps = v_mps;
  m.heading_rate_radps = heading_rate_radps;
  m.load = load;
  check_friction(params_, options_.mujoco.friction, m);
  m.axle_height_m = params_.wheel_radius - static_penetration_m_;
  // Start from rigid rolling: the motors cancel their back-EMF (k_e N w through the gear).
  const double rolling_radius = params_.wheel_radius - 0.5 * static_penetration_m_;
  const double half_track = 0.5 * params_.wheel_track;
  m.u = params_.gear_ratio * params_.motor_back_emf_constant / rolling_radius *
        Input(v_mps + half_track * heading_rate_radps, v_mps - half_track * heading_rate_radps);
  // MuJoCo's constraint solver stops at a relative improvement of opt.tolerance (1e-8); the
  // steady state is sought to rounding, so it iterates to its own limit meanwhile.
  mjModel* model = sim_->model.get();
  const double tolerance = model->opt.tolerance;
  model->opt.tolerance = 0.0;
  const auto restore = [&] {
    model->opt.tolerance = tolerance;
    mujoco_detail::apply_load(params_, load_, model, sim_->data.get(), sim_->chassis_body);
  };
  try {
    m = newton_steady(params_, options_.mujoco, *sim_, m);
    steady_equations(params_, options_.mujoco, *sim_, m);
    measure_contacts(*sim_, m);
  } catch (...) {
    restore();
    throw;
  }
  restore();
  check_steady(m);
  return m;
}


LinearModel MujocoModel::linearize_about(const State& y_eq, const Input& u_eq,
                                         const ExternalLoad& load) const {
  const bool flat_rest = y_eq[kV] == 0.0 && y_eq[kHeadingRate] == 0.0 && load.force_N == 0.0 &&
                         load.pitch_torque_Nm == 0.0 && load.ground_slope_rad == 0.0;
  // At flat, unloaded rest the steady contact is reset()'s by symmetry (no roll, side slip or
  // creep): derivative_at's state, so linearize() keeps its bits.
  if (flat_rest) return Plant::linearize_about(y_eq, u_eq, load);
  const MujocoSteadyMotion motion = steady_motion(y_eq[kV], y_eq[kHeadingRate], load);
  mjModel* m = sim_->model.get();
  mjData* d = sim_->scratch.get();
  const auto derivative = [&](const State& y, const Input& u) {
    mj_resetData(m, d);
    mujoco_detail::set_contact_state(params_, motion, y, d);
    d->ctrl[0] = u[0];
    d->ctrl[1] = u[1];
    mujoco_detail::apply_load(params_, load, m, d, sim_->chassis_body);
    mj_forward(m, d);
    return mujoco_detail::canonical_derivative(m, d);
  };
  const LinearModel lin = central_difference_linearization(derivative, y_eq, u_eq);
  mujoco_detail::apply_load(params_, load_, m, sim_->data.get(), sim_->chassis_body);
  return lin;
}

void MujocoModel::reset_to(const MujocoSteadyMotion& motion) {
  State y = State::Zero();
  y[kV] = motion.v_mps;
  y[kPitch] = motion.pitch_rad;
  y[kHeadingRate] = motion.heading_rate_radps;
  reset(y);
  mujoco_detail::set_contact_state(params_, motion, y, sim_->data.get());
  sim_->state_changed();
  set_voltages(motion.u);
  set_external_load(motion.load);
}

}  // namespace twip
