// The paper's model, Nawawi et al. (2.1), (2.2), (2.5), exactly as printed.
//
// Reading of the paper (documented in docs/models.md):
//  * Tilt. (2.1)-(2.2) are the FBD equations of a pendulum measured from the hanging-down
//    position: their coupling, centripetal and gravity terms are those of a chassis COM at
//    (x + l sin(theta_p), -l cos(theta_p)), upright at theta_p = pi. Matching the COM of
//    CONVENTIONS, (x + l sin(pitch), l cos(pitch)), fixes theta_p = pi - pitch, so
//    theta_p' = -pitch'. (theta_p = pi + pitch would put the COM behind the axle.)
//  * Position. Positive V_a drives x forward in (2.2), as our V_i drives s: x = s.
//  * Heading. (2.5) gives delta_p'' the sign of V_aL - V_aR: delta_p = -heading.
//  * Kept as printed (these are the paper's physics, not ours): the motor terms of (2.1)
//    act on the chassis with the sign of the wheel torque (reaction sign flipped), its
//    back-EMF uses the wheel's absolute speed x'/r (no pitch-rate term), and (2.5) uses
//    the chassis yaw inertia I_pdel alone with no back-EMF yaw damping.
#include <cmath>

#include <Eigen/Dense>

#include "generalized_loads.hpp"
#include "twip/models/reduced_models.hpp"

namespace twip {
namespace {

struct PaperCoefficients {
  double A1, B3, Mpl, damping_pitch, damping_forward, drive_pitch, drive_forward, heading_gain;
  explicit PaperCoefficients(const RobotParams& p) {
    const double r = p.wheel_radius;
    const double R = p.motor_resistance;
    A1 = p.chassis_pitch_inertia + p.chassis_mass * p.com_height * p.com_height;   // I_p + M_p l^2
    B3 = 2.0 * p.wheel_mass + 2.0 * p.wheel_inertia / (r * r) + p.chassis_mass;   // (2.2) LHS
    Mpl = p.chassis_mass * p.com_height;
    damping_pitch = 2.0 * p.motor_torque_constant * p.motor_back_emf_constant / (R * r);
    damping_forward = 2.0 * p.motor_torque_constant * p.motor_back_emf_constant / (R * r * r);
    drive_pitch = p.motor_torque_constant / R;          // k_m/R, (2.1)
    drive_forward = p.motor_torque_constant / (R * r);  // k_m/(R r), (2.2)
    heading_gain = p.motor_torque_constant * p.wheel_track / (2.0 * R * r * p.chassis_yaw_inertia);
  }
};

}  // namespace

State PaperDynamics::derivative(const State& y, const Input& u, const ExternalLoad& load) const {
  const PaperCoefficients c(params);
  const RobotParams& p = params;
  // Boundary map: CONVENTIONS -> paper.
  const double theta_p = M_PI - y[kPitch];
  const double theta_p_rate = -y[kPitchRate];
  const double x_rate = y[kV];
  const double voltage_sum = u[kVR] + u[kVL];

  // (2.1): A1 th'' + Mpl cos(th) x'' = 2 km ke/(R r) x' - km/R (V_L + V_R) - Mp g l sin(th)
  // (2.2): B3 x'' + Mpl cos(th) th'' = -2 km ke/(R r^2) x' + km/(R r)(V_L + V_R)
  //                                    + Mpl th'^2 sin(th)
  Eigen::Matrix2d mass;
  mass << c.B3, c.Mpl * std::cos(theta_p), c.Mpl * std::cos(theta_p), c.A1;
  Eigen::Vector2d rhs;
  rhs << -c.damping_forward * x_rate + c.drive_forward * voltage_sum +
             c.Mpl * theta_p_rate * theta_p_rate * std::sin(theta_p),
      c.damping_pitch * x_rate - c.drive_pitch * voltage_sum -
          c.Mpl * p.gravity * std::sin(theta_p);
  // Loads are generalized forces on (s, pitch); on theta_p = pi - pitch they change sign.
  const ode::GeneralizedLoad q = ode::generalized_load(p, y, load);
  rhs[0] += q.forward_N;
  rhs[1] -= q.pitch_Nm;
  const Eigen::Vector2d accel = mass.partialPivLu().solve(rhs);  // (x'', theta_p'')

  // (2.5): delta_p'' = km D/(2 R r I_pdel) (V_aL - V_aR); heading = -delta_p.
  const double heading_accel =
      c.heading_gain * (u[kVR] - u[kVL]) + q.heading_Nm / p.chassis_yaw_inertia;

  State dy;
  dy << y[kV], accel[0], y[kPitchRate], -accel[1], y[kHeadingRate], heading_accel;
  return dy;
}

LinearModel PaperDynamics::linearization_about(const State& y, const Input& u,
                                              const ExternalLoad& load) const {
  const PaperCoefficients c(params);
  const double pitch = y[kPitch], pitch_rate = y[kPitchRate], g = params.gravity;
  const ode::GeneralizedLoadJacobian dq = ode::generalized_load_jacobian(params, y, load);
  enum Column { kColumnVR = 6, kColumnVL = 7 };
  // In (x, theta_p) with theta_p = pi - pitch: cos(theta_p) = -cos(pitch),
  // sin(theta_p) = sin(pitch), theta_p'^2 = pitch'^2; the load's pitch torque enters negated.
  ode::PlanarJacobianAbout planar;
  planar.pitch_sign = -1.0;
  planar.mass << c.B3, -c.Mpl * std::cos(pitch), -c.Mpl * std::cos(pitch), c.A1;
  planar.dmass_dpitch << 0.0, c.Mpl * std::sin(pitch), c.Mpl * std::sin(pitch), 0.0;
  const State dy = derivative(y, u, load);
  planar.accel << dy[kV], -dy[kPitchRate];
  planar.dF.setZero();
  planar.dF(0, kV) = -c.damping_forward;
  planar.dF(0, kPitch) = c.Mpl * pitch_rate * pitch_rate * std::cos(pitch) + dq.d_pitch.forward_N;
  planar.dF(0, kPitchRate) = 2.0 * c.Mpl * pitch_rate * std::sin(pitch);
  planar.dF(0, kHeading) = dq.d_heading.forward_N;
  planar.dF(0, kColumnVR) = planar.dF(0, kColumnVL) = c.drive_forward;
  planar.dF(1, kV) = c.damping_pitch;
  planar.dF(1, kPitch) = -c.Mpl * g * std::cos(pitch) - dq.d_pitch.pitch_Nm;
  planar.dF(1, kHeading) = -dq.d_heading.pitch_Nm;
  planar.dF(1, kColumnVR) = planar.dF(1, kColumnVL) = -c.drive_pitch;
  planar.dheading_accel.setZero();
  planar.dheading_accel(kPitch) = dq.d_pitch.heading_Nm / params.chassis_yaw_inertia;
  planar.dheading_accel(kHeading) = dq.d_heading.heading_Nm / params.chassis_yaw_inertia;
  planar.dheading_accel(kColumnVR) = c.heading_gain;
  planar.dheading_accel(kColumnVL) = -c.heading_gain;
  return ode::assemble_linearization_about(planar);
}

LinearModel PaperDynamics::linearization() const {
  const PaperCoefficients c(params);
  // At theta_p = pi: cos = -1, sin(theta_p) = sin(pitch) ~ pitch, th'^2 terms vanish.
  // In (s, pitch): [[B3, Mpl], [Mpl, A1]] [s'', pitch''] = [F_s, F_pitch] with
  //   F_s     = -damping_forward v + drive_forward (V_R + V_L)
  //   F_pitch =  Mp g l pitch - damping_pitch v + drive_pitch (V_R + V_L)
  ode::PlanarJacobian planar;
  planar.mass << c.B3, c.Mpl, c.Mpl, c.A1;
  planar.dF_dv = {-c.damping_forward, -c.damping_pitch};
  planar.dF_dpitch = {0.0, c.Mpl * params.gravity};
  planar.dF_dpitch_rate = {0.0, 0.0};  // the paper's back-EMF ignores the pitch rate
  planar.dF_dV = {c.drive_forward, c.drive_pitch};
  return ode::assemble_linearization(planar, 0.0, c.heading_gain);  // (2.5): no yaw damping
}

}  // namespace twip
