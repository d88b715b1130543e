#pragma once
// Closed-form ground reactions of chassis + two wheels rolling without slip (issue 15),
// given the motion: Newton-Euler of each wheel and of the whole robot (docs/models.md,
// "Contact forces"). Used by the `exact` model; the full model gets the same forces from
// Simbody, and tests/test_contact.cpp checks the two against each other.
#include <array>

#include "twip/models/contact.hpp"
#include "twip/models/robot_params.hpp"
#include "twip/types.hpp"

namespace twip::ode {

/// (robot, canonical y, its rate dy = [v, v', pitch', pitch'', heading', heading''], motor
/// torques [tau_R, tau_L] on the wheels about +a2 in N m, ground slope in rad) => the ground's
/// forces on the wheels. Gravity is g (-sin(slope), 0, -cos(slope)) in ground axes, the ground
/// normal is ground z; the scenario loads (force along a1, pitch torque) have no vertical or
/// roll component, so they enter only through the accelerations.
ContactForces rolling_contact_forces(const RobotParams& p, const State& y, const State& dy,
                                     const std::array<double, 2>& motor_torques_Nm,
                                     double ground_slope_rad);

}  // namespace twip::ode
