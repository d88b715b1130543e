// Eigen side of the full model: twip::Plant on top of the Simbody system (robot_system.hpp),
// translating types and errors. No Simbody header here.
#include "twip/models/full_model.hpp"
#include "twip/models/actuator.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "../finite_inputs.hpp"
#include "robot_system.hpp"
#include "twip/errors.hpp"
#include "twip/format.hpp"

namespace twip {
namespace {

/// The options as the Simbody side takes them, after validate_model_options (which holds the
/// full model's limits: a known integrator, tolerances in [1e-14, 1)).
full::SystemOptions checked_options(const ModelOptions& options) {
  validate_model_options(options, "full model", "full");
  full::SystemOptions checked;
  checked.integrator = options.integrator;  // "": rk-merson
  checked.accuracy = options.accuracy;
  checked.constraint_tolerance = options.constraint_tolerance;
  checked.max_step_s = options.max_step_s;
  checked.max_steps_per_run = options.max_steps_per_run;
  return checked;
}

/// With inductance the currents are states with time constant L/R. Below kFastestElectrical_s
/// an explicit integrator needs over a million steps per simulated second (L = 1e-7 H took
/// 12.5 s of CPU per 10 ms simulated; 1e-15 H never finished), while the mechanics (closed-loop
/// poles up to ~150 1/s) cannot tell such a motor from L = 0, the quasi-static limit the
/// model takes exactly. So such an L is refused, naming both ways out.
void check_electrical_time_constant(const RobotParams& p) {
  constexpr double kFastestElectrical_s = 1e-6;
  const double L = p.motor_inductance, tau_s = L / p.motor_resistance;
  if (L > 0.0 && tau_s < kFastestElectrical_s)
    throw input_error("full model", "motor_inductance", format_number(L),
                      "the electrical time constant L/R = " + format_number(tau_s) +
                          " s is below " + format_number(kFastestElectrical_s) +
                          " s, too stiff to integrate; use 0 (no inductance: the limit L/R -> 0) "
                          "or at least " + format_number(kFastestElectrical_s * p.motor_resistance) + " H");
}

/// With inductance the current is a state the motor's voltage drives; a driver limiting it
/// would be a current loop, which the law does not model (docs/actuator.md).
void check_current_limit(const RobotParams& p) {
  if (p.motor_inductance > 0.0 && p.motor_current_limit > 0.0)
    throw input_error("full model", "motor_current_limit", format_number(p.motor_current_limit),
                      "the current limit is modelled without inductance only (the driver "
                      "clamps the resistive current); use motor_inductance 0 with it");
}

full::Canonical to_plain(const State& y) {
  full::Canonical plain;
  for (int i = 0; i < 6; ++i) plain[i] = y[i];
  return plain;
}

State from_plain(const full::Canonical& plain) {
  State y;
  for (int i = 0; i < 6; ++i) y[i] = plain[i];
  return y;
}

using plant_inputs::require_finite;
using plant_inputs::require_finite_input;
using plant_inputs::require_finite_load;
using plant_inputs::require_finite_state;

full::LoadValues to_plain(const ExternalLoad& load) {
  return {load.force_N, load.force_height_m, load.pitch_torque_Nm, load.ground_slope_rad};
}

/// Runs `action`, turning the Simbody side's plain exceptions into the project's.
template <class F>
auto translating_errors(const std::string& source, F&& action) {
  try {
    return action();
  } catch (const std::invalid_argument& e) {
    throw InputError(source + ": " + e.what());
  } catch (const InputError&) {
    throw;
  } catch (const Interrupted&) {
    throw;
  } catch (const std::runtime_error& e) {
    throw SimulationError(e.what());
  }
}

/// The law with Eigen types, called from the Simbody side with plain ones. Scratch vectors
/// avoid a heap allocation at every force evaluation.
struct EigenFeedback {
  FeedbackLaw law;
  Eigen::VectorXd z;

  const Eigen::VectorXd& controller_state(const std::vector<double>& plain) {
    z.resize(static_cast<Eigen::Index>(plain.size()));
    for (std::size_t i = 0; i < plain.size(); ++i) z[static_cast<Eigen::Index>(i)] = plain[i];
    return z;
  }
};

full::PlainFeedback to_plain(FeedbackLaw law) {
  full::PlainFeedback plain;
  plain.state_dim = law.state_dim;
  auto shared = std::make_shared<EigenFeedback>(EigenFeedback{std::move(law), {}});
  plain.voltages = [shared](double t, const full::Canonical& y, const std::vector<double>& z,
                            full::Voltages& u) {
    const Input volts = shared->law.voltages(t, from_plain(y), shared->controller_state(z));
    u = {volts[0], volts[1]};
  };
  if (shared->law.state_rate)
    plain.state_rate = [shared](double t, const full::Canonical& y,
                                const std::vector<double>& z, std::vector<double>& zdot) {
      const Eigen::VectorXd rate =
          shared->law.state_rate(t, from_plain(y), shared->controller_state(z));
      if (rate.size() != static_cast<Eigen::Index>(zdot.size()))
        throw std::runtime_error("feedback state_rate returned " + std::to_string(rate.size()) +
                                 " values, expected " + std::to_string(zdot.size()));
      for (std::size_t i = 0; i < zdot.size(); ++i) zdot[i] = rate[static_cast<Eigen::Index>(i)];
    };
  return plain;
}

}  // namespace

const std::vector<std::string>& full_model_integrators() { return full::integrator_names(); }

FullModel::FullModel(const RobotParams& params, const ModelOptions& options)
    : max_steps_per_run_(options.max_steps_per_run), params_(params) {
  const full::SystemOptions checked = checked_options(options);
  // Simbody asserts abort rather than throw: every value passes the shared validator first
  // (it requires wheel_inertia > 0, without which the wheel pins' mass matrix is singular).
  validate_robot_params(params, "full model");
  check_electrical_time_constant(params);
  check_current_limit(params);
  check_backlash_keys(params, "full");
  if (params.gear_backlash > 0.0 && params.motor_inductance > 0.0)
    throw input_error("full model", "gear_backlash", format_number(params.gear_backlash),
                      "not modelled together with motor_inductance (in the play the current "
                      "would have to balance the free motor's friction); use one of them");
  system_ = translating_errors("full model", [&] {
    return std::make_unique<full::RobotSystem>(params_, checked);
  });
}

FullModel::~FullModel() = default;

void FullModel::reset(const State& y0, double t0_s, const Eigen::VectorXd& z0) {
  require_finite_state("reset", y0);
  require_finite("reset", "t0", t0_s);
  for (Eigen::Index i = 0; i < z0.size(); ++i)
    require_finite("reset", "z0[" + std::to_string(i) + "]", z0[i]);
  const std::vector<double> z(z0.data(), z0.data() + z0.size());
  translating_errors("reset", [&] {
    system_->reset(to_plain(y0), t0_s, z);
    return 0;
  });
}

void FullModel::set_voltages(const Input& u) {
  require_finite_input("set_voltages", u);
  system_->set_voltages({u[0], u[1]});
}

void FullModel::set_feedback(FeedbackLaw law) {
  if (!law.voltages) throw input_error("set_feedback", "voltages", "", "must be a function");
  if (law.state_dim < 0)
    throw input_error("set_feedback", "state_dim", std::to_string(law.state_dim),
                      "must be >= 0");
  if (law.state_dim > 0 && !law.state_rate)
    throw input_error("set_feedback", "state_rate", "",
                      "must be a function when state_dim > 0");
  translating_errors("set_feedback", [&] {
    system_->set_feedback(to_plain(std::move(law)));
    return 0;
  });
}

void FullModel::set_external_load(const ExternalLoad& load) {
  require_finite_load("set_external_load", load);
  system_->set_load(to_plain(load));
}

void FullModel::advance_to(double t_s) { advance_to_output(t_s, t_s); }

void FullModel::advance_to_output(double t_s, double inputs_held_until_s) {
  require_finite("advance_to", "t", t_s);
  translating_errors("advance_to", [&] {
    if (!system_->advance_to(t_s, inputs_held_until_s, stop_))
      throw Interrupted("full model: interrupted at t = " + format_number(system_->snapshot().t_s) + " s");
    return 0;
  });
}

Observation FullModel::observe() const {
  const full::Snapshot snap = translating_errors("observe", [&] { return system_->snapshot(); });
  Observation out;
  out.t_s = snap.t_s;
  out.y = from_plain(snap.y);
  out.z = Eigen::Map<const Eigen::VectorXd>(snap.z.data(), static_cast<Eigen::Index>(snap.z.size()));
  out.x_m = snap.x_m;
  out.y_m = snap.y_m;
  out.voltages << snap.voltages[0], snap.voltages[1];
  out.wheel_angle_R_rad = snap.wheel_angle_R_rad;
  out.wheel_angle_L_rad = snap.wheel_angle_L_rad;
  out.slip_speed_mps = snap.slip_speed_mps;
  out.constraint_error = snap.constraint_error;
  const std::array<double, 5>& f = snap.contact;
  out.contact = ContactForces{f[0], f[1], f[2], f[3], f[4]};
  return out;
}

LinearModel FullModel::linearize() const { return linearize_about(State::Zero(), Input::Zero()); }

LinearModel FullModel::linearize_about(const State& y_eq, const Input& u_eq,
                                       const ExternalLoad& load) const {
  require_finite_state("linearize_about", y_eq);
  require_finite_input("linearize_about", u_eq);
  require_finite_load("linearize_about", load);
  // The differences see the ideal driver (no dead band or current limit), as the analytic
  // linearizations of reduced and exact do (docs/actuator.md); the law is otherwise the same.
  return central_difference_linearization(
      [&](const State& y, const Input& u) {
        return from_plain(translating_errors("linearize_about", [&] {
          return system_->derivative_at(to_plain(y), {u[0], u[1]}, to_plain(load), true);
        }));
      },
      y_eq, u_eq);
}

IntegratorStats FullModel::stats() const {
  const full::Counters c = system_->counters();
  IntegratorStats out;
  out.steps = c.steps;
  out.failed_steps = c.failed_steps;
  out.rhs_evaluations = c.realizations;
  out.projections = c.projections;
  return out;
}

State FullModel::state_derivative() const {
  return from_plain(translating_errors("state_derivative", [&] { return system_->derivative(); }));
}

State FullModel::derivative_at(const State& y, const Input& u, const ExternalLoad& load) const {
  require_finite_state("derivative_at", y);
  require_finite_input("derivative_at", u);
  require_finite_load("derivative_at", load);
  return from_plain(translating_errors("derivative_at", [&] {
    return system_->derivative_at(to_plain(y), {u[0], u[1]}, to_plain(load));
  }));
}

double FullModel::mechanical_energy() const {
  return translating_errors("mechanical_energy", [&] { return system_->mechanical_energy(); });
}

double FullModel::motor_shaft_power() const {
  return translating_errors("motor_shaft_power", [&] { return system_->motor_shaft_power(); });
}

double FullModel::motor_shaft_work() const { return system_->motor_shaft_work(); }

std::array<double, 2> FullModel::wheel_centre_heights() const {
  return translating_errors("wheel_centre_heights",
                            [&] { return system_->wheel_centre_heights(); });
}

std::unique_ptr<Plant> make_full_model(const RobotParams& params, const ModelOptions& options) {
  return std::make_unique<FullModel>(params, options);
}

}  // namespace twip
