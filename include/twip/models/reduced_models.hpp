#pragma once
/// @file The two reduced (ODE) models: `paper` as published and `reduced` derived anew.
/// Derivations and every difference between them: docs/models.md.
#include <memory>

#include "twip/models/models.hpp"
#include "twip/models/actuator.hpp"
#include "twip/models/plant.hpp"

namespace twip {

/// Nawawi et al. (2.1), (2.2), (2.5) exactly as printed, mapped to CONVENTIONS at the
/// boundary: paper tilt theta_p = pi - pitch, paper heading delta_p = -heading, x = s.
struct PaperDynamics {
  RobotParams params;
  /// (y, u, load) => dy/dt, canonical coordinates.
  State derivative(const State& y, const Input& u, const ExternalLoad& load = {}) const;
  /// Analytic linearization about upright rest.
  LinearModel linearization() const;
  /// Analytic Jacobian of derivative() at (y, u) under `load`: x' = A x + B u in deviation
  /// coordinates (A 6x6 in 1/s etc., B 6x2 per volt). Equals linearization() at rest.
  LinearModel linearization_about(const State& y, const Input& u,
                                  const ExternalLoad& load = {}) const;
};

/// Newton-Euler model of chassis + two wheels: planar forward/pitch dynamics with motor
/// torque on the wheels and reaction on the chassis, back-EMF from wheel rate relative to the
/// chassis; heading with the robot's true yaw inertia and motor yaw damping (pitch-yaw
/// coupling neglected: that is what the full model adds).
struct ReducedDynamics {
  RobotParams params;
  /// `engaged`: which gears transmit the actuator law's torque (gear backlash, actuator.hpp);
  /// a disengaged wheel feels its bearing's friction only.
  State derivative(const State& y, const Input& u, const ExternalLoad& load = {},
                   const Engagement& engaged = kEngaged) const;
  LinearModel linearization() const;
  /// Analytic Jacobian of derivative() at (y, u) under `load` (as PaperDynamics').
  LinearModel linearization_about(const State& y, const Input& u,
                                  const ExternalLoad& load = {}) const;
  /// Yaw inertia about the vertical through O at upright, kg m^2.
  double yaw_inertia() const;
};

std::unique_ptr<Plant> make_paper_model(const RobotParams& params, const ModelOptions& options);
std::unique_ptr<Plant> make_reduced_model(const RobotParams& params, const ModelOptions& options);

}  // namespace twip
