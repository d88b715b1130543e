#pragma once
/// @file The `mujoco` plant: the robot in MuJoCo 2.2.2 with soft wheel-ground contact.
///
/// The same three bodies as `full`, generated as MJCF from RobotParams (mujoco_mjcf): the
/// chassis on a free joint (frame at the axle midpoint O, COM com_height above it), two wheels
/// on hinges about the chassis axle at +-wheel_track/2 (spin inertia I_w, diametral I_w/2),
/// sphere (default) or cylinder wheel geoms touching a ground plane z = 0 with soft contact
/// (MujocoOptions: solref, solimp, friction, condim 3, pyramidal cone). The DC motors are
/// MuJoCo `general` actuators on the hinges with an affine bias: the hinge coordinate is the
/// motor angle phi_i - pitch, so tau = (k_m/R) V - (k_m k_e/R) (phi_i' - pitch') is exactly
/// docs/conventions.md's motor, its reaction on the chassis applied by MuJoCo's joint space;
/// no per-step force code. Inductance is not modelled (refused).
///
/// Time stepping: MuJoCo's fixed step (MujocoOptions::timestep_s, default 1 ms; the last step
/// before a requested time is shortened to land on it), Euler (semi-implicit) or RK4.
/// Continuous feedback is evaluated once per MuJoCo step and held over it; the controller
/// state z is integrated by explicit Euler with the same step.
///
/// Canonical observation: pitch and heading are the chassis's yaw-pitch-roll angles (the
/// small roll the soft contact allows is not a state); v = O' . a1; s = the integral of the
/// displacement of O along the heading (not r(phi_R + phi_L)/2, which differs by the slip);
/// slip_speed_mps = the largest horizontal speed of a wheel's material point straight below
/// its centre; penetration_m = the deepest contact (-dist over MuJoCo's contacts).
///
/// reset() starts at the upright static contact equilibrium: the wheel-centre height at which
/// MuJoCo's vertical acceleration at rest is zero (found once at construction by bisection
/// with mj_forward), for any pitch. derivative_at() and the linearizations evaluate
/// mj_forward at that contact state with rolling-consistent velocities (zero slip): the
/// instantaneous response of the soft contact, in which MuJoCo enforces the contact
/// acceleration only partially (impedance d); docs/models.md says how far it is from rigid
/// rolling. linearize_about() instead holds the contact state of the steady motion.
///
/// Steady motions (steady_motion(), docs/models.md "mujoco: trim"): the soft contact's own
/// relative equilibrium, with the hidden contact state (roll, axle height, side slip, wheel
/// creep) solved together with pitch and voltages; find_trim uses it for this plant and
/// linearize_about() differentiates about that contact state.
///
/// Not thread-safe (one mjData); separate plants are independent.
#include <memory>
#include <string>
#include <vector>

#include "twip/models/models.hpp"
#include "twip/models/plant.hpp"

namespace twip {

namespace mujoco_detail {
struct Simulation;  // mjModel + mjData (src/models/mujoco/simulation.hpp)
}

/// "euler" (default), "rk4".
const std::vector<std::string>& mujoco_integrators();
/// "sphere" (default), "cylinder".
const std::vector<std::string>& mujoco_contact_shapes();

/// Throws InputError(source, key_of(key), value, problem) for an out-of-range MujocoOptions
/// value (keys mujoco_*).
void validate_mujoco_options(const MujocoOptions& options, const std::string& source,
                             const KeyNamer& key_of = {});

/// The MJCF document of the robot with these options (gravity -g z; slopes tilt it at run
/// time). Precondition: valid params (wheel_inertia > 0) and options.
std::string mujoco_mjcf(const RobotParams& params, const MujocoOptions& options);

/// A steady motion of the mujoco plant: every generalized acceleration is that of the motion
/// (O on a circle, or a line, at speed v with heading rate w; the chassis and the wheels'
/// rates constant in the turning frame), here with heading 0 and O at (0, 0).
struct MujocoSteadyMotion {
  double v_mps = 0.0;
  double heading_rate_radps = 0.0;
  ExternalLoad load;
  double pitch_rad = 0.0;
  Input u = Input::Zero();         ///< [V_R, V_L], V
  double roll_rad = 0.0;           ///< chassis roll (about a1; > 0 lowers the left wheel)
  double axle_height_m = 0.0;      ///< height of O: the wheels' mean penetration below r
  double lateral_speed_mps = 0.0;  ///< O' . a2: the soft lateral friction's side slip
  double creep_R_radps = 0.0;      ///< hinge rate minus the rolling one (soft longitudinal
  double creep_L_radps = 0.0;      ///< friction: the wheel turns faster than it rolls)
  /// Largest steady-motion equation residual, m/s^2 or rad/s^2 (generalized accelerations).
  double residual = 0.0;
  int iterations = 0;              ///< Newton steps
  double penetration_R_m = 0.0;    ///< each wheel's contact depth (-dist)
  double penetration_L_m = 0.0;
};

class MujocoModel final : public Plant {
 public:
  /// Throws InputError for bad options (validate_model_options, model "mujoco"),
  /// motor_inductance != 0 or wheel_inertia <= 0.
  MujocoModel(const RobotParams& params, const ModelOptions& options);
  ~MujocoModel() override;
  MujocoModel(const MujocoModel&) = delete;
  MujocoModel& operator=(const MujocoModel&) = delete;

  std::string name() const override { return "mujoco"; }
  const RobotParams& params() const override { return params_; }
  void reset(const State& y0, double t0_s = 0.0,
             const Eigen::VectorXd& z0 = Eigen::VectorXd()) override;
  void set_voltages(const Input& u) override;
  void set_feedback(FeedbackLaw law) override;
  void set_external_load(const ExternalLoad& load) override;
  void advance_to(double t_s) override;
  Observation observe() const override;
  /// Central differences of derivative_at about upright rest, zero volts.
  LinearModel linearize() const override;
  State derivative_at(const State& y, const Input& u,
                      const ExternalLoad& load = {}) const override;
  /// Central differences about (y_eq, u_eq) with the contact in the steady state of the motion
  /// (y_eq's v and heading_rate, load): steady_motion()'s roll, height, side slip and creep
  /// held while y and u are perturbed. At flat, unloaded rest that state is reset()'s and this
  /// is the default (derivative_at) linearization, bit for bit.
  /// @throws SimulationError when that motion has no steady state (steady_motion).
  LinearModel linearize_about(const State& y_eq, const Input& u_eq,
                              const ExternalLoad& load = {}) const override;
  /// The plant's own steady motion at speed v_mps and heading rate w under `load` (slope
  /// included): Newton on the 8 generalized accelerations for (pitch, roll, axle height, side
  /// slip, the two creeps, V_R, V_L). With the euler integrator it is the exact relative
  /// equilibrium of the stepped plant at mujoco_timestep (the world velocity turns by w h per
  /// step), with rk4 that of the continuous dynamics (O(h^4) from rk4's).
  /// @throws SimulationError saying why when Newton does not converge (no such motion).
  MujocoSteadyMotion steady_motion(double v_mps, double heading_rate_radps,
                                   const ExternalLoad& load = {}) const;
  /// reset() into a steady motion: its full contact state, s = heading = 0, its voltages held
  /// and its load acting (slope included).
  void reset_to(const MujocoSteadyMotion& motion);
  long max_steps_per_run() const override { return options_.max_steps_per_run; }
  IntegratorStats stats() const override { return stats_; }
  void set_stop_flag(const std::atomic<bool>* stop) override { stop_ = stop; }

  /// Static penetration of each wheel at upright rest (reset's contact state), m.
  double static_penetration_m() const { return static_penetration_m_; }
  /// Sum of the contact normal forces on the wheels now, N.
  double contact_normal_force_N() const;

 private:
  double find_static_penetration() const;
  State canonical() const;
  Input voltages(const State& y) const;
  void step_once(double h);
  /// Whether a step is MuJoCo's mj_step1 + mj_step2 (Euler) rather than mj_step (RK4).
  bool split_steps() const;

  RobotParams params_;
  ModelOptions options_;
  std::unique_ptr<mujoco_detail::Simulation> sim_;
  double static_penetration_m_ = 0.0;
  double t_ = 0.0;
  double s_m_ = 0.0;         ///< integrated forward distance of O along the heading
  double heading_rad_ = 0.0; ///< unwrapped heading
  Eigen::VectorXd z_;
  Input held_ = Input::Zero();
  FeedbackLaw feedback_;
  ExternalLoad load_;
  IntegratorStats stats_;
  const std::atomic<bool>* stop_ = nullptr;
};

/// Builds the mujoco plant (the registry's "mujoco").
std::unique_ptr<Plant> make_mujoco_model(const RobotParams& params, const ModelOptions& options);

}  // namespace twip
