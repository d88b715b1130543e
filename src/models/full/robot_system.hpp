#pragma once
// The full model's Simbody system behind a plain interface (doubles, std::array, std::vector,
// std::function): included by the Eigen side (full_model.cpp) and implemented by the SimTK
// side (robot_system.cpp). No Eigen and no Simbody header may appear here: SimTK's catch-all
// operator templates clash with Eigen's.
#include <atomic>
#include <array>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "twip/models/robot_params.hpp"

namespace twip::full {

/// Canonical [s, v, pitch, pitch_rate, heading, heading_rate] (docs/conventions.md).
using Canonical = std::array<double, 6>;
/// [V_R, V_L], V.
using Voltages = std::array<double, 2>;

struct SystemOptions {
  /// One of integrator_names(), or "" for the default (rk-merson).
  std::string integrator;
  double accuracy = 1e-8;
  double constraint_tolerance = 1e-10;
  double max_step_s = 0.0;  ///< 0 = unbounded
  /// advance_to() fails once the steps attempted since reset() exceed this (Plant's work
  /// budget, kMaxIntegrationStepsPerRun).
  long max_steps_per_run = 2'000'000;
};

/// Names of the Simbody integrators the system can use, default first.
const std::vector<std::string>& integrator_names();

/// ExternalLoad in plain numbers, same meaning.
struct LoadValues {
  double force_N = 0.0;
  double force_height_m = 0.0;
  double pitch_torque_Nm = 0.0;
  double ground_slope_rad = 0.0;
};

/// Continuous feedback on the canonical state: u = voltages(t, y, z), z' = state_rate(t, y, z)
/// with z of size state_dim. The callbacks write their results into the last argument.
struct PlainFeedback {
  int state_dim = 0;
  std::function<void(double t_s, const Canonical& y, const std::vector<double>& z,
                     Voltages& u)>
      voltages;
  std::function<void(double t_s, const Canonical& y, const std::vector<double>& z,
                     std::vector<double>& zdot)>
      state_rate;  ///< may be empty when state_dim == 0
};

/// What the system reports at its current time.
struct Snapshot {
  double t_s = 0.0;
  Canonical y{};
  std::vector<double> z;  ///< controller state
  double x_m = 0.0, y_m = 0.0;
  Voltages voltages{};
  double wheel_angle_R_rad = 0.0, wheel_angle_L_rad = 0.0;
  double slip_speed_mps = 0.0;
  double constraint_error = 0.0;
  /// The ground's forces on the wheels [N_R, N_L, F_long,R, F_long,L, F_lat], N
  /// (twip::ContactForces; contact_forces.hpp says how they are obtained).
  std::array<double, 5> contact{};
};

struct Counters {
  long steps = 0, failed_steps = 0, realizations = 0, projections = 0;
};

/// Errors thrown: std::invalid_argument for bad options/inputs (the Eigen side turns them into
/// InputError with the proper source), std::runtime_error for failed integration or projection
/// (turned into SimulationError). No Simbody exception escapes.
class RobotSystem {
 public:
  RobotSystem(const RobotParams& params, const SystemOptions& options);
  ~RobotSystem();
  RobotSystem(const RobotSystem&) = delete;
  RobotSystem& operator=(const RobotSystem&) = delete;

  /// Consistent state from canonical y0 (x = y = 0), controller state z0; holds zero volts,
  /// clears load and feedback. Inputs must be finite (checked by the caller).
  void reset(const Canonical& y0, double t0_s, const std::vector<double>& z0);
  void set_voltages(const Voltages& u);
  /// z keeps its value if its size is feedback.state_dim, else (if empty) starts at zero.
  void set_feedback(PlainFeedback feedback);
  void set_load(const LoadValues& load);
  /// Integrates to t_s; returns false (at an intermediate time) when *stop became true, which
  /// is polled every <= 1000 internal steps. stop may be nullptr. With advance_limit_s > t_s
  /// (the inputs hold until then) the integrator may step on up to advance_limit_s and the
  /// state at t_s is interpolated (Simbody's 3rd-order Hermite, projected onto the
  /// constraints); with advance_limit_s <= t_s it stops exactly at t_s.
  bool advance_to(double t_s, double advance_limit_s, const std::atomic<bool>* stop = nullptr);

  Snapshot snapshot() const;
  /// Canonical dy/dt at the current state, inputs and load.
  Canonical derivative() const;
  /// Canonical dy/dt at the consistent state built from y (x = y = 0, as reset() does) with
  /// held voltages u and `load`, no feedback; does not touch the current state. With
  /// `ideal_driver` the motors' dead band and current limit are inactive (the linearization's
  /// law, docs/actuator.md).
  Canonical derivative_at(const Canonical& y, const Voltages& u, const LoadValues& load,
                          bool ideal_driver = false) const;
  double mechanical_energy() const;
  double motor_shaft_power() const;
  double motor_shaft_work() const;
  std::array<double, 2> wheel_centre_heights() const;
  Counters counters() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace twip::full
