#include "model_flags.hpp"

#include "twip/errors.hpp"
#include "twip/format.hpp"

namespace twip::cli {

std::string require_model(const Args& args) {
  if (!args.has("--model"))
    throw input_error("command line", "--model", "", "required (" + one_of(model_names()) + ")");
  return args.get("--model");
}

RobotParams robot_from(const Args& args) {
  const RobotParams base = args.has("--params") ? load_robot_params(args.get("--params"))
                                                : paper_robot_params();
  return apply_param_overrides(base, args.all("--set"), "--set");
}

ModelOptions model_options_from(const Args& args, const std::vector<std::string>& models) {
  ModelOptions o;
  o.accuracy = args.number("--accuracy", o.accuracy);
  o.integrator = args.get("--integrator", o.integrator);
  for (const std::string& model : models) validate_model_options(o, "command line", model, "--");
  return o;
}

}  // namespace twip::cli
