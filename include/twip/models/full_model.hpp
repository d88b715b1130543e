#pragma once
/// @file The `full` plant: the robot as a Simbody multibody system with exact rolling.
///
/// Bodies: a massless axle (yaw) frame at height r on a nonholonomic custom mobilizer
/// (q = heading, x, y; u = heading rate, forward speed: the lateral no-slip condition is
/// embedded), the chassis on a pitch pin, each wheel on a pin from the chassis (its coordinate
/// is the motor angle phi_i - pitch, so a mobility force there is motor torque plus reaction).
/// Rolling without slip along a1: two nonholonomic equations (one at each wheel's contact
/// point) in a Constraint::Custom (docs/performance.md, "Constraint formulation"). DC
/// motors per docs/conventions.md on the wheel pins; optional armature inductance
/// (params.motor_inductance > 0: the currents become states; stiff for small L/R).
/// The contact slip and wheel heights reported are computed from the bodies' kinematics,
/// independently of the constraint equations.
///
/// ModelOptions, as used here:
///  - accuracy: relative local error tolerance of the Simbody integrator (default 1e-8).
///    Simbody weighs errors of small quantities absolutely (unit scales), so it is also the
///    absolute error per step for motions much smaller than 1 (m, rad);
///  - constraint_tolerance: velocity-constraint projection tolerance (default 1e-10, in m/s
///    for the contact slip): the rolling equations are enforced at acceleration level and the
///    slip that integration errors leave is projected away once it exceeds this (measured:
///    <= 1.7e-10 m/s at the defaults in a violent open-loop run, ~1e-14 at 1e-12/1e-12);
///  - max_step_s: step-size bound (0 = none);
///  - integrator: one of full_model_integrators(), or "" (the default): Runge-Kutta-Merson
///    (4th order, 5 evaluations per step). rk3 is 1.45x faster for a smooth 1 kHz ZOH LQR
///    but took 5x the steps of rk-merson under PISMC's 1 kHz chattering (mismatch study), so
///    rk-merson is the default in every control mode (docs/performance.md).
/// Integration strategy: advance_to() stops exactly at the requested time, and a change of
/// voltages, feedback or load restarts the integrator there (cheap: Simbody keeps the step
/// size). advance_to_output() (an output instant, inputs held until a later time) does not
/// stop the integrator: it steps on up to the next input change and reports the state at the
/// output time interpolated (Simbody's cubic Hermite interpolation, projected onto the
/// rolling constraints), so output samples never shorten the steps. An input change at a
/// time the integrator has already stepped past restarts it from the reported state.
/// Continuous feedback is evaluated at every force evaluation; its controller state z is a
/// Simbody continuous state integrated with the mechanics.
///
/// Not thread-safe: const methods update Simbody's caches.
/// No Simbody header is included here (pimpl): Simbody and Eigen live in separate
/// translation units (src/models/full/).
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "twip/models/models.hpp"
#include "twip/models/plant.hpp"

namespace twip {

namespace full {
class RobotSystem;  // the Simbody system (src/models/full/robot_system.hpp)
}

/// Names accepted in ModelOptions::integrator by the full model, default first.
const std::vector<std::string>& full_model_integrators();

/// The full multibody plant. Everything of Plant plus energy/power diagnostics and
/// linearization about any equilibrium.
class FullModel final : public Plant {
 public:
  /// Throws InputError (validate_model_options with source "full model" and model "full") for
  /// bad options: unknown integrator, accuracy or constraint_tolerance outside [1e-14, 1),
  /// max_step_s < 0 or not finite.
  /// `params` must already have passed validate_robot_params; the full model also needs
  /// wheel_inertia > 0 (InputError otherwise).
  FullModel(const RobotParams& params, const ModelOptions& options);
  ~FullModel() override;
  FullModel(const FullModel&) = delete;
  FullModel& operator=(const FullModel&) = delete;

  std::string name() const override { return "full"; }
  const RobotParams& params() const override { return params_; }
  /// Throws InputError for a non-finite y0, t0 or z0; SimulationError if the state cannot be
  /// made consistent with the rolling constraints.
  void reset(const State& y0, double t0_s = 0.0,
             const Eigen::VectorXd& z0 = Eigen::VectorXd()) override;
  void set_voltages(const Input& u) override;
  /// z keeps its value; if z is empty it starts at zero. Throws InputError when z has another
  /// size than law.state_dim.
  void set_feedback(FeedbackLaw law) override;
  void set_external_load(const ExternalLoad& load) override;
  /// Stops exactly at t_s (an input may change there).
  void advance_to(double t_s) override;
  /// Dense output: steps on up to inputs_held_until_s and reports the state at t_s
  /// interpolated (see the file comment).
  void advance_to_output(double t_s, double inputs_held_until_s) override;
  Observation observe() const override;
  /// Central differences about upright rest, zero volts, no external load.
  LinearModel linearize() const override;
  IntegratorStats stats() const override;
  void set_stop_flag(const std::atomic<bool>* stop) override { stop_ = stop; }

  /// Linearization x' = A x + B u about the state y_eq with voltages u_eq under `load`, e.g.
  /// steady rolling; central differences over constraint-consistent states.
  LinearModel linearize_about(const State& y_eq, const Input& u_eq,
                              const ExternalLoad& load = {}) const override;
  /// Canonical dy/dt = [v, v', pitch', pitch'', heading', heading''] at the current state with
  /// the current inputs and load (s' is r(phi_R' + phi_L')/2, equal to v when rolling).
  State state_derivative() const;
  /// The same at the consistent state built from y as reset() does, with held voltages u and
  /// `load`; the current state is untouched (this is what the linearizations evaluate).
  State derivative_at(const State& y, const Input& u,
                      const ExternalLoad& load = {}) const override;
  long max_steps_per_run() const override { return max_steps_per_run_; }
  /// Kinetic energy + gravitational potential (zero at ground height z = 0), J.
  double mechanical_energy() const;
  /// Sum over both motors of tau_i (phi_i' - pitch'), W: the power motors feed the mechanism.
  double motor_shaft_power() const;
  /// Integral of motor_shaft_power() since reset(), J (integrated with the plant).
  double motor_shaft_work() const;
  /// Heights of the right and left wheel centres above the ground plane, m.
  std::array<double, 2> wheel_centre_heights() const;

 private:
  const std::atomic<bool>* stop_ = nullptr;
  long max_steps_per_run_ = kMaxIntegrationStepsPerRun;
  RobotParams params_;
  std::unique_ptr<full::RobotSystem> system_;
};

/// Builds the full plant (the registry's "full").
std::unique_ptr<Plant> make_full_model(const RobotParams& params, const ModelOptions& options);

}  // namespace twip
