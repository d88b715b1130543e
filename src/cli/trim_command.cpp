// `twip trim`: the equilibrium state and voltages of a model at a steady motion, as JSON.
#include <iostream>

#include "command_flags.hpp"
#include "commands.hpp"
#include "model_flags.hpp"
#include "operating_flags.hpp"

namespace twip::cli {

int trim_command(int argc, char** argv, std::ostream&) {
  const Args a = parse_command(argc, argv, "trim");
  require_no_positional(a);
  const std::string model = require_model(a);
  auto plant = make_plant(model, robot_from(a), model_options_from(a, {model}));
  OperatingPoint point;
  point.v_mps = a.number("--v", 0.0);
  point.heading_rate_radps = a.number("--heading-rate", 0.0);
  point.slope_rad = a.number("--slope", 0.0);
  const Trim trim = trim_from(*plant, point, "--v/--heading-rate/--slope",
                              operating_point_text(point));
  nlohmann::json out = trim_json(trim);
  out["model"] = model;
  std::cout << out.dump(a.has("--json") ? -1 : 2) << "\n";
  return 0;
}

}  // namespace twip::cli
