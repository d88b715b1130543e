// `twip run --set KEY=VALUE` on the parsed experiment file (key_assignments.hpp).
#include "key_assignments.hpp"

#include <cctype>

#include "../controller_kinds/kind.hpp"
#include "experiment_schema.hpp"
#include "twip/errors.hpp"
#include "twip/experiment/experiment.hpp"
#include "twip/format.hpp"
#include "twip/io/input_keys.hpp"

namespace twip {
namespace {

/// One step of a key path: a mapping's key, or (index >= 0) a list's item.
struct PathStep {
  std::string key;
  long index = -1;
};

[[noreturn]] void bad_path(const KeyAssignment& a, const std::string& why) {
  throw input_error("--set", shorten_for_message(a.path), shorten_for_message(a.value), why);
}

/// "controllers[0].Q[0]" => controllers, [0], Q, [0]; names are plain key names.
std::vector<PathStep> steps_of(const KeyAssignment& a) {
  std::vector<PathStep> steps;
  const std::string& p = a.path;
  const auto is_name = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; };
  for (size_t i = 0; i < p.size();) {
    if (p[i] == '[') {
      const size_t close = p.find(']', i);
      const std::string digits = p.substr(i + 1, close == std::string::npos ? 0 : close - i - 1);
      if (steps.empty() || digits.empty() || digits.size() > 6 ||
          digits.find_first_not_of("0123456789") != std::string::npos)
        bad_path(a, "expected an index [N] after a key (controllers[0].Q[0])");
      steps.push_back({"", std::stol(digits)});
      i = close + 1;
      continue;
    }
    if (!steps.empty() && p[i++] != '.') bad_path(a, "expected '.' or '[' after a key");
    size_t end = i;
    while (end < p.size() && is_name(p[end])) ++end;
    if (end == i) bad_path(a, "expected a key path like controllers[0].Q[0] or scenario.duration");
    steps.push_back({p.substr(i, end - i)});
    i = end;
  }
  if (steps.empty()) bad_path(a, "expected KEY=VALUE");
  return steps;
}

/// The kind's default of `key` for a controller entry that does not give it (its list to
/// index into), else an undefined node.
YAML::Node kind_default(const YAML::Node& entry, const std::string& key) {
  const YAML::Node type = entry["type"];
  const ControllerKind* kind = type.IsScalar() ? find_controller_kind(type.Scalar()) : nullptr;
  if (!kind) return YAML::Node(YAML::NodeType::Undefined);
  nlohmann::json defaults;
  kind->write(*kind->defaults, defaults);
  return defaults.contains(key) ? YAML::Load(defaults[key].dump()) : YAML::Node(YAML::NodeType::Undefined);
}

/// The child of mapping `node` at `step` (created when missing: a mapping, or the kind's
/// default list when the path indexes it next).
YAML::Node key_child(YAML::Node node, const PathStep& step, const PathStep* next, bool in_controller,
                     const std::string& at, const KeyAssignment& a) {
  if (!node.IsMap()) bad_path(a, at + " is not a mapping; its value: " + yaml::flow_text(node));
  const YAML::Node& lookup = node;  // const: a lookup must not add the key
  if (lookup[step.key].IsDefined()) return node[step.key];
  if (!next) return node[step.key];  // the key to set
  if (next->index < 0) return node[step.key] = YAML::Node(YAML::NodeType::Map);
  const YAML::Node list = in_controller ? kind_default(node, step.key) : YAML::Node();
  if (!list.IsDefined() && in_controller && lookup["type"].IsScalar())  // e.g. Q of a pp entry
    bad_path(a, child_key_path(at, step.key) + " is not in the file, and " + step.key +
                    " is no list key of " + lookup["type"].Scalar() + " controllers");
  if (!list.IsDefined())
    bad_path(a, child_key_path(at, step.key) + " is not in the file: give the whole list");
  return node[step.key] = list;
}

}  // namespace

KeyAssignment key_assignment(const std::string& text) {
  const size_t eq = text.find('=');
  if (eq == std::string::npos)
    throw input_error("--set", shorten_for_message(text), shorten_for_message(text),
                      "expected KEY=VALUE (controllers[0].Q[0]=100, robot.chassis_mass=1.5)");
  return {text, text.substr(0, eq), text.substr(eq + 1)};
}

void apply_key_assignments(const yaml::Field& root, const std::vector<KeyAssignment>& sets) {
  for (const KeyAssignment& a : sets) {
    const std::vector<PathStep> steps = steps_of(a);
    YAML::Node node = root.node;  // shares the tree: assignments below edit it
    std::string at;
    for (size_t i = 0; i + 1 < steps.size(); ++i) {
      const PathStep& step = steps[i];
      if (step.index < 0) {
        const bool in_controller = at.rfind("controllers[", 0) == 0 && at.find('.') == std::string::npos;
        node.reset(key_child(node, step, &steps[i + 1], in_controller, at, a));
        at = child_key_path(at, step.key);
        continue;
      }
      if (!node.IsSequence() || static_cast<size_t>(step.index) >= node.size())
        bad_path(a, at + (node.IsSequence() ? " has " + std::to_string(node.size()) + " items"
                                            : " is not a list"));
      node.reset(node[static_cast<size_t>(step.index)]);
      at = item_key_path(at, static_cast<size_t>(step.index));
    }
    const YAML::Node value = command_line_value(a.value, "--set", a.path);
    const PathStep& last = steps.back();
    if (last.index < 0) {
      key_child(node, last, nullptr, false, at, a) = value;
    } else if (node.IsSequence() && static_cast<size_t>(last.index) < node.size()) {
      node[static_cast<size_t>(last.index)] = value;
    } else {
      bad_path(a, at + (node.IsSequence() ? " has " + std::to_string(node.size()) + " items"
                                          : " is not a list"));
    }
  }
}

std::string with_assignment_named(const std::string& error, const std::string& source,
                                  const std::vector<KeyAssignment>& sets) {
  for (const KeyAssignment& a : sets) {
    const std::string prefix = source + ": " + a.path;
    if (error.rfind(prefix, 0) != 0) continue;
    const char after = error.size() > prefix.size() ? error[prefix.size()] : ':';
    if (after == ':' || after == '.' || after == '[')
      return error + " (set by --set " + shorten_for_message(a.text) + ")";
  }
  return error;
}

std::optional<std::string> robot_override(const std::string& assignment) {
  const std::string prefix = "robot.";
  if (assignment.rfind(prefix, 0) == 0) return assignment.substr(prefix.size());
  const std::string key = assignment.substr(0, assignment.find('='));
  if (key.find_first_of(".[") != std::string::npos) return std::nullopt;
  for (const experiment_schema::TopLevelKey& top : experiment_schema::top_level_keys())
    if (top.name == key) return std::nullopt;
  return assignment;
}

}  // namespace twip
