#pragma once
/// @file Experiment files: models x controllers x one scenario, run and reported.
///
/// Format (YAML; every key optional unless marked; paths relative to the file):
///   name: paper                    # required
///   robot: ../models/paper.yaml    # required
///   set: {chassis_mass: 1.2}       # parameter overrides
///   models: [paper, reduced, full] # required
///   model_options: {accuracy: 1e-8, constraint_tolerance: 1e-10, max_step: 0}
///   scenario: {x0: {pitch: 0.5236}, duration: 10, sample_dt: 0.001, stop_pitch: 1.2,
///              voltage_offset: {R: 0, L: 0, from: 0}, slope: 0,   # rad, ground rises along +x
///              disturbances: [                # Disturbance (twip/sim/simulate.hpp); t, s
///                {type: impulse, t: 1.0, impulse: 0.5, height: 0.1, width: 0.001},  # N s, m, s
///                {type: force_pulse, t: 2, duration: 0.1, force: 3, height: 0.1},   # N, m
///                {type: torque_step, t: 3, torque: 0.05},                            # N m
///                {type: torque_pulse, t: 4, duration: 0.1, torque: 0.2}]}
///              (type, t and the magnitude are required, duration for pulses; height
///              defaults to 0, width to 0.001; keys of another type are refused)
///   controllers:                   # required, one or more
///     - {name: pp, type: pp, placement: decoupled, balance_poles: [-1, -9, -50, -80],
///        heading_poles: [-100, -150], design_model: reduced, control_dt: 0,
///        saturation: 0, reference: {s: 0, heading: 0}}
///     - {name: pismc, type: pismc, eta: 100, C: [[...6], [...6]], boundary_layer: 0}
///     - {name: lqr, type: lqr, Q: [6 numbers], R: [2 numbers]}
///   pole_split_study: true         # pp with every 4+2 split of `poles`, on every model
///   report: paper                  # the paper-claims report
#include <ostream>
#include <string>
#include <vector>

#include "twip/experiment/controller_spec.hpp"
#include "twip/models/models.hpp"
#include "twip/sim/simulate.hpp"

namespace twip {

struct Experiment {
  std::string source;  ///< the file it came from
  std::string name;
  RobotParams robot;
  std::vector<std::string> models;
  ModelOptions model_options;
  Scenario scenario;
  std::vector<ControllerSpec> controllers;
  bool pole_split_study = false;
  std::vector<double> split_poles{-1, -9, -50, -80, -100, -150};
  std::string report;
};

/// Parses and validates the file; `overrides` ("key=value") apply to the robot.
/// Throws InputError naming the file, the key path (e.g. controllers[1].eta) and the value.
Experiment load_experiment(const std::string& path, const std::vector<std::string>& overrides = {});

/// Runs every (model, controller) pair, writes under out_dir: trajectories/<model>_<ctrl>.csv,
/// metrics.json, linearizations.json, figures (PNG) and report.md, each atomically.
/// Returns the number of runs that did not finish ok. Progress goes to `log`.
int run_experiment(const Experiment& experiment, const std::string& out_dir, std::ostream& log);

}  // namespace twip
