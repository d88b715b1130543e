// What sweeps (controller.<name>) and the command line (--controller KIND and a flag per key)
// reach of a kind.
#include <algorithm>
#include <map>
#include <optional>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

#include "../file/experiment_schema.hpp"
#include "kind.hpp"
#include "twip/errors.hpp"
#include "twip/format.hpp"
#include "twip/io/input_keys.hpp"

namespace twip {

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

/// design_point.v|heading_rate|slope (units from its key's declaration, in that order): the
/// spec's (an unset key starts from 0), scratch when the spec has no design point.
std::optional<ControllerParameter> design_point_parameter(const std::string& key) {
  using Member = std::optional<double> DesignPoint::*;
  const std::pair<const char*, Member> members[] = {{"v", &DesignPoint::v_mps},
                                                    {"heading_rate", &DesignPoint::heading_rate_radps},
                                                    {"slope", &DesignPoint::slope_rad}};
  const char* units[] = {"m/s", "rad/s", "rad"};
  for (int i = 0; i < 3; ++i) {
    if (key != members[i].first) continue;
    const Member member = members[i].second;
    return ControllerParameter{[member](ControllerSpec& spec, double& scratch) -> double* {
                                 if (!spec.design_point) return &(scratch = 0.0);
                                 std::optional<double>& slot = (*spec.design_point).*member;
                                 if (!slot) slot = 0.0;
                                 return &*slot;
                               },
                               units[i], true};
  }
  return std::nullopt;
}

/// A kind's parameter on every spec: the spec's own when its kind declares it, else scratch
/// holding the first declaring kind's default (changing nothing there, as it never did).
std::optional<ControllerParameter> kind_parameter(const std::string& name) {
  std::map<std::string, KindParameter> by_kind;
  std::optional<double> fallback;
  std::string unit;
  for (const ControllerKind& kind : controller_kinds()) {
    std::optional<KindParameter> p = kind.parameter ? kind.parameter(name) : std::nullopt;
    if (!p) continue;
    if (!fallback) {
      const std::unique_ptr<ControllerKindOptions> defaults = kind.defaults->clone();
      fallback = *p->locate(*defaults);
      unit = p->unit;
    }
    by_kind.emplace(kind.name, std::move(*p));
  }
  if (!fallback) return std::nullopt;
  return ControllerParameter{[by_kind, value = *fallback](ControllerSpec& spec, double& scratch) {
                               const auto own = by_kind.find(spec.type);
                               return own != by_kind.end() ? own->second.locate(spec.kind_options())
                                                           : &(scratch = value);
                             },
                             unit, true};
}

}  // namespace

std::optional<ControllerParameter> resolve_controller_parameter(const std::string& name) {
  const std::string prefix = "design_point.";
  if (name.rfind(prefix, 0) == 0) return design_point_parameter(name.substr(prefix.size()));
  if (const auto shared = schema::resolve_parameter(experiment_schema::controller_keys(), name))
    return ControllerParameter{[locate = shared->locate](ControllerSpec& spec, double&) {
                                 return locate(spec);
                               },
                               shared->unit, false};
  return kind_parameter(name);
}

void validate_controller_parameter(const ControllerSpec& spec, const std::string& name,
                                   double value, const std::string& source) {
  for (const ControllerKind& kind : controller_kinds()) {
    if (!kind.parameter || !kind.validate) continue;
    const std::optional<KindParameter> p = kind.parameter(name);
    if (!p) continue;
    ControllerSpec as_kind = spec;
    as_kind.type = kind.name;
    *p->locate(as_kind.kind_options()) = value;
    kind.validate(as_kind, source);
  }
}

namespace {

/// The controller keys every kind takes that the command line gives as flags (the rest:
/// --controller is name and type, --about the design point; reference and redesign are the
/// experiment file's).
constexpr const char* kSharedFlagKeys[] = {"design_model", "control_dt", "saturation"};

std::vector<ControllerKeyFlag> make_controller_key_flags() {
  std::vector<ControllerKeyFlag> flags;
  for (const char* key : kSharedFlagKeys) flags.push_back({as_flag(key), key, {}});
  for (const ControllerKind& kind : controller_kinds())
    for (const std::string& key : kind.keys) {
      if (key == kind.argument_key) continue;  // given as --controller name:ARGUMENT
      auto same = std::find_if(flags.begin(), flags.end(),
                               [&](const ControllerKeyFlag& f) { return f.key == key; });
      if (same == flags.end()) same = flags.insert(flags.end(), {as_flag(key), key, {}});
      same->kinds.push_back(kind.name);
    }
  return flags;
}

/// The kind `--controller text` names and the text after "name:" (gains:FILE); nullptr if none.
std::pair<const ControllerKind*, std::string> kind_of_flag(const std::string& text) {
  for (const ControllerKind& kind : controller_kinds()) {
    if (text == kind.name) return {&kind, ""};
    if (!kind.argument_key.empty() && text.rfind(kind.name + ":", 0) == 0)
      return {&kind, text.substr(kind.name.size() + 1)};
  }
  return {nullptr, ""};
}

/// The flags given, as the mapping of their keys an experiment file's controller entry would
/// hold; a flag of another kind is refused (it would do nothing).
YAML::Node keys_of_flags(const ControllerKind& kind, const std::string& argument,
                         const std::map<std::string, std::string>& given) {
  YAML::Node keys(YAML::NodeType::Map);
  for (const auto& entry : given) {
    const std::string &flag = entry.first, &text = entry.second;  // named: lambdas capture them
    const auto& all = controller_key_flags();
    const auto it = std::find_if(all.begin(), all.end(),
                                 [&](const ControllerKeyFlag& f) { return f.flag == flag; });
    if (it == all.end()) throw std::invalid_argument("not a controller key flag: " + flag);
    if (!it->kinds.empty() && std::find(it->kinds.begin(), it->kinds.end(), kind.name) == it->kinds.end())
      throw input_error("command line", flag, shorten_for_message(text),
                        "applies to --controller " + one_of(it->kinds) + ", not " + kind.name);
    keys[it->key] = command_line_value(text, "command line", flag);
  }
  if (!kind.argument_key.empty() && !argument.empty()) {
    YAML::Node value(argument);
    value.SetTag("?");  // text as given: read as a plain scalar
    keys[kind.argument_key] = value;
  }
  return keys;
}

}  // namespace

const std::vector<ControllerKeyFlag>& controller_key_flags() {
  static const std::vector<ControllerKeyFlag> flags = make_controller_key_flags();
  return flags;
}

std::string controller_flags_help() {
  constexpr size_t kWidth = 96;  // the help's line width
  std::string help;
  for (const ControllerKind& kind : controller_kinds()) {
    std::string line = "  " + kind.flag_form + ":";
    bool any = false;
    for (const std::string& key : kind.keys) {
      if (key == kind.argument_key) continue;
      std::string flag = as_flag(key);
      const auto choices = kind.choices.find(key);
      if (choices != kind.choices.end()) {
        std::string names;
        for (const std::string& name : choices->second) names += (names.empty() ? "" : "|") + name;
        flag += " " + names;
      }
      if (line.size() + 1 + flag.size() > kWidth) help += line + "\n", line = "     ";
      line += " " + flag;
      any = true;
    }
    help += line + (any ? "" : " (no key flags)") + "\n";
  }
  return help;
}

namespace {

/// Refuses a key given twice in a mapping of the value ({pitch: 0.1, pitch: 0.2}): yaml-cpp
/// keeps both and a lookup silently finds the first (the file's reader refuses it the same way).
void refuse_duplicate_keys(const YAML::Node& node, const std::string& source,
                           const std::string& key, const std::string& text) {
  if (node.IsSequence())
    for (const YAML::Node& item : node) refuse_duplicate_keys(item, source, key, text);
  if (!node.IsMap()) return;
  SeenKeys seen;
  for (const auto& entry : node) {
    const std::string name = entry.first.IsScalar() ? entry.first.Scalar() : yaml::flow_text(entry.first);
    if (seen.add(name))
      throw input_error(source, key, shorten_for_message(text), "key " + name + " given twice");
    refuse_duplicate_keys(entry.second, source, key, text);
  }
}

}  // namespace

YAML::Node command_line_value(const std::string& text, const std::string& source,
                              const std::string& key) {
  if (text.empty()) {  // an empty plain scalar, so messages show <empty> (YAML reads null)
    YAML::Node empty(std::string{});
    empty.SetTag("?");
    return empty;
  }
  // A list may drop its brackets on the command line: --Q 400,4,100,1,100,1.
  const bool bare_list = text.find(',') != std::string::npos &&
                         std::string("[{\"'").find(text.front()) == std::string::npos;
  const std::string yaml = bare_list ? "[" + text + "]" : text;
  std::size_t documents = 0;
  YAML::Node node;
  try {
    documents = yaml::count_documents(yaml, source);  // before Load: it guards a parser loop
    node = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    throw input_error(source, key, shorten_for_message(text),
                      "not a YAML value (" + shorten_for_message(e.msg) + ")");
  } catch (const InputError&) {
    throw input_error(source, key, shorten_for_message(text), "not a YAML value");
  }
  if (documents > 1)
    throw input_error(source, key, shorten_for_message(text), "expected one YAML value");
  refuse_duplicate_keys(node, source, key, text);
  return node;
}

ControllerSpec controller_from_command_line(const std::string& text,
                                            const std::map<std::string, std::string>& given) {
  const auto [kind, argument] = kind_of_flag(text);
  if (!kind)
    throw input_error("--controller", "controller", shorten_for_message(text),
                      "unknown controller; expected " + one_of(controller_kind_flag_forms()));
  if (!kind->argument_key.empty() && argument.empty())  // "gains:" names no file
    throw input_error("command line", "--controller " + kind->flag_form, text,
                      "the " + kind->argument_key + " path after '" + kind->name +
                          ":' is empty: give " + kind->flag_form);
  const yaml::Field keys{keys_of_flags(*kind, argument, given), "", "command line"};
  // The file's reader, naming each key by its flag.
  const schema::KeyNaming naming = [kind = kind](const std::string& key) {
    return key == kind->argument_key ? "--controller " + kind->flag_form : as_flag(key);
  };
  ControllerSpec spec;
  spec.label = text;
  spec.type = kind->name;
  kind->read_named(keys, spec.kind_options(), naming);
  spec.options.sample_period_s = kind->default_control_dt ? kind->default_control_dt(keys) : 0.0;
  schema::read(keys, experiment_schema::controller_keys(), spec, naming);
  return spec;
}

}  // namespace twip
