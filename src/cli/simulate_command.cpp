// `twip simulate`: one closed-loop run of one model => a trajectory CSV.
#include <algorithm>
#include <iostream>

#include "commands.hpp"
#include "model_flags.hpp"
#include "twip/errors.hpp"
#include "twip/format.hpp"
#include "twip/experiment/controller_spec.hpp"
#include "twip/io/atomic_file.hpp"
#include "twip/io/results.hpp"
#include "twip/sim/metrics.hpp"
#include "twip/sim/simulate.hpp"

namespace twip::cli {
namespace {

/// --x0, --voltage-offset, --duration, --stop-pitch, --sample-dt => a validated scenario.
Scenario scenario_from(const Args& a) {
  Scenario scenario;
  if (a.has("--x0")) {
    const std::vector<std::string> keys(state_names().begin(), state_names().end());
    for (const auto& [k, v] : parse_assignments(a.get("--x0"), "--x0", keys))
      scenario.initial_state[std::find(keys.begin(), keys.end(), k) - keys.begin()] = v;
  }
  if (a.has("--voltage-offset")) {
    const auto v = parse_assignments(a.get("--voltage-offset"), "--voltage-offset", {"R", "L", "from"});
    scenario.voltage_offset_V = Input(v.count("R") ? v.at("R") : 0.0, v.count("L") ? v.at("L") : 0.0);
    scenario.voltage_offset_from_s = v.count("from") ? v.at("from") : 0.0;
  }
  scenario.duration_s = a.number("--duration", scenario.duration_s);
  scenario.stop_pitch_rad = a.number("--stop-pitch", scenario.stop_pitch_rad);
  scenario.output_period_s = a.number("--sample-dt", scenario.output_period_s);
  validate_scenario(scenario, "command line", "--");
  return scenario;
}

/// --controller, --design-model, --control-dt, --saturation, --boundary-layer => a spec.
ControllerSpec controller_from(const Args& a, const std::string& model) {
  ControllerSpec spec;
  const std::string controller = a.get("--controller", "none");
  if (controller.rfind("gains:", 0) == 0) {
    spec.type = "gains";
    spec.gains_file = controller.substr(6);
  } else {
    spec.type = controller;
  }
  spec.label = controller;
  spec.design_model = a.get("--design-model", model);
  // PISMC's sgn switching makes a continuous loop's right-hand side discontinuous: unless a
  // boundary layer smooths it, it runs as a 1 kHz digital controller by default.
  const bool smooth = a.has("--boundary-layer") || spec.type != "pismc";
  spec.options.sample_period_s = non_negative(a, "--control-dt", smooth ? 0.0 : 0.001);
  spec.options.saturation_V = non_negative(a, "--saturation", 0.0);
  spec.options.boundary_layer = non_negative(a, "--boundary-layer", 0.0);
  if (spec.type != "none" && spec.type != "gains" && spec.type != "pp" && spec.type != "lqr" &&
      spec.type != "pismc")
    throw input_error("--controller", "controller", shorten_for_message(controller),
                      "unknown controller; expected none, pp, pismc, lqr or gains:FILE");
  return spec;
}

}  // namespace

int simulate_command(int argc, char** argv) {
  const Args a = parse_args(
      argc, argv,
      {"--model", "--params", "--set", "--x0", "--controller", "--design-model", "--voltage-offset",
       "--duration", "--stop-pitch", "--control-dt", "--sample-dt", "--saturation",
       "--boundary-layer", "--accuracy", "--integrator", "-o"},
      {});
  require_no_positional(a);
  if (!a.has("-o")) throw input_error("command line", "-o", "", "required: the output CSV path");
  const std::string model = require_model(a);
  const RobotParams robot = robot_from(a);
  const ModelOptions options = model_options_from(a, {model, a.get("--design-model", model)});
  const Scenario scenario = scenario_from(a);
  const ControllerSpec spec = controller_from(a, model);
  require_distinct_output(a.get("-o"), {{"--params", a.get("--params")},
                                        {"--controller gains:", spec.gains_file}});
  {
    AtomicFile probe(a.get("-o"));  // an unwritable -o fails now, not after the simulation
  }
  auto plant = make_plant(model, robot, options);
  const LinearModel design = spec.design_model == model
                                 ? plant->linearize()
                                 : make_plant(spec.design_model, robot, options, "--design-model")->linearize();
  const auto controller = build_controller(spec, design, "command line");
  const Trajectory traj = simulate(*plant, *controller, scenario, "command line");
  write_trajectory_csv(traj, a.get("-o"));
  const RunMetrics m = compute_metrics(traj);
  std::cerr << "twip simulate: " << model << " / " << spec.label << ": " << to_string(traj.status)
            << (traj.reason.empty() ? "" : " (" + traj.reason + ")") << "; peak |V| "
            << m.peak_abs_voltage_V << " V; wrote " << a.get("-o") << "\n";
  return traj.status == RunStatus::ok ? 0 : 3;
}

}  // namespace twip::cli
