#pragma once
// The flags that choose a model and its robot: --model, --params, --set, and its options
// (--accuracy, --integrator, --max-steps-per-run, --mujoco-*), for every command that builds a plant.
#include <string>
#include <vector>

#include "args.hpp"
#include "twip/models/models.hpp"

namespace twip::cli {

/// --model, required.
std::string require_model(const Args& args);
/// --params FILE (default: the paper's robot) with every --set applied.
RobotParams robot_from(const Args& args);
/// --log-imu-height (m, > 0) for a log's accelerometer columns; NaN without the flag.
double imu_height_from(const Args& args);
/// The model-option flags model_options_from() reads, for parse_args: --accuracy,
/// --integrator, --max-steps-per-run and the mujoco model's --mujoco-timestep,
/// --mujoco-integrator, --mujoco-contact, --mujoco-friction, --mujoco-solref T,ZETA,
/// --mujoco-solimp DMIN,DMAX,WIDTH (the experiment file's model_options keys).
std::vector<std::string> model_option_flags();
/// One line per flag above: the flag, its unit and the model_options key's doc (the experiment
/// file's declaration, experiment_schema::model_options_keys()).
std::string model_option_flags_help();
/// Those flags, checked for each model that will be built (the plant and the design model),
/// naming the flag; a --mujoco-* flag is refused unless one of `models` is "mujoco".
ModelOptions model_options_from(const Args& args, const std::vector<std::string>& models);

}  // namespace twip::cli
