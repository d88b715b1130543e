#pragma once
/// @file The one actuator law (driver, DC motor, gear, friction) between a wheel and the
/// chassis, used by the reduced, exact and full models (docs/actuator.md). Plain C++ (no
/// Eigen): the Simbody side includes it too.
#include <array>
#include <string>

#include "twip/models/robot_params.hpp"

namespace twip {

/// The actuator's constants, SI units, taken from the robot file by actuator_of(). Motor-side
/// constants (k_m, k_e, motor friction) are at the motor shaft; bearing friction at the wheel.
struct Actuator {
  double torque_per_volt = 0.0;      ///< k_m / R, N m / V (motor shaft)
  double emf_torque_per_rate = 0.0;  ///< k_m k_e / R, N m s / rad (motor shaft)
  double torque_constant = 0.0;      ///< k_m, N m / A
  double back_emf_constant = 0.0;    ///< k_e, V s / rad
  double resistance = 0.0;           ///< R, ohm
  double gear_ratio = 1.0;           ///< N: motor speed = N x wheel speed relative to chassis
  double gear_efficiency = 1.0;      ///< eta: wheel torque = eta N x motor-side torque
  double current_limit = 0.0;        ///< i_max, A; 0 = no limit
  double voltage_dead_band = 0.0;    ///< V_db, V; 0 = none
  double motor_coulomb = 0.0;        ///< N m at the motor shaft
  double motor_viscous = 0.0;        ///< N m s / rad at the motor shaft
  double bearing_coulomb = 0.0;      ///< N m at the wheel
  double bearing_viscous = 0.0;      ///< N m s / rad at the wheel
  double smoothing_speed = 0.01;     ///< omega_s of tanh(omega / omega_s), wheel rad/s
  double backlash = 0.0;             ///< total play of the gear, rad at the wheel; 0 = none
};

/// The law's constants from the robot file (the keys of docs/actuator.md).
Actuator actuator_of(const RobotParams& params);

/// True when every key beyond k_m, k_e, R is at its default: the law is k_m (V - k_e w)/R.
bool is_plain_motor(const RobotParams& params);

/// The first actuator key (gear, friction, limit, dead band) not at its default, or nullptr:
/// for the models that cannot represent them to refuse it by name.
const char* first_actuator_key_set(const RobotParams& params);

/// The first actuator key set that is not a smooth term of the law (the current limit, the
/// dead band, the gear's play: wheel_torque_slopes takes them as inactive), or nullptr: for
/// the analyses written on the law's smooth part (the robust margin's linearized loop, the
/// certified region of attraction) to refuse by name.
const char* first_unlinearized_actuator_key_set(const RobotParams& params);

/// The driver's voltage after its dead band: sign(V) max(|V| - V_db, 0) (subtracted, so
/// continuous). V_db = 0 returns V unchanged.
double driver_voltage(const Actuator& a, double voltage_V);

/// The friction torque opposing the wheel's rate w relative to the chassis, on the wheel side:
/// eta N (c_m tanh(w/w_s) + b_m N w) + c_b tanh(w/w_s) + b_b w, N m. 0 with no friction keys.
double friction_torque(const Actuator& a, double wheel_rate_rad_s);

/// Torque on the wheel about +a2 (its reaction on the chassis) from the armature current i:
/// eta N k_m i - friction_torque(w), N m. Used by the full model's inductance state.
double wheel_torque_at_current(const Actuator& a, double current_A, double wheel_rate_rad_s);

/// Torque on the wheel about +a2 (reaction on the chassis), N m, with no inductance:
/// eta N clamp(k_m/R (V_a - k_e N w), +-k_m i_max) - friction_torque(w), V_a the voltage
/// after the dead band and w = phi' - pitch'. With the defaults exactly
/// (k_m/R) V - (k_m k_e/R) w, the same floating-point operations as before the law existed.
double wheel_torque(const Actuator& a, double voltage_V, double wheel_rate_rad_s);

/// The bearing's friction alone (the wheel side of friction_torque), N m.
double bearing_friction_torque(const Actuator& a, double wheel_rate_rad_s);

/// Gear backlash (docs/actuator.md, "Backlash"). The gap angle g = (motor angle / N) - (the
/// wheel's angle relative to the chassis) lies within +-b/2, b = Actuator::backlash. The motor
/// side is massless and the teeth rigid: at an end of the play the teeth touch while the gear
/// drives the wheel towards it (the law's torque less the bearing's friction, > 0 at +b/2,
/// < 0 at -b/2) and the law's torque reaches the wheel; elsewhere the gear transmits nothing
/// and the free motor runs at its no-load speed, so the gap opens at no_load_rate(V) - w.
struct GearPlay {
  bool engaged = true;    ///< the teeth touch: wheel_torque() acts on the wheel
  double gap_rate = 0.0;  ///< dg/dt, rad/s: 0 while engaged
};
/// [right, left]: whether each gear's teeth touch (both, always, without backlash).
using Engagement = std::array<bool, 2>;
inline constexpr Engagement kEngaged{true, true};

/// The play at gap angle `gap_rad`, voltage V and wheel rate w; always engaged when b = 0.
GearPlay gear_play(const Actuator& a, double voltage_V, double wheel_rate_rad_s, double gap_rad);
/// The free motor's speed on the wheel side, rad/s, where its torque balances its viscous
/// friction: (k_m/R) V_a / (N (k_m k_e/R + b_m)). (Motor Coulomb friction with backlash is
/// refused: the no-load speed would need an implicit solve.)
double no_load_rate(const Actuator& a, double voltage_V);
/// The torque on the wheel through the play: wheel_torque() when engaged, else minus the
/// bearing's friction alone.
double wheel_torque_through_play(const Actuator& a, double voltage_V, double wheel_rate_rad_s,
                                 bool engaged);

/// Locating the meeting of an end of the play (the models' steppers: src/models/ode/
/// ode_plant.hpp, src/models/full/robot_system.cpp). A gap more than kPlayTolerance b past an
/// end after a step means the teeth met inside it: the step is redone to the fraction
/// play_meeting_fraction() of its length, where the gap, taken as linear over the step, meets
/// the end (a secant iteration over the retries); 1 when no gap crossed. A gap within the
/// tolerance of an end, moving out, is then set onto it (snapped_gap) and the integrator
/// restarted, since the torque jumps there. 1e-9 b is far below the integrators' error.
inline constexpr double kPlayTolerance = 1e-9;
double play_meeting_fraction(const Actuator& a, const std::array<double, 2>& gap_before_rad,
                             const std::array<double, 2>& gap_after_rad);
/// The gap set onto the end it is within kPlayTolerance b of while `play` moves it outward;
/// else `gap_rad` unchanged.
double snapped_gap(const Actuator& a, double gap_rad, const GearPlay& play);

/// Throws InputError (source "<model> model") when `gear_backlash` is set together with a key
/// the play's no-load speed cannot take: motor_coulomb_friction (an implicit no-load speed).
void check_backlash_keys(const RobotParams& params, const std::string& model);

/// The slopes of wheel_torque for the analytic linearizations: d/dV and d/dw. Friction's
/// smooth form is differentiated exactly; the dead band and the current limit are taken as
/// inactive (slope of the ideal driver), whatever the operating point (docs/actuator.md).
struct TorqueSlopes {
  double per_volt;  ///< N m / V
  double per_rate;  ///< N m s / rad (negative: braking)
};
TorqueSlopes wheel_torque_slopes(const Actuator& a, double wheel_rate_rad_s);

}  // namespace twip
