#pragma once
/// @file Experiment files: models x controllers x scenarios x sweep points, run and reported.
///
/// Format (YAML; paths relative to the file): docs/experiment_files.md lists every key with
/// its default, unit and meaning. It is generated from the declarations that drive the reader
/// and the experiment.json writer (src/experiment/file/experiment_schema*.cpp, the controller-kind
/// table in src/experiment/controller_kinds/, twip/experiment/disturbance_kinds.hpp), so it
/// cannot drift; README.md has a worked example.
#include <atomic>
#include <cstdint>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "twip/analysis/roa_requests.hpp"
#include "twip/experiment/controller_kinds.hpp"
#include "twip/experiment/controller_spec.hpp"
#include "twip/io/results.hpp"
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

/// `roa:` the region of attraction of every controller on each of `models`
/// (docs/robustness.md): roa.json holds one entry per (controller, model), what `twip roa`
/// prints for that pair with these settings.
struct RoaStudy {
  std::vector<std::string> models;  ///< of the experiment's models (default all of them)
  std::string scenario;             ///< whose settings the runs take (default the first)
  RecoveryCriterion criterion;
  std::vector<State> rays = default_roa_rays();  ///< directions, canonical state order
  double tolerance = 1e-3;          ///< relative width of each ray's final bracket
  bool certify = false;             ///< the certified inner estimate where it covers the loop
  std::vector<SliceRequest> slices;
  std::optional<VolumeRequest> volume;
  /// Of `models`, those the slices and the volume run on (each map costs hundreds of runs);
  /// default the first of `models`.
  std::vector<std::string> map_models;
};

/// `robustness:` the parametric robust stability margin of every controller on `exact`
/// (docs/robustness.md): robustness.json holds one entry per controller, what
/// `twip robustness --vary VARY` prints for it.
struct RobustnessStudy {
  std::string vary;  ///< KEY=±X%,... (parse_parameter_ranges, about the nominal robot)
  long max_boxes = 400000;  ///< branch-and-bound budget per attempted lower bound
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
  /// `bisection:` one search or a list; each scenario is bisected by at most one of them
  /// (bisection_of), so bisection.csv has one row per (group, model).
  std::vector<Bisection> bisections;
  bool save_trajectories = true;
  std::vector<Animation> animations;
  bool pole_split_study = false;
  std::vector<double> split_poles{-1, -9, -50, -80, -100, -150};
  std::string report = "study";
  std::optional<RoaStudy> roa;
  std::optional<RobustnessStudy> robustness;
};

/// The search that bisects scenario `scenario_name`, or nullptr when none does.
const Bisection* bisection_of(const Experiment& experiment, const std::string& scenario_name);

/// Parses and validates the file with `overrides` (`twip run --set KEY=VALUE`, in order): a
/// robot parameter (robot_override), or any key path of the file ("controllers[0].Q[0]=100",
/// "scenarios[1].duration=2", "model_options.accuracy=1e-9") whose VALUE, a YAML value
/// (command-line form: a list may drop its brackets), is put into the parsed file before it is
/// read, so the file's checks and messages apply. Throws InputError naming the file, the key
/// path (e.g. sweeps[1].values) and the value (and the --set it came from).
Experiment load_experiment(const std::string& path, const std::vector<std::string>& overrides = {});

/// "KEY=VALUE" for apply_param_overrides when `assignment` sets a robot parameter:
/// "robot.KEY=VALUE", or a bare "KEY=VALUE" whose KEY is no top-level key of an experiment
/// file (chassis_mass=1.5); nullopt for another key path.
std::optional<std::string> robot_override(const std::string& assignment);

/// The key reference of experiment files (docs/experiment_files.md), generated from the
/// declarations that drive the reader and dump_experiment.
std::string experiment_file_reference();

/// The fully resolved experiment (every default filled in) as JSON: `twip run --dump`, and
/// experiment.json in every output folder (merge checks shards against it).
std::string dump_experiment(const Experiment& experiment);

/// The sidecar description of a run's trajectory (twip/io/results.hpp): the controller and
/// scenario as experiment.json spells them, the controller with the gain K it ran.
TrajectoryDescription describe_trajectory(const std::string& model, const RobotParams& robot,
                                          const ControllerSpec& controller, const GainMatrix& K,
                                          const NamedScenario& scenario);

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
/// naming the folder when shards disagree, overlap or are missing, or a row names a trajectory
/// its shard does not hold (only the files the rows name are copied). Throws Interrupted once
/// `stop` is set (polled between files and around the report): the files written are complete
/// and a rerun of the merge finishes.
void merge_shards(const std::vector<std::string>& shard_dirs, const std::string& out_dir,
                  std::ostream& log, const std::atomic<bool>* stop = nullptr);

}  // namespace twip
