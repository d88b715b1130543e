#include "twip/experiment/controller_spec.hpp"

#include <cmath>
#include <memory>
#include <set>
#include <vector>

#include <nlohmann/json.hpp>

#include "controller_kinds/kind.hpp"
#include "twip/errors.hpp"
#include "twip/format.hpp"
#include "twip/input_file.hpp"

namespace twip {
namespace {

const ControllerKind& kind_of(const ControllerSpec& spec, const std::string& source) {
  const ControllerKind* kind = find_controller_kind(spec.type);
  if (!kind) unknown_controller_kind(spec, source);
  return *kind;
}

/// At most 60 characters of `v` for a message. json::dump() recurses once per nesting level,
/// so dumping a deeply nested file (`[[[[...`, some 10^5 levels) overflows the stack; this
/// shows two levels and elides deeper ones as [...] / {...}.
std::string excerpt(const nlohmann::json& v, int depth = 0) {
  constexpr std::size_t kMax = 60;
  if (!v.is_structured()) return v.dump().substr(0, kMax);
  if (depth >= 2) return v.is_array() ? "[...]" : "{...}";
  std::string s = v.is_array() ? "[" : "{";
  for (auto it = v.begin(); it != v.end() && s.size() < kMax; ++it) {
    if (it != v.begin()) s += ",";
    if (v.is_object()) s += nlohmann::json(it.key()).dump() + ":";
    s += excerpt(*it, depth + 1);
  }
  s += v.is_array() ? "]" : "}";
  return s.substr(0, kMax);
}

}  // namespace

ControllerSpec::ControllerSpec(const ControllerSpec& other)
    : label(other.label),
      type(other.type),
      design_model(other.design_model),
      options(other.options),
      key_path(other.key_path),
      kind_options_(other.kind_options_ ? other.kind_options_->clone() : nullptr),
      kind_options_type_(other.kind_options_type_) {}

ControllerSpec& ControllerSpec::operator=(const ControllerSpec& other) {
  if (this != &other) *this = ControllerSpec(other);
  return *this;
}

const ControllerKindOptions& ControllerSpec::kind_options() const {
  if (kind_options_ && kind_options_type_ == type) return *kind_options_;
  return *kind_of(*this, "controller").defaults;
}

ControllerKindOptions& ControllerSpec::kind_options() {
  if (!kind_options_ || kind_options_type_ != type) {
    kind_options_ = kind_of(*this, "controller").defaults->clone();
    kind_options_type_ = type;
  }
  return *kind_options_;
}

GainMatrix design_gain(const ControllerSpec& spec, const LinearModel& design,
                       const std::string& source) {
  const ControllerKind& kind = kind_of(spec, source);
  try {
    return kind.design_gain(spec, design, source);
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw input_error(source, key_of(spec, "type"), spec.type,
                      "design of " + spec.label + " failed: " + e.what());
  }
}

std::unique_ptr<Controller> build_controller(const ControllerSpec& spec, const LinearModel& design,
                                             const std::string& source) {
  return build_controller_with_gain(spec, design_gain(spec, design, source), design, source);
}

void validate_controller_options(const ControllerSpec& spec, const std::string& source) {
  const ControllerOptions& o = spec.options;
  if (!(o.saturation_V >= 0.0) || !std::isfinite(o.saturation_V))
    throw input_error(source, key_of(spec, "saturation"), format_number(o.saturation_V), "must be >= 0 V");
  if (!(o.sample_period_s >= 0.0) || !std::isfinite(o.sample_period_s))
    throw input_error(source, key_of(spec, "control_dt"), format_number(o.sample_period_s),
                      "must be >= 0 s (0 = continuous)");
  const ControllerKind& kind = kind_of(spec, source);
  if (kind.validate) kind.validate(spec, source);
}

std::unique_ptr<Controller> build_controller_with_gain(const ControllerSpec& spec,
                                                       const GainMatrix& K,
                                                       const LinearModel& design,
                                                       const std::string& source) {
  validate_controller_options(spec, source);
  return kind_of(spec, source).build(spec, K, design, source);
}

/// A gain file is one line of JSON; a bigger file is the wrong file (or /dev/zero).
constexpr InputFileKind kGainFile{"gain file", std::size_t{1} << 16,
                                  "a gain file is {\"K\": [[6 numbers], [6 numbers]]}"};

GainMatrix read_gain_file(const std::string& path) {
  const std::string content = read_input_file(path, kGainFile);
  // The parser callback sees every key: a key given twice in one object would otherwise be
  // resolved silently (the last one wins).
  std::vector<std::set<std::string>> open_objects;
  std::string duplicate;
  const nlohmann::json::parser_callback_t check_keys =
      [&](int, nlohmann::json::parse_event_t event, nlohmann::json& parsed) {
        using Event = nlohmann::json::parse_event_t;
        if (event == Event::object_start) open_objects.emplace_back();
        if (event == Event::object_end && !open_objects.empty()) open_objects.pop_back();
        if (event == Event::key && !open_objects.empty() &&
            !open_objects.back().insert(parsed.get<std::string>()).second && duplicate.empty())
          duplicate = parsed.get<std::string>();
        return true;
      };
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(content, check_keys);  // whole text: trailing garbage is an error
  } catch (const std::exception& e) {
    std::string start = content.substr(0, content.find('\n'));
    if (start.size() > 40) start = start.substr(0, 37) + "...";
    for (char& c : start)
      if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7f) c = '?';
    throw input_error(path, "json", content.empty() ? "<empty file>" : start,
                      std::string("malformed JSON: ") + e.what());
  }
  if (!duplicate.empty())
    throw input_error(path, duplicate, "<given twice>", "duplicated key; give each key once");
  if (!j.is_object() || !j.contains("K"))
    throw input_error(path, "K", excerpt(j), "expected an object with key K");
  for (const auto& item : j.items())
    if (item.key() != "K")
      throw input_error(path, item.key(), excerpt(item.value()),
                        "unknown key; a gain file holds only K");
  const nlohmann::json& k = j["K"];
  if (!k.is_array() || k.size() != 2)
    throw input_error(path, "K", excerpt(k), "expected 2 rows of 6 numbers");
  GainMatrix K;
  for (int i = 0; i < 2; ++i) {
    if (!k[i].is_array() || k[i].size() != 6)
      throw input_error(path, "K[" + std::to_string(i) + "]", excerpt(k[i]),
                        "expected 6 numbers");
    for (int c = 0; c < 6; ++c) {
      const nlohmann::json& v = k[i][c];
      const std::string key = "K[" + std::to_string(i) + "][" + std::to_string(c) + "]";
      if (!v.is_number()) throw input_error(path, key, excerpt(v), "not a number");
      K(i, c) = v.get<double>();
      if (!std::isfinite(K(i, c))) throw input_error(path, key, excerpt(v), "not finite");
    }
  }
  return K;
}

}  // namespace twip
