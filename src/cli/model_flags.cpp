#include "model_flags.hpp"

#include <algorithm>
#include <limits>
#include <optional>

#include "../experiment/file/experiment_schema.hpp"
#include "twip/errors.hpp"
#include "twip/experiment/experiment.hpp"
#include "twip/format.hpp"
#include "twip/identification/log.hpp"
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
  std::vector<std::string> sets;
  for (const std::string& set : args.all("--set")) {
    const std::optional<std::string> robot = robot_override(set);
    if (!robot)
      throw input_error("--set", shorten_for_message(set.substr(0, set.find('='))),
                        shorten_for_message(set),
                        "twip " + std::string(args.command) + " --set takes robot keys "
                        "(chassis_mass=1.5 or robot.chassis_mass=1.5); the controller's keys "
                        "are flags (--help)");
    sets.push_back(*robot);
  }
  return sets.empty() ? base : apply_param_overrides(base, sets, "--set");
}

namespace {

const std::vector<std::string> kMujocoFlags{"--mujoco-timestep", "--mujoco-integrator",
                                            "--mujoco-contact",  "--mujoco-friction",
                                            "--mujoco-solref",   "--mujoco-solimp"};

bool any_number(double) { return true; }  // validate_mujoco_options judges the values

MujocoOptions mujoco_options_from(const Args& args, const std::vector<std::string>& models) {
  MujocoOptions o;
  const bool mujoco = std::find(models.begin(), models.end(), "mujoco") != models.end();
  for (const std::string& flag : kMujocoFlags)
    if (args.has(flag) && !mujoco)
      throw input_error("command line", flag, shorten_for_message(args.get(flag)),
                        "applies to --model mujoco only");
  o.timestep_s = args.number("--mujoco-timestep", o.timestep_s);
  o.integrator = args.get("--mujoco-integrator", o.integrator);
  o.contact = args.get("--mujoco-contact", o.contact);
  o.friction = args.number("--mujoco-friction", o.friction);
  if (args.has("--mujoco-solref"))
    o.solref = number_list(args, "--mujoco-solref", 2, any_number, "");
  if (args.has("--mujoco-solimp"))
    o.solimp = number_list(args, "--mujoco-solimp", 3, any_number, "");
  return o;
}

}  // namespace

std::vector<std::string> model_option_flags() {
  std::vector<std::string> flags{"--accuracy", "--integrator", "--max-steps-per-run"};
  flags.insert(flags.end(), kMujocoFlags.begin(), kMujocoFlags.end());
  return flags;
}

std::string model_option_flags_help() {
  const std::vector<std::string> flags = model_option_flags();
  std::string help;
  for (const auto& key : experiment_schema::model_options_keys()) {
    const std::string flag = as_flag(key.name);
    if (std::find(flags.begin(), flags.end(), flag) == flags.end()) continue;
    help += "  " + flag + (key.unit.empty() ? "" : " (" + key.unit + ")") + ": " + key.doc + "\n";
  }
  return help;
}

ModelOptions model_options_from(const Args& args, const std::vector<std::string>& models) {
  // constraint_tolerance and max_step have no flag: their defaults are valid, but a message
  // would name them as flags too.
  ModelOptions o;
  o.accuracy = args.number("--accuracy", o.accuracy);
  o.integrator = args.get("--integrator", o.integrator);
  o.max_steps_per_run =
      whole_number(args, "--max-steps-per-run", o.max_steps_per_run, 1, 1'000'000'000'000);
  o.mujoco = mujoco_options_from(args, models);
  for (const std::string& model : models) validate_model_options(o, "command line", model, as_flag);
  return o;
}

double imu_height_from(const Args& args) {
  return args.has("--log-imu-height")
             ? checked_imu_height(args.number("--log-imu-height", 0.0), "command line", "--log-imu-height")
             : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace twip::cli
