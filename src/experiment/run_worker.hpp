#pragma once
// Executes the runs of one group (or one bisection) => table rows. One Worker per thread: it
// owns its plants; the shared RunContext is read-only once built.
#include <atomic>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "twip/experiment/run_plan.hpp"
#include "twip/models/plant.hpp"
#include "twip/sim/metrics.hpp"

namespace twip {

/// A controller's gain as designed (main thread, SLICOT) for one run model.
struct DesignedController {
  std::string design_model;
  LinearModel design;  ///< the design model's linearization (nominal robot)
  GainMatrix K = GainMatrix::Zero();
};

struct RunContext {
  const Experiment* experiment = nullptr;
  const RunPlan* plan = nullptr;
  std::map<std::string, LinearModel> nominal_linearizations;  ///< by model name
  std::vector<std::vector<DesignedController>> designed;      ///< [controller][model index]
  std::string out_dir;
  bool save_trajectories = false;
  bool compare_with_full = false;  ///< full and at least one other model: diff columns
  const std::atomic<bool>* stop = nullptr;  ///< set on SIGINT/SIGTERM: runs throw Interrupted
};

/// runs.csv columns for this experiment.
std::vector<std::string> runs_header(const RunContext& context);
/// bisection.csv columns.
std::vector<std::string> bisection_header(const RunContext& context);
/// The trajectory file of a run, relative to the output folder.
std::string trajectory_path(const RunContext& context, const RunGroup& group, int model);

/// The recovery criterion of bisections and recovery maps: the run finished ok and the tilt
/// ended inside +-0.01 rad for good.
bool recovered(const std::string& status, const RunMetrics& metrics);

class Worker {
 public:
  explicit Worker(const RunContext& context) : context_(context) {}
  /// One row per model, in model order. Failures are rows with status error; throws only
  /// Interrupted (the group is then incomplete and not recorded).
  std::vector<std::vector<std::string>> run_group(const RunGroup& group);
  /// One bisection row for (group, model). Throws only Interrupted.
  std::vector<std::string> bisect(const RunGroup& group, int model);

 private:
  /// The plant for `model` with `robot`: a cached one for the nominal robot, else a new one.
  Plant& plant(const std::string& model, const RobotParams& robot,
               std::unique_ptr<Plant>& scratch);

  const RunContext& context_;
  std::map<std::string, std::unique_ptr<Plant>> nominal_plants_;
};

}  // namespace twip
