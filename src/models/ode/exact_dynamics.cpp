// The `exact` model: Kane's equations of chassis + two wheels with rolling embedded
// (derivation, every term named: docs/models.md, "`exact`").
//
// Generalized speeds (v, pitch', heading'); rolling r phi_R' = v + (D/2) heading',
// r phi_L' = v - (D/2) heading'; actuator torque tau_i = wheel_torque(V_i, phi_i' - pitch')
// (twip/models/actuator.hpp; the plain motor (k_m/R)(V_i - k_e (phi_i' - pitch')) by default)
// on wheel i about +a2, -tau_i on the chassis:
//   m v' + M_p l c pitch'' = M_p l s (pitch'^2 + heading'^2) + (tau_R + tau_L)/r + Q_s
//   M_p l c v' + A1 pitch'' = K2 s c heading'^2 + M_p g l s - (tau_R + tau_L) + Q_pitch
//   J(pitch) heading''      = D/(2r)(tau_R - tau_L) - 2 K2 s c pitch' heading'
//                             - M_p l s v heading' + Q_heading
// with s, c = sin, cos(pitch), m = M_p + 2 M_w + 2 I_w/r^2, A1 = I_p + M_p l^2,
// K2 = M_p l^2 + I_roll - I_yaw, J(pitch) = I_yaw c^2 + (I_roll + M_p l^2) s^2 + J_w,
// J_w = M_w D^2/2 + I_w + I_w D^2/(2 r^2), and Q the loads' generalized forces beyond nominal
// gravity (generalized_loads.cpp: the same virtual work in 3D, since the load point's
// heading partial velocity h sin(pitch) a2 is normal to the force).
#include <array>
#include <cmath>

#include <Eigen/Dense>

#include "contact_reactions.hpp"
#include "generalized_loads.hpp"
#include "twip/models/actuator.hpp"
#include "twip/models/exact_model.hpp"

namespace twip {
namespace {

/// The constant coefficients of the equations, SI units.
struct ExactCoefficients {
  double r, D, m, A1, Mpl, K2;
  double roll_inertia_about_axle;  ///< I_roll + M_p l^2: the tilted chassis' yaw share, kg m^2
  double wheel_yaw_inertia;        ///< J_w, kg m^2
  Actuator actuator;
  explicit ExactCoefficients(const RobotParams& p)
      : r(p.wheel_radius), D(p.wheel_track), actuator(actuator_of(p)) {
    const double l = p.com_height, Mp = p.chassis_mass;
    m = Mp + 2.0 * p.wheel_mass + 2.0 * p.wheel_inertia / (r * r);
    A1 = p.chassis_pitch_inertia + Mp * l * l;
    Mpl = Mp * l;
    K2 = Mp * l * l + p.chassis_roll_inertia - p.chassis_yaw_inertia;
    roll_inertia_about_axle = p.chassis_roll_inertia + Mp * l * l;
    wheel_yaw_inertia =
        p.wheel_mass * D * D / 2.0 + p.wheel_inertia + p.wheel_inertia * D * D / (2.0 * r * r);
    // exact has always rounded k_m k_e / R as (k_m / R) k_e (the law: (k_m k_e) / R, 1 ulp
    // apart for the paper robot); kept, so its runs stay bit for bit what they were.
    actuator.emf_torque_per_rate = actuator.torque_per_volt * p.motor_back_emf_constant;
  }
};

/// The equations' terms at one state: mass * (v', pitch'') = planar_force and
/// yaw_inertia * heading'' = heading_torque.
struct ExactTerms {
  double sin_pitch, cos_pitch;
  Eigen::Matrix2d mass;
  Eigen::Vector2d planar_force;  ///< (N, N m)
  double yaw_inertia;            ///< J(pitch), kg m^2
  double heading_torque;         ///< N m
};

/// The wheels' rates relative to the chassis phi_i' - pitch' that rolling gives, rad/s.
std::array<double, 2> shaft_rates(const ExactCoefficients& c, const State& y) {
  const double v = y[kV], pitch_rate = y[kPitchRate], heading_rate = y[kHeadingRate];
  return {(v + 0.5 * c.D * heading_rate) / c.r - pitch_rate,
          (v - 0.5 * c.D * heading_rate) / c.r - pitch_rate};
}

/// [tau_R, tau_L] (N m) on the wheels about +a2: the actuator law at the shaft rates.
std::array<double, 2> motor_torques(const ExactCoefficients& c, const State& y, const Input& u,
                                    const Engagement& engaged) {
  const auto [rate_R, rate_L] = shaft_rates(c, y);
  return {wheel_torque_through_play(c.actuator, u[kVR], rate_R, engaged[0]),
          wheel_torque_through_play(c.actuator, u[kVL], rate_L, engaged[1])};
}

ExactTerms exact_terms(const ExactCoefficients& c, const RobotParams& p, const State& y,
                       const Input& u, const ExternalLoad& load,
                       const Engagement& engaged = kEngaged) {
  ExactTerms t;
  const double v = y[kV], pitch_rate = y[kPitchRate], heading_rate = y[kHeadingRate];
  const double sn = std::sin(y[kPitch]), cs = std::cos(y[kPitch]);
  t.sin_pitch = sn;
  t.cos_pitch = cs;
  const auto [tau_R, tau_L] = motor_torques(c, y, u, engaged);
  const ode::GeneralizedLoad q = ode::generalized_load(p, y, load);
  t.mass << c.m, c.Mpl * cs, c.Mpl * cs, c.A1;
  t.planar_force << c.Mpl * sn * (pitch_rate * pitch_rate + heading_rate * heading_rate) +
                        (tau_R + tau_L) / c.r + q.forward_N,
      c.K2 * sn * cs * heading_rate * heading_rate + c.Mpl * p.gravity * sn - (tau_R + tau_L) +
          q.pitch_Nm;
  t.yaw_inertia = p.chassis_yaw_inertia * cs * cs + c.roll_inertia_about_axle * sn * sn +
                  c.wheel_yaw_inertia;
  t.heading_torque = 0.5 * c.D / c.r * (tau_R - tau_L) -
                     2.0 * c.K2 * sn * cs * pitch_rate * heading_rate -
                     c.Mpl * sn * v * heading_rate + q.heading_Nm;
  return t;
}

/// Rows (F_s, F_pitch, heading torque) differentiated by the state (columns in state order)
/// and by the volts (columns V_R, V_L).
struct ForceJacobian {
  Eigen::Matrix<double, 3, 6> state = Eigen::Matrix<double, 3, 6>::Zero();
  Eigen::Matrix<double, 3, 2> input = Eigen::Matrix<double, 3, 2>::Zero();
};

/// The actuators' part, with a_i = d tau_i/dV_i and k_i = -d tau_i/dw_i at the state's shaft
/// rates w_i = (v +- D h'/2)/r - pitch': tau_R + tau_L feeds F_s with 1/r and F_pitch with
/// -1, tau_R - tau_L the heading torque with D/(2r). With k_R = k_L = k (a straight or resting
/// state, or no Coulomb friction) the sum is a (V_R + V_L) - 2k (v/r - pitch') and the
/// difference a (V_R - V_L) - k D heading'/r, written so they give the plain motor's bits.
void add_motor_terms(const ExactCoefficients& c, const State& y, ForceJacobian& j) {
  const auto [rate_R, rate_L] = shaft_rates(c, y);
  const TorqueSlopes R = wheel_torque_slopes(c.actuator, rate_R);
  const TorqueSlopes L = wheel_torque_slopes(c.actuator, rate_L);
  const double k_sum = -R.per_rate - L.per_rate, k_difference = L.per_rate - R.per_rate;
  const double yaw_arm = 0.5 * c.D / c.r;
  j.state(0, kV) += -k_sum / (c.r * c.r);
  j.state(0, kPitchRate) += k_sum / c.r;
  j.state(0, kHeadingRate) += -k_difference * yaw_arm / c.r;
  j.state(1, kV) += k_sum / c.r;
  j.state(1, kPitchRate) += -k_sum;
  j.state(1, kHeadingRate) += k_difference * yaw_arm;
  j.state(2, kV) += -yaw_arm * k_difference / c.r;
  j.state(2, kPitchRate) += yaw_arm * k_difference;
  j.state(2, kHeadingRate) += -yaw_arm * (0.5 * k_sum) * c.D / c.r;
  j.input.row(0) << R.per_volt / c.r, L.per_volt / c.r;
  j.input.row(1) << -R.per_volt, -L.per_volt;
  j.input.row(2) << yaw_arm * R.per_volt, -yaw_arm * L.per_volt;
}

/// The inertial (centrifugal, Coriolis) and nominal-gravity part; d(s c)/d pitch = cos 2 pitch.
void add_inertial_terms(const ExactCoefficients& c, const RobotParams& p, const State& y,
                        double sn, double cs, ForceJacobian& j) {
  const double v = y[kV], pitch_rate = y[kPitchRate], heading_rate = y[kHeadingRate];
  const double sc = sn * cs, cos_2pitch = cs * cs - sn * sn;
  j.state(0, kPitch) += c.Mpl * cs * (pitch_rate * pitch_rate + heading_rate * heading_rate);
  j.state(0, kPitchRate) += 2.0 * c.Mpl * sn * pitch_rate;
  j.state(0, kHeadingRate) += 2.0 * c.Mpl * sn * heading_rate;
  j.state(1, kPitch) += c.K2 * cos_2pitch * heading_rate * heading_rate + c.Mpl * p.gravity * cs;
  j.state(1, kHeadingRate) += 2.0 * c.K2 * sc * heading_rate;
  j.state(2, kV) += -c.Mpl * sn * heading_rate;
  j.state(2, kPitch) += -2.0 * c.K2 * cos_2pitch * pitch_rate * heading_rate -
                        c.Mpl * cs * v * heading_rate;
  j.state(2, kPitchRate) += -2.0 * c.K2 * sc * heading_rate;
  j.state(2, kHeadingRate) += -2.0 * c.K2 * sc * pitch_rate - c.Mpl * sn * v;
}

/// The loads' part: the derivatives of ode::generalized_load by pitch and heading. With
/// gravity components g_a1 = -g sin(a) cos(heading), g_a2 = g sin(a) sin(heading) (so
/// d g_a1/d heading = g_a2, d g_a2/d heading = -g_a1).
void add_load_terms(const RobotParams& p, const ExternalLoad& load, double sn, double cs,
                    double heading, ForceJacobian& j) {
  const double Mpl = p.chassis_mass * p.com_height;
  j.state(1, kPitch) += -load.force_N * load.force_height_m * sn;
  if (load.ground_slope_rad == 0.0) return;
  const double sa = std::sin(load.ground_slope_rad), ca = std::cos(load.ground_slope_rad);
  const double g_a1 = -p.gravity * sa * std::cos(heading);
  const double g_a2 = p.gravity * sa * std::sin(heading);
  const double total_mass = p.chassis_mass + 2.0 * p.wheel_mass;
  j.state(0, kHeading) += total_mass * g_a2;
  j.state(1, kPitch) += Mpl * (-g_a1 * sn + p.gravity * (ca - 1.0) * cs);
  j.state(1, kHeading) += Mpl * cs * g_a2;
  j.state(2, kPitch) += Mpl * cs * g_a2;
  j.state(2, kHeading) += -Mpl * sn * g_a1;
}

}  // namespace

State ExactDynamics::derivative(const State& y, const Input& u, const ExternalLoad& load,
                               const Engagement& engaged) const {
  const ExactCoefficients c(params);
  const ExactTerms t = exact_terms(c, params, y, u, load, engaged);
  const Eigen::Vector2d accel = t.mass.partialPivLu().solve(t.planar_force);
  State dy;
  dy << y[kV], accel[0], y[kPitchRate], accel[1], y[kHeadingRate],
      t.heading_torque / t.yaw_inertia;
  return dy;
}

ContactForces ExactDynamics::contact_forces(const State& y, const Input& u,
                                            const ExternalLoad& load,
                                            const Engagement& engaged) const {
  return ode::rolling_contact_forces(params, y, derivative(y, u, load, engaged),
                                     motor_torques(ExactCoefficients(params), y, u, engaged),
                                     load.ground_slope_rad);
}

LinearModel ExactDynamics::linearization() const {
  return linearization_about(State::Zero(), Input::Zero());
}

LinearModel ExactDynamics::linearization_about(const State& y_eq, const Input& u_eq,
                                               const ExternalLoad& load) const {
  const ExactCoefficients c(params);
  const ExactTerms t = exact_terms(c, params, y_eq, u_eq, load);
  const Eigen::Vector2d accel = t.mass.partialPivLu().solve(t.planar_force);
  const double heading_accel = t.heading_torque / t.yaw_inertia;
  ForceJacobian j;
  add_motor_terms(c, y_eq, j);
  add_inertial_terms(c, params, y_eq, t.sin_pitch, t.cos_pitch, j);
  add_load_terms(params, load, t.sin_pitch, t.cos_pitch, y_eq[kHeading], j);
  // mass(pitch) a = F  =>  mass da = dF - (d mass/d pitch) a d pitch; likewise J(pitch).
  const double mass_coupling_slope = -c.Mpl * t.sin_pitch;  // d(M_p l cos)/d pitch
  j.state(0, kPitch) -= mass_coupling_slope * accel[1];
  j.state(1, kPitch) -= mass_coupling_slope * accel[0];
  j.state(2, kPitch) -= 2.0 * c.K2 * t.sin_pitch * t.cos_pitch * heading_accel;  // dJ/d pitch
  const Eigen::Matrix2d inverse_mass = t.mass.inverse();
  const Eigen::Matrix<double, 2, 6> planar_A = inverse_mass * j.state.topRows<2>();
  const Eigen::Matrix<double, 2, 2> planar_B = inverse_mass * j.input.topRows<2>();
  LinearModel lin;
  lin.A(kS, kV) = lin.A(kPitch, kPitchRate) = lin.A(kHeading, kHeadingRate) = 1.0;
  lin.A.row(kV) = planar_A.row(0);
  lin.A.row(kPitchRate) = planar_A.row(1);
  lin.A.row(kHeadingRate) = j.state.row(2) / t.yaw_inertia;
  lin.B.row(kV) = planar_B.row(0);
  lin.B.row(kPitchRate) = planar_B.row(1);
  lin.B.row(kHeadingRate) = j.input.row(2) / t.yaw_inertia;
  return lin;
}

}  // namespace twip
