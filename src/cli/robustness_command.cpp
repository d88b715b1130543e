// `twip robustness`: the robust stability margin of the linearized closed loop over a box of
// robot parameters (--vary), with a destabilising point and a certified lower bound.
#include <iostream>

#include <nlohmann/json.hpp>

#include "command_flags.hpp"
#include "plot_figure.hpp"
#include "commands.hpp"
#include "model_flags.hpp"
#include "operating_flags.hpp"
#include "twip/analysis/roa_analysis.hpp"
#include "twip/errors.hpp"
#include "twip/experiment/controller_kinds.hpp"
#include "twip/experiment/run_pipeline.hpp"
#include "twip/format.hpp"
#include "twip/models/robot_params.hpp"

namespace twip::cli {

int robustness_command(int argc, char** argv, std::ostream& info) {
  const Args a = parse_command(argc, argv, "robustness");
  require_no_positional(a);
  const std::string model = require_model(a);
  if (model != "exact")
    throw input_error("command line", "--model", model,
                      "the margin is of exact's linearization (its closed form is what the lower "
                      "bound encloses); use --model exact and --design-model for the gain's model");
  if (!a.has("--vary"))
    throw input_error("command line", "--vary", "", "required: KEY=±X%,... (robot parameter keys)");
  RobustRequest request;
  request.nominal = robot_from(a);
  const ModelOptions options = model_options_from(a, {model, a.get("--design-model", model)});
  const ControllerSpec spec = required_controller_from(a, model);
  request.ranges =
      parse_parameter_ranges(a.get("--vary"), request.nominal, "command line", "--vary");
  if (a.has("--plot") && request.ranges.size() > 2)  // refused before the search
    throw input_error("command line", "--plot", a.get("--plot"),
                      "the figure shows one or two parameters (--vary has " +
                          std::to_string(request.ranges.size()) + ")");
  request.max_boxes = whole_number(a, "--max-boxes", request.max_boxes, 1, 100000000);
  nlohmann::json out = analyse_robustness(request, spec, options, {"command line", "--about"},
                                          "--controller", a.has("--plot"));
  if (a.has("--plot")) plot_figure(a.get("--plot"), out, info);
  info << "twip robustness: " << model << " / " << spec.label << "\n";
  std::cout << out.dump(a.has("--json") ? -1 : 2) << "\n";
  return 0;
}

}  // namespace twip::cli
