#pragma once
// SimTK side only (compiled with -UNDEBUG, never together with Eigen).
// The robot's mobilized bodies and rolling constraints, and the readout of canonical
// coordinates from a Simbody State, shared by the force elements and the system.
#include <Simbody.h>

#include "robot_system.hpp"

namespace twip::full {

class AxleMobilizer;
class RollingConstraint;

/// Tree: Ground -AxleMobilizer-> axle frame -Pin-> chassis -Pin-> right wheel, left wheel.
///  - axle frame: massless yaw frame at height r; q = [heading, x, y] in the ground's xy plane,
///    u = [heading rate, forward speed v]: it moves only along a1, so the lateral no-slip
///    condition holds by construction (axle_mobilizer.hpp);
///  - chassis: q = pitch about a2 (+y of the axle frame), > 0 leans forward;
///  - wheels: q = phi_i - pitch (the motor/encoder angle), about a2, right at -D/2 a2.
/// Rolling without slip along a1: RollingConstraint (two nonholonomic equations in mobility
/// space).
/// The wheel centres are at height r by construction; there is no position constraint.
struct RobotBodies {
  SimTK::MobilizedBody::Custom axle;
  AxleMobilizer* axle_mobilizer = nullptr;  ///< owned by `axle`
  SimTK::MobilizedBody::Pin chassis;
  SimTK::MobilizedBody::Pin wheel_right;
  SimTK::MobilizedBody::Pin wheel_left;
  SimTK::Constraint::Custom rolling;
  RollingConstraint* rolling_equations = nullptr;  ///< owned by `rolling`
  double wheel_radius = 0.0;  ///< r, m
  double wheel_track = 0.0;   ///< D, m

  /// Builds the bodies, mobilizers and the rolling constraint in `matter`.
  RobotBodies(SimTK::SimbodyMatterSubsystem& matter, const RobotParams& params);
  /// Tells the rolling constraint and the axle mobilizer where their coordinates and speeds
  /// are; once, from a state realized to Stage::Instance (fixed by the topology).
  void cache_constraint_layout(const SimTK::State& state) const;

  /// Canonical y from q and u only (no realization needed).
  Canonical canonical(const SimTK::State& state) const;
  /// Wheel angles phi_R, phi_L relative to the yaw frame (pitch + pin angle), rad.
  std::array<double, 2> wheel_angles(const SimTK::State& state) const;
  /// Motor shaft speeds phi_i' - pitch' (the wheel pin rates), rad/s.
  std::array<double, 2> shaft_rates(const SimTK::State& state) const;
  /// Writes q and u of the consistent state for canonical y with O at (x, y) = (0, 0):
  /// phi_R = (s + D heading/2)/r, phi_L = (s - D heading/2)/r, rolling speeds.
  void set_canonical(SimTK::State& state, const Canonical& y) const;
  /// Canonical dy/dt from u and u' (state realized to Acceleration).
  Canonical canonical_derivative(const SimTK::State& state) const;
  /// Max over both wheels of the speed of the wheel's material point at its contact point,
  /// m/s (state realized to Velocity).
  double slip_speed(const SimTK::State& state) const;
  /// Unit vectors a1 (forward) and a2 (axle, to the left wheel) in ground (Position stage).
  SimTK::Vec3 forward_direction(const SimTK::State& state) const;
  SimTK::Vec3 axle_direction(const SimTK::State& state) const;
};

}  // namespace twip::full
