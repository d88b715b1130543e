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
  // (Skipped when absent: the cosine was a fifth of an unloaded right-hand side's cost.)
  if (load.force_N != 0.0) {
    q.forward_N += load.force_N;
    q.pitch_Nm += load.force_N * load.force_height_m * std::cos(pitch);
  }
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

GeneralizedLoadJacobian generalized_load_jacobian(const RobotParams& p, const State& y,
                                                  const ExternalLoad& load) {
  const double pitch = y[kPitch], heading = y[kHeading];
  GeneralizedLoadJacobian j;
  // Term by term the derivatives of generalized_load().
  j.d_pitch.pitch_Nm = -load.force_N * load.force_height_m * std::sin(pitch);
  if (load.ground_slope_rad != 0.0) {
    const double sa = std::sin(load.ground_slope_rad);
    const double ca = std::cos(load.ground_slope_rad);
    const double Mpl = p.chassis_mass * p.com_height;
    const double along_a1 = -p.gravity * sa * std::cos(heading);
    const double along_a2 = p.gravity * sa * std::sin(heading);
    // d(along_a1)/d(heading) = along_a2 and d(along_a2)/d(heading) = -along_a1.
    j.d_heading.forward_N = (p.chassis_mass + 2.0 * p.wheel_mass) * along_a2;
    j.d_pitch.pitch_Nm +=
        Mpl * (-along_a1 * std::sin(pitch) + p.gravity * (ca - 1.0) * std::cos(pitch));
    j.d_heading.pitch_Nm = Mpl * along_a2 * std::cos(pitch);
    j.d_pitch.heading_Nm = Mpl * std::cos(pitch) * along_a2;
    j.d_heading.heading_Nm = -Mpl * std::sin(pitch) * along_a1;
  }
  return j;
}

LinearModel assemble_linearization_about(const PlanarJacobianAbout& planar) {
  Eigen::Matrix<double, 2, 8> d_rhs = planar.dF;
  d_rhs.col(kPitch) -= planar.dmass_dpitch * planar.accel;
  const Eigen::Matrix<double, 2, 8> d_accel = planar.mass.partialPivLu().solve(d_rhs);
  LinearModel lin;
  lin.A(kS, kV) = 1.0;
  lin.A(kPitch, kPitchRate) = 1.0;
  lin.A(kHeading, kHeadingRate) = 1.0;
  lin.A.row(kV) = d_accel.row(0).head<6>();
  lin.B.row(kV) = d_accel.row(0).tail<2>();
  lin.A.row(kPitchRate) = planar.pitch_sign * d_accel.row(1).head<6>();
  lin.B.row(kPitchRate) = planar.pitch_sign * d_accel.row(1).tail<2>();
  lin.A.row(kHeadingRate) = planar.dheading_accel.head<6>();
  lin.B.row(kHeadingRate) = planar.dheading_accel.tail<2>();
  return lin;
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
