// The `reduced` model: chassis + two wheels from Newton-Euler (derivation: docs/models.md).
//
// Generalized coordinates (s, pitch, heading) with rolling r phi_R' = v + (D/2) heading',
// r phi_L' = v - (D/2) heading'. Motor torque tau_i = (k_m/R)(V_i - k_e (phi_i' - pitch'))
// acts on wheel i about +a2 and -tau_i on the chassis, so its virtual work is
// tau_i (d phi_i - d pitch):
//   m v' + M_p l cos(pitch) pitch'' - M_p l sin(pitch) pitch'^2 = (tau_R + tau_L) / r
//   M_p l cos(pitch) v' + A1 pitch'' - M_p g l sin(pitch)      = -(tau_R + tau_L)
//   J heading''                                               = D/(2r) (tau_R - tau_L)
// with m = M_p + 2 M_w + 2 I_w/r^2, A1 = I_p + M_p l^2 and the yaw inertia about the vertical
// through O at upright, J = I_pdel + M_w D^2/2 + I_w + I_w D^2/(2 r^2) (chassis; wheel masses at
// +-D/2; wheel diametral inertia I_w/2 each; wheel spin, since phi_R' - phi_L' = D heading'/r).
// Neglected, and present in the full model: the pitch-yaw coupling of a turning, tilted robot
// (centrifugal M_p l sin(pitch) heading'^2 on s, (M_p l^2 + I_roll - I_yaw) sin cos heading'^2
// on pitch, and J's dependence on pitch with its Coriolis terms).
#include <cmath>

#include <Eigen/Dense>

#include "generalized_loads.hpp"
#include "twip/models/reduced_models.hpp"

namespace twip {
namespace {

struct ReducedCoefficients {
  double m, A1, Mpl, torque_per_volt, emf_torque_per_rate, yaw_inertia;
  explicit ReducedCoefficients(const RobotParams& p) {
    const double r = p.wheel_radius;
    m = p.chassis_mass + 2.0 * p.wheel_mass + 2.0 * p.wheel_inertia / (r * r);
    A1 = p.chassis_pitch_inertia + p.chassis_mass * p.com_height * p.com_height;
    Mpl = p.chassis_mass * p.com_height;
    torque_per_volt = p.motor_torque_constant / p.motor_resistance;  // k_m / R, N m / V
    emf_torque_per_rate =
        p.motor_torque_constant * p.motor_back_emf_constant / p.motor_resistance;  // N m s
    const double D = p.wheel_track;
    yaw_inertia = p.chassis_yaw_inertia + p.wheel_mass * D * D / 2.0 + p.wheel_inertia +
                  p.wheel_inertia * D * D / (2.0 * r * r);
  }
};

}  // namespace

double ReducedDynamics::yaw_inertia() const { return ReducedCoefficients(params).yaw_inertia; }

State ReducedDynamics::derivative(const State& y, const Input& u, const ExternalLoad& load) const {
  const ReducedCoefficients c(params);
  const RobotParams& p = params;
  const double r = p.wheel_radius, D = p.wheel_track;
  const double pitch = y[kPitch], pitch_rate = y[kPitchRate];
  // Motor shaft speeds phi_i' - pitch' from rolling.
  const double shaft_rate_R = (y[kV] + 0.5 * D * y[kHeadingRate]) / r - pitch_rate;
  const double shaft_rate_L = (y[kV] - 0.5 * D * y[kHeadingRate]) / r - pitch_rate;
  const double tau_R = c.torque_per_volt * u[kVR] - c.emf_torque_per_rate * shaft_rate_R;
  const double tau_L = c.torque_per_volt * u[kVL] - c.emf_torque_per_rate * shaft_rate_L;
  const ode::GeneralizedLoad q = ode::generalized_load(p, y, load);

  Eigen::Matrix2d mass;
  mass << c.m, c.Mpl * std::cos(pitch), c.Mpl * std::cos(pitch), c.A1;
  Eigen::Vector2d rhs;
  rhs << c.Mpl * std::sin(pitch) * pitch_rate * pitch_rate + (tau_R + tau_L) / r + q.forward_N,
      c.Mpl * p.gravity * std::sin(pitch) - (tau_R + tau_L) + q.pitch_Nm;
  const Eigen::Vector2d accel = mass.partialPivLu().solve(rhs);
  const double heading_accel = (0.5 * D / r * (tau_R - tau_L) + q.heading_Nm) / c.yaw_inertia;

  State dy;
  dy << y[kV], accel[0], pitch_rate, accel[1], y[kHeadingRate], heading_accel;
  return dy;
}

LinearModel ReducedDynamics::linearization_about(const State& y, const Input& u,
                                                 const ExternalLoad& load) const {
  const ReducedCoefficients c(params);
  const double r = params.wheel_radius, D = params.wheel_track, g = params.gravity;
  const double pitch = y[kPitch], pitch_rate = y[kPitchRate];
  const double k = c.emf_torque_per_rate, kv = c.torque_per_volt;
  const ode::GeneralizedLoadJacobian dq = ode::generalized_load_jacobian(params, y, load);
  enum Column { kColumnVR = 6, kColumnVL = 7 };
  ode::PlanarJacobianAbout planar;
  planar.mass << c.m, c.Mpl * std::cos(pitch), c.Mpl * std::cos(pitch), c.A1;
  planar.dmass_dpitch << 0.0, -c.Mpl * std::sin(pitch), -c.Mpl * std::sin(pitch), 0.0;
  const State dy = derivative(y, u, load);
  planar.accel << dy[kV], dy[kPitchRate];
  // tau_R + tau_L = kv (V_R + V_L) - k (2 v / r - 2 pitch'): d/dv = -2k/r, d/dpitch' = 2k.
  planar.dF.setZero();
  planar.dF(0, kV) = -2.0 * k / (r * r);
  planar.dF(0, kPitch) = c.Mpl * std::cos(pitch) * pitch_rate * pitch_rate + dq.d_pitch.forward_N;
  planar.dF(0, kPitchRate) = 2.0 * c.Mpl * std::sin(pitch) * pitch_rate + 2.0 * k / r;
  planar.dF(0, kHeading) = dq.d_heading.forward_N;
  planar.dF(0, kColumnVR) = planar.dF(0, kColumnVL) = kv / r;
  planar.dF(1, kV) = 2.0 * k / r;
  planar.dF(1, kPitch) = c.Mpl * g * std::cos(pitch) + dq.d_pitch.pitch_Nm;
  planar.dF(1, kPitchRate) = -2.0 * k;
  planar.dF(1, kHeading) = dq.d_heading.pitch_Nm;
  planar.dF(1, kColumnVR) = planar.dF(1, kColumnVL) = -kv;
  // J heading'' = D/(2r) (kv (V_R - V_L) - k D heading'/r) + Q_heading.
  planar.dheading_accel.setZero();
  planar.dheading_accel(kPitch) = dq.d_pitch.heading_Nm / c.yaw_inertia;
  planar.dheading_accel(kHeading) = dq.d_heading.heading_Nm / c.yaw_inertia;
  planar.dheading_accel(kHeadingRate) = -0.5 * D / r * k * D / r / c.yaw_inertia;
  planar.dheading_accel(kColumnVR) = 0.5 * D / r * kv / c.yaw_inertia;
  planar.dheading_accel(kColumnVL) = -planar.dheading_accel(kColumnVR);
  return ode::assemble_linearization_about(planar);
}

LinearModel ReducedDynamics::linearization() const {
  const ReducedCoefficients c(params);
  const double r = params.wheel_radius, D = params.wheel_track;
  // tau_R + tau_L = (k_m/R)(V_R + V_L) - 2 (k_m k_e/R)(v/r - pitch'); right-hand sides
  // F = ((tau_R + tau_L)/r, M_p g l pitch - (tau_R + tau_L)).
  const double k = c.emf_torque_per_rate;
  ode::PlanarJacobian planar;
  planar.mass << c.m, c.Mpl, c.Mpl, c.A1;
  planar.dF_dv = {-2.0 * k / (r * r), 2.0 * k / r};
  planar.dF_dpitch = {0.0, c.Mpl * params.gravity};
  planar.dF_dpitch_rate = {2.0 * k / r, -2.0 * k};
  planar.dF_dV = {c.torque_per_volt / r, -c.torque_per_volt};
  // J heading'' = D/(2r) [(k_m/R)(V_R - V_L) - (k_m k_e/R) D heading'/r].
  return ode::assemble_linearization(planar, -0.5 * D / r * k * D / r / c.yaw_inertia,
                                     0.5 * D / r * c.torque_per_volt / c.yaw_inertia);
}

}  // namespace twip
