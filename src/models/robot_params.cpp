/// @file Robot parameter files: parsing, overrides and the single validation gate.
#include "twip/models/robot_params.hpp"

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include "twip/errors.hpp"
#include "twip/format.hpp"
#include "twip/input_file.hpp"

namespace twip {
namespace {

/// The lower bound a field must respect. Masses, lengths and the resistance divide or scale
/// the dynamics and must be strictly positive; inertias, motor constants, inductance and
/// gravity may legitimately be zero (a point mass, an unpowered motor, zero g).
enum class Bound { positive, non_negative };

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
      {{"motor_inductance", "H", &P::motor_inductance, false}, Bound::non_negative},
  };
  return specs;
}

const FieldSpec* find_spec(const std::string& key) {
  for (const FieldSpec& spec : field_specs())
    if (key == spec.field.key) return &spec;
  return nullptr;
}

std::string lowercase(std::string text) {
  for (char& c : text) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return text;
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t substitute = diagonal + (a[i - 1] == b[j - 1] ? 0 : 1);
      diagonal = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, substitute});
    }
  }
  return row[b.size()];
}

/// "unknown key; did you mean X?" when some key is close (case-insensitive edit distance of at
/// most a third of its length, at least 2); otherwise the full list, since a far-off guess
/// would mislead.
std::string unknown_key_problem(const std::string& key) {
  const std::string wanted = lowercase(key);
  const FieldSpec* best = nullptr;
  std::size_t best_distance = 0;
  for (const FieldSpec& spec : field_specs()) {
    const std::size_t d = edit_distance(wanted, spec.field.key);
    if (best == nullptr || d < best_distance) {
      best = &spec;
      best_distance = d;
    }
  }
  const std::size_t limit = std::max<std::size_t>(2, std::strlen(best->field.key) / 3);
  if (best_distance <= limit)
    return std::string("unknown key; did you mean ") + best->field.key + "?";
  std::string known;
  for (const FieldSpec& spec : field_specs())
    known += (known.empty() ? "" : ", ") + std::string(spec.field.key);
  return "unknown key; known keys: " + known;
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
  const std::string unit = std::string(" (") + spec.field.unit + ")";
  if (!std::isfinite(value)) throw input_error(source, key, shown, "must be finite");
  if (spec.bound == Bound::positive && !(value > 0))
    throw input_error(source, key, shown, "must be > 0" + unit);
  if (spec.bound == Bound::non_negative && value < 0)
    throw input_error(source, key, shown, "must be >= 0" + unit);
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

// ------------------------------------------------------------------ YAML file reading

/// A model file is a dozen lines; anything beyond this is the wrong file (or /dev/zero).
constexpr InputFileKind kModelFile{"model file", std::size_t{1} << 20,
                                   "a model file is a few `key: value` lines"};

/// Counts the documents of a YAML stream through the parser's events only. yaml-cpp 0.7's
/// LoadAll never returns on a ',' where a document should start (the file ",", or "- 1\n,"):
/// its parser yields an empty document without consuming the token, forever, allocating a node
/// each time (found by fuzzing). Here a document that starts where the previous one started is
/// reported as `stuck_at`.
class DocumentCounter final : public YAML::EventHandler {
 public:
  void OnDocumentStart(const YAML::Mark& mark) override {
    if (count > 0 && mark.pos == last_start.pos) stuck = true;
    last_start = mark;
    ++count;
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& /*mark*/, YAML::anchor_t /*anchor*/) override {}
  void OnAlias(const YAML::Mark& /*mark*/, YAML::anchor_t /*anchor*/) override {}
  void OnScalar(const YAML::Mark& /*mark*/, const std::string& /*tag*/, YAML::anchor_t /*anchor*/,
                const std::string& /*value*/) override {}
  void OnSequenceStart(const YAML::Mark& /*mark*/, const std::string& /*tag*/,
                       YAML::anchor_t /*anchor*/, YAML::EmitterStyle::value /*style*/) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark& /*mark*/, const std::string& /*tag*/,
                  YAML::anchor_t /*anchor*/, YAML::EmitterStyle::value /*style*/) override {}
  void OnMapEnd() override {}

  std::size_t count = 0;
  bool stuck = false;
  YAML::Mark last_start = YAML::Mark::null_mark();
};

std::string malformed(const std::string& path, const YAML::Mark& mark, const std::string& why) {
  return path + ": malformed YAML at line " + std::to_string(mark.line + 1) + ", column " +
         std::to_string(mark.column + 1) + ": " + why;
}

YAML::Node parse_single_mapping(const std::string& text, const std::string& path) {
  const std::string expected =
      "; expected one mapping of `key: value` lines, e.g. `chassis_mass: 1.13`";
  YAML::Node root;
  try {
    std::istringstream stream(text);
    YAML::Parser parser(stream);
    DocumentCounter counter;
    while (parser.HandleNextDocument(counter)) {
      if (counter.stuck) throw InputError(malformed(path, counter.last_start, "unexpected ','"));
    }
    if (counter.count == 0) throw InputError(path + ": file is empty" + expected);
    if (counter.count > 1)
      throw InputError(path + ": file holds " + std::to_string(counter.count) +
                       " YAML documents" + expected);
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(malformed(path, e.mark, e.msg));
  }
  if (root.IsMap()) return root;
  if (root.IsSequence()) throw InputError(path + ": top level is a list" + expected);
  if (root.IsScalar())
    throw InputError(path + ": top level is the scalar '" + shorten_for_message(root.Scalar()) + "'" + expected);
  throw InputError(path + ": top level is empty" + expected);
}

/// The value as the user wrote it, for messages: quotes kept, lists and maps in flow style.
std::string describe_node(const YAML::Node& node) {
  if (node.IsNull()) return "";
  if (node.IsScalar()) {
    const std::string& tag = node.Tag();
    const std::string core = "tag:yaml.org,2002:";
    if (tag == "?") return shorten_for_message(node.Scalar());
    if (tag == "!") return "\"" + shorten_for_message(node.Scalar()) + "\"";
    const std::string shown_tag =
        tag.compare(0, core.size(), core) == 0 ? "!!" + tag.substr(core.size()) : tag;
    return shown_tag + " " + shorten_for_message(node.Scalar());
  }
  YAML::Emitter out;
  out << YAML::Flow << node;
  return shorten_for_message(out.c_str());
}

double parse_value_node(const YAML::Node& node, const std::string& path, const std::string& key) {
  if (!node.IsScalar()) {
    const char* kind = node.IsSequence() ? "a list" : node.IsMap() ? "a mapping" : "empty";
    throw input_error(path, key, describe_node(node), std::string("must be a number, not ") + kind);
  }
  // Tag "!" marks a quoted scalar: YAML says that is a string, whatever it looks like.
  if (node.Tag() != "?")
    throw input_error(path, key, describe_node(node),
                      "must be a plain number (quoted or tagged values are strings)");
  return parse_number(node.Scalar(), path, key);
}

std::string key_text(const YAML::Node& key) {
  return key.IsScalar() ? shorten_for_message(key.Scalar()) : describe_node(key);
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
  if (spec == nullptr) throw input_error(where, key, value, unknown_key_problem(key));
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

RobotParams load_robot_params(const std::string& path) {
  const YAML::Node root = parse_single_mapping(read_input_file(path, kModelFile), path);
  const std::vector<FieldSpec>& specs = field_specs();
  std::vector<int> seen_on_line(specs.size(), 0);  // 1-based; 0 = not seen
  RobotParams params;                              // optional keys keep their defaults
  for (auto it = root.begin(); it != root.end(); ++it) {
    const std::string key = key_text(it->first);
    const FieldSpec* spec = it->first.IsScalar() ? find_spec(key) : nullptr;
    if (spec == nullptr)
      throw input_error(path, key, describe_node(it->second), unknown_key_problem(key));
    const std::size_t index = static_cast<std::size_t>(spec - specs.data());
    const int line = it->first.Mark().line + 1;
    if (seen_on_line[index] != 0)
      throw input_error(path, key, describe_node(it->second),
                        "duplicated key (lines " + std::to_string(seen_on_line[index]) + " and " +
                            std::to_string(line) + ")");
    seen_on_line[index] = line;
    const double value = parse_value_node(it->second, path, key);
    check_field(*spec, value, path, &it->second.Scalar());
    params.*(spec->field.member) = value;
  }
  for (std::size_t i = 0; i < specs.size(); ++i)
    if (specs[i].field.required && seen_on_line[i] == 0)
      throw input_error(path, specs[i].field.key, "<missing>",
                        std::string("required key is missing (") + specs[i].field.unit + ")");
  validate_robot_params(params, path);
  return params;
}

RobotParams apply_param_overrides(RobotParams params, const std::vector<std::string>& overrides,
                                  const std::string& source) {
  for (const std::string& arg : overrides) apply_one_override(params, arg, source);
  // Cross-field rules (the inertia triangle) can only be judged once all overrides are in.
  validate_robot_params(params, source);
  return params;
}

}  // namespace twip
