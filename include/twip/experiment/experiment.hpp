#pragma once
/// @file Experiment files: models x controllers x scenarios x sweep points, run and reported.
///
/// Format (YAML; every key optional unless marked; paths relative to the file; README has a
/// worked example):
///   name: mismatch                 # required
///   description: one line for the report
///   notes: |                       # free text printed in the report (the study's physics)
///   robot: ../models/paper.yaml    # required
///   set: {chassis_mass: 1.2}       # parameter overrides of the nominal robot
///   payload: {mass: 0, height: 0.1}  # point mass (kg) on the chassis axis, m above the axle
///   models: [paper, reduced, full] # required
///   model_options: {accuracy: 1e-8, constraint_tolerance: 1e-10, max_step: 0, integrator: ..}
///   controllers:                   # required, one or more; designed on the NOMINAL robot
///     - {name: pp, type: pp, placement: decoupled, balance_poles: [-1, -9, -50, -80],
///        heading_poles: [-100, -150], design_model: reduced, control_dt: 0,
///        saturation: 0, reference: {s: 0, heading: 0}}
///     - {name: pismc, type: pismc, eta: 100, C: [[...6], [...6]], boundary_layer: 0}
///     - {name: lqr, type: lqr, Q: [6 numbers], R: [2 numbers]}
///   scenario: {...}                # one scenario (named "default"), or
///   scenarios:                     # several, each with a unique name
///     - name: push
///       x0: {pitch: 0.5236}        # canonical state names
///       duration: 10               # s
///       sample_dt: 0.001           # output sample period, s
///       stop_pitch: 1.2            # rad: beyond this the robot fell
///       max_saturated: 1           # s at the supply limit => status saturated (0: never)
///       voltage_offset: {R: 0, L: 0, from: 0}   # V added to the command from t = from
///       slope: 0                   # rad, ground rises along +x
///       reference: [{t: 0, s: 0, v: 0, heading: 0, heading_rate: 0}, ...]
///                                  # piecewise linear; replaces every controller's reference
///       measurement: {noise: {pitch: 1e-3, ...}, delay: 0.005}  # sampled controllers only
///       disturbances: [            # Disturbance (twip/sim/simulate.hpp); t, s
///         {type: impulse, t: 1.0, impulse: 0.5, height: 0.1, width: 0.001},  # N s, m, s
///         {type: force_pulse, t: 2, duration: 0.1, force: 3, height: 0.1},   # N, m
///         {type: torque_step, t: 3, torque: 0.05},                            # N m
///         {type: torque_pulse, t: 4, duration: 0.1, torque: 0.2}]
///   sweeps:                        # axes of the run grid (Parameter names below)
///     - {param: payload.mass, values: [0, 0.5, 1, 1.5, 2]}
///     - {param: robot.com_height, scale: [0.5, 1, 1.5]}       # times the nominal value
///     - {param: scenario.x0.pitch, range: [0.1, 0.5], count: 5}  # evenly spaced
///   sampling: {mode: random, count: 100}  # instead of the grid: each axis uniform in its span
///   seed: 1                        # base of every random draw (sampling, sensor noise)
///   bisection: {param: scenario.disturbances[0].impulse, low: 0, high: 5,
///               tolerance: 0.01, scenarios: [push]}
///                                  # largest value each (controller, model) recovers from
///   trajectories: all | none       # default: all without sweeps, none with sweeps
///   animations: [{scenario: turn, controller: lqr, models: [reduced, full], file: turn.gif}]
///   pole_split_study: true         # pp with every 4+2 split of split_poles, on every model
///   report: paper | study          # default study
///
/// Parameter names (sweeps, bisection):
///   robot.<model-file key>       payload.mass, payload.height
///   scenario.x0.<state>          scenario.duration  scenario.slope
///   scenario.voltage_offset.R|L  scenario.disturbances[i].t|duration|width|force|impulse|height|torque
///   scenario.measurement.noise.<state>   scenario.measurement.delay
///   controller.control_dt|saturation|boundary_layer   (every controller)
#include <atomic>
#include <cstdint>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "twip/experiment/controller_kinds.hpp"
#include "twip/experiment/controller_spec.hpp"
#include "twip/models/models.hpp"
#include "twip/sim/simulate.hpp"

namespace twip {

struct NamedScenario {
  std::string name = "default";
  Scenario scenario;
  /// Replaces the controllers' reference when set.
  std::optional<Reference> reference;
};

/// A point mass rigidly fixed on the chassis axis (payload studies).
struct Payload {
  double mass_kg = 0.0;
  double height_m = 0.0;  ///< above the axle, along the chassis axis
};

/// One sweep axis: a named parameter and the values it takes.
struct SweepAxis {
  std::string param;
  std::vector<double> values;  ///< absolute values (scale axes are resolved at load time)
  std::string key_path;        ///< "sweeps[1]", for messages
};

struct Bisection {
  std::string param;
  double low = 0.0, high = 1.0;
  double relative_tolerance = 0.01;  ///< stop when (fail - ok) <= tolerance * |fail| (ok may be 0)
  int max_iterations = 40;
  std::vector<std::string> scenarios;  ///< empty = every scenario
};

struct Animation {
  std::string scenario, controller, file;
  std::vector<std::string> models;
};

struct Experiment {
  std::string source;  ///< the file it came from
  std::string name;
  std::string description;
  std::string notes;
  RobotParams robot;  ///< nominal robot: controllers are designed on it
  Payload payload;
  std::vector<std::string> models;
  ModelOptions model_options;
  std::vector<NamedScenario> scenarios;
  std::vector<ControllerSpec> controllers;
  std::vector<SweepAxis> sweeps;
  bool random_sampling = false;
  long random_count = 0;
  std::uint64_t seed = 1;
  std::optional<Bisection> bisection;
  bool save_trajectories = true;
  std::vector<Animation> animations;
  bool pole_split_study = false;
  std::vector<double> split_poles{-1, -9, -50, -80, -100, -150};
  std::string report = "study";
};

/// Parses and validates the file; `overrides` ("key=value") apply to the robot.
/// Throws InputError naming the file, the key path (e.g. sweeps[1].values) and the value.
Experiment load_experiment(const std::string& path, const std::vector<std::string>& overrides = {});

/// The key reference of experiment files (docs/experiment_files.md), generated from the
/// declarations that drive the reader and dump_experiment.
std::string experiment_file_reference();

/// The fully resolved experiment (every default filled in) as JSON: `twip run --dump`, and
/// experiment.json in every output folder (merge checks shards against it).
std::string dump_experiment(const Experiment& experiment);

/// How to run: parallelism, sharding, selection.
struct RunOptions {
  int jobs = 0;             ///< worker threads; 0 = all cores
  int shard_index = 1;      ///< 1-based
  int shard_count = 1;
  long only_run = -1;       ///< >= 0: only this run's group, with its trajectories saved
  bool progress = true;     ///< progress line on the log stream
  bool write_report = true; ///< figures and report.md (off: the tables only, e.g. benchmarks)
  /// Keep the complete rows of an earlier, interrupted run of the same experiment in out_dir
  /// and run only the missing ones (the result is byte-identical to an uninterrupted run).
  bool resume = false;
  /// Polled by every run: once true (SIGINT/SIGTERM), running runs end, the complete rows are
  /// written, interrupted.json says what is missing, and run_experiment throws Interrupted.
  const std::atomic<bool>* stop = nullptr;
};

/// Runs the experiment and writes under out_dir (each file atomically): runs.csv,
/// bisection.csv, pole_splits.csv, experiment.json, linearizations.json, trajectories/*.csv,
/// figures/*.png, animations, report.md. A sharded run writes only its share of the tables
/// and no report (twip merge makes it). Returns the number of runs that did not finish ok.
/// Throws InputError before writing anything when a controller cannot be built.
int run_experiment(const Experiment& experiment, const std::string& out_dir, std::ostream& log,
                   const RunOptions& options = {});

/// Combines shard folders (each from `run --shard I/N` of the same experiment) into out_dir:
/// the same runs.csv, tables, trajectories and report as one unsharded run. Throws InputError
/// naming the folder when shards disagree, overlap or are missing.
void merge_shards(const std::vector<std::string>& shard_dirs, const std::string& out_dir,
                  std::ostream& log);

}  // namespace twip
