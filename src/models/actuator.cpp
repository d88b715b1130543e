/// @file The actuator law (docs/actuator.md): driver dead band and current limit, DC motor,
/// gear ratio and efficiency, smooth Coulomb + viscous friction at the motor and the bearing.
#include "twip/models/actuator.hpp"

#include <algorithm>
#include <cmath>

#include "twip/errors.hpp"
#include "twip/format.hpp"

namespace twip {

namespace {

/// The actuator's robot-file keys beyond k_m, k_e, R, each with its Actuator constant: the one
/// list actuator_of() copies and first_actuator_key_set() checks.
struct ActuatorKey {
  const char* key;
  double RobotParams::*param;
  double Actuator::*constant;
  bool changes_the_law;  ///< false: changes nothing alone (the smoothing speed)
  /// false: the linearization at rest takes it as inactive (wheel_torque_slopes), so the
  /// small-signal loop it makes is not the linearized one (a dead band's zero gain, the play)
  bool linearized;
};
constexpr ActuatorKey kActuatorKeys[] = {
    {"gear_ratio", &RobotParams::gear_ratio, &Actuator::gear_ratio, true, true},
    {"gear_efficiency", &RobotParams::gear_efficiency, &Actuator::gear_efficiency, true, true},
    {"motor_current_limit", &RobotParams::motor_current_limit, &Actuator::current_limit, true, false},
    {"motor_voltage_dead_band", &RobotParams::motor_voltage_dead_band, &Actuator::voltage_dead_band, true, false},
    {"motor_coulomb_friction", &RobotParams::motor_coulomb_friction, &Actuator::motor_coulomb, true, true},
    {"motor_viscous_friction", &RobotParams::motor_viscous_friction, &Actuator::motor_viscous, true, true},
    {"bearing_coulomb_friction", &RobotParams::bearing_coulomb_friction, &Actuator::bearing_coulomb, true, true},
    {"bearing_viscous_friction", &RobotParams::bearing_viscous_friction, &Actuator::bearing_viscous, true, true},
    {"gear_backlash", &RobotParams::gear_backlash, &Actuator::backlash, true, false},
    // Changes nothing without Coulomb friction.
    {"friction_smoothing_speed", &RobotParams::friction_smoothing_speed, &Actuator::smoothing_speed, false, true}};

}  // namespace

Actuator actuator_of(const RobotParams& p) {
  Actuator a;
  a.torque_per_volt = p.motor_torque_constant / p.motor_resistance;
  // k_m k_e / R in this order: the reduced and full models' operations before the law.
  a.emf_torque_per_rate = p.motor_torque_constant * p.motor_back_emf_constant / p.motor_resistance;
  a.torque_constant = p.motor_torque_constant;
  a.back_emf_constant = p.motor_back_emf_constant;
  a.resistance = p.motor_resistance;
  for (const ActuatorKey& k : kActuatorKeys) a.*k.constant = p.*k.param;
  return a;
}

const char* first_actuator_key_set(const RobotParams& p) {
  const RobotParams plain;
  for (const ActuatorKey& k : kActuatorKeys)
    if (k.changes_the_law && p.*k.param != plain.*k.param) return k.key;
  return nullptr;
}

const char* first_unlinearized_actuator_key_set(const RobotParams& p) {
  const RobotParams plain;
  for (const ActuatorKey& k : kActuatorKeys)
    if (!k.linearized && p.*k.param != plain.*k.param) return k.key;
  return nullptr;
}

bool is_plain_motor(const RobotParams& params) { return first_actuator_key_set(params) == nullptr; }

double driver_voltage(const Actuator& a, double voltage_V) {
  if (a.voltage_dead_band == 0.0) return voltage_V;
  const double magnitude = std::max(std::abs(voltage_V) - a.voltage_dead_band, 0.0);
  return std::copysign(magnitude, voltage_V);
}

double friction_torque(const Actuator& a, double w) {
  // Each term only when its key is set: with no friction the law adds nothing (not even the
  // rounding of a zero product), and w_s is never divided by when it is not needed.
  const double sign = a.motor_coulomb != 0.0 ? std::tanh(w / a.smoothing_speed) : 0.0;
  double motor_side = 0.0;
  if (a.motor_coulomb != 0.0) motor_side += a.motor_coulomb * sign;
  if (a.motor_viscous != 0.0) motor_side += a.motor_viscous * (a.gear_ratio * w);
  return a.gear_efficiency * a.gear_ratio * motor_side + bearing_friction_torque(a, w);
}

double wheel_torque_at_current(const Actuator& a, double current_A, double w) {
  const double motor_torque = a.torque_constant * current_A;
  return a.gear_efficiency * a.gear_ratio * motor_torque - friction_torque(a, w);
}

double wheel_torque(const Actuator& a, double voltage_V, double w) {
  double motor_torque = a.torque_per_volt * driver_voltage(a, voltage_V) -
                        a.emf_torque_per_rate * (a.gear_ratio * w);
  if (a.current_limit > 0.0) {
    // The driver limits the current it commands, |i| <= i_max: the torque k_m i with it.
    const double limit = a.torque_constant * a.current_limit;
    motor_torque = std::clamp(motor_torque, -limit, limit);
  }
  const double torque = a.gear_efficiency * a.gear_ratio * motor_torque;
  return a.motor_coulomb == 0.0 && a.motor_viscous == 0.0 && a.bearing_coulomb == 0.0 &&
                 a.bearing_viscous == 0.0
             ? torque
             : torque - friction_torque(a, w);
}

double bearing_friction_torque(const Actuator& a, double w) {
  double torque = 0.0;
  if (a.bearing_coulomb != 0.0) torque += a.bearing_coulomb * std::tanh(w / a.smoothing_speed);
  if (a.bearing_viscous != 0.0) torque += a.bearing_viscous * w;
  return torque;
}

double no_load_rate(const Actuator& a, double voltage_V) {
  return a.torque_per_volt * driver_voltage(a, voltage_V) /
         (a.gear_ratio * (a.emf_torque_per_rate + a.motor_viscous));
}

GearPlay gear_play(const Actuator& a, double voltage_V, double w, double gap_rad) {
  if (a.backlash == 0.0) return {};
  const double end = 0.5 * a.backlash;
  // What the gear would hand the wheel with the teeth touching: its sign says which end the
  // motor drives into.
  const double transmitted = wheel_torque(a, voltage_V, w) + bearing_friction_torque(a, w);
  if ((gap_rad >= end && transmitted > 0.0) || (gap_rad <= -end && transmitted < 0.0)) return {};
  return {false, no_load_rate(a, voltage_V) - w};
}

double wheel_torque_through_play(const Actuator& a, double voltage_V, double w, bool engaged) {
  return engaged ? wheel_torque(a, voltage_V, w) : -bearing_friction_torque(a, w);
}

double play_meeting_fraction(const Actuator& a, const std::array<double, 2>& before,
                             const std::array<double, 2>& after) {
  const double end = 0.5 * a.backlash, tolerance = kPlayTolerance * a.backlash;
  double fraction = 1.0;
  for (int i = 0; i < 2; ++i) {
    const double g = after[i], g0 = before[i];
    if (std::abs(g) > end + tolerance && std::abs(g0) <= end + tolerance)
      fraction = std::min(fraction, (std::copysign(end, g) - g0) / (g - g0));
  }
  return fraction;
}

double snapped_gap(const Actuator& a, double g, const GearPlay& play) {
  const double end = 0.5 * a.backlash;
  const bool near_end = std::abs(g) >= end - kPlayTolerance * a.backlash && std::abs(g) != end;
  return near_end && !play.engaged && play.gap_rate * g > 0.0 ? std::copysign(end, g) : g;
}

void check_backlash_keys(const RobotParams& p, const std::string& model) {
  if (p.gear_backlash > 0.0 && p.motor_coulomb_friction != 0.0)
    throw input_error(model + " model", "motor_coulomb_friction", format_number(p.motor_coulomb_friction),
                      "not modelled together with gear_backlash (in the play the free motor's "
                      "speed would balance a Coulomb friction, an implicit equation); use "
                      "motor_viscous_friction, or bearing_coulomb_friction, with backlash");
}

TorqueSlopes wheel_torque_slopes(const Actuator& a, double w) {
  const double gear = a.gear_efficiency * a.gear_ratio;
  double per_rate = -gear * a.emf_torque_per_rate * a.gear_ratio;
  const double coulomb = gear * a.motor_coulomb + a.bearing_coulomb;
  if (coulomb != 0.0) {
    const double t = std::tanh(w / a.smoothing_speed);
    per_rate -= coulomb * (1.0 - t * t) / a.smoothing_speed;  // d tanh(x)/dx = 1 - tanh^2
  }
  per_rate -= gear * a.motor_viscous * a.gear_ratio + a.bearing_viscous;
  return {gear * a.torque_per_volt, per_rate};
}

}  // namespace twip
