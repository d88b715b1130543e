#include "model_flags.hpp"

#include "twip/errors.hpp"
#include "twip/format.hpp"
#include "twip/io/robot_file.hpp"

namespace twip::cli {

std::string require_model(const Args& args) {
  if (!args.has("--model"))
    throw input_error("command line", "--model", "", "required (" + one_of(model_names()) + ")");
  return args.get("--model");
}

RobotParams robot_from(const Args& args) {
  const RobotParams base = args.has("--params") ? load_robot_params(args.get("--params"))
                                                : paper_robot_params();
  // Each source is validated where it enters: the file by its loader, --set by the overrides.
  const std::vector<std::string> sets = args.all("--set");
  return sets.empty() ? base : apply_param_overrides(base, sets, "--set");
}

ModelOptions model_options_from(const Args& args, const std::vector<std::string>& models) {
  // constraint_tolerance and max_step have no flag: their defaults are valid, but a message
  // would name these.
  const ModelOptionKeys flags{as_flag("accuracy"), as_flag("constraint_tolerance"),
                              as_flag("max_step"), as_flag("integrator"), as_flag("max_steps_per_run")};
  ModelOptions o;
  o.accuracy = args.number("--accuracy", o.accuracy);
  o.integrator = args.get("--integrator", o.integrator);
  o.max_steps_per_run =
      whole_number(args, "--max-steps-per-run", o.max_steps_per_run, 1, 1'000'000'000'000);
  for (const std::string& model : models) validate_model_options(o, "command line", model, flags);
  return o;
}

}  // namespace twip::cli
