/// @file Robot parameters: the field table, parsing of values, --set overrides and the single
/// validation gate (files are read by twip/io/robot_file.hpp).
#include "twip/models/robot_params.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include "twip/errors.hpp"
#include "twip/format.hpp"
#include "twip/io/input_keys.hpp"

namespace twip {
namespace {

/// The lower bound a field must respect. Masses, lengths and the resistance divide or scale
/// the dynamics and must be strictly positive; inertias, motor constants, inductance and
/// gravity may legitimately be zero (a point mass, an unpowered motor, zero g).
/// A gear efficiency is a fraction: 0 < eta <= 1.
enum class Bound { positive, non_negative, unit_interval };

struct FieldSpec {
  ParamField field;
  Bound bound;
};

/// The one table of parameters: robot_param_fields() and every check derive from it, so a
/// new field cannot be added without choosing its bound.
const std::vector<FieldSpec>& field_specs() {
  using P = RobotParams;
  static const std::vector<FieldSpec> specs = {
      {{"chassis_mass", "kg", &P::chassis_mass, true}, Bound::positive},
      {{"chassis_pitch_inertia", "kg m^2", &P::chassis_pitch_inertia, true}, Bound::non_negative},
      {{"chassis_yaw_inertia", "kg m^2", &P::chassis_yaw_inertia, true}, Bound::non_negative},
      {{"chassis_roll_inertia", "kg m^2", &P::chassis_roll_inertia, true}, Bound::non_negative},
      {{"com_height", "m", &P::com_height, true}, Bound::positive},
      {{"wheel_mass", "kg", &P::wheel_mass, true}, Bound::positive},
      // A wheel is a disc: its spin inertia is positive (0 makes the wheel pin massless and
      // the full model's mass matrix singular).
      {{"wheel_inertia", "kg m^2", &P::wheel_inertia, true}, Bound::positive},
      {{"wheel_radius", "m", &P::wheel_radius, true}, Bound::positive},
      {{"wheel_track", "m", &P::wheel_track, true}, Bound::positive},
      {{"motor_torque_constant", "N m/A", &P::motor_torque_constant, true}, Bound::non_negative},
      {{"motor_back_emf_constant", "V s/rad", &P::motor_back_emf_constant, true},
       Bound::non_negative},
      {{"motor_resistance", "ohm", &P::motor_resistance, true}, Bound::positive},
      {{"gravity", "m/s^2", &P::gravity, true}, Bound::non_negative},
      {{"wheel_friction", "", &P::wheel_friction, false}, Bound::non_negative},
      {{"motor_supply_voltage", "V", &P::motor_supply_voltage, false}, Bound::non_negative},
      {{"motor_inductance", "H", &P::motor_inductance, false}, Bound::non_negative},
      // The actuator (docs/actuator.md). A gear ratio divides nothing but scales the motor's
      // torque and speed: > 0 (a reversing gear is a wiring sign, not a ratio).
      {{"gear_ratio", "", &P::gear_ratio, false}, Bound::positive},
      {{"gear_efficiency", "", &P::gear_efficiency, false}, Bound::unit_interval},
      {{"motor_current_limit", "A", &P::motor_current_limit, false}, Bound::non_negative},
      {{"motor_voltage_dead_band", "V", &P::motor_voltage_dead_band, false}, Bound::non_negative},
      {{"motor_coulomb_friction", "N m", &P::motor_coulomb_friction, false}, Bound::non_negative},
      {{"motor_viscous_friction", "N m s/rad", &P::motor_viscous_friction, false},
       Bound::non_negative},
      {{"bearing_coulomb_friction", "N m", &P::bearing_coulomb_friction, false},
       Bound::non_negative},
      {{"bearing_viscous_friction", "N m s/rad", &P::bearing_viscous_friction, false},
       Bound::non_negative},
      // Divides the rate inside tanh: > 0.
      {{"gear_backlash", "rad", &P::gear_backlash, false}, Bound::non_negative},
      {{"friction_smoothing_speed", "rad/s", &P::friction_smoothing_speed, false},
       Bound::positive},
  };
  return specs;
}

const FieldSpec* find_spec(const std::string& key) {
  for (const FieldSpec& spec : field_specs())
    if (key == spec.field.key) return &spec;
  return nullptr;
}

std::string unit_of(const std::string& key) {
  const FieldSpec* spec = find_spec(key);
  return spec != nullptr ? spec->field.unit : "";
}

/// True for the spellings of NaN and infinity that YAML or strtod would accept, so they get
/// a precise "must be finite" rather than "not a number".
bool names_non_finite(const std::string& text) {
  std::string t = lowercase(text);
  if (!t.empty() && (t[0] == '+' || t[0] == '-')) t.erase(0, 1);
  return t == "nan" || t == ".nan" || t == "inf" || t == ".inf" || t == "infinity";
}

/// Length of the longest prefix of `text` that is a plain decimal (0 if none), in one pass:
/// trying every prefix would be quadratic in the length of a (possibly huge) value.
/// Plain decimal: [+-] (digits [. digits] | . digits) [(e|E) [+-] digits].
std::size_t plain_decimal_prefix(const std::string& text) {
  const auto digit = [&](std::size_t k) {
    return k < text.size() && std::isdigit(static_cast<unsigned char>(text[k]));
  };
  std::size_t i = 0;
  if (i < text.size() && (text[i] == '+' || text[i] == '-')) ++i;
  std::size_t mantissa = 0;
  while (digit(i)) ++i, ++mantissa;
  if (i < text.size() && text[i] == '.') {
    std::size_t j = i + 1, fraction = 0;
    while (digit(j)) ++j, ++fraction;
    if (mantissa + fraction > 0) i = j, mantissa += fraction;
  }
  if (mantissa == 0) return 0;
  if (i < text.size() && (text[i] == 'e' || text[i] == 'E')) {
    std::size_t j = i + 1;
    if (j < text.size() && (text[j] == '+' || text[j] == '-')) ++j;
    const std::size_t first = j;
    while (digit(j)) ++j;
    if (j > first) i = j;
  }
  return i;
}

/// The whole text is a plain decimal. strtod alone would also take hex ("0x10"), leading
/// blanks and "infinity"; this keeps the file format boring.
bool is_plain_decimal(const std::string& text) {
  const std::size_t n = plain_decimal_prefix(text);
  return n > 0 && n == text.size();
}

/// " (no unit: kg is implied)" when `text` looks like a number followed by a unit word
/// ("12kg", "1.2 kg"), since users then mean well but the file's units are fixed.
std::string unit_hint(const std::string& text, const std::string& key) {
  const std::size_t prefix = plain_decimal_prefix(text);
  std::size_t rest = prefix;
  while (rest < text.size() && text[rest] == ' ') ++rest;
  if (prefix == 0 || rest == text.size()) return "";
  const char c = text[rest];
  // "0x10" and "1e" are malformed numbers, not units.
  if (!std::isalpha(static_cast<unsigned char>(c)) ||
      std::string("xXeE").find(c) != std::string::npos)
    return "";
  const std::string unit = unit_of(key);
  return unit.empty() ? "" : " (no unit: " + unit + " is implied)";
}

/// `text` is the value as the user wrote it, so the message quotes their spelling ("-0.0",
/// "-1e-5"); values built in code pass nullptr and are shown in shortest form.
void check_field(const FieldSpec& spec, double value, const std::string& source,
                 const std::string* text = nullptr) {
  const std::string key = spec.field.key;
  const std::string shown = text != nullptr ? shorten_for_message(*text) : format_number(value);
  const std::string unit = *spec.field.unit ? std::string(" (") + spec.field.unit + ")" : "";
  if (!std::isfinite(value)) throw input_error(source, key, shown, "must be finite");
  if (spec.bound == Bound::positive && !(value > 0))
    throw input_error(source, key, shown, "must be > 0" + unit);
  if (spec.bound == Bound::non_negative && value < 0)
    throw input_error(source, key, shown, "must be >= 0" + unit);
  if (spec.bound == Bound::unit_interval && !(value > 0 && value <= 1))
    throw input_error(source, key, shown, "must be in (0, 1]");
}

/// Principal inertias of any rigid body satisfy I_a <= I_b + I_c. The tiny relative slack
/// lets exact boundary cases (a thin plate) survive rounding of the decimal input.
void check_inertia_triangle(const RobotParams& p, const std::string& source) {
  struct Axis {
    const char* key;
    double value;
  };
  const Axis axes[3] = {{"chassis_roll_inertia", p.chassis_roll_inertia},
                        {"chassis_pitch_inertia", p.chassis_pitch_inertia},
                        {"chassis_yaw_inertia", p.chassis_yaw_inertia}};
  const double slack = 1e-12 * (axes[0].value + axes[1].value + axes[2].value);
  for (int i = 0; i < 3; ++i) {
    const Axis& a = axes[i];
    const Axis& b = axes[(i + 1) % 3];
    const Axis& c = axes[(i + 2) % 3];
    if (a.value <= b.value + c.value + slack) continue;
    throw input_error(source, a.key, format_number(a.value),
                      std::string("chassis principal inertias violate the triangle inequality: ") +
                          a.key + " " + format_number(a.value) + " > " + b.key + " " +
                          format_number(b.value) + " + " + c.key + " " + format_number(c.value) +
                          " (kg m^2)");
  }
}

// ------------------------------------------------------------------ --set overrides

std::string trim(const std::string& text) {
  const auto blank = [](char c) { return std::isspace(static_cast<unsigned char>(c)) != 0; };
  const auto first = std::find_if_not(text.begin(), text.end(), blank);
  const auto last = std::find_if_not(text.rbegin(), text.rend(), blank).base();
  return first < last ? std::string(first, last) : std::string();
}

/// Applies one "key=value"; per-argument errors name the flag with the whole argument as the
/// source, so the user sees which of several --set flags is wrong.
void apply_one_override(RobotParams& params, const std::string& arg, const std::string& source) {
  const std::string where = source + " " + (arg.empty() ? "<empty>" : arg);
  const std::size_t eq = arg.find('=');
  if (eq == std::string::npos)
    throw InputError(where + ": expected key=value, e.g. chassis_mass=1.13");
  const std::string key = trim(arg.substr(0, eq));
  const std::string value = trim(arg.substr(eq + 1));
  if (key.empty()) throw InputError(where + ": empty key before '='; expected key=value");
  const FieldSpec* spec = find_spec(key);
  if (spec == nullptr) throw input_error(where, key, value, unknown_robot_param_problem(key));
  const double number = parse_number(value, where, key);
  check_field(*spec, number, where, &value);
  params.*(spec->field.member) = number;
}

}  // namespace

const std::vector<ParamField>& robot_param_fields() {
  static const std::vector<ParamField> fields = [] {
    std::vector<ParamField> out;
    for (const FieldSpec& spec : field_specs()) out.push_back(spec.field);
    return out;
  }();
  return fields;
}

const ParamField* find_robot_param(const std::string& key) {
  const FieldSpec* spec = find_spec(key);
  return spec != nullptr ? &spec->field : nullptr;
}

std::string unknown_robot_param_problem(const std::string& key) {
  static const std::vector<std::string> keys = [] {
    std::vector<std::string> out;
    for (const FieldSpec& spec : field_specs()) out.emplace_back(spec.field.key);
    return out;
  }();
  return unknown_key_problem(key, keys, kRobotKeyRule);
}

void check_robot_param(const ParamField& field, double value, const std::string& source,
                       const std::string& text) {
  check_field(*find_spec(field.key), value, source, &text);
}

RobotParams paper_robot_params() {
  // The member initializers of RobotParams are the paper's values (see the header).
  return RobotParams{};
}

void validate_robot_params(const RobotParams& params, const std::string& source) {
  for (const FieldSpec& spec : field_specs())
    check_field(spec, params.*(spec.field.member), source);
  check_inertia_triangle(params, source);
}

double parse_number(const std::string& text, const std::string& source, const std::string& key) {
  if (names_non_finite(text)) throw input_error(source, key, text, "must be finite");
  if (!is_plain_decimal(text))
    throw input_error(source, key, shorten_for_message(text),
                      "must be a plain decimal number" + unit_hint(text, key));
  errno = 0;
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  // The grammar check already passed, so a short parse can only mean a non-"C" locale.
  if (end != text.c_str() + text.size())
    throw input_error(source, key, shorten_for_message(text),
                      "must be a plain decimal number" + unit_hint(text, key));
  // Overflow gives ERANGE with +-HUGE_VAL; underflow gives ERANGE with a tiny finite value,
  // which is accepted (it is the nearest double).
  if (errno == ERANGE && std::isinf(value))
    throw input_error(source, key, shorten_for_message(text), "must be finite (outside the range of double)");
  return value;
}

RobotParams apply_param_overrides(RobotParams params, const std::vector<std::string>& overrides,
                                  const std::string& source) {
  for (const std::string& arg : overrides) apply_one_override(params, arg, source);
  // Cross-field rules (the inertia triangle) can only be judged once all overrides are in.
  validate_robot_params(params, source);
  return params;
}

}  // namespace twip
