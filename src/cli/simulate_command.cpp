// `twip simulate`: one closed-loop run of one model => a trajectory CSV.
#include <algorithm>
#include <iostream>
#include <optional>

#include "command_flags.hpp"
#include "commands.hpp"
#include "model_flags.hpp"
#include "operating_flags.hpp"
#include "twip/errors.hpp"
#include "twip/format.hpp"
#include "twip/experiment/controller_kinds.hpp"
#include "twip/experiment/controller_spec.hpp"
#include "twip/experiment/experiment.hpp"
#include "twip/experiment/run_pipeline.hpp"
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
  if (a.has("--excitation")) scenario.excitation = excitation_from(a.get("--excitation"));  // shared
  scenario.duration_s = a.number("--duration", scenario.duration_s);
  scenario.stop_pitch_rad = a.number("--stop-pitch", scenario.stop_pitch_rad);
  scenario.output_period_s = a.number("--sample-dt", scenario.output_period_s);
  validate_scenario(scenario, "command line", as_flag);
  return scenario;
}

}  // namespace

int simulate_command(int argc, char** argv, std::ostream& info) {
  const Args a = parse_command(argc, argv, "simulate");
  require_no_positional(a);
  if (!a.has("-o")) throw input_error("command line", "-o", "", "required: the output CSV path");
  const std::string model = require_model(a);
  const RobotParams robot = robot_from(a);
  const ModelOptions options = model_options_from(a, {model, a.get("--design-model", model)});
  Scenario scenario = scenario_from(a);
  ControllerSpec spec = controller_from(a, model);
  if (a.has("--about")) {  // the robot runs on the slope it is designed for
    const OperatingPoint about = about_from(a);
    scenario.ground_slope_rad = about.slope_rad;
    validate_scenario(scenario, "command line", as_flag);
    spec.design_point = DesignPoint{about.v_mps, about.heading_rate_radps, about.slope_rad};
  }
  require_distinct_output(a.get("-o"), {{"--params", a.get("--params")},
                                        {"--controller gains:", spec.type == "gains" ? spec.kind<GainFileOptions>().file : ""}});
  {
    AtomicFile probe(a.get("-o"));  // an unwritable -o fails now, not after the simulation
  }
  // An unknown name is refused naming its flag (the pipeline's messages name the command line).
  for (const auto& [flag, name] : {std::pair<std::string, std::string>{"--model", model},
                                   {"--design-model", spec.design_model}})
    if (std::find(model_names().begin(), model_names().end(), name) == model_names().end())
      throw input_error(flag, "model", name, "unknown model; expected " + one_of(model_names()));
  RunSpecification run;
  run.model = model;
  run.robot = robot;
  run.options = options;
  run.controller = spec;
  run.scenario = NamedScenario{"command line", scenario, std::nullopt};
  run.site = {"command line", "--about"};
  const PipelineRun done = run_pipeline(run);
  const Trajectory& traj = done.run.trajectory;
  write_trajectory_csv(traj, a.get("-o"));
  write_trajectory_sidecar(done.description, traj, a.get("-o"));
  const RunMetrics& m = done.run.metrics;
  info << "twip simulate: " << model << " / " << spec.label << ": " << to_string(traj.status)
            << (traj.reason.empty() ? "" : " (" + traj.reason + ")") << "; peak |V| "
            << m.peak_abs_voltage_V << " V; wrote " << a.get("-o") << "\n";
  return traj.status == RunStatus::ok ? 0 : 3;
}

}  // namespace twip::cli
