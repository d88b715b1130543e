#include "operating_flags.hpp"

#include <algorithm>
#include <map>

#include "../experiment/file/experiment_schema.hpp"
#include "model_flags.hpp"
#include "twip/errors.hpp"
#include "twip/format.hpp"
#include "twip/models/robot_params.hpp"

namespace twip::cli {

OperatingPoint about_from(const Args& args) {
  OperatingPoint point;
  if (!args.has("--about")) return point;
  const auto values = parse_assignments(args.get("--about"), "--about", {"v", "heading_rate", "slope"});
  const auto value = [&](const char* key) { return values.count(key) ? values.at(key) : 0.0; };
  point.v_mps = value("v");
  point.heading_rate_radps = value("heading_rate");
  point.slope_rad = value("slope");
  return point;
}

Trim trim_from(const Plant& plant, const OperatingPoint& point, const std::string& flag,
               const std::string& text) {
  TrimRequest request;
  request.point = point;
  request.source = "command line";
  request.key = flag;
  request.value = text;
  return find_trim(plant, request);
}

nlohmann::json trim_json(const Trim& trim) {
  nlohmann::json out;
  for (int i = 0; i < 6; ++i) out["state"][state_names()[i]] = trim.y[i];
  for (int i = 0; i < 2; ++i) out["input"][input_names()[i]] = trim.u[i];
  out["residual"] = trim.residual;
  out["iterations"] = trim.iterations;
  out["operating_point"] = {{"v", trim.y[kV]},
                            {"heading_rate", trim.y[kHeadingRate]},
                            {"slope", trim.load.ground_slope_rad}};
  return out;
}

ControllerSpec required_controller_from(const Args& a, const std::string& model) {
  if (!a.has("--controller"))
    throw input_error("command line", "--controller", "",
                      "required: " + one_of(controller_kind_flag_forms()));
  return controller_from(a, model);
}

ControllerSpec controller_from(const Args& a, const std::string& model) {
  std::map<std::string, std::string> given;
  for (const ControllerKeyFlag& flag : controller_key_flags())
    if (a.has(flag.flag)) given[flag.flag] = a.get(flag.flag);
  ControllerSpec spec = controller_from_command_line(a.get("--controller", "none"), given);
  if (spec.design_model.empty()) spec.design_model = model;
  spec.design_robot = robot_from(a);  // what --params/--set give: the estimators' geometry
  return spec;
}

std::vector<std::string> controller_flags() {
  std::vector<std::string> flags{"--controller"};
  for (const ControllerKeyFlag& flag : controller_key_flags()) flags.push_back(flag.flag);
  return flags;
}

Excitation excitation_from(const std::string& text) {
  const std::size_t colon = text.find(':');
  YAML::Node node(YAML::NodeType::Map);
  const auto set = [&node](const std::string& key, const std::string& value) {
    node[key] = value;
    node[key].SetTag("?");  // a plain scalar, as the file's reader sees one
  };
  set("type", text.substr(0, colon));
  std::size_t begin = colon == std::string::npos ? text.size() : colon + 1;
  while (begin < text.size()) {
    const std::size_t comma = std::min(text.find(',', begin), text.size());
    const std::string item = text.substr(begin, comma - begin);
    const std::size_t equals = item.find('=');
    if (equals == std::string::npos || equals == 0)
      throw input_error("command line", "--excitation", shorten_for_message(item),
                        "expected TYPE:key=value,... (keys of scenario.excitation)");
    set(item.substr(0, equals), item.substr(equals + 1));
    begin = comma + 1;
  }
  const yaml::Field field{node, "--excitation", "command line"};
  field.only_keys(schema::names(experiment_schema::excitation_keys()));
  Excitation e;
  schema::read(field, experiment_schema::excitation_keys(), e);
  return e;
}

}  // namespace twip::cli
