#pragma once
/// @file Ground contact forces of a rolling model and the friction they demand (issue 15).
/// Derivation and the way each model obtains them: docs/models.md, "Contact forces".
#include <optional>

namespace twip {

/// The ground's forces on the wheels at their contact points, N. Directions: normal along the
/// ground normal (> 0 pushes the wheel up; <= 0 means the wheel would have to pull the ground:
/// it lifts), longitudinal along a1 (heading direction), lateral along a2 (towards the left
/// wheel). Rolling has one lateral condition for the whole axle, so only the total lateral
/// force is determined, not its split between the wheels.
struct ContactForces {
  double normal_R_N = 0.0;
  double normal_L_N = 0.0;
  double long_R_N = 0.0;
  double long_L_N = 0.0;
  double lateral_N = 0.0;  ///< total over both wheels
};

/// mu_req = max(|F_long,R| / N_R, |F_long,L| / N_L, |F_lat| / (N_R + N_L)): the smallest
/// Coulomb friction coefficient with which no wheel slides (dimensionless). Empty when a
/// normal force is <= 0 (a lifted wheel demands no friction; the rolling model is not valid).
std::optional<double> friction_required(const ContactForces& contact);

}  // namespace twip
