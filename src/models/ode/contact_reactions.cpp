// Closed-form ground reactions of the rolling robot (see contact_reactions.hpp).
//
// Yaw frame a1 (forward), a2 (to the left wheel), a3 (up), turning at heading' a3; O the
// axle midpoint, right wheel at -D/2 a2, chassis COM at l (sin pitch a1 + cos pitch a3).
//  - wheel i spin (moment about its centre along a2; the pin passes only the motor torque):
//      I_w phi_i'' = tau_i - r F_long,i,   r phi_i' = v +- (D/2) heading'
//  - whole robot, a2:  F_lat = M_p a_G2 + 2 M_w v heading' - M g_a2
//  - whole robot, a3:  N_R + N_L = M g cos(slope) + M_p a_G3
//  - whole robot, moments about O along a1 (contacts at -+D/2 a2 - r a3):
//      (D/2)(N_L - N_R) + r F_lat - M_p l cos(pitch) g_a2 =
//          -M_p l cos(pitch) a_G2 + dH_chassis/dt . a1 - I_w heading' (phi_R' + phi_L')
// with M = M_p + 2 M_w, g_a2 = g sin(slope) sin(heading) and the chassis COM acceleration
//   a_G2 = v heading' + 2 l pitch' heading' cos(pitch) + l heading'' sin(pitch)
//   a_G3 = -l (pitch'' sin(pitch) + pitch'^2 cos(pitch)).
// The first term of a_G2 is the chassis' centripetal acceleration: it and the lateral force
// at the ground carry the load from the inner to the outer wheel in a turn.
#include "contact_reactions.hpp"

#include <cmath>

namespace twip::ode {
namespace {

/// d/dt of the chassis' angular momentum about its COM, along a1 (N m). Its angular velocity
/// in body axes b1 = c a1 - s a3, b2 = a2, b3 = s a1 + c a3 is (-heading' s, pitch',
/// heading' c) (a3 = -s b1 + c b3); Euler's equations in b, then a1 = c b1 + s b3.
double chassis_roll_moment_rate(const RobotParams& p, const State& y, const State& dy) {
  const double s = std::sin(y[kPitch]), c = std::cos(y[kPitch]);
  const double pitch_rate = y[kPitchRate], yaw_rate = y[kHeadingRate];
  const double yaw_accel = dy[kHeadingRate];
  const double roll = p.chassis_roll_inertia, pitch = p.chassis_pitch_inertia,
               yaw = p.chassis_yaw_inertia;
  const double b1 = -roll * (yaw_accel * s + yaw_rate * pitch_rate * c) +
                    (yaw - pitch) * pitch_rate * yaw_rate * c;
  const double b3 = yaw * (yaw_accel * c - yaw_rate * pitch_rate * s) +
                    (roll - pitch) * yaw_rate * pitch_rate * s;
  return c * b1 + s * b3;
}

}  // namespace

ContactForces rolling_contact_forces(const RobotParams& p, const State& y, const State& dy,
                                     const std::array<double, 2>& motor_torques_Nm,
                                     double ground_slope_rad) {
  const double r = p.wheel_radius, half_track = 0.5 * p.wheel_track, l = p.com_height;
  const double Mp = p.chassis_mass, M = Mp + 2.0 * p.wheel_mass;
  const double s = std::sin(y[kPitch]), c = std::cos(y[kPitch]);
  const double v = y[kV], pitch_rate = y[kPitchRate], yaw_rate = y[kHeadingRate];
  const double g_a2 = p.gravity * std::sin(ground_slope_rad) * std::sin(y[kHeading]);
  ContactForces f;
  const double spin_accel_R = (dy[kV] + half_track * dy[kHeadingRate]) / r;
  const double spin_accel_L = (dy[kV] - half_track * dy[kHeadingRate]) / r;
  f.long_R_N = (motor_torques_Nm[0] - p.wheel_inertia * spin_accel_R) / r;
  f.long_L_N = (motor_torques_Nm[1] - p.wheel_inertia * spin_accel_L) / r;
  const double a_G2 = v * yaw_rate + 2.0 * l * pitch_rate * yaw_rate * c + l * dy[kHeadingRate] * s;
  const double a_G3 = -l * (dy[kPitchRate] * s + pitch_rate * pitch_rate * c);
  f.lateral_N = Mp * a_G2 + 2.0 * p.wheel_mass * v * yaw_rate - M * g_a2;
  const double total = M * p.gravity * std::cos(ground_slope_rad) + Mp * a_G3;
  // phi_R' + phi_L' = 2 v / r: the wheels' gyroscopic roll moment.
  const double roll_moment = -Mp * l * c * a_G2 + chassis_roll_moment_rate(p, y, dy) -
                             p.wheel_inertia * yaw_rate * 2.0 * v / r - r * f.lateral_N +
                             Mp * l * c * g_a2;
  const double left_minus_right = roll_moment / half_track;
  f.normal_R_N = 0.5 * (total - left_minus_right);
  f.normal_L_N = 0.5 * (total + left_minus_right);
  return f;
}

}  // namespace twip::ode
