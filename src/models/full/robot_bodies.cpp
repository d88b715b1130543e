// SimTK side: bodies, mobilizers and rolling constraints of the full model.
#include "robot_bodies.hpp"

#include <algorithm>
#include <cmath>

#include "axle_mobilizer.hpp"
#include "rolling_constraint.hpp"

namespace twip::full {
namespace {

using SimTK::Inertia;
using SimTK::MassProperties;
using SimTK::Rotation;
using SimTK::Transform;
using SimTK::Vec3;

// Pin mobilizers turn about the z axis of their frames; this frame has its z along the
// body's +y (the axle direction a2): a rotation of -90 degrees about x maps z to +y.
Transform pin_about_y_at(const Vec3& origin) {
  return Transform(Rotation(-SimTK::Pi / 2, SimTK::XAxis), origin);
}

SimTK::Body::Rigid chassis_body(const RobotParams& p) {
  // Chassis frame b1 forward, b2 = a2, b3 up; COM at l b3; central inertia diag(roll, pitch, yaw).
  const Vec3 com(0, 0, p.com_height);
  const Inertia central(p.chassis_roll_inertia, p.chassis_pitch_inertia, p.chassis_yaw_inertia);
  return SimTK::Body::Rigid(
      MassProperties(p.chassis_mass, com, central.shiftFromMassCenter(com, p.chassis_mass)));
}

SimTK::Body::Rigid wheel_body(const RobotParams& p) {
  // Thin disc in the b1-b3 plane: spin inertia I_w about b2, diametral I_w / 2.
  const double spin = p.wheel_inertia;
  return SimTK::Body::Rigid(
      MassProperties(p.wheel_mass, Vec3(0), Inertia(spin / 2, spin, spin / 2)));
}

}  // namespace

RobotBodies::RobotBodies(SimTK::SimbodyMatterSubsystem& matter, const RobotParams& p)
    : wheel_radius(p.wheel_radius), wheel_track(p.wheel_track) {
  const double r = p.wheel_radius, half_track = 0.5 * p.wheel_track;
  SimTK::MobilizedBody& ground = matter.updGround();
  // The axle frame carries no mass; Simbody accepts it because it is not a terminal body.
  axle_mobilizer = new AxleMobilizer(matter);
  axle = SimTK::MobilizedBody::Custom(ground, axle_mobilizer, Transform(Vec3(0, 0, r)),
                                      SimTK::Body::Massless(), Transform());
  chassis = SimTK::MobilizedBody::Pin(axle, pin_about_y_at(Vec3(0)), chassis_body(p),
                                      pin_about_y_at(Vec3(0)));
  wheel_right = SimTK::MobilizedBody::Pin(chassis, pin_about_y_at(Vec3(0, -half_track, 0)),
                                          wheel_body(p), pin_about_y_at(Vec3(0)));
  wheel_left = SimTK::MobilizedBody::Pin(chassis, pin_about_y_at(Vec3(0, half_track, 0)),
                                         wheel_body(p), pin_about_y_at(Vec3(0)));

  // Rolling without slip of both wheels (see rolling_constraint.hpp).
  rolling_equations = new RollingConstraint(matter, axle, chassis, wheel_right, wheel_left, r,
                                            p.wheel_track);
  rolling = SimTK::Constraint::Custom(rolling_equations);
}

void RobotBodies::cache_constraint_layout(const SimTK::State& state) const {
  RollingConstraint::Layout layout;
  int next = 0;
  const std::array<SimTK::ConstrainedMobilizerIndex, 4> mobilizers =
      rolling_equations->mobilizers();
  for (int m = 0; m < 4; ++m)
    for (int k = 0; k < (m == 0 ? 2 : 1); ++k)
      layout.constrained_u[next++] =
          rolling.getConstrainedUIndex(state, mobilizers[m], SimTK::MobilizerUIndex(k));
  rolling_equations->set_layout(layout);
  axle_mobilizer->set_indices(axle.getFirstQIndex(state), axle.getFirstUIndex(state));
}

std::array<double, 2> RobotBodies::wheel_angles(const SimTK::State& state) const {
  const double pitch = chassis.getOneQ(state, 0);
  return {pitch + wheel_right.getOneQ(state, 0), pitch + wheel_left.getOneQ(state, 0)};
}

std::array<double, 2> RobotBodies::shaft_rates(const SimTK::State& state) const {
  return {wheel_right.getOneU(state, 0), wheel_left.getOneU(state, 0)};
}

Canonical RobotBodies::canonical(const SimTK::State& state) const {
  const std::array<double, 2> phi = wheel_angles(state);
  return {0.5 * wheel_radius * (phi[0] + phi[1]),
          axle.getOneU(state, 1),
          chassis.getOneQ(state, 0),
          chassis.getOneU(state, 0),
          axle.getOneQ(state, 0),
          axle.getOneU(state, 0)};
}

void RobotBodies::set_canonical(SimTK::State& state, const Canonical& y) const {
  const double r = wheel_radius, half_track = 0.5 * wheel_track;
  const double s = y[0], v = y[1], pitch = y[2], pitch_rate = y[3];
  const double heading = y[4], heading_rate = y[5];
  axle.setOneQ(state, 0, heading);
  axle.setOneQ(state, 1, 0.0);
  axle.setOneQ(state, 2, 0.0);
  axle.setOneU(state, 0, heading_rate);
  axle.setOneU(state, 1, v);
  chassis.setOneQ(state, 0, pitch);
  chassis.setOneU(state, 0, pitch_rate);
  wheel_right.setOneQ(state, 0, (s + half_track * heading) / r - pitch);
  wheel_left.setOneQ(state, 0, (s - half_track * heading) / r - pitch);
  wheel_right.setOneU(state, 0, (v + half_track * heading_rate) / r - pitch_rate);
  wheel_left.setOneU(state, 0, (v - half_track * heading_rate) / r - pitch_rate);
}

Canonical RobotBodies::canonical_derivative(const SimTK::State& state) const {
  const double pitch_rate = chassis.getOneU(state, 0);
  // s' = r (phi_R' + phi_L') / 2 with phi_i' = pitch' + pin rate.
  const double path_rate = 0.5 * wheel_radius *
                           (2 * pitch_rate + wheel_right.getOneU(state, 0) +
                            wheel_left.getOneU(state, 0));
  return {path_rate,
          axle.getOneUDot(state, 1),
          pitch_rate,
          chassis.getOneUDot(state, 0),
          axle.getOneU(state, 0),
          axle.getOneUDot(state, 0)};
}

double RobotBodies::slip_speed(const SimTK::State& state) const {
  double worst = 0.0;
  for (const SimTK::MobilizedBody* wheel : {&wheel_right, &wheel_left}) {
    // Contact point: straight below the wheel centre on the ground plane.
    const Vec3 centre = wheel->getBodyOriginLocation(state);
    const Vec3 contact(centre[0], centre[1], centre[2] - wheel_radius);
    const Vec3 station = wheel->findStationAtGroundPoint(state, contact);
    worst = std::max(worst, wheel->findStationVelocityInGround(state, station).norm());
  }
  return worst;
}

Vec3 RobotBodies::forward_direction(const SimTK::State& state) const {
  return axle.getBodyRotation(state).x();
}

Vec3 RobotBodies::axle_direction(const SimTK::State& state) const {
  return axle.getBodyRotation(state).y();
}

}  // namespace twip::full
