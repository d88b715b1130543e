// The `reduced` model: chassis + two wheels from Newton-Euler (derivation: docs/models.md).
//
// Generalized coordinates (s, pitch, heading) with rolling r phi_R' = v + (D/2) heading',
// r phi_L' = v - (D/2) heading'. The actuator torque tau_i = wheel_torque(V_i, phi_i' - pitch')
// (twip/models/actuator.hpp; the plain motor (k_m/R)(V_i - k_e (phi_i' - pitch')) by default)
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
#include "twip/models/actuator.hpp"
#include "twip/models/reduced_models.hpp"

namespace twip {
namespace {

struct ReducedCoefficients {
  double m, A1, Mpl, yaw_inertia;
  Actuator actuator;
  explicit ReducedCoefficients(const RobotParams& p) : actuator(actuator_of(p)) {
    const double r = p.wheel_radius;
    m = p.chassis_mass + 2.0 * p.wheel_mass + 2.0 * p.wheel_inertia / (r * r);
    A1 = p.chassis_pitch_inertia + p.chassis_mass * p.com_height * p.com_height;
    Mpl = p.chassis_mass * p.com_height;
    const double D = p.wheel_track;
    yaw_inertia = p.chassis_yaw_inertia + p.wheel_mass * D * D / 2.0 + p.wheel_inertia +
                  p.wheel_inertia * D * D / (2.0 * r * r);
  }
};

}  // namespace

double ReducedDynamics::yaw_inertia() const { return ReducedCoefficients(params).yaw_inertia; }

State ReducedDynamics::derivative(const State& y, const Input& u, const ExternalLoad& load,
                                  const Engagement& engaged) const {
  const ReducedCoefficients c(params);
  const RobotParams& p = params;
  const double r = p.wheel_radius, D = p.wheel_track;
  const double pitch = y[kPitch], pitch_rate = y[kPitchRate];
  // Motor shaft speeds phi_i' - pitch' from rolling.
  const double shaft_rate_R = (y[kV] + 0.5 * D * y[kHeadingRate]) / r - pitch_rate;
  const double shaft_rate_L = (y[kV] - 0.5 * D * y[kHeadingRate]) / r - pitch_rate;
  const double tau_R = wheel_torque_through_play(c.actuator, u[kVR], shaft_rate_R, engaged[0]);
  const double tau_L = wheel_torque_through_play(c.actuator, u[kVL], shaft_rate_L, engaged[1]);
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

namespace {

/// The actuators' slopes at the wheels' rates: a_i = d tau_i/dV_i, k_i = -d tau_i/dw_i.
struct WheelSlopes {
  double a_R, a_L, k_R, k_L;
};

WheelSlopes wheel_slopes(const Actuator& actuator, const RobotParams& p, const State& y) {
  const double r = p.wheel_radius, D = p.wheel_track;
  const TorqueSlopes R =
      wheel_torque_slopes(actuator, (y[kV] + 0.5 * D * y[kHeadingRate]) / r - y[kPitchRate]);
  const TorqueSlopes L =
      wheel_torque_slopes(actuator, (y[kV] - 0.5 * D * y[kHeadingRate]) / r - y[kPitchRate]);
  return {R.per_volt, L.per_volt, -R.per_rate, -L.per_rate};
}

/// The actuators' part of dF and of the heading acceleration. With w_i = (v +- D h'/2)/r -
/// pitch': d(tau_R + tau_L) = (a_R, a_L) dV - (k_R + k_L)(dv/r - d pitch') - (k_R - k_L) D
/// dh'/(2r), d(tau_R - tau_L) likewise with the sum and difference of the k exchanged.
/// Added (+=) to zeroed entries so that symmetric slopes (k_R = k_L) give the same bits as
/// the plain motor's symmetric formulas.
void add_actuator_terms(const WheelSlopes& w, double r, double D, double yaw_inertia,
                        ode::PlanarJacobianAbout& planar) {
  enum Column { kColumnVR = 6, kColumnVL = 7 };
  const double k_sum = w.k_R + w.k_L, k_difference = w.k_R - w.k_L, yaw_arm = 0.5 * D / r;
  planar.dF(0, kV) += -k_sum / (r * r);
  planar.dF(0, kPitchRate) += k_sum / r;
  planar.dF(0, kHeadingRate) += -k_difference * yaw_arm / r;
  planar.dF(0, kColumnVR) += w.a_R / r;
  planar.dF(0, kColumnVL) += w.a_L / r;
  planar.dF(1, kV) += k_sum / r;
  planar.dF(1, kPitchRate) += -k_sum;
  planar.dF(1, kHeadingRate) += k_difference * yaw_arm;
  planar.dF(1, kColumnVR) += -w.a_R;
  planar.dF(1, kColumnVL) += -w.a_L;
  // J heading'' = D/(2r) (tau_R - tau_L) + Q_heading.
  planar.dheading_accel(kV) += yaw_arm * (-k_difference / r) / yaw_inertia;
  planar.dheading_accel(kPitchRate) += yaw_arm * k_difference / yaw_inertia;
  planar.dheading_accel(kHeadingRate) += -0.5 * D / r * (0.5 * k_sum) * D / r / yaw_inertia;
  planar.dheading_accel(kColumnVR) += 0.5 * D / r * w.a_R / yaw_inertia;
  planar.dheading_accel(kColumnVL) += -(0.5 * D / r * w.a_L / yaw_inertia);
}

}  // namespace

LinearModel ReducedDynamics::linearization_about(const State& y, const Input& u,
                                                 const ExternalLoad& load) const {
  const ReducedCoefficients c(params);
  const double r = params.wheel_radius, D = params.wheel_track, g = params.gravity;
  const double pitch = y[kPitch], pitch_rate = y[kPitchRate];
  const ode::GeneralizedLoadJacobian dq = ode::generalized_load_jacobian(params, y, load);
  ode::PlanarJacobianAbout planar;
  planar.mass << c.m, c.Mpl * std::cos(pitch), c.Mpl * std::cos(pitch), c.A1;
  planar.dmass_dpitch << 0.0, -c.Mpl * std::sin(pitch), -c.Mpl * std::sin(pitch), 0.0;
  const State dy = derivative(y, u, load);
  planar.accel << dy[kV], dy[kPitchRate];
  planar.dF.setZero();
  planar.dF(0, kPitch) = c.Mpl * std::cos(pitch) * pitch_rate * pitch_rate + dq.d_pitch.forward_N;
  planar.dF(0, kPitchRate) = 2.0 * c.Mpl * std::sin(pitch) * pitch_rate;
  planar.dF(0, kHeading) = dq.d_heading.forward_N;
  planar.dF(1, kPitch) = c.Mpl * g * std::cos(pitch) + dq.d_pitch.pitch_Nm;
  planar.dF(1, kHeading) = dq.d_heading.pitch_Nm;
  planar.dheading_accel.setZero();
  planar.dheading_accel(kPitch) = dq.d_pitch.heading_Nm / c.yaw_inertia;
  planar.dheading_accel(kHeading) = dq.d_heading.heading_Nm / c.yaw_inertia;
  add_actuator_terms(wheel_slopes(c.actuator, params, y), r, D, c.yaw_inertia, planar);
  return ode::assemble_linearization_about(planar);
}

LinearModel ReducedDynamics::linearization() const {
  const ReducedCoefficients c(params);
  const double r = params.wheel_radius, D = params.wheel_track;
  // At upright rest the wheels' rates are 0: tau_R + tau_L = a (V_R + V_L) - 2 k (v/r -
  // pitch') with a, -k the actuator's slopes there; right-hand sides
  // F = ((tau_R + tau_L)/r, M_p g l pitch - (tau_R + tau_L)).
  const TorqueSlopes slopes = wheel_torque_slopes(c.actuator, 0.0);
  const double k = -slopes.per_rate;
  ode::PlanarJacobian planar;
  planar.mass << c.m, c.Mpl, c.Mpl, c.A1;
  planar.dF_dv = {-2.0 * k / (r * r), 2.0 * k / r};
  planar.dF_dpitch = {0.0, c.Mpl * params.gravity};
  planar.dF_dpitch_rate = {2.0 * k / r, -2.0 * k};
  planar.dF_dV = {slopes.per_volt / r, -slopes.per_volt};
  // J heading'' = D/(2r) [a (V_R - V_L) - k D heading'/r].
  return ode::assemble_linearization(planar, -0.5 * D / r * k * D / r / c.yaw_inertia,
                                     0.5 * D / r * slopes.per_volt / c.yaw_inertia);
}

}  // namespace twip
