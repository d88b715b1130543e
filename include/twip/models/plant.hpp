#pragma once
/// @file The Plant interface every model implements (paper, reduced, full).
///
/// A plant integrates its own equations of motion; a simulation loop drives it:
///   reset(y0) -> { set_voltages(u) | set_feedback(law) } -> advance_to(t) -> observe()
/// input:  voltages [V_R, V_L] (V), held (zero-order hold) or from a continuous feedback law
/// output: Observation (canonical state, ground position, wheel angles, diagnostics)
#include <atomic>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include <Eigen/Core>

#include "twip/models/contact.hpp"
#include "twip/models/robot_params.hpp"
#include "twip/types.hpp"

namespace twip {

/// Thrown by advance_to() when integration fails (step-size underflow, projection failure,
/// non-finite state). The message says which and at what time.
class SimulationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Thrown by simulate() when its cancel flag is set (SIGINT/SIGTERM during a study), and by a
/// plant's advance_to() when its stop flag is (Plant::set_stop_flag): the run is incomplete
/// and must not be recorded as a result.
class Interrupted : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Continuous-time closed loop: evaluated by the plant at every right-hand-side evaluation.
/// The controller's own state z (dimension state_dim) is integrated together with the plant.
struct FeedbackLaw {
  int state_dim = 0;
  /// (t_s, y, z) => voltages [V_R, V_L]
  std::function<Input(double, const State&, const Eigen::VectorXd&)> voltages;
  /// (t_s, y, z) => dz/dt; may be empty when state_dim == 0
  std::function<Eigen::VectorXd(double, const State&, const Eigen::VectorXd&)> state_rate;
};

/// External loads and environment, held until changed; act identically on every model.
struct ExternalLoad {
  double force_N = 0.0;          ///< horizontal force along a1 on the chassis
  double force_height_m = 0.0;   ///< its point: on the chassis axis, this far from the axle
  double pitch_torque_Nm = 0.0;  ///< torque on the chassis about +a2 (reaction on nothing)
  double ground_slope_rad = 0.0; ///< ground rises along ground +x: gravity gets -g sin(slope) x
};

/// The default work budget of one run (ModelOptions::max_steps_per_run), independent of the
/// wall clock: advance_to() throws SimulationError once the integration steps attempted since
/// reset() (accepted and rejected) reach it. The shipped studies take at most ~10,000 steps per run (1 kHz control
/// restarts the step at every sample); a solution that needs this many is stiff or running
/// away, and an explicit integrator would grind on for minutes to hours (issue 11).
inline constexpr long kMaxIntegrationStepsPerRun = 2'000'000;

/// Integrator statistics since reset().
struct IntegratorStats {
  long steps = 0;
  long failed_steps = 0;
  long rhs_evaluations = 0;
  long projections = 0;  ///< constraint projections (full model only)
};

/// Everything a plant reports at its current time.
struct Observation {
  double t_s = 0.0;
  State y = State::Zero();        ///< canonical [s, v, pitch, pitch_rate, heading, heading_rate]
  Eigen::VectorXd z;              ///< controller state integrated with the plant (may be empty)
  double x_m = 0.0;               ///< ground position of the axle midpoint O
  double y_m = 0.0;
  Input voltages = Input::Zero(); ///< voltages applied at t_s
  double wheel_angle_R_rad = 0.0; ///< relative to the yaw frame, > 0 rolling forward
  double wheel_angle_L_rad = 0.0;
  double slip_speed_mps = 0.0;    ///< max contact-point speed of the wheels (0 for ODE models)
  double constraint_error = 0.0;  ///< max |constraint residual| (0 for ODE models)
  double penetration_m = 0.0;     ///< deepest wheel-ground penetration (soft contact: mujoco)
  // Contact (issue 15): the ground's forces on the wheels at t_s (full: Simbody's constraint
  // multipliers and the axle mobilizer's reaction; exact: closed-form Newton-Euler). Empty
  // for the models that do not compute them (paper, reduced, mujoco).
  std::optional<ContactForces> contact;
};

class Plant {
 public:
  virtual ~Plant() = default;
  /// "paper", "reduced", "full" or "mujoco".
  virtual std::string name() const = 0;
  virtual const RobotParams& params() const = 0;

  /// Sets time t0_s, canonical state y0 with the axle midpoint at x = y = 0, wheel angles
  /// consistent with s and heading, and controller state z0. Clears loads and feedback,
  /// holds zero volts.
  virtual void reset(const State& y0, double t0_s = 0.0,
                     const Eigen::VectorXd& z0 = Eigen::VectorXd()) = 0;
  /// Holds u (V) from now on (zero-order hold); clears any feedback law.
  virtual void set_voltages(const Input& u) = 0;
  /// Uses `law` for the voltages from now on (continuous control); z keeps its value.
  virtual void set_feedback(FeedbackLaw law) = 0;
  /// Holds `load` from now on.
  virtual void set_external_load(const ExternalLoad& load) = 0;
  /// Integrates to t_s >= current time, stopping exactly there. Throws SimulationError.
  virtual void advance_to(double t_s) = 0;
  /// Integrates to the output instant t_s, at which no input changes: the inputs in force stay
  /// as they are until at least inputs_held_until_s (>= t_s; the next control instant, load
  /// change or end). A plant may then step past t_s up to inputs_held_until_s and report at
  /// t_s a state interpolated to its integrator's accuracy (dense output), so output samples
  /// never shorten its steps. A later input change before its integrator's time is still
  /// handled (it restarts from the reported state). The default: advance_to(t_s).
  virtual void advance_to_output(double t_s, double inputs_held_until_s) {
    (void)inputs_held_until_s;
    advance_to(t_s);
  }
  virtual Observation observe() const = 0;
  /// Linearization about upright rest with zero volts, canonical coordinates.
  virtual LinearModel linearize() const = 0;
  /// Canonical dy/dt at state y (axle midpoint at the origin, wheel angles from s and heading,
  /// as reset() builds it) with voltages u held and `load` acting. The plant's own state,
  /// inputs and load are untouched: trims and linearizations evaluate this. The default
  /// throws SimulationError (a plant whose state is more than y, e.g. soft contact, may have
  /// no derivative at y alone).
  virtual State derivative_at(const State& y, const Input& u,
                              const ExternalLoad& load = {}) const;
  /// Linearization x' = A x + B u in deviation coordinates about (y_eq, u_eq) under `load`
  /// (6x6, 6x2). The default: central differences of derivative_at (plant.cpp).
  virtual LinearModel linearize_about(const State& y_eq, const Input& u_eq,
                                      const ExternalLoad& load = {}) const;
  /// The run's work budget (ModelOptions::max_steps_per_run): integration steps attempted
  /// since reset() after which advance_to() throws SimulationError.
  virtual long max_steps_per_run() const { return kMaxIntegrationStepsPerRun; }
  virtual IntegratorStats stats() const = 0;
  /// Polled inside advance_to() at least every 1000 integration steps: once *stop is true it
  /// throws Interrupted, so one long interval (a stiff stretch, a long output period) cannot
  /// outlast a SIGINT. nullptr (the default) = never. A plant whose intervals are always short
  /// may ignore it (the default does).
  virtual void set_stop_flag(const std::atomic<bool>* /*stop*/) {}
};

/// Central differences of `derivative` about (y_eq, u_eq): A (6x6) and B (6x2). Step
/// h = 1e-5 max(1, |x_j|): truncation h^2 |f'''| / 6 and rounding eps |f| / h both near 1e-11
/// relative for the robot's equations (no truncation for entries linear in rates and volts).
LinearModel central_difference_linearization(
    const std::function<State(const State&, const Input&)>& derivative, const State& y_eq,
    const Input& u_eq);

}  // namespace twip
