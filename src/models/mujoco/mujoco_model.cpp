// The mujoco plant (twip/models/mujoco_model.hpp): Plant on top of MuJoCo's mj_step.
#include "twip/models/mujoco_model.hpp"

#include <cmath>
#include <stdexcept>

#include <Eigen/Geometry>

#include "../finite_inputs.hpp"
#include "simulation.hpp"
#include "twip/errors.hpp"
#include "twip/format.hpp"

namespace twip {
namespace {

using mujoco_detail::ChassisMotion;
using mujoco_detail::apply_load;
using mujoco_detail::chassis_motion;

using plant_inputs::require_finite;

/// (-pi, pi] difference of two angles.
double wrapped_difference(double a, double b) { return std::remainder(a - b, 2.0 * M_PI); }

[[noreturn]] void fail(double t, const std::string& what) {
  throw SimulationError("mujoco model: integration failed at t = " + format_number(t) + " s: " + what);
}

}  // namespace

namespace {

/// MuJoCo refuses to compile a moving body whose mass or any principal inertia is below
/// mjMINVAL (1e-15): refused here, before any work, naming the key and its limit (the wheel's
/// MJCF inertias are wheel_inertia / 2 about the diameters, wheel_inertia about the axle).
void check_compilable(const RobotParams& p) {
  const std::pair<const char*, std::pair<double, double>> values[] = {
      {"chassis_mass", {p.chassis_mass, 1.0}},           {"wheel_mass", {p.wheel_mass, 1.0}},
      {"wheel_inertia", {p.wheel_inertia, 0.5}},         {"chassis_roll_inertia", {p.chassis_roll_inertia, 1.0}},
      {"chassis_pitch_inertia", {p.chassis_pitch_inertia, 1.0}}, {"chassis_yaw_inertia", {p.chassis_yaw_inertia, 1.0}}};
  for (const auto& [key, value] : values) {
    const auto [given, factor] = value;
    if (!(given * factor > mjMINVAL))
      throw input_error("mujoco model", key, format_number(given),
                        "must be > " + format_number(mjMINVAL / factor) +
                            " for the mujoco model (MuJoCo compiles no body mass or inertia below "
                            "mjMINVAL = 1e-15)");
  }
}

/// MuJoCo's actuator represents the gear, the efficiency, the current limit (force range) and
/// viscous friction (joint damping) exactly (mjcf.cpp); not the smooth Coulomb friction (its
/// frictionloss is a dry-friction constraint, another law) nor the driver's dead band.
void refuse_unrepresentable_actuator(const RobotParams& p) {
  const std::pair<const char*, double> keys[] = {
      {"motor_voltage_dead_band", p.motor_voltage_dead_band},
      {"motor_coulomb_friction", p.motor_coulomb_friction},
      {"bearing_coulomb_friction", p.bearing_coulomb_friction},
      {"gear_backlash", p.gear_backlash}};
  for (const auto& [key, value] : keys)
    if (value != 0.0)
      throw input_error("mujoco model", key, format_number(value),
                        "the mujoco model cannot represent it (MuJoCo's actuator has no dead band "
                        "and no gear play, and its frictionloss is not the smooth Coulomb law of "
                        "docs/actuator.md); "
                        "use 0 with this model, or reduced, exact or full");
}

}  // namespace

MujocoModel::MujocoModel(const RobotParams& params, const ModelOptions& options)
    : params_(params), options_(options) {
  validate_model_options(options, "mujoco model", "mujoco");
  if (params.motor_inductance != 0.0)
    throw input_error("mujoco model", "motor_inductance", format_number(params.motor_inductance),
                      "the mujoco model has no armature inductance (only full models it); use 0 "
                      "with this model");
  refuse_unrepresentable_actuator(params);
  if (!(params.wheel_inertia > 0.0))  // the hinge's mass matrix entry would be singular
    throw input_error("mujoco model", "wheel_inertia", format_number(params.wheel_inertia),
                      "must be > 0 for the mujoco model");
  check_compilable(params);
  try {
    sim_ = mujoco_detail::load_simulation(mujoco_mjcf(params, options.mujoco));
  } catch (const std::runtime_error& e) {  // what the check above does not foresee: still the robot's
    throw InputError(std::string("mujoco model: this robot cannot be compiled by MuJoCo: ") + e.what());
  }
  static_penetration_m_ = find_static_penetration();
  reset(State::Zero());
}

MujocoModel::~MujocoModel() = default;

double MujocoModel::find_static_penetration() const {
  mjModel* m = sim_->model.get();
  mjData* d = sim_->scratch.get();
  // Vertical acceleration of O at upright rest with the wheels `depth` into the ground: < 0
  // above the equilibrium, > 0 below (the contact force grows with depth). Bisection to
  // rounding: ~60 mj_forward calls, once per plant.
  const auto vertical_acceleration = [&](double depth) {
    mj_resetData(m, d);
    mujoco_detail::set_canonical(params_, State::Zero(), params_.wheel_radius - depth, d);
    mj_forward(m, d);
    return d->qacc[2];
  };
  double above = 0.0, below = 0.5 * params_.wheel_radius;
  // Bad input, not a failure of the run: these contact options cannot hold the robot up.
  // With the pyramidal friction cone MuJoCo softens the normal direction as the friction
  // grows (measured: friction 2 holds the paper robot, 5 does not).
  if (!(vertical_acceleration(above) < 0.0 && vertical_acceleration(below) > 0.0)) {
    const MujocoOptions& o = options_.mujoco;
    throw input_error("mujoco model", "mujoco_friction, mujoco_solref, mujoco_solimp",
                      format_number(o.friction) + ", [" + format_number(o.solref[0]) + " " +
                          format_number(o.solref[1]) + "], [" + format_number(o.solimp[0]) +
                          " " + format_number(o.solimp[1]) + " " + format_number(o.solimp[2]) +
                          "]",
                      "no static contact equilibrium within half a wheel radius of "
                      "penetration: the contact is too soft (a large friction softens the "
                      "normal contact of MuJoCo's pyramidal cone; lower mujoco_friction or "
                      "stiffen mujoco_solref)");
  }
  while (below - above > 1e-15) {
    const double middle = 0.5 * (above + below);
    (vertical_acceleration(middle) < 0.0 ? above : below) = middle;
  }
  return 0.5 * (above + below);
}

void MujocoModel::reset(const State& y0, double t0_s, const Eigen::VectorXd& z0) {
  plant_inputs::require_finite_state("reset", y0);
  require_finite("reset", "t0", t0_s);
  for (Eigen::Index i = 0; i < z0.size(); ++i)
    require_finite("reset", "z0[" + std::to_string(i) + "]", z0[i]);
  mjData* d = sim_->data.get();
  mj_resetData(sim_->model.get(), d);
  mujoco_detail::set_canonical(params_, y0, params_.wheel_radius - static_penetration_m_, d);
  sim_->state_changed();
  d->time = t0_s;
  t_ = t0_s;
  s_m_ = y0[kS];
  heading_rad_ = y0[kHeading];
  z_ = z0;
  held_ = Input::Zero();
  feedback_ = FeedbackLaw{};
  load_ = ExternalLoad{};
  apply_load(params_, load_, sim_->model.get(), d, sim_->chassis_body);  // gravity of the flat
  stats_ = IntegratorStats{};
}

void MujocoModel::set_voltages(const Input& u) {
  plant_inputs::require_finite_input("set_voltages", u);
  held_ = u;
  feedback_ = FeedbackLaw{};
}

void MujocoModel::set_feedback(FeedbackLaw law) {
  if (!law.voltages) throw input_error("set_feedback", "voltages", "", "must be a function");
  if (law.state_dim < 0)
    throw input_error("set_feedback", "state_dim", std::to_string(law.state_dim), "must be >= 0");
  if (law.state_dim > 0 && !law.state_rate)
    throw input_error("set_feedback", "state_rate", "", "must be a function when state_dim > 0");
  if (z_.size() == 0) z_ = Eigen::VectorXd::Zero(law.state_dim);
  if (z_.size() != law.state_dim)
    throw input_error("set_feedback", "state_dim", std::to_string(law.state_dim),
                      "does not match the controller state of reset() (" +
                          std::to_string(z_.size()) + ")");
  feedback_ = std::move(law);
}

void MujocoModel::set_external_load(const ExternalLoad& load) {
  plant_inputs::require_finite_load("set_external_load", load);
  load_ = load;
  // The slope tilts the gravity, which the velocity stage (the bias forces) reads: set now,
  // and an observation's stages of the old gravity are not continued from.
  apply_load(params_, load_, sim_->model.get(), sim_->data.get(), sim_->chassis_body);
  sim_->stage1_current = false;
}

State MujocoModel::canonical() const {
  const ChassisMotion& c = sim_->current_motion();
  State y;
  y << s_m_, c.velocity.dot(Eigen::Vector3d(std::cos(c.heading), std::sin(c.heading), 0.0)),
      c.pitch, c.pitch_rate, heading_rad_, c.heading_rate;
  return y;
}

Input MujocoModel::voltages(const State& y) const {
  if (!feedback_.voltages) return held_;
  const Input u = feedback_.voltages(t_, y, z_);
  // MuJoCo would zero a non-finite control silently (mjWARN_BADCTRL).
  if (!u.allFinite()) fail(t_, "the feedback law returned non-finite voltages");
  return u;
}

bool MujocoModel::split_steps() const { return options_.mujoco.integrator == "euler"; }

void MujocoModel::step_once(double h) {
  mjModel* m = sim_->model.get();
  mjData* d = sim_->data.get();
  // The law, the load and `before` read the state as the step starts, before MuJoCo's
  // pipeline renormalizes its quaternion (as for mj_step).
  const State y = canonical();
  const ChassisMotion before = sim_->current_motion();
  const Input u = voltages(y);
  d->ctrl[0] = u[0];
  d->ctrl[1] = u[1];
  apply_load(params_, load_, m, d, sim_->chassis_body);
  const Eigen::VectorXd z_rate = feedback_.state_rate && z_.size() > 0
                                     ? feedback_.state_rate(t_, y, z_)
                                     : Eigen::VectorXd::Zero(z_.size());
  // Euler: mj_step1 (position, velocity stages), mj_step2 (forces, acceleration, Euler), as
  // mj_step, the first stages of an observation at this state reused. RK4 (mj_step2 has no
  // RK4) evaluates the whole pipeline at each of its stages: mj_step.
  if (split_steps() && !sim_->stage1_current) sim_->run_pipeline(false);
  m->opt.timestep = h;
  split_steps() ? mj_step2(m, d) : mj_step(m, d);
  sim_->state_changed();
  ++stats_.steps;
  stats_.rhs_evaluations += options_.mujoco.integrator == "rk4" ? 4 : 1;
  if (mujoco_detail::went_bad(d)) fail(t_, "MuJoCo reported a bad (non-finite or huge) state");
  z_ += h * z_rate;
  const ChassisMotion& after = sim_->current_motion();
  const double heading_step = wrapped_difference(after.heading, before.heading);
  // s advances by O's displacement along the heading at mid-step (exact on straight lines).
  const double mid = before.heading + 0.5 * heading_step;
  s_m_ += (after.position - before.position).dot(Eigen::Vector3d(std::cos(mid), std::sin(mid), 0.0));
  heading_rad_ += heading_step;
  if (!std::isfinite(s_m_) || !z_.allFinite()) fail(t_, "the state became non-finite");
}

void MujocoModel::advance_to(double t_s) {
  require_finite("advance_to", "t", t_s);
  if (!(t_s >= t_))
    throw SimulationError("mujoco model: advance_to(" + format_number(t_s) +
                          ") is before the current time " + format_number(t_));
  const double dt = options_.mujoco.timestep_s;
  while (t_ < t_s) {
    const long attempted = stats_.steps + stats_.failed_steps;
    if (attempted >= options_.max_steps_per_run)
      fail(t_, "the run's work budget of " + std::to_string(options_.max_steps_per_run) +
                   " integration steps is used up");
    if (stop_ && attempted % 1000 == 0 && stop_->load())
      throw Interrupted("mujoco model: interrupted at t = " + format_number(t_) + " s");
    // A remainder within 1e-9 steps of a full step is taken as one step landing on t_s.
    const double remaining = t_s - t_;
    const bool last = remaining <= dt * (1.0 + 1e-9);
    step_once(last ? remaining : dt);
    t_ = last ? t_s : t_ + dt;
    sim_->data->time = t_;
  }
  sim_->model->opt.timestep = dt;
}

Observation MujocoModel::observe() const {
  mjModel* m = sim_->model.get();
  mjData* d = sim_->data.get();
  // The contacts of the current state (a step leaves those of the state before it).
  if (!split_steps() || !sim_->stage1_current) {
    sim_->run_pipeline(!split_steps());
    if (mujoco_detail::went_bad(d)) fail(t_, "MuJoCo reported a bad (non-finite or huge) state");
  }
  Observation o;
  o.t_s = t_;
  o.y = canonical();
  o.z = z_;
  o.x_m = d->qpos[0];
  o.y_m = d->qpos[1];
  o.voltages = voltages(o.y);
  o.wheel_angle_R_rad = d->qpos[7] + o.y[kPitch];
  o.wheel_angle_L_rad = d->qpos[8] + o.y[kPitch];
  o.slip_speed_mps = mujoco_detail::wheel_slip_speed(params_, m, d);
  o.penetration_m = mujoco_detail::deepest_penetration(d);
  return o;
}

State MujocoModel::derivative_at(const State& y, const Input& u, const ExternalLoad& load) const {
  for (int i = 0; i < 6; ++i) require_finite("derivative_at", "y." + state_names()[i], y[i]);
  for (int i = 0; i < 2; ++i) require_finite("derivative_at", input_names()[i], u[i]);
  mjModel* m = sim_->model.get();
  mjData* d = sim_->scratch.get();
  mj_resetData(m, d);
  mujoco_detail::set_canonical(params_, y, params_.wheel_radius - static_penetration_m_, d);
  d->ctrl[0] = u[0];
  d->ctrl[1] = u[1];
  apply_load(params_, load, m, d, sim_->chassis_body);
  mj_forward(m, d);
  State dy = mujoco_detail::canonical_derivative(m, d);
  apply_load(params_, load_, m, sim_->data.get(), sim_->chassis_body);  // the plant's own gravity
  return dy;
}

LinearModel MujocoModel::linearize() const { return linearize_about(State::Zero(), Input::Zero()); }

double MujocoModel::contact_normal_force_N() const {
  sim_->run_pipeline(true);
  return mujoco_detail::contact_normal_force(sim_->model.get(), sim_->data.get());
}

std::unique_ptr<Plant> make_mujoco_model(const RobotParams& params, const ModelOptions& options) {
  return std::make_unique<MujocoModel>(params, options);
}

}  // namespace twip
