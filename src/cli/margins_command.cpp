// `twip margins`: loop analysis of one controller on one model at upright rest: margins per
// motor input and MIMO, continuous and (for a sampled controller) the sampled loop.
#include <iostream>

#include "commands.hpp"
#include "model_flags.hpp"
#include "operating_flags.hpp"
#include "twip/analysis/margins_output.hpp"
#include "twip/errors.hpp"
#include "twip/experiment/controller_kinds.hpp"
#include "twip/format.hpp"
#include "twip/io/atomic_file.hpp"

namespace twip::cli {

int margins_command(int argc, char** argv, std::ostream&) {
  std::vector<std::string> valued{"--model", "--params", "--set", "--delay", "--bode"};
  for (const std::string& flag : controller_flags()) valued.push_back(flag);
  for (const std::string& flag : model_option_flags()) valued.push_back(flag);
  const Args a = parse_args(argc, argv, valued, {"--json"});
  require_no_positional(a);
  const std::string model = require_model(a);
  const RobotParams robot = robot_from(a);
  const ModelOptions options = model_options_from(a, {model, a.get("--design-model", model)});
  if (!a.has("--controller"))
    throw input_error("command line", "--controller", "", "required: pp, lqr, pismc or gains:FILE");
  const ControllerSpec spec = controller_from(a, model);
  const double period = spec.options.sample_period_s, delay = non_negative(a, "--delay", 0.0);
  if (delay > 0.0 && !(period > 0.0))
    throw input_error("command line", "--delay", a.get("--delay"),
                      "a measurement delay needs a sampled controller (--control-dt > 0)");
  if (a.has("--bode"))
    require_distinct_output(a.get("--bode"),
                            {{"--params", a.get("--params")},
                             {"--controller gains:",
                              spec.type == "gains" ? spec.kind<GainFileOptions>().file : ""}});
  const LinearModel run = make_plant(model, robot, options)->linearize();
  const LinearModel design = spec.design_model == model
                                 ? run
                                 : make_plant(spec.design_model, robot, options, "--design-model")->linearize();
  const auto controller = build_controller(spec, design, "command line");
  const PairingLoops loops = pairing_loops(
      run.A, run.B, [&](double T) { return linear_compensator(*controller, T); }, period, delay);
  nlohmann::json out = {{"model", model}, {"controller", spec.label},
                        {"design_model", spec.design_model}};
  out.update(pairing_margins_json(loops));
  if (a.has("--bode")) write_file_atomically(a.get("--bode"), frequency_response_csv(loops));
  std::cout << out.dump(a.has("--json") ? -1 : 2) << "\n";
  return 0;
}

}  // namespace twip::cli
