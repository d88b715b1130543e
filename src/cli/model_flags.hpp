#pragma once
// The flags that choose a model and its robot: --model, --params, --set, --accuracy,
// --integrator (linearize and simulate).
#include <string>
#include <vector>

#include "args.hpp"
#include "twip/models/models.hpp"

namespace twip::cli {

/// --model, required.
std::string require_model(const Args& args);
/// --params FILE (default: the paper's robot) with every --set applied.
RobotParams robot_from(const Args& args);
/// --accuracy and --integrator, checked for each model that will be built (the plant and the
/// design model), naming the flag.
ModelOptions model_options_from(const Args& args, const std::vector<std::string>& models);

}  // namespace twip::cli
