// Validation of the `full` plant (Simbody multibody model with exact rolling) against exact
// physics: equilibria, Kane's equations, energy balance, rolling kinematics, symmetry, the
// analytic linearization, convergence. Every tolerance states its numerical reason.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <unsupported/Eigen/MatrixFunctions>

#include <algorithm>
#include <cmath>
#include <random>

#include "test_support.hpp"
#include "twip/errors.hpp"
#include "twip/models/full_model.hpp"
#include "twip/models/reduced_models.hpp"

namespace twip {
namespace {

// ----------------------------------------------------------------------------- helpers

ModelOptions tight_options() {
  ModelOptions options;
  options.accuracy = 1e-12;
  options.constraint_tolerance = 1e-12;
  return options;
}

State canonical(double s, double v, double pitch, double pitch_rate, double heading,
                double heading_rate) {
  State y;
  y << s, v, pitch, pitch_rate, heading, heading_rate;
  return y;
}

/// The lead's exact equations of motion (Kane's method, same assumptions as the full model),
/// extended by the generalized forces of ExternalLoad. Returns [v, v', pitch', pitch'',
/// heading', heading''].
State kane_derivative(const RobotParams& p, const State& y, const Input& u,
                      const ExternalLoad& load = {}) {
  const double r = p.wheel_radius, D = p.wheel_track, l = p.com_height, Mp = p.chassis_mass;
  const double m = Mp + 2 * p.wheel_mass + 2 * p.wheel_inertia / (r * r);
  const double A1 = p.chassis_pitch_inertia + Mp * l * l;
  const double K2 = Mp * l * l + p.chassis_roll_inertia - p.chassis_yaw_inertia;
  const double v = y[kV], th = y[kPitch], thd = y[kPitchRate], de = y[kHeading],
               ded = y[kHeadingRate];
  const double sn = std::sin(th), cs = std::cos(th);
  const double J = p.chassis_yaw_inertia * cs * cs + p.chassis_roll_inertia * sn * sn +
                   Mp * l * l * sn * sn + p.wheel_mass * D * D / 2 + p.wheel_inertia +
                   p.wheel_inertia * D * D / (2 * r * r);
  const double km_R = p.motor_torque_constant / p.motor_resistance;
  const double ke = p.motor_back_emf_constant;
  const double tau_R = km_R * (u[kVR] - ke * ((v + D * ded / 2) / r - thd));
  const double tau_L = km_R * (u[kVL] - ke * ((v - D * ded / 2) / r - thd));
  // Gravity g(-sin(a) X - cos(a) Z) projected on a1, a2, a3.
  const double a = load.ground_slope_rad, g = p.gravity;
  const double g_a1 = -g * std::sin(a) * std::cos(de), g_a2 = g * std::sin(a) * std::sin(de);
  const double g_a3 = -g * std::cos(a);
  const double real_mass = Mp + 2 * p.wheel_mass;  // spin inertia has no weight
  Eigen::Matrix2d mass;
  mass << m, Mp * l * cs, Mp * l * cs, A1;
  Eigen::Vector2d rhs;
  rhs << Mp * l * sn * (thd * thd + ded * ded) + (tau_R + tau_L) / r + load.force_N +
             real_mass * g_a1,
      K2 * sn * cs * ded * ded - (tau_R + tau_L) + load.force_N * load.force_height_m * cs +
          load.pitch_torque_Nm + Mp * l * (cs * g_a1 - sn * g_a3);
  const Eigen::Vector2d acc = mass.partialPivLu().solve(rhs);
  const double heading_acc = (D / (2 * r) * (tau_R - tau_L) + Mp * l * sn * g_a2 -
                              2 * K2 * sn * cs * thd * ded - Mp * l * sn * v * ded) /
                             J;
  State dy;
  dy << v, acc[0], thd, acc[1], ded, heading_acc;
  return dy;
}

/// Expected linearization at upright rest from the closed-form expressions of the brief.
LinearModel analytic_linearization(const RobotParams& p) {
  const double r = p.wheel_radius, D = p.wheel_track, l = p.com_height, Mp = p.chassis_mass;
  const double m = Mp + 2 * p.wheel_mass + 2 * p.wheel_inertia / (r * r);
  const double A1 = p.chassis_pitch_inertia + Mp * l * l;
  const double c = 2 * p.motor_torque_constant * p.motor_back_emf_constant / p.motor_resistance;
  const double b = p.motor_torque_constant / p.motor_resistance;
  const double J0 = p.chassis_yaw_inertia + p.wheel_mass * D * D / 2 + p.wheel_inertia +
                    p.wheel_inertia * D * D / (2 * r * r);
  Eigen::Matrix2d mass;
  mass << m, Mp * l, Mp * l, A1;
  const Eigen::Matrix2d inv = mass.inverse();
  // Generalized forces: damping c (v/r - pitch') on the wheels, i.e. -c(v/r - pitch')/r on v
  // and +c(v/r - pitch') on pitch; gravity M_p g l pitch; volts b (V_R + V_L) (1/r, -1).
  Eigen::Matrix<double, 2, 3> forces;  // columns: v, pitch, pitch_rate
  forces << -c / (r * r), 0.0, c / r, c / r, Mp * p.gravity * l, -c;
  const Eigen::Matrix<double, 2, 3> acc = inv * forces;
  const Eigen::Vector2d per_volt = inv * Eigen::Vector2d(b / r, -b);
  LinearModel lin;
  lin.A(kS, kV) = lin.A(kPitch, kPitchRate) = lin.A(kHeading, kHeadingRate) = 1.0;
  for (int row = 0; row < 2; ++row) {
    const int index = row == 0 ? kV : kPitchRate;
    lin.A(index, kV) = acc(row, 0);
    lin.A(index, kPitch) = acc(row, 1);
    lin.A(index, kPitchRate) = acc(row, 2);
    lin.B(index, kVR) = lin.B(index, kVL) = per_volt[row];
  }
  lin.A(kHeadingRate, kHeadingRate) =
      -p.motor_torque_constant * p.motor_back_emf_constant * D * D /
      (2 * p.motor_resistance * r * r) / J0;
  lin.B(kHeadingRate, kVR) = p.motor_torque_constant * D / (2 * p.motor_resistance * r) / J0;
  lin.B(kHeadingRate, kVL) = -lin.B(kHeadingRate, kVR);
  return lin;
}

using twip::testing::stabilizing_gain;

/// u = u_ff - K (y - y_ref(t)) tracking steady turning at (v_ref, heading_rate_ref), with the
/// feedforward voltages at which the motors give zero torque in that motion.
FeedbackLaw turning_law(const RobotParams& p, double v_ref, double heading_rate_ref) {
  FeedbackLaw law;
  const GainMatrix K = stabilizing_gain();
  const double half = p.wheel_track / 2, scale = p.motor_back_emf_constant / p.wheel_radius;
  law.voltages = [=](double t, const State& y, const Eigen::VectorXd&) -> Input {
    const State reference = canonical(v_ref * t, v_ref, 0, 0, heading_rate_ref * t,
                                      heading_rate_ref);
    Input feedforward;
    feedforward << scale * (v_ref + half * heading_rate_ref),
        scale * (v_ref - half * heading_rate_ref);
    return feedforward - K * (y - reference);
  };
  return law;
}

double max_abs(const State& y) { return y.cwiseAbs().maxCoeff(); }

// -------------------------------------------------------------------------- equilibria

// Forces cancel to rounding: the largest terms are ~1 N m on inertias ~1e-3 kg m^2, so a
// residual acceleration of a few 1e-16 * 1e3 = 1e-13 is rounding; 1e-12 leaves margin.
constexpr double kEquilibriumTolerance = 1e-12;

/// Largest of |v'|, |pitch''|, |heading''|.
double acceleration_residual(const State& dy) {
  return std::max({std::abs(dy[kV]), std::abs(dy[kPitchRate]), std::abs(dy[kHeadingRate])});
}

TEST(FullModelEquilibrium, UprightRestWithZeroVoltsIsEquilibrium) {
  FullModel model(RobotParams{}, ModelOptions{});
  model.reset(State::Zero());
  const State dy = model.state_derivative();
  EXPECT_LT(max_abs(dy), kEquilibriumTolerance) << dy.transpose();
  std::printf("[ figures  ] upright rest: max |dy| = %.3g\n", max_abs(dy));
}

TEST(FullModelEquilibrium, UprightRollingAtBackEmfSpeedIsEquilibrium) {
  const RobotParams p;
  FullModel model(p, ModelOptions{});
  const double volts = 0.3;
  const double v = p.wheel_radius * volts / p.motor_back_emf_constant;  // 2.5 m/s: zero torque
  model.reset(canonical(0.4, v, 0, 0, 0.3, 0));
  model.set_voltages(Input(volts, volts));
  const State dy = model.state_derivative();
  EXPECT_NEAR(dy[kS], v, 1e-15 * v);
  EXPECT_LT(acceleration_residual(dy), kEquilibriumTolerance);
  std::printf("[ figures  ] rolling at %.3g m/s: max |acceleration| = %.3g\n", v,
              acceleration_residual(dy));
  // Torque cancels to rounding of k_m V / R (~1e-17 N m) at shaft speed ~1e2 rad/s.
  EXPECT_LT(std::abs(model.motor_shaft_power()), 1e-12);
}

TEST(FullModelEquilibrium, UprightTurningAtBackEmfSpeedsIsEquilibrium) {
  const RobotParams p;
  FullModel model(p, tight_options());
  const double v = 0.5, heading_rate = 2.0, half = p.wheel_track / 2;
  const double scale = p.motor_back_emf_constant / p.wheel_radius;
  model.reset(canonical(0, v, 0, 0, -1.0, heading_rate));
  model.set_voltages(Input(scale * (v + half * heading_rate), scale * (v - half * heading_rate)));
  const State dy = model.state_derivative();
  EXPECT_LT(acceleration_residual(dy), kEquilibriumTolerance);
  std::printf("[ figures  ] turning at %.3g m/s, %.3g rad/s: max |acceleration| = %.3g\n", v,
              heading_rate, acceleration_residual(dy));
  // ... and it stays there for a while: upright is unstable (rate ~14 1/s), so integration
  // errors (local 1e-12) grow by ~1e3 in 0.5 s; within that time speed, turn rate and the
  // circular path are those of the equilibrium.
  model.advance_to(0.5);
  const Observation ob = model.observe();
  EXPECT_NEAR(ob.y[kV], v, 1e-9);
  EXPECT_NEAR(ob.y[kHeadingRate], heading_rate, 1e-9);
  EXPECT_NEAR(ob.y[kHeading], -1.0 + 0.5 * heading_rate, 1e-9);
  // The centre O runs on a circle of radius v / heading_rate.
  const double radius = v / heading_rate;
  const double centre_x = -radius * std::sin(-1.0), centre_y = radius * std::cos(-1.0);
  EXPECT_NEAR(std::hypot(ob.x_m - centre_x, ob.y_m - centre_y), radius, 1e-9);
}

// --------------------------------------------------------------------- Kane's equations

TEST(FullModelKane, AccelerationsMatchKaneEquationsAtRandomStates) {
  const RobotParams p;
  FullModel model(p, ModelOptions{});
  std::mt19937 rng(20240611);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  double worst = 0.0;
  for (int trial = 0; trial < 200; ++trial) {
    const State y = canonical(unit(rng), 2 * unit(rng), 1.5 * unit(rng), 4 * unit(rng),
                              3 * unit(rng), 5 * unit(rng));
    const Input u(12 * unit(rng), 12 * unit(rng));
    ExternalLoad load;
    if (trial % 2 == 1) {  // every other state also under an external load and a slope
      load.force_N = 2 * unit(rng);
      load.force_height_m = 0.1 * (1 + unit(rng));
      load.pitch_torque_Nm = 0.2 * unit(rng);
      load.ground_slope_rad = 0.3 * unit(rng);
    }
    model.reset(y);
    model.set_voltages(u);
    model.set_external_load(load);
    const State full = model.state_derivative();
    const State kane = kane_derivative(p, y, u, load);
    // derivative_at (what trims and linearizations evaluate) is the running plant's
    // derivative: the same realization of the same state, so equal to rounding.
    const State at = model.derivative_at(y, u, load);
    for (int i = 0; i < 6; ++i) {
      worst = std::max(worst, std::abs(full[i] - kane[i]) / (1.0 + std::abs(kane[i])));
      EXPECT_NEAR(at[i], full[i], 1e-12 * (1.0 + std::abs(full[i]))) << "trial " << trial;
    }
  }
  // Both sides are exact; the difference is rounding in Simbody's O(n) articulated-body
  // solve and constraint projection (~1e-14 relative); 1e-9 is the brief's bound.
  EXPECT_LT(worst, 1e-9);
  RecordProperty("kane_max_relative_difference", std::to_string(worst));
  std::printf("[ figures  ] Kane vs full: max |a_full - a_kane| / (1 + |a_kane|) = %.3g\n",
              worst);
}

// ------------------------------------------------------------------------------- energy

TEST(FullModelEnergy, ConservedWithoutBackEmfAndVoltage) {
  RobotParams p;
  p.motor_back_emf_constant = 0.0;  // no motor damping; zero volts = zero torque
  FullModel model(p, tight_options());
  model.reset(canonical(0, 0.5, 0.3, -0.5, 0.2, 1.5));
  const double e0 = model.mechanical_energy();
  double worst = 0.0;
  for (int k = 1; k <= 50; ++k) {  // 5 s: the chassis swings through large angles
    model.advance_to(0.1 * k);
    worst = std::max(worst, std::abs(model.mechanical_energy() - e0));
  }
  // Local error 1e-12 per step over ~1e4 steps accumulates to ~1e-9 relative at most; the
  // brief's bound 1e-8 relative to the initial energy (potential zero at the ground).
  EXPECT_LT(worst / std::abs(e0), 1e-8) << "e0 = " << e0;
  std::printf("[ figures  ] energy drift without motors over 5 s: %.3g relative (E0 = %.6g J)\n",
              worst / std::abs(e0), e0);
}

TEST(FullModelEnergy, ChangeEqualsIntegratedMotorShaftPower) {
  const RobotParams p;
  FullModel model(p, tight_options());
  model.reset(canonical(0, 0.2, 0.05, 0.0, 0.0, 0.5));
  const double e0 = model.mechanical_energy();
  double worst = 0.0, largest_change = 0.0;
  for (int k = 1; k <= 300; ++k) {  // 3 s of varying held voltages (10 ms zero-order hold)
    const double t = 0.01 * (k - 1);
    model.set_voltages(Input(4.0 * std::sin(3.0 * t) + 1.0, -3.0 * std::cos(2.0 * t)));
    model.advance_to(0.01 * k);
    const double change = model.mechanical_energy() - e0;
    largest_change = std::max(largest_change, std::abs(change));
    worst = std::max(worst, std::abs(change - model.motor_shaft_work()));
  }
  // The shaft work is an integral state of the same integrator: both sides carry the local
  // error 1e-12, accumulated over ~3e3 steps: ~1e-9 of the energy scale.
  EXPECT_LT(worst, 1e-8 * std::max(std::abs(e0), largest_change));
  EXPECT_GT(largest_change, 1e-3);  // the motors really did work
  std::printf("[ figures  ] |dE - W_motor| max over 3 s: %.3g J (largest |dE| %.3g J)\n", worst,
              largest_change);
}

// ------------------------------------------------------------------------------ rolling

TEST(FullModelRolling, NoSlipAndWheelsOnGroundInClosedLoopTurning) {
  const RobotParams p;
  FullModel model(p, tight_options());
  model.reset(canonical(0, 0, 0.05, 0, 0, 0));
  model.set_feedback(turning_law(p, 0.3, 1.5));
  double worst_slip = 0.0, worst_height = 0.0, worst_residual = 0.0;
  for (int k = 1; k <= 3000; ++k) {  // 3 s, checked every millisecond
    model.advance_to(1e-3 * k);
    const Observation ob = model.observe();
    worst_slip = std::max(worst_slip, ob.slip_speed_mps);
    worst_residual = std::max(worst_residual, ob.constraint_error);
    for (double h : model.wheel_centre_heights())
      worst_height = std::max(worst_height, std::abs(h - p.wheel_radius));
  }
  const Observation ob = model.observe();
  EXPECT_NEAR(ob.y[kHeadingRate], 1.5, 0.05);  // it really turns
  EXPECT_GT(std::abs(ob.y[kHeading]), 3.0);
  // The rolling equations are linear in the speeds and enforced at acceleration level, so
  // the contact speed stays at rounding level (~1e-16 m/s); the brief asks for < 1e-9 m/s.
  EXPECT_LT(worst_slip, 1e-9);
  EXPECT_LT(worst_residual, 1e-9);
  // Wheel centres are at height r by construction of the planar mobilizer (rounding only).
  EXPECT_LT(worst_height, 1e-15);
  std::printf("[ figures  ] closed-loop turning 3 s: max slip %.3g m/s, max residual %.3g, "
              "max |h - r| %.3g m\n", worst_slip, worst_residual, worst_height);
}

TEST(FullModelRolling, ObservedWheelAnglesAndPathFollowRolling) {
  const RobotParams p;
  FullModel model(p, ModelOptions{});
  const State y0 = canonical(0.1, 0.3, 0.0, 0.0, 0.4, 0.8);
  model.reset(y0);
  Observation ob = model.observe();
  const double half = p.wheel_track / 2, r = p.wheel_radius;
  // reset's convention: phi_R = (s + D heading / 2) / r, phi_L = (s - D heading / 2) / r.
  EXPECT_NEAR(ob.wheel_angle_R_rad, (0.1 + half * 0.4) / r, 1e-14);
  EXPECT_NEAR(ob.wheel_angle_L_rad, (0.1 - half * 0.4) / r, 1e-14);
  EXPECT_EQ(ob.x_m, 0.0);
  EXPECT_EQ(ob.y_m, 0.0);
  model.advance_to(0.5);
  ob = model.observe();
  // Rolling keeps r (phi_R - phi_L) = D (heading - heading0) + r (phi_R0 - phi_L0) and
  // s = r (phi_R + phi_L) / 2 exactly, whatever the motion.
  EXPECT_NEAR(r * (ob.wheel_angle_R_rad - ob.wheel_angle_L_rad), p.wheel_track * ob.y[kHeading],
              1e-9);
  EXPECT_NEAR(r * (ob.wheel_angle_R_rad + ob.wheel_angle_L_rad) / 2, ob.y[kS], 1e-14);
}

// ----------------------------------------------------------------------------- symmetry

TEST(FullModelSymmetry, EqualVoltagesGiveNoHeadingChange) {
  FullModel model(RobotParams{}, ModelOptions{});
  model.reset(canonical(0, 0, 0.02, 0, 0.7, 0));
  model.set_voltages(Input(5.0, 5.0));
  for (int k = 1; k <= 20; ++k) {  // 2 s: the robot accelerates and falls, but straight
    model.advance_to(0.1 * k);
    const Observation ob = model.observe();
    // Left and right are mirror images: heading changes only by rounding (1e-16 per step).
    EXPECT_NEAR(ob.y[kHeading], 0.7, 1e-12);
    EXPECT_LT(std::abs(ob.y[kHeadingRate]), 1e-12);
  }
  EXPECT_GT(std::abs(model.observe().y[kPitch]), 0.1);  // ... and it did move
}

TEST(FullModelSymmetry, OppositeVoltagesSpinUpToBackEmfRate) {
  const RobotParams p;
  FullModel model(p, tight_options());
  const double volts = 0.05;
  // Spin rate at which r phi_i' = +-(D/2) omega gives k_e phi_i' = +-V: zero motor torque.
  const double omega = 2 * p.wheel_radius * volts / (p.motor_back_emf_constant * p.wheel_track);
  // Upright spinning in place at that rate is an equilibrium ...
  model.reset(canonical(0, 0, 0, 0, 0, omega));
  model.set_voltages(Input(volts, -volts));
  EXPECT_LT(acceleration_residual(model.state_derivative()), kEquilibriumTolerance);
  // ... which the yaw rate approaches from rest as omega (1 - exp(-t / T)), the time constant
  // T = J(0) / (k_m k_e D^2 / (2 R r^2)) of the yaw equation. That is exact while pitch stays
  // 0; upright is unstable, so a common-mode balancing feedback (equal on both wheels, hence
  // without any effect on the yaw equation) keeps rounding errors from growing.
  const double time_constant = -1.0 / analytic_linearization(p).A(kHeadingRate, kHeadingRate);
  const GainMatrix K = stabilizing_gain();
  FeedbackLaw law;
  law.voltages = [K, volts](double, const State& y, const Eigen::VectorXd&) -> Input {
    const double common = -K.row(0).head<4>().dot(y.head<4>());
    return Input(volts + common, -volts + common);
  };
  model.reset(State::Zero());
  model.set_feedback(law);
  double worst = 0.0;
  for (double t : {0.5, 1.0, 2.0}) {
    model.advance_to(t);
    const Observation ob = model.observe();
    // Integration error only (local 1e-12).
    const double expected = omega * (1 - std::exp(-t / time_constant));
    EXPECT_NEAR(ob.y[kHeadingRate], expected, 1e-9 * omega);
    worst = std::max(worst, std::abs(ob.y[kHeadingRate] - expected) / omega);
    EXPECT_LT(std::abs(ob.y[kPitch]), 1e-12);  // mirror symmetry: the chassis stays upright
    EXPECT_LT(std::abs(ob.y[kV]), 1e-12);
  }
  std::printf("[ figures  ] spin-up vs omega (1 - exp(-t/T)), omega = %.4g rad/s, T = %.4g s: "
              "max error %.3g of omega\n", omega, time_constant, worst);
}

// ------------------------------------------------------------------------ linearization

/// Largest |full - expected| relative to max(|expected entry|, 1e-3 * row scale): entries
/// that are exactly zero are compared on the scale of their row.
double linearization_difference(const LinearModel& full, const LinearModel& expected) {
  double worst = 0.0;
  for (int i = 0; i < 6; ++i) {
    const double row_scale =
        std::max(expected.A.row(i).cwiseAbs().maxCoeff(), expected.B.row(i).cwiseAbs().maxCoeff());
    const auto compare = [&](double a, double b) {
      const double scale = std::max(std::abs(b), 1e-3 * row_scale);
      if (scale > 0) worst = std::max(worst, std::abs(a - b) / scale);
      else worst = std::max(worst, std::abs(a));
    };
    for (int j = 0; j < 6; ++j) compare(full.A(i, j), expected.A(i, j));
    for (int j = 0; j < 2; ++j) compare(full.B(i, j), expected.B(i, j));
  }
  return worst;
}

TEST(FullModelLinearization, EqualsAnalyticAndReducedLinearizationAtUprightRest) {
  const RobotParams p;
  FullModel model(p, ModelOptions{});
  const LinearModel full = model.linearize();
  const double vs_formulas = linearization_difference(full, analytic_linearization(p));
  const double vs_reduced = linearization_difference(full, ReducedDynamics{p}.linearization());
  // Central differences with h = 1e-5: truncation h^2/6 ~ 2e-11 relative for the sin/cos
  // entries (zero for the linear ones), rounding ~ 1e-16 / 1e-5 = 1e-11; bound 1e-6 (brief).
  EXPECT_LT(vs_formulas, 1e-6);
  EXPECT_LT(vs_reduced, 1e-6);
  std::printf("[ figures  ] linearization vs formulas: %.3g, vs ReducedDynamics: %.3g\n",
              vs_formulas, vs_reduced);
}

TEST(FullModelLinearization, AboutSteadyRollingMatchesKaneJacobian) {
  const RobotParams p;
  FullModel model(p, ModelOptions{});
  const double volts = 0.1, v = p.wheel_radius * volts / p.motor_back_emf_constant;  // 0.84 m/s
  const State y_eq = canonical(0, v, 0, 0, 0.3, 0);
  const Input u_eq(volts, volts);
  const LinearModel full = model.linearize_about(y_eq, u_eq);
  // Jacobian of Kane's equations by the same central differences (an independent model).
  LinearModel kane;
  for (int j = 0; j < 6; ++j) {
    State plus = y_eq, minus = y_eq;
    const double h = 1e-5 * std::max(1.0, std::abs(y_eq[j]));
    plus[j] += h;
    minus[j] -= h;
    kane.A.col(j) = (kane_derivative(p, plus, u_eq) - kane_derivative(p, minus, u_eq)) / (2 * h);
  }
  for (int j = 0; j < 2; ++j) {
    Input plus = u_eq, minus = u_eq;
    plus[j] += 1e-5 * volts;
    minus[j] -= 1e-5 * volts;
    kane.B.col(j) = (kane_derivative(p, y_eq, plus) - kane_derivative(p, y_eq, minus)) /
                    (2e-5 * volts);
  }
  const double difference = linearization_difference(full, kane);
  EXPECT_LT(difference, 1e-6);
  std::printf("[ figures  ] linearization about rolling at %.3g m/s vs Kane Jacobian: %.3g\n", v,
              difference);
  // Rolling couples pitch and yaw only through tilt: upright, rolling straight has the
  // upright-rest structure plus the (v, pitch) dependence of the pitch-rate terms.
  EXPECT_NEAR(full.A(kS, kV), 1.0, 1e-9);
}

TEST(FullModelLinearization, SmallTiltFreeFallGrowsAtUnstableEigenvalue) {
  const RobotParams p;
  FullModel model(p, tight_options());
  const LinearModel lin = analytic_linearization(p);
  Eigen::EigenSolver<StateMatrix> eigen(lin.A);
  int unstable_index = 0;
  for (int i = 1; i < 6; ++i)
    if (eigen.eigenvalues()[i].real() > eigen.eigenvalues()[unstable_index].real())
      unstable_index = i;
  const double unstable = eigen.eigenvalues()[unstable_index].real();
  ASSERT_GT(unstable, 1.0);
  // Start on the unstable eigenvector (pitch component 1e-6 rad): the linear solution is then
  // the single exponential y0 exp(lambda t), with no other mode to wait for.
  State direction = eigen.eigenvectors().col(unstable_index).real();
  const State y0 = 1e-6 * direction / direction[kPitch];
  model.reset(y0);
  model.advance_to(0.1);
  const double pitch_early = model.observe().y[kPitch];
  model.advance_to(0.4);
  const Observation late = model.observe();
  // Pitch stays below 2e-4 rad, so the nonlinear terms (relative size ~pitch^2 and
  // pitch_rate^2 / (g / l)) stay below 1e-7. The integrator's error control is absolute for
  // small values (Simbody weights errors by unit scales): its ~1e-13 local errors on a 1e-6
  // signal leave a ~4e-7 relative offset, constant once the motion grows.
  const double rate = std::log(late.y[kPitch] / pitch_early) / 0.3;
  EXPECT_NEAR(rate, unstable, 1e-6 * unstable);
  const State linear = y0 * std::exp(unstable * 0.4);
  EXPECT_LT(max_abs(late.y - linear), 2e-6 * max_abs(linear));
  std::printf("[ figures  ] free-fall growth rate %.10g 1/s vs eigenvalue %.10g 1/s\n", rate,
              unstable);
}

// ----------------------------------------------------------------------------- accuracy

TEST(FullModelConvergence, TrajectoryErrorShrinksAsAccuracyTightens) {
  const RobotParams p;
  const auto run = [&](double accuracy) {
    ModelOptions options;
    options.accuracy = accuracy;
    options.constraint_tolerance = std::min(1e-10, accuracy);
    FullModel model(p, options);
    model.reset(canonical(0, 0.3, 0.2, 0.5, 0, 1.0));
    model.set_voltages(Input(1.0, -0.5));
    model.advance_to(1.0);  // open loop: the chassis falls through ~2 rad, a demanding run
    return model.observe().y;
  };
  const State reference = run(1e-13);
  double previous = std::numeric_limits<double>::infinity();
  for (double accuracy : {1e-4, 1e-6, 1e-8, 1e-10}) {
    const double error = max_abs(run(accuracy) - reference);
    std::printf("[ figures  ] accuracy %.0e: max |y - y_ref| at 1 s = %.3g\n", accuracy, error);
    EXPECT_LT(error, previous);
    previous = error;
  }
  EXPECT_LT(previous, 1e-8);  // 1e-10 local accuracy: global error well below 1e-8
}

// ------------------------------------------------------------------------------ control

TEST(FullModelControl, GainStabilizesTheLinearization) {
  FullModel model(RobotParams{}, ModelOptions{});
  const LinearModel lin = model.linearize();
  const Eigen::VectorXcd eigenvalues = (lin.A - lin.B * stabilizing_gain()).eigenvalues();
  for (int i = 0; i < eigenvalues.size(); ++i) EXPECT_LT(eigenvalues[i].real(), -0.1);
}

TEST(FullModelControl, SampledOneKilohertzClosedLoopSettles) {
  FullModel model(RobotParams{}, ModelOptions{});
  model.reset(canonical(0, 0, 0.1, 0, 0, 0));
  const GainMatrix K = stabilizing_gain();
  double worst_slip = 0.0;
  for (int k = 0; k < 8000; ++k) {  // 8 s at 1 kHz, zero-order hold
    const Observation ob = model.observe();
    ASSERT_NEAR(ob.t_s, 1e-3 * k, 1e-15);  // advance_to stops exactly at the sample time
    worst_slip = std::max(worst_slip, ob.slip_speed_mps);
    model.set_voltages(-K * ob.y);
    model.advance_to(1e-3 * (k + 1));
  }
  const Observation ob = model.observe();
  EXPECT_LT(std::abs(ob.y[kPitch]), 1e-3);
  EXPECT_LT(std::abs(ob.y[kS]), 0.05);
  EXPECT_LT(worst_slip, 1e-9);
  EXPECT_GE(model.stats().steps, 8000);  // at least one step per sample
}

TEST(FullModelControl, ContinuousFeedbackIntegratesControllerState) {
  const RobotParams p;
  FullModel model(p, tight_options());
  Eigen::VectorXd z0(1);
  z0 << 0.25;
  model.reset(canonical(0, 0, 0.1, 0, 0, 0), 0.0, z0);
  const GainMatrix K = stabilizing_gain();
  FeedbackLaw law;
  law.state_dim = 1;
  law.voltages = [K](double, const State& y, const Eigen::VectorXd& z) -> Input {
    return -K * y - Input::Constant(0.5 * z[0]);  // the integral acts on both wheels
  };
  law.state_rate = [](double, const State& y, const Eigen::VectorXd&) {
    return Eigen::VectorXd::Constant(1, y[kS]);  // z' = s
  };
  model.set_feedback(law);
  // z = z0 + integral of s: compare with composite Simpson on the 1 ms samples of s.
  double integral = 0.0, s_previous = 0.0, s_middle = 0.0;
  for (int k = 1; k <= 4000; ++k) {
    model.advance_to(0.5e-3 * (2 * k - 1));
    s_middle = model.observe().y[kS];
    model.advance_to(1e-3 * k);
    const double s_now = model.observe().y[kS];
    integral += 1e-3 / 6 * (s_previous + 4 * s_middle + s_now);
    s_previous = s_now;
  }
  const Observation ob = model.observe();
  ASSERT_EQ(ob.z.size(), 1);
  // Simpson's error (h^4/2880) max|s''''| T ~ 1e-12/2880 * 1e4 * 4 ~ 1e-11, plus the
  // integrator's 1e-12 local errors.
  EXPECT_NEAR(ob.z[0], 0.25 + integral, 1e-9);
  EXPECT_GT(std::abs(integral), 1e-3);
  // The controller's voltages are the ones reported.
  const Input expected = -K * ob.y - Input::Constant(0.5 * ob.z[0]);
  EXPECT_NEAR((ob.voltages - expected).cwiseAbs().maxCoeff(), 0.0, 1e-12);
  // Back to held voltages: z is held.
  model.set_voltages(Input::Zero());
  model.advance_to(4.1);
  EXPECT_EQ(model.observe().z[0], ob.z[0]);
}

TEST(FullModelControl, SetFeedbackMidRunAllocatesZeroControllerStateAndKeepsTheRest) {
  FullModel model(RobotParams{}, ModelOptions{});
  model.reset(canonical(0, 0.1, 0.02, 0, 0.5, 0.3));
  ExternalLoad load;
  load.ground_slope_rad = 0.05;
  load.pitch_torque_Nm = 0.01;
  model.set_external_load(load);
  model.set_voltages(Input(0.5, 0.4));
  model.advance_to(0.2);
  const Observation before = model.observe();
  const State derivative_before = model.state_derivative();
  FeedbackLaw law;  // same voltages as held, plus a controller state z' = 1
  law.state_dim = 1;
  law.voltages = [](double, const State&, const Eigen::VectorXd&) -> Input {
    return Input(0.5, 0.4);
  };
  law.state_rate = [](double, const State&, const Eigen::VectorXd&) {
    return Eigen::VectorXd::Ones(1);
  };
  model.set_feedback(law);
  const Observation after = model.observe();
  EXPECT_EQ(after.t_s, before.t_s);
  // The state is carried over; restarting the integrator projects the speeds onto the rolling
  // constraints, which moves them by the residual they had (<= constraint_tolerance 1e-10).
  EXPECT_LT(max_abs(after.y - before.y), 10 * std::max(before.constraint_error, 1e-15));
  ASSERT_EQ(after.z.size(), 1);
  EXPECT_EQ(after.z[0], 0.0);
  // Same voltages and the load (slope, torque) still applied: same accelerations, up to the
  // effect of that projection (accelerations change ~1e2 1/s times the speed change).
  EXPECT_LT(max_abs(model.state_derivative() - derivative_before),
            1e3 * std::max(before.constraint_error, 1e-15));
  model.advance_to(0.5);
  EXPECT_NEAR(model.observe().z[0], 0.3, 1e-12);  // z' = 1 integrated exactly
}

TEST(FullModelControl, ArmatureInductanceApproachesResistiveModel) {
  // With inductance L the current lags V/R - k_e w/R by L/R (here 10 us, against mechanical
  // time scales of ~0.1 s), so the trajectories differ by O(1e-4) relative. The explicit
  // integrator then needs steps of ~L/R: a short run.
  RobotParams p;
  FullModel resistive(p, ModelOptions{});
  p.motor_inductance = 3e-5;
  FullModel inductive(p, ModelOptions{});
  for (FullModel* model : {&resistive, &inductive}) {
    model->reset(canonical(0, 0, 0.05, 0, 0, 0.2));
    model->set_voltages(Input(3.0, 1.0));
    model->advance_to(0.1);
  }
  const State a = resistive.observe().y, b = inductive.observe().y;
  EXPECT_LT(max_abs(a - b), 1e-3 * max_abs(a));
  EXPECT_GT(max_abs(a - b), 1e-7 * max_abs(a));  // ... but the current state is there
}

// ------------------------------------------------------------------------------- inputs

TEST(FullModelInputs, ResetWithNaNThrows) {
  FullModel model(RobotParams{}, ModelOptions{});
  State y = State::Zero();
  y[kPitch] = std::nan("");
  EXPECT_THROW(model.reset(y), InputError);
  Eigen::VectorXd z(1);
  z << std::numeric_limits<double>::infinity();
  EXPECT_THROW(model.reset(State::Zero(), 0.0, z), InputError);
  EXPECT_THROW(model.set_voltages(Input(std::nan(""), 0)), InputError);
  // The model is still usable.
  model.reset(State::Zero());
  model.advance_to(0.01);
  EXPECT_EQ(model.observe().t_s, 0.01);
}

TEST(FullModelInputs, BadOptionsThrowInputError) {
  ModelOptions options;
  options.integrator = "euler-forward";
  try {
    FullModel model(RobotParams{}, options);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("full model: integrator: euler-forward: unknown"),
              std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("euler-forward"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("rk-merson"), std::string::npos) << e.what();
  }
  options = ModelOptions{};
  options.accuracy = 0.0;
  EXPECT_THROW(FullModel(RobotParams{}, options), InputError);
  options = ModelOptions{};
  options.constraint_tolerance = -1.0;
  EXPECT_THROW(FullModel(RobotParams{}, options), InputError);
  options.constraint_tolerance = 1e-16;  // below rounding: Simbody would never finish a step
  EXPECT_THROW(FullModel(RobotParams{}, options), InputError);
  RobotParams no_spin_inertia;
  no_spin_inertia.wheel_inertia = 0.0;  // singular tree mass matrix for Simbody
  EXPECT_THROW(FullModel(no_spin_inertia, ModelOptions{}), InputError);
  options = ModelOptions{};
  options.max_step_s = std::nan("");
  EXPECT_THROW(FullModel(RobotParams{}, options), InputError);
  for (const std::string& name : full_model_integrators()) {
    options = ModelOptions{};
    options.integrator = name;
    FullModel model(RobotParams{}, options);
    model.reset(canonical(0, 0, 0.01, 0, 0, 0));
    model.advance_to(0.05);
    EXPECT_EQ(model.observe().t_s, 0.05) << name;
  }
}

TEST(FullModelInputs, AdvanceBackwardsAndBadFeedbackThrow) {
  FullModel model(RobotParams{}, ModelOptions{});
  model.reset(State::Zero(), 1.0);
  EXPECT_THROW(model.advance_to(0.5), InputError);
  FeedbackLaw law;
  EXPECT_THROW(model.set_feedback(law), InputError);  // no voltages function
  law.voltages = [](double, const State&, const Eigen::VectorXd&) -> Input {
    return Input::Constant(std::nan(""));
  };
  model.set_feedback(law);
  EXPECT_THROW(model.advance_to(1.1), SimulationError);
}

TEST(FullModelInputs, RegistryNameAndStatistics) {
  std::unique_ptr<Plant> plant = make_full_model(RobotParams{}, ModelOptions{});
  EXPECT_EQ(plant->name(), "full");
  plant->reset(canonical(0, 0, 0.05, 0, 0, 0));
  plant->advance_to(0.2);
  const IntegratorStats stats = plant->stats();
  EXPECT_GT(stats.steps, 0);
  EXPECT_GE(stats.rhs_evaluations, stats.steps);
  plant->reset(State::Zero());
  EXPECT_EQ(plant->stats().steps, 0);  // statistics count since reset()
}

}  // namespace
}  // namespace twip
