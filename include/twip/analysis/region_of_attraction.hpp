#pragma once
/// @file Regions of attraction of the saturated closed loop (docs/robustness.md).
///
/// Outer estimate, by simulation through the one run pipeline (twip/experiment/
/// run_pipeline.hpp, as `twip simulate` runs): the limit along rays of initial states
/// (bisection), 2-D recovery maps with their boundary traced by rays, and a Monte-Carlo
/// volume in a box with a Wilson confidence interval. Every simulation is judged by one
/// stated RecoveryCriterion. Inner estimate, certified: twip/analysis/roa_certificate.hpp.
#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <mutex>
#include <string>
#include <vector>

#include "twip/analysis/roa_requests.hpp"
#include "twip/experiment/run_pipeline.hpp"

namespace twip {

/// The verdict on one run.
struct RecoveryVerdict {
  bool recovered = false;
  RunStatus status = RunStatus::ok;
  std::string reason;  ///< why not (empty when recovered)
};
RecoveryVerdict judge_recovery(const Trajectory& trajectory, const RecoveryCriterion& criterion);

/// One closed loop whose runs from many initial states are judged: the controller is designed
/// once (design_controller, as run_pipeline does), each run builds it (build_run_controller)
/// and a plant of its own and simulates under run_measured. `spec.scenario` supplies
/// everything but the initial state, the duration and the fall limit (the criterion's);
/// max_saturated_s is set to 0 so that only the criterion judges a run. `stop`: every run's
/// cancel flag (simulate() throws Interrupted once it is set). Thread-safe.
class RecoverySimulator {
 public:
  RecoverySimulator(RunSpecification spec, RecoveryCriterion criterion,
                    const std::atomic<bool>* stop = nullptr);
  /// The run from x0 (canonical state order), judged.
  RecoveryVerdict attempt(const State& x0) const;
  /// The run from x0 itself (the same pipeline), for figures and cross-checks.
  Trajectory trajectory(const State& x0) const;
  const RecoveryCriterion& criterion() const { return criterion_; }
  const DesignedController& designed() const { return designed_; }
  const RunSpecification& spec() const { return spec_; }

 private:
  RunSpecification spec_;
  RecoveryCriterion criterion_;
  DesignedController designed_;
  const std::atomic<bool>* stop_ = nullptr;
  mutable std::mutex build_lock_;  ///< building may design (lqg, lqi): one thread at a time
};

/// The limit along one ray. Regions of attraction need not be star-shaped: this is the first
/// boundary crossing the bracket finds, the largest a with a recovered run below a failed one.
struct RayLimit {
  State direction = State::Zero();
  double largest_recovered = 0.0;  ///< a
  double smallest_failed = 0.0;    ///< a; +inf when recovered up to max_scale
  int simulations = 0;
  std::string failure;  ///< the verdict at smallest_failed
};
RayLimit ray_limit(const RecoverySimulator& sim, const State& direction, const RaySearch& search);
/// The same search over any judge of initial states (a closed-form region in the tests).
using RecoveryOracle = std::function<RecoveryVerdict(const State&)>;
RayLimit ray_limit(const RecoveryOracle& attempt, const State& direction, const RaySearch& search);

/// Rays in parallel (`jobs` threads; the same result for any jobs).
std::vector<RayLimit> ray_limits(const RecoverySimulator& sim, const std::vector<State>& directions,
                                 const RaySearch& search, int jobs);

struct Slice {
  SliceRequest request;
  std::vector<double> xs, ys;           ///< grid coordinates
  std::vector<std::uint8_t> recovered;  ///< ny rows of nx: recovered[j * nx + i] at (xs[i], ys[j])
  std::vector<RayLimit> boundary;       ///< directions in the plane (other components 0)
};
Slice recovery_slice(const RecoverySimulator& sim, const SliceRequest& request,
                     const RaySearch& search, int jobs);

struct VolumeEstimate {
  long samples = 0, recovered = 0;
  double fraction = 0.0;                           ///< recovered / samples
  double fraction_low = 0.0, fraction_high = 0.0;  ///< Wilson score interval
  double box_volume = 0.0;                         ///< product of the sampled widths (SI units)
  double volume = 0.0, volume_low = 0.0, volume_high = 0.0;
};
/// Sample k's component i is low_i + (high_i - low_i) u with u from the counter-based
/// generator (seed, k, i): the samples do not depend on the thread count.
VolumeEstimate roa_volume(const RecoverySimulator& sim, const VolumeRequest& request, int jobs);

/// The Wilson score interval of a binomial proportion k/n at `confidence` (0 < c < 1).
std::array<double, 2> wilson_interval(long k, long n, double confidence);

/// Runs fn(0..count-1) on `jobs` threads (the runner's run_units loop); exceptions rethrown.
void parallel_indices(long count, int jobs, const std::function<void(long)>& fn);

}  // namespace twip
