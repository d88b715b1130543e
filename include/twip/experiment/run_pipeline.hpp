#pragma once
/// @file One measured run, assembled once for every front end (`twip simulate`,
/// `twip.simulate`, the study worker): design the controller (at its design point's trim when
/// it has one) -> build it -> simulate under a DemandRecorder -> metrics against the reference
/// the controller follows -> the trajectory's description (its sidecar).
///
/// The worker calls the stages (design_controller's parts are cached per study and run under
/// its design lock; build_run_controller and run_measured per run); twip simulate and
/// twip.simulate call run_pipeline, which chains the same stages.
#include <atomic>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "twip/design/trim.hpp"
#include "twip/experiment/controller_spec.hpp"
#include "twip/experiment/experiment.hpp"
#include "twip/io/results.hpp"
#include "twip/models/models.hpp"
#include "twip/sim/metrics.hpp"
#include "twip/sim/simulate.hpp"

namespace twip {

/// A controller's gain as designed (main thread, SLICOT) for one run model.
struct DesignedController {
  std::string design_model;
  LinearModel design;  ///< the design model's linearization (nominal robot; at the trim)
  RobotParams robot;   ///< the robot it is linearized for (ControllerSpec::design_robot)
  GainMatrix K = GainMatrix::Zero();
  /// With a design point: the design model's trim there and the resolved point.
  std::optional<Trim> trim;
  OperatingPoint point;
};

/// The linearization `design_model` on `robot` gives a controller: at the trim of `point`
/// (kept in the result, refusals naming source and key) or, without one, at upright rest.
/// K is left zero for the caller's design_gain.
DesignedController linearized_design(const std::string& design_model, const RobotParams& robot,
                                     const ModelOptions& options,
                                     const std::optional<OperatingPoint>& point,
                                     const std::string& source, const std::string& key);

/// Where a design's messages point: `source` and the key a refused trim names (the experiment
/// file's "design_point", the command line's "--about").
struct DesignSite {
  std::string source = "command line";
  std::string key = "design_point";
};

/// `spec` designed for a run on `run_model` in a scenario on `slope_rad`: linearized on its
/// design model (run_model when spec.design_model is empty) at its design point's trim (the
/// point resolved against the scenario) or at rest, then K = `given_K` when set (a gain the
/// caller has) else design_gain. Runs SLICOT: one thread at a time.
DesignedController design_controller(const ControllerSpec& spec, const std::string& run_model,
                                     const RobotParams& robot, const ModelOptions& options,
                                     double slope_rad, const std::optional<GainMatrix>& given_K,
                                     const DesignSite& site);

/// The controller a run uses, from its designed gain: with a trim, u = u_trim + the law on the
/// deviation, the reference following the steady motion unless the spec gives one. `as_run`
/// receives the spec as run (design_robot = d.robot; the followed reference). Some kinds
/// design while building (lqg's Kalman filter, lqi's augmented LQR): one thread at a time.
std::unique_ptr<Controller> build_run_controller(const ControllerSpec& spec,
                                                 const DesignedController& d,
                                                 ControllerSpec& as_run,
                                                 const std::string& source);

/// A simulated run and its runs.csv metrics.
struct MeasuredRun {
  Trajectory trajectory;
  RunMetrics metrics;
};

/// Simulates `controller` under a DemandRecorder, then the metrics against `reference` (the
/// one the controller follows) with supply_demand_ratio against `supply_V` (0 = not set).
/// `stop`: simulate()'s cancel flag.
MeasuredRun run_measured(Plant& plant, const Controller& controller, const Scenario& scenario,
                         const Reference& reference, double supply_V, const std::string& source,
                         const std::atomic<bool>* stop = nullptr);

/// Everything one run of one model takes (twip simulate, twip.simulate).
struct RunSpecification {
  std::string model;
  RobotParams robot;
  ModelOptions options;
  ControllerSpec controller;  ///< design_model "" = the run model
  NamedScenario scenario;     ///< its name labels the description; its reference, when set,
                              ///< replaces the controller's (as in an experiment file)
  std::optional<GainMatrix> given_K;  ///< a gain to use instead of a design (twip.Gains(K))
  DesignSite site;
};

/// A run through the whole pipeline.
struct PipelineRun {
  DesignedController designed;
  ControllerSpec controller;  ///< as run (build_run_controller's as_run)
  MeasuredRun run;
  TrajectoryDescription description;  ///< the trajectory's sidecar (the spec as given)
};

/// A run of a controller designed already: build_run_controller (under `build_lock` when
/// given: some kinds design while building, SLICOT one thread at a time) -> make_plant ->
/// run_measured. The stages after the design, for callers that design once and run many
/// (twip.simulate_many, twip roa) and for run_pipeline.
struct DesignedRun {
  ControllerSpec controller;  ///< as run (build_run_controller's as_run)
  MeasuredRun run;
};
DesignedRun run_designed(const RunSpecification& spec, const DesignedController& designed,
                         std::mutex* build_lock = nullptr, const std::atomic<bool>* stop = nullptr);

/// design_controller -> run_designed -> describe_trajectory.
/// Throws InputError for impossible specs (a trim that does not exist, unstabilizable poles)
/// and SimulationError as simulate() does; a run that fails physically is a status.
/// `stop`: simulate()'s cancel flag (twip.simulate's Ctrl-C).
PipelineRun run_pipeline(const RunSpecification& spec, const std::atomic<bool>* stop = nullptr);

}  // namespace twip
