#pragma once
/// @file Physical parameters of the robot: a validated, immutable value type.
#include <string>
#include <vector>

namespace twip {

/// The robot's parameters, with the names of docs/conventions.md ("Parameter names").
/// Field names equal the model-file keys. Construct through load_robot_params()
/// (twip/io/robot_file.hpp), paper_robot_params() or apply_param_overrides(): values are
/// validated there, where they enter; layers below (make_plant, the models) take them as valid.
struct RobotParams {
  double chassis_mass = 1.13;             ///< M_p, kg
  double chassis_pitch_inertia = 0.0041;  ///< I_p about the COM, about a2, kg m^2
  double chassis_yaw_inertia = 0.00018;   ///< I_pdel about the COM, about the chassis up axis, kg m^2
  double chassis_roll_inertia = 0.004;    ///< about the COM, about the chassis forward axis, kg m^2 (assumed)
  double com_height = 0.07;               ///< l, axle to chassis COM, m
  double wheel_mass = 0.03;               ///< M_w, each wheel, kg
  double wheel_inertia = 0.000039;        ///< I_w, spin inertia of one wheel; diametral is I_w/2, kg m^2
  double wheel_radius = 0.051;            ///< r, m
  double wheel_track = 0.2;               ///< D, distance between the wheel centres, m
  double motor_torque_constant = 0.006123;    ///< k_m, N m / A
  double motor_back_emf_constant = 0.006087;  ///< k_e, V s / rad
  double motor_resistance = 3.0;              ///< R, ohm
  double gravity = 9.81;                      ///< g, m / s^2
  /// V; optional key, 0 = unlimited (not given). Recorded against each run's peak demand
  /// (runs.csv supply_demand_ratio); it does not limit the command (a controller's
  /// `saturation` does).
  double motor_supply_voltage = 0.0;
  double motor_inductance = 0.0;  ///< L, H; optional key, 0 = no armature inductance state
  /// mu, Coulomb friction coefficient of wheel and ground; optional key, 0 = not given (runs
  /// are not judged for sliding). A run whose friction demand exceeds it is `slipped`.
  double wheel_friction = 0.0;
  // The actuator (docs/actuator.md; optional keys, the defaults give the plain motor of
  // docs/conventions.md bit for bit). Motor-side values are at the motor shaft.
  double gear_ratio = 1.0;               ///< N, motor speed / wheel speed relative to chassis
  double gear_efficiency = 1.0;          ///< eta in (0, 1]: wheel torque = eta N motor torque
  double motor_current_limit = 0.0;      ///< i_max, A, the driver's current limit; 0 = none
  double motor_voltage_dead_band = 0.0;  ///< V_db, V, subtracted from |V|; 0 = none
  double motor_coulomb_friction = 0.0;   ///< N m at the motor shaft (smooth, tanh)
  double motor_viscous_friction = 0.0;   ///< N m s/rad at the motor shaft
  double bearing_coulomb_friction = 0.0; ///< N m at the wheel bearing (smooth, tanh)
  double bearing_viscous_friction = 0.0; ///< N m s/rad at the wheel bearing
  /// Total play of the gear, rad at the wheel (the angle the wheel turns with the motor held);
  /// 0 = none. Massless motor side, rigid teeth (docs/actuator.md, "Backlash").
  double gear_backlash = 0.0;
  /// omega_s, rad/s of the wheel relative to the chassis: Coulomb friction is c tanh(w/w_s).
  double friction_smoothing_speed = 0.01;
};

/// One entry of the parameter table: key, unit, and member pointer.
struct ParamField {
  const char* key;
  const char* unit;
  double RobotParams::*member;
  bool required;  ///< false only for optional extensions (motor_inductance, the actuator's)
};
/// All fields in docs/conventions.md order (plus optional ones last).
const std::vector<ParamField>& robot_param_fields();

/// The paper's robot (Nawawi et al., Sec. III), identical to the shipped paper model file
/// (tests/test_robot_params.cpp checks it).
RobotParams paper_robot_params();

/// Throws InputError naming `source`, the key and the value for the first value that is
/// non-finite, non-positive where a mass/length/resistance must be positive, a negative
/// inertia or constant, or a chassis inertia violating the triangle inequality.
void validate_robot_params(const RobotParams& params, const std::string& source);

/// The table entry whose key is `key`, or nullptr.
const ParamField* find_robot_param(const std::string& key);

/// The problem for a key not in the table: "unknown key; did you mean chassis_mass?" when a
/// key is close (case-insensitive), else "unknown key; known keys: " and all of them.
std::string unknown_robot_param_problem(const std::string& key);

/// Throws InputError(source, field.key, text, problem) unless `value` is finite and within the
/// field's bound (> 0 for masses, lengths and the resistance, >= 0 otherwise). `text` is the
/// value as the user wrote it, quoted in the message (shortened).
void check_robot_param(const ParamField& field, double value, const std::string& source,
                       const std::string& text);

/// Applies "key=value" overrides (as from `--set`) in order, then validates.
/// `source` names where they came from, e.g. "--set".
RobotParams apply_param_overrides(RobotParams params, const std::vector<std::string>& overrides,
                                  const std::string& source = "--set");

/// Parses a finite double from text; throws InputError(source, key, text, ...) otherwise.
double parse_number(const std::string& text, const std::string& source, const std::string& key);

}  // namespace twip
