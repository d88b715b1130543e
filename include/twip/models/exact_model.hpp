#pragma once
/// @file The `exact` model: the closed-form minimal (3-DOF) equations of motion of the full
/// 3D robot, chassis + two wheels rolling without slip, in the ODE family. Derivation with
/// every term named: docs/models.md ("`exact`").
#include <memory>

#include "twip/models/models.hpp"
#include "twip/models/actuator.hpp"
#include "twip/models/plant.hpp"

namespace twip {

/// Kane's equations of the three bodies of `full` with the rolling constraints embedded
/// (generalized speeds v, pitch', heading'): `reduced` plus the pitch-yaw coupling of a
/// tilted, turning robot (centrifugal terms, the pitch-dependent yaw inertia J(pitch) and its
/// Coriolis terms). No armature inductance (the factory refuses one).
struct ExactDynamics {
  RobotParams params;
  /// (y, u, load) => dy/dt, canonical coordinates [s, v, pitch, pitch_rate, heading,
  /// heading_rate]; u volts [V_R, V_L]; load beyond nominal gravity (ExternalLoad).
  /// `engaged`: which gears transmit the actuator law's torque (gear backlash, actuator.hpp).
  State derivative(const State& y, const Input& u, const ExternalLoad& load = {},
                   const Engagement& engaged = kEngaged) const;
  /// (y, u, load) => the ground's forces on the wheels: Newton-Euler of each wheel and of the
  /// whole robot given derivative(y, u, load) (src/models/ode/contact_reactions.hpp).
  ContactForces contact_forces(const State& y, const Input& u, const ExternalLoad& load = {},
                               const Engagement& engaged = kEngaged) const;
  /// Analytic linearization about upright rest (y = 0, u = 0, no load).
  LinearModel linearization() const;
  /// Closed-form Jacobians A = d(dy/dt)/dy, B = d(dy/dt)/du of derivative() at (y_eq, u_eq,
  /// load): any state, not only equilibria (straight driving, steady turning, slopes).
  LinearModel linearization_about(const State& y_eq, const Input& u_eq,
                                  const ExternalLoad& load = {}) const;
};

/// Throws InputError for motor_inductance != 0 or out-of-range options.
std::unique_ptr<Plant> make_exact_model(const RobotParams& params, const ModelOptions& options);

}  // namespace twip
