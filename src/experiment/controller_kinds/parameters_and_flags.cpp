// What sweeps (controller.<name>) and the command line (--controller ...) reach of a kind.
#include <optional>

#include "kind.hpp"
#include "twip/errors.hpp"
#include "twip/format.hpp"

namespace twip {

double* indexed_option(const std::string& name,
                       const std::vector<std::pair<std::string, std::vector<double>*>>& lists) {
  for (const auto& [list, values] : lists) {
    const std::string prefix = list + "[";
    if (name.size() < prefix.size() + 2 || name.rfind(prefix, 0) != 0 || name.back() != ']')
      continue;
    const std::string digits = name.substr(prefix.size(), name.size() - prefix.size() - 1);
    if (digits.empty() || digits.size() > 6 || digits.find_first_not_of("0123456789") != std::string::npos)
      return nullptr;
    const size_t index = std::stoul(digits);
    return index < values->size() ? &(*values)[index] : nullptr;
  }
  return nullptr;
}

bool same_design_options(const ControllerSpec& a, const ControllerSpec& b) {
  if (a.type != b.type) return false;
  const ControllerKind* kind = find_controller_kind(a.type);
  if (!kind) return true;
  nlohmann::json ja, jb;
  kind->write(a.kind_options(), ja);
  kind->write(b.kind_options(), jb);
  return ja == jb;
}

namespace {

/// design_point.v|heading_rate|slope of the spec (an unset key starts from 0), scratch when the
/// spec has no design point, nullptr for another name.
double* design_point_parameter(ControllerSpec& spec, const std::string& name, double& scratch) {
  const std::string prefix = "design_point.";
  if (name.rfind(prefix, 0) != 0) return nullptr;
  const std::string key = name.substr(prefix.size());
  if (key != "v" && key != "heading_rate" && key != "slope") return nullptr;
  if (!spec.design_point) return &(scratch = 0.0);
  DesignPoint& p = *spec.design_point;
  std::optional<double>& slot = key == "v"              ? p.v_mps
                                : key == "heading_rate" ? p.heading_rate_radps
                                                        : p.slope_rad;
  if (!slot) slot = 0.0;
  return &*slot;
}

}  // namespace

double* controller_parameter(ControllerSpec& spec, const std::string& name, double& scratch) {
  if (name == "control_dt") return &spec.options.sample_period_s;
  if (name == "saturation") return &spec.options.saturation_V;
  if (name.rfind("design_point.", 0) == 0) return design_point_parameter(spec, name, scratch);
  const ControllerKind* own = find_controller_kind(spec.type);
  if (own && own->parameter)
    if (double* slot = own->parameter(spec.kind_options(), name)) return slot;
  for (const ControllerKind& kind : controller_kinds()) {
    if (!kind.parameter) continue;
    // Another kind's parameter: its default, changing nothing on this spec.
    const std::unique_ptr<ControllerKindOptions> defaults = kind.defaults->clone();
    if (const double* slot = kind.parameter(*defaults, name)) {
      scratch = *slot;
      return &scratch;
    }
  }
  return nullptr;
}

void validate_controller_parameter(const ControllerSpec& spec, const std::string& name,
                                   double value, const std::string& source) {
  for (const ControllerKind& kind : controller_kinds()) {
    if (!kind.parameter || !kind.validate) continue;
    ControllerSpec as_kind = spec;
    as_kind.type = kind.name;
    if (double* slot = kind.parameter(as_kind.kind_options(), name)) {
      *slot = value;
      kind.validate(as_kind, source);
    }
  }
}

std::vector<std::string> controller_kind_flags() {
  std::vector<std::string> flags;
  for (const ControllerKind& kind : controller_kinds())
    flags.insert(flags.end(), kind.flags.begin(), kind.flags.end());
  return flags;
}

namespace {

/// The kind `--controller text` names and the text after "name:" (gains:FILE); nullptr if none.
std::pair<const ControllerKind*, std::string> kind_of_flag(const std::string& text) {
  for (const ControllerKind& kind : controller_kinds()) {
    if (text == kind.name) return {&kind, ""};
    const bool takes_argument = kind.flag_form.find(':') != std::string::npos;
    if (takes_argument && text.rfind(kind.name + ":", 0) == 0)
      return {&kind, text.substr(kind.name.size() + 1)};
  }
  return {nullptr, ""};
}

}  // namespace

ControllerSpec controller_from_command_line(const std::string& text, const CommandLineFlags& flags) {
  const auto [kind, argument] = kind_of_flag(text);
  ControllerSpec spec;
  spec.label = text;
  const double default_dt = kind && kind->default_control_dt ? kind->default_control_dt(flags) : 0.0;
  spec.options.sample_period_s = flags.non_negative("--control-dt", default_dt);
  spec.options.saturation_V = flags.non_negative("--saturation", 0.0);
  // Every kind's flag is checked whichever kind runs (a bad value is a bad command line).
  for (const std::string& flag : controller_kind_flags()) flags.non_negative(flag, 0.0);
  if (!kind)
    throw input_error("--controller", "controller", shorten_for_message(text),
                      "unknown controller; expected " + one_of(controller_kind_flag_forms()));
  spec.type = kind->name;
  if (kind->read_flags) kind->read_flags(argument, flags, spec);
  return spec;
}

}  // namespace twip
