#pragma once
// Executes the runs of one group (or one bisection) => typed records. One Worker per thread: it
// owns its plants; the shared RunContext is read-only once built.
#include <array>
#include <atomic>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "twip/design/trim.hpp"
#include "twip/experiment/run_pipeline.hpp"
#include "twip/experiment/run_plan.hpp"
#include "twip/experiment/run_record.hpp"
#include "twip/io/results.hpp"
#include "twip/models/plant.hpp"
#include "twip/sim/metrics.hpp"

namespace twip {

struct RunContext {
  const Experiment* experiment = nullptr;
  const RunPlan* plan = nullptr;
  std::map<std::string, LinearModel> nominal_linearizations;  ///< by model name
  std::vector<std::vector<DesignedController>> designed;      ///< [controller][model index]
  /// Controllers with a design point, designed at each scenario's resolved point:
  /// [controller][scenario][model index] (empty for the others; designed = its scenario 0).
  std::vector<std::vector<std::vector<DesignedController>>> designed_in_scenario;
  std::string out_dir;
  bool save_trajectories = false;
  bool compare_with_full = false;  ///< full and at least one other model: diff columns
  const std::atomic<bool>* stop = nullptr;  ///< set on SIGINT/SIGTERM: runs throw Interrupted
  /// Serializes the designs of sweep points that change a controller's Q, R, poles or eta
  /// (SLICOT runs in one thread at a time).
  std::shared_ptr<std::mutex> design_lock = std::make_shared<std::mutex>();
};

/// The sweep and diff columns of this experiment's runs.csv and bisection.csv.
RecordLayout record_layout(const RunContext& context);
/// The trajectory file of a run, relative to the output folder.
std::string trajectory_path(const RunContext& context, const RunGroup& group, int model);

/// The recovery criterion of bisections and recovery maps: the run finished ok and the tilt
/// ended inside +-0.01 rad for good.
bool recovered(RecordStatus status, const RunMetrics& metrics);

/// RMS and max |a - b| per state over the samples both trajectories have (same output
/// grid); nullopt without a common sample.
std::optional<std::pair<std::array<double, 6>, std::array<double, 6>>> diffs_against(
    const Trajectory& a, const Trajectory& b);

/// A simulated run before it becomes a record.
struct RunOutcome {
  RecordStatus status = RecordStatus::ok;
  std::string reason;  ///< one line
  Trajectory trajectory;
  RunMetrics metrics;
  std::optional<double> closed_loop_max_real;  ///< 1/s; set once the linear loop is known
  TrajectoryDescription description;  ///< for the trajectory's sidecar (set when saved)
};

/// The runs.csv record of model `model` of group `group` from its outcome and, when the
/// experiment compares with full, the outcome of full (nullptr for full itself).
RunRecord run_record(const RunContext& context, const RunGroup& group, int model,
                     const RunOutcome& outcome, const RunOutcome* full);

class Worker {
 public:
  explicit Worker(const RunContext& context) : context_(context) {}
  /// One record per model, in model order; saves the trajectories when the context asks.
  /// Failures are records with status error; throws only Interrupted (the group is then
  /// incomplete and not recorded) or a trajectory write failure.
  std::vector<RunRecord> run_group(const RunGroup& group);
  /// The bisection record of (group, model). Throws only Interrupted.
  BisectionRecord bisect(const RunGroup& group, int model);

 private:
  /// The plant for `model` with `robot`: a cached one for the nominal robot, else a new one.
  Plant& plant(const std::string& model, const RobotParams& robot,
               std::unique_ptr<Plant>& scratch);

  /// The simulations of a group, one outcome per model.
  std::vector<RunOutcome> simulate_group(const RunGroup& group);
  /// One model's run of a group whose setup succeeded.
  RunOutcome simulate_model(const RunGroup& group, const RunSetup& setup, bool nominal, int model);

  const RunContext& context_;
  std::map<std::string, std::unique_ptr<Plant>> nominal_plants_;
};

}  // namespace twip
