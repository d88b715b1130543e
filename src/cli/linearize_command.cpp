// `twip linearize`: A, B of a model at upright rest as JSON.
#include <iostream>

#include "commands.hpp"
#include "model_flags.hpp"
#include "twip/io/results.hpp"

namespace twip::cli {

int linearize_command(int argc, char** argv) {
  const Args a = parse_args(argc, argv, {"--model", "--params", "--set", "--accuracy", "--integrator"},
                            {"--json"});
  require_no_positional(a);
  const std::string model = require_model(a);
  auto plant = make_plant(model, robot_from(a), model_options_from(a, {model}));
  std::cout << to_json(plant->linearize()).dump(a.has("--json") ? -1 : 2) << "\n";
  return 0;
}

}  // namespace twip::cli
