// The actuator law (twip/models/actuator.hpp, docs/actuator.md) against closed forms: stall
// torque through the gear and the current limit, coasting with Coulomb + viscous friction,
// the steady state on a slope with friction; reduced, exact and full agreeing; the analytic
// linearizations against central differences; the models that cannot represent a key
// refusing it by name.
#include <algorithm>
#include <cmath>
#include <memory>
#include <set>
#include <string>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "test_support.hpp"
#include "twip/analysis/robust_stability.hpp"
#include "twip/design/trim.hpp"
#include "twip/models/actuator.hpp"
#include "twip/models/models.hpp"

namespace twip {
namespace {

using testing::expect_input_error;

/// A geared robot with every actuator effect on: the paper's chassis and motor constants, a
/// 10:1 gear at 80 %, friction at the motor and the bearing.
RobotParams geared_robot() {
  RobotParams p;
  p.gear_ratio = 10.0;
  p.gear_efficiency = 0.8;
  p.motor_coulomb_friction = 5e-5;    // N m at the motor: 4e-4 N m at the wheel
  p.motor_viscous_friction = 1e-6;    // N m s/rad at the motor: 8e-5 at the wheel
  p.bearing_coulomb_friction = 2e-4;  // N m
  p.bearing_viscous_friction = 1e-4;  // N m s/rad
  p.friction_smoothing_speed = 1e-3;  // rad/s
  return p;
}

const char* const kLawModels[] = {"reduced", "exact", "full"};

TEST(ActuatorLaw, DefaultsAreThePlainMotorBitForBit) {
  const RobotParams p;
  const Actuator a = actuator_of(p);
  EXPECT_TRUE(is_plain_motor(p));
  const double kv = p.motor_torque_constant / p.motor_resistance;
  const double k = p.motor_torque_constant * p.motor_back_emf_constant / p.motor_resistance;
  for (double V : {0.0, 1.0, -3.7, 12.0})
    for (double w : {0.0, 0.3, -25.0}) {
      EXPECT_EQ(wheel_torque(a, V, w), kv * V - k * w) << V << " V, " << w << " rad/s";
      EXPECT_EQ(wheel_torque_at_current(a, V, w), p.motor_torque_constant * V);
      EXPECT_EQ(driver_voltage(a, V), V);
      const TorqueSlopes s = wheel_torque_slopes(a, w);
      EXPECT_EQ(s.per_volt, kv);
      EXPECT_EQ(s.per_rate, -k);
    }
}

// Every robot-file key beyond the paper's plain motor (robot_param_fields(): the registry the
// file, --set, Python and the docs derive from) is an actuator key the law reads and the
// refusing front ends name: set alone, it is the key first_actuator_key_set() reports, and it
// reaches actuator_of(). The smoothing speed alone changes nothing (no Coulomb term to smooth);
// the backlash reaches the play (gear_play), not the law's torque.
TEST(ActuatorLaw, EveryActuatorKeyOfTheRegistryIsReadAndNamed) {
  const std::set<std::string> not_actuator{"motor_supply_voltage", "motor_inductance", "wheel_friction"};
  int actuator_keys = 0;
  for (const ParamField& f : robot_param_fields()) {
    if (f.required || not_actuator.count(f.key)) continue;
    ++actuator_keys;
    RobotParams p;
    p.*f.member = f.key == std::string("gear_efficiency") ? 0.5 : 2.0 * (p.*f.member) + 0.25;
    const char* named = first_actuator_key_set(p);
    if (f.key == std::string("friction_smoothing_speed")) {
      EXPECT_EQ(named, nullptr);
      EXPECT_EQ(actuator_of(p).smoothing_speed, p.friction_smoothing_speed);
      continue;
    }
    ASSERT_NE(named, nullptr) << f.key;
    EXPECT_EQ(std::string(named), f.key);
    if (f.key == std::string("gear_backlash")) {  // not the law's torque: the play's state
      EXPECT_EQ(actuator_of(p).backlash, p.gear_backlash);
      EXPECT_FALSE(gear_play(actuator_of(p), 1.0, 0.5, 0.0).engaged);
      EXPECT_TRUE(gear_play(actuator_of(RobotParams{}), 1.0, 0.5, 0.0).engaged);
      continue;
    }
    EXPECT_NE(wheel_torque(actuator_of(p), 1.0, 0.5), wheel_torque(actuator_of(RobotParams{}), 1.0, 0.5))
        << f.key << " does not reach the law";
  }
  EXPECT_EQ(actuator_keys, 10);
}

TEST(ActuatorLaw, StallTorqueThroughTheGearTheCurrentLimitAndTheDeadBand) {
  RobotParams p;
  p.gear_ratio = 10.0;
  p.gear_efficiency = 0.8;
  const double km = p.motor_torque_constant, R = p.motor_resistance;
  // Held wheel (w = 0): tau = eta N k_m V / R; one rounding per operation, so 4 ulp.
  EXPECT_NEAR(wheel_torque(actuator_of(p), 2.0, 0.0), 0.8 * 10.0 * km * 2.0 / R, 1e-15);
  p.motor_current_limit = 0.5;  // A; 2 V / 3 ohm = 0.667 A would exceed it
  EXPECT_NEAR(wheel_torque(actuator_of(p), 2.0, 0.0), 0.8 * 10.0 * km * 0.5, 1e-15);
  EXPECT_NEAR(wheel_torque(actuator_of(p), -2.0, 0.0), -0.8 * 10.0 * km * 0.5, 1e-15);
  EXPECT_NEAR(wheel_torque(actuator_of(p), 1.2, 0.0), 0.8 * 10.0 * km * 1.2 / R, 1e-15);
  // Subtracted dead band: inside it 0, outside |V| - V_db.
  p.motor_voltage_dead_band = 0.5;
  EXPECT_EQ(wheel_torque(actuator_of(p), 0.4, 0.0), 0.0);
  EXPECT_EQ(wheel_torque(actuator_of(p), -0.5, 0.0), 0.0);
  EXPECT_NEAR(wheel_torque(actuator_of(p), -1.1, 0.0), -0.8 * 10.0 * km * 0.6 / R, 1e-15);
}

/// v' and pitch'' at upright rest with both wheels' torque tau: the planar equations
/// [m, M_p l; M_p l, A1] (v', pitch'') = (2 tau / r, -2 tau) (docs/models.md).
Eigen::Vector2d rest_accelerations(const RobotParams& p, double tau) {
  const double r = p.wheel_radius, l = p.com_height;
  Eigen::Matrix2d mass;
  mass << p.chassis_mass + 2 * p.wheel_mass + 2 * p.wheel_inertia / (r * r),
      p.chassis_mass * l, p.chassis_mass * l, p.chassis_pitch_inertia + p.chassis_mass * l * l;
  return mass.partialPivLu().solve(Eigen::Vector2d(2 * tau / r, -2 * tau));
}

TEST(ActuatorModels, StallAccelerationsOfEveryModelAreTheClosedForm) {
  RobotParams p = geared_robot();
  const double km = p.motor_torque_constant, R = p.motor_resistance;
  for (double limit_A : {0.0, 0.3}) {
    p.motor_current_limit = limit_A;
    const double volts = 1.5;  // 0.5 A unlimited
    const double current = limit_A > 0 ? std::min(volts / R, limit_A) : volts / R;
    // At rest the smooth Coulomb friction is tanh(0) = 0: stall torque eta N k_m i.
    const Eigen::Vector2d expected = rest_accelerations(p, 0.8 * 10.0 * km * current);
    for (const char* model : kLawModels) {
      const State dy = make_plant(model, p)->derivative_at(State::Zero(), Input(volts, volts));
      // reduced/exact: a 2x2 solve, rounding ~1e-15 of |accel| ~ 1..10; full: Simbody's
      // constrained solve, rounding of its larger system (observed ~1e-13).
      EXPECT_NEAR(dy[kV], expected[0], 1e-11) << model << " i_max " << limit_A;
      EXPECT_NEAR(dy[kPitchRate], expected[1], 1e-11) << model << " i_max " << limit_A;
      EXPECT_NEAR(dy[kHeadingRate], 0.0, 1e-11) << model;
    }
  }
}

/// Spinning in place at upright with V = 0, each wheel's rate relative to the chassis is
/// w = +-D heading'/(2r) and J heading'' = (D/r) tau(w): w' = D^2/(2 r^2 J) tau(w) with
/// tau = -c sign(w) - b w, b = eta N^2 (k_m k_e/R + b_m) + b_b (back-EMF braking is viscous),
/// c = eta N c_m + c_b. Closed form until the stop: w(t) = (w0 + c/b) e^{-beta t} - c/b,
/// beta = b D^2/(2 r^2 J), t_stop = ln(1 + b w0/c)/beta.
struct CoastClosedForm {
  double w0, beta, coulomb_over_viscous, t_stop;
  CoastClosedForm(const RobotParams& p, double heading_rate0) {
    const double r = p.wheel_radius, D = p.wheel_track, N = p.gear_ratio,
                 eta = p.gear_efficiency;
    const double J = p.chassis_yaw_inertia + p.wheel_mass * D * D / 2 + p.wheel_inertia +
                     p.wheel_inertia * D * D / (2 * r * r);
    const double b = eta * N * N *
                         (p.motor_torque_constant * p.motor_back_emf_constant /
                              p.motor_resistance +
                          p.motor_viscous_friction) +
                     p.bearing_viscous_friction;
    const double c = eta * N * p.motor_coulomb_friction + p.bearing_coulomb_friction;
    w0 = D * heading_rate0 / (2 * r);
    beta = b * D * D / (2 * r * r * J);
    coulomb_over_viscous = c / b;
    t_stop = std::log(1 + w0 / coulomb_over_viscous) / beta;
  }
  double rate(double t) const {
    return (w0 + coulomb_over_viscous) * std::exp(-beta * t) - coulomb_over_viscous;
  }
};

TEST(ActuatorModels, CoastingSpinDeceleratesByTheCoulombViscousClosedForm) {
  const RobotParams p = geared_robot();
  const CoastClosedForm coast(p, 2.0);  // w0 = 3.9 rad/s, t_stop = 0.27 s
  ASSERT_GT(coast.t_stop, 0.2);
  State y0 = State::Zero();
  y0[kHeadingRate] = 2.0;
  for (const char* model : kLawModels) {
    const auto plant = make_plant(model, p);
    plant->reset(y0);
    for (double fraction : {0.25, 0.5, 0.75, 0.9}) {
      const double t = fraction * coast.t_stop;
      plant->advance_to(t);
      const double w = p.wheel_track * plant->observe().y[kHeadingRate] / (2 * p.wheel_radius);
      // Here w >= 0.1 rad/s = 100 w_s: tanh(w/w_s) = 1 - 2e-87, so the smooth law is the
      // Coulomb one to rounding; what remains is the integrators' global error: accuracy
      // 1e-8 bounds each step's local error, and full's steps (~50 to here) add up to ~1e-7.
      // Measured at these instants: 8e-8 rad/s (full), 2e-12 (reduced, exact): 1e-6 rad/s.
      EXPECT_NEAR(w, coast.rate(t), 1e-6) << model << " at t = " << t << " s";
    }
    // After the stop the smooth law holds it within a few w_s (a viscous decay at rate
    // c/w_s D^2/(2 r^2 J) ~ 4000 1/s), not at a negative rate.
    plant->advance_to(coast.t_stop + 0.05);
    const double w = p.wheel_track * plant->observe().y[kHeadingRate] / (2 * p.wheel_radius);
    EXPECT_LT(std::abs(w), 2 * p.friction_smoothing_speed) << model;
    EXPECT_NEAR(plant->observe().y[kPitch], 0.0, 1e-9) << model;  // the spin never pitches
  }
}

/// Straight uphill at speed v on slope alpha: 2 tau = (M_p + 2 M_w) g r sin(alpha) and
/// M_p g l sin(pitch - alpha) = 2 tau (docs/models.md, "Trim"); the law inverted for V at
/// w = v/r: V = V_db + (tau + friction(w))/(eta N k_m/R) + k_e N w.
struct SlopeWithFriction {
  double pitch, volts;
  SlopeWithFriction(const RobotParams& p, double alpha, double v) {
    const double total = p.chassis_mass + 2 * p.wheel_mass;
    const double tau = total * p.gravity * p.wheel_radius * std::sin(alpha) / 2;
    pitch = alpha + std::asin(2 * tau / (p.chassis_mass * p.gravity * p.com_height));
    const Actuator a = actuator_of(p);
    const double w = v / p.wheel_radius, N = p.gear_ratio;
    volts = p.motor_voltage_dead_band +
            (tau + friction_torque(a, w)) / (p.gear_efficiency * N * a.torque_per_volt) +
            p.motor_back_emf_constant * N * w;
  }
};

TEST(ActuatorModels, SteadyStateOnASlopeWithFrictionIsTheClosedForm) {
  RobotParams p = geared_robot();
  p.motor_voltage_dead_band = 0.3;
  p.motor_current_limit = 2.0;  // A: not reached (the trim draws ~0.6 A)
  const double alpha = 0.1, v = 0.4;
  const SlopeWithFriction expected(p, alpha, v);
  OperatingPoint point;
  point.v_mps = v;
  point.slope_rad = alpha;
  TrimRequest request;
  request.point = point;
  for (const char* model : kLawModels) {
    const Trim trim = find_trim(*make_plant(model, p), request);
    // Newton to residual 1e-12 (test_trim.cpp's bound 1e-10 on the root).
    EXPECT_NEAR(trim.y[kPitch], expected.pitch, 1e-10) << model;
    EXPECT_NEAR(trim.u[0], expected.volts, 1e-10) << model;
    EXPECT_NEAR(trim.u[1], expected.volts, 1e-10) << model;
  }
}

double max_difference(const LinearModel& a, const LinearModel& b) {
  return std::max((a.A - b.A).cwiseAbs().maxCoeff(), (a.B - b.B).cwiseAbs().maxCoeff());
}

/// max |a - b| / (|b| + 1) over the entries of A and B.
double relative_difference(const LinearModel& a, const LinearModel& b) {
  const auto gap = [](const auto& x, const auto& y) {
    return ((x - y).cwiseAbs().array() / (y.cwiseAbs().array() + 1.0)).maxCoeff();
  };
  return std::max(gap(a.A, b.A), gap(a.B, b.B));
}

TEST(ActuatorModels, AnalyticLinearizationsEqualCentralDifferences) {
  RobotParams p = geared_robot();
  // A w_s the differences' step resolves. Their truncation is h^2/6 times the third
  // derivative of tau, at most 2c/w_s^3 per (rad/s)^3; v = r w, h = 1e-5 m/s: 1e-9 N m over
  // the pitch inertia ~1e-3, i.e. ~1e-6 absolute on entries ~50 (measured 1.2e-6 on
  // A(pitch'', v) = 46.9 at rest): 1e-6 relative. Rounding eps/h |f| ~ 1e-10 adds nothing.
  p.friction_smoothing_speed = 0.5;
  State y = State::Zero();
  y[kV] = 0.2;
  y[kPitch] = 0.05;
  y[kPitchRate] = 0.3;
  y[kHeadingRate] = 0.8;  // unequal wheel rates: the sum and difference slopes both enter
  const Input u(1.0, 0.6);
  ExternalLoad load;
  load.ground_slope_rad = 0.05;
  for (const char* model : {"reduced", "exact"}) {
    const auto plant = make_plant(model, p);
    const LinearModel analytic = plant->linearize_about(y, u, load);
    const LinearModel differences = plant->Plant::linearize_about(y, u, load);
    EXPECT_LT(relative_difference(analytic, differences), 1e-6) << model;
    // At upright rest (w = 0 on both wheels) the tanh's slope c/w_s enters; V = 0.
    EXPECT_LT(relative_difference(plant->linearize(),
                                  plant->Plant::linearize_about(State::Zero(), Input::Zero())),
              1e-6)
        << model;
  }
  // full linearizes by differences of Simbody running the same law: exact's analytic
  // Jacobian at the moving point, to the differences' 1e-6.
  EXPECT_LT(relative_difference(make_plant("exact", p)->linearize_about(y, u, load),
                                make_plant("full", p)->linearize_about(y, u, load)),
            1e-6);
}

TEST(ActuatorModels, TheDeadBandAndCurrentLimitAreNotInTheLinearization) {
  // docs/actuator.md: linearize returns the ideal driver's slopes (the band and the limit
  // inactive), so a controller is designed on the motor, not on a zero gain at V = 0; full's
  // central differences run on the ideal driver too: the same bits as without the keys.
  RobotParams p;
  p.motor_voltage_dead_band = 0.5;
  p.motor_current_limit = 0.1;
  for (const char* model : kLawModels)
    EXPECT_EQ(max_difference(make_plant(model, p)->linearize(),
                             make_plant(model, RobotParams{})->linearize()),
              0.0)
        << model;
}

TEST(ActuatorModels, ModelsThatCannotRepresentAKeyRefuseItByName) {
  RobotParams geared;
  geared.gear_ratio = 5.0;
  expect_input_error([&] { make_plant("paper", geared); }, {"paper model", "gear_ratio", "5"});
  for (const auto& [key, member] :
       {std::pair{"motor_voltage_dead_band", &RobotParams::motor_voltage_dead_band},
        std::pair{"motor_coulomb_friction", &RobotParams::motor_coulomb_friction},
        std::pair{"bearing_coulomb_friction", &RobotParams::bearing_coulomb_friction}}) {
    RobotParams p;
    p.*member = 0.25;
    expect_input_error([&] { make_plant("mujoco", p); }, {"mujoco model", key, "0.25"});
  }
  RobotParams inductive;
  inductive.motor_inductance = 0.01;
  inductive.motor_current_limit = 1.0;
  expect_input_error([&] { make_plant("full", inductive); },
                     {"full model", "motor_current_limit", "inductance"});
  // The robust margin's linearized loop has the gear and friction (robust_polynomial.hpp),
  // not what the linearization takes as inactive.
  RobustRequest request;
  request.nominal.motor_voltage_dead_band = 0.25;
  request.ranges = {{"chassis_mass", 0.1, 0.1}};
  expect_input_error([&] { robust_margin(request); }, {"robustness", "motor_voltage_dead_band", "inactive"});
}

/// The state after a 0.2 s step (1.5 V, 1.2 V) from pitch 0.02, no controller.
State after_step(const std::string& model, const RobotParams& p) {
  State y0 = State::Zero();
  y0[kPitch] = 0.02;
  const auto plant = make_plant(model, p);
  plant->reset(y0);
  plant->set_voltages(Input(1.5, 1.2));
  plant->advance_to(0.2);
  return plant->observe().y;
}

/// max over v, pitch, heading rate of |a - b| / (|b| + 0.01).
double relative_gap(const State& a, const State& b) {
  double gap = 0.0;
  for (int i : {kV, kPitch, kHeadingRate})
    gap = std::max(gap, std::abs(a[i] - b[i]) / (std::abs(b[i]) + 0.01));
  return gap;
}

TEST(ActuatorModels, MujocoRepresentsTheGearViscousFrictionAndCurrentLimit) {
  RobotParams geared;
  geared.gear_ratio = 10.0;
  geared.gear_efficiency = 0.8;
  // The gear alone is the plain motor with k_m' = eta N k_m, k_e' = N k_e: the same MuJoCo
  // run up to the rounding of the gains (1 ulp), grown over 0.2 s of an unstable plant.
  RobotParams equivalent;
  equivalent.motor_torque_constant = 0.8 * 10.0 * geared.motor_torque_constant;
  equivalent.motor_back_emf_constant = 10.0 * geared.motor_back_emf_constant;
  EXPECT_LT(relative_gap(after_step("mujoco", geared), after_step("mujoco", equivalent)), 1e-9);
  // Viscous friction (joint damping) and the current limit (force range) against exact's law.
  // The soft contact makes mujoco differ from exact by up to 3 % here even for the plain
  // motor (measured: heading rate 0.4986 vs 0.5149 rad/s), hence 5 %; leaving either
  // effect out moves the state by 15 % (the limit) to 75 % (the damping).
  RobotParams damped = geared;
  damped.bearing_viscous_friction = 2e-3;
  damped.motor_viscous_friction = 1e-5;
  RobotParams limited = geared;
  limited.motor_current_limit = 0.3;
  for (const RobotParams& p : {damped, limited}) {
    const State exact = after_step("exact", p);
    EXPECT_LT(relative_gap(after_step("mujoco", p), exact), 0.05);
    EXPECT_GT(relative_gap(after_step("exact", geared), exact), 0.1);
  }
}

}  // namespace
}  // namespace twip
