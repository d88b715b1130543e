#pragma once
/// @file The `full` plant: the robot as a Simbody multibody system with exact rolling.
///
/// Bodies: a massless axle (yaw) frame on a Planar mobilizer at height r (x, y, heading),
/// the chassis on a pitch pin, each wheel on a pin from the chassis (its coordinate is the
/// motor angle phi_i - pitch). Rolling without slip: three Constraint::NoSlip1D whose contact
/// point and direction are fixed in the axle frame, so they follow the moving contact exactly
/// (longitudinal at each wheel's contact point, one lateral below the axle midpoint).
/// DC motors per CONVENTIONS.md act on the wheel pins; optional armature inductance.
///
/// ModelOptions, as used here:
///  - accuracy: relative local error tolerance of the Simbody integrator (default 1e-8);
///  - constraint_tolerance: velocity-constraint projection tolerance (default 1e-10); the
///    contact slip stays about a tenth of it (m/s);
///  - max_step_s: step-size bound (0 = none);
///  - integrator: one of full_model_integrators(); "" means "rk-merson" (Simbody's
///    Runge-Kutta-Merson, 4th order with a 5th-order error estimate: the fastest here at the
///    default tolerances, see bench/bench_full_model.cpp).
/// Simulation state beyond the canonical y: heading and the ground position x, y of O, the wheel
/// angles, and auxiliary integrals (motor shaft work, armature currents, controller state z).
///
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
  /// Throws InputError (source "--integrator", "--accuracy", ...) for bad options.
  /// `params` must already have passed validate_robot_params.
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
  void advance_to(double t_s) override;
  Observation observe() const override;
  /// Central differences about upright rest, zero volts, no external load.
  LinearModel linearize() const override;
  IntegratorStats stats() const override;

  /// Linearization x' = A x + B u about the state y_eq with voltages u_eq (no external load),
  /// e.g. steady rolling; central differences over constraint-consistent states.
  LinearModel linearize_about(const State& y_eq, const Input& u_eq) const;
  /// Canonical dy/dt = [v, v', pitch', pitch'', heading', heading''] at the current state with
  /// the current inputs and load (s' is r(phi_R' + phi_L')/2, equal to v when rolling).
  State state_derivative() const;
  /// The same at the consistent state built from y as reset() does, with held voltages u and no
  /// external load; the current state is untouched (this is what the linearizations evaluate).
  State derivative_at(const State& y, const Input& u) const;
  /// Kinetic energy + gravitational potential (zero at ground height z = 0), J.
  double mechanical_energy() const;
  /// Sum over both motors of tau_i (phi_i' - pitch'), W: the power motors feed the mechanism.
  double motor_shaft_power() const;
  /// Integral of motor_shaft_power() since reset(), J (integrated with the plant).
  double motor_shaft_work() const;
  /// Heights of the right and left wheel centres above the ground plane, m.
  std::array<double, 2> wheel_centre_heights() const;

 private:
  RobotParams params_;
  std::unique_ptr<full::RobotSystem> system_;
};

/// Builds the full plant (the registry's "full").
std::unique_ptr<Plant> make_full_model(const RobotParams& params, const ModelOptions& options);

}  // namespace twip
