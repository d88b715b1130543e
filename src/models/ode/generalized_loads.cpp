#include "generalized_loads.hpp"

#include <cmath>

#include <Eigen/Dense>

namespace twip::ode {

GeneralizedLoad generalized_load(const RobotParams& p, const State& y, const ExternalLoad& load) {
  const double pitch = y[kPitch];
  const double heading = y[kHeading];
  GeneralizedLoad q;
  // Horizontal force F a1 at the chassis point O + h b3 (b3 = sin(pitch) a1 + cos(pitch) a3):
  // its point moves by ds a1 + h cos(pitch) dpitch a1 + h sin(pitch) dheading a2.
  q.forward_N += load.force_N;
  q.pitch_Nm += load.force_N * load.force_height_m * std::cos(pitch);
  // A pure torque about a2 on the chassis does virtual work only through dpitch.
  q.pitch_Nm += load.pitch_torque_Nm;
  // Slope: gravity g(-sin(a) X - cos(a) Z) instead of g(-Z); the surplus over nominal gravity,
  // evaluated on the chassis COM O + l b3 and the wheel centres (which move with O).
  if (load.ground_slope_rad != 0.0) {
    const double sa = std::sin(load.ground_slope_rad);
    const double ca = std::cos(load.ground_slope_rad);
    const double total_mass = p.chassis_mass + 2.0 * p.wheel_mass;
    const double along_a1 = -p.gravity * sa * std::cos(heading);  // gravity . a1
    const double along_a2 = p.gravity * sa * std::sin(heading);   // gravity . a2
    q.forward_N += total_mass * along_a1;
    // d(COM)/d(pitch) = l (cos(pitch) a1 - sin(pitch) a3); gravity . a3 = -g cos(a).
    q.pitch_Nm += p.chassis_mass * p.com_height *
                  (along_a1 * std::cos(pitch) + p.gravity * (ca - 1.0) * std::sin(pitch));
    // d(COM)/d(heading) = l sin(pitch) a2.
    q.heading_Nm += p.chassis_mass * p.com_height * std::sin(pitch) * along_a2;
  }
  return q;
}

LinearModel assemble_linearization(const PlanarJacobian& planar, double yaw_damping,
                                   double yaw_gain) {
  const Eigen::Matrix2d inverse = planar.mass.inverse();
  const Eigen::Vector2d a_v = inverse * planar.dF_dv, a_pitch = inverse * planar.dF_dpitch,
                        a_pitch_rate = inverse * planar.dF_dpitch_rate,
                        b = inverse * planar.dF_dV;
  LinearModel lin;
  lin.A(kS, kV) = 1.0;
  lin.A(kPitch, kPitchRate) = 1.0;
  lin.A(kHeading, kHeadingRate) = 1.0;
  lin.A(kV, kV) = a_v[0];
  lin.A(kPitchRate, kV) = a_v[1];
  lin.A(kV, kPitch) = a_pitch[0];
  lin.A(kPitchRate, kPitch) = a_pitch[1];
  lin.A(kV, kPitchRate) = a_pitch_rate[0];
  lin.A(kPitchRate, kPitchRate) = a_pitch_rate[1];
  lin.B(kV, kVR) = lin.B(kV, kVL) = b[0];
  lin.B(kPitchRate, kVR) = lin.B(kPitchRate, kVL) = b[1];
  lin.A(kHeadingRate, kHeadingRate) = yaw_damping;
  lin.B(kHeadingRate, kVR) = yaw_gain;
  lin.B(kHeadingRate, kVL) = -yaw_gain;
  return lin;
}

}  // namespace twip::ode
