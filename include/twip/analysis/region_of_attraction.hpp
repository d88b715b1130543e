#pragma once
/// @file Regions of attraction of the saturated closed loop (docs/robustness.md).
///
/// Outer estimate, by simulation through the one run pipeline (twip/experiment/
/// run_pipeline.hpp, as `twip simulate` runs): the limit along rays of initial states
/// (bisection), 2-D recovery maps with their boundary traced by rays, and a Monte-Carlo
/// volume in a box with a Wilson confidence interval. Every simulation is judged by one
/// stated RecoveryCriterion. Inner estimate, certified: twip/analysis/roa_certificate.hpp.
#include <array>
#include <cstdint>
#include <functional>
#include <mutex>
#include <string>
#include <vector>

#include "twip/experiment/run_pipeline.hpp"

namespace twip {

/// When a run from x0 counts as recovered: it ran its whole duration with status ok (never
/// past the fall limit, not diverged, not lifted or slipped) and its final state is back at
/// upright rest within these tolerances. Position s and heading are not judged (the loop
/// brings them back too, but slowly and a displaced rest is still upright rest).
struct RecoveryCriterion {
  double pitch_rad = 1e-3;           ///< |pitch(T)| <=
  double pitch_rate_radps = 1e-2;    ///< |pitch_rate(T)| <=
  double v_mps = 1e-2;               ///< |v(T)| <=
  double heading_rate_radps = 1e-2;  ///< |heading_rate(T)| <=
  double duration_s = 10.0;          ///< T, the run's length, s
  double fall_pitch_rad = 1.2;       ///< the run fails once |pitch| passes this, rad
};

/// Throws InputError(source, key_prefix + field, ...) for a non-positive or non-finite field.
void validate_recovery_criterion(const RecoveryCriterion& c, const std::string& source,
                                 const std::string& key_prefix);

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
/// max_saturated_s is set to 0 so that only the criterion judges a run. Thread-safe.
class RecoverySimulator {
 public:
  RecoverySimulator(RunSpecification spec, RecoveryCriterion criterion);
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
  mutable std::mutex build_lock_;  ///< building may design (lqg, lqi): one thread at a time
};

/// A ray search: x0 = a d for a >= 0. The bracket starts at [0, initial_scale] and doubles
/// until a run fails or a passes max_scale; then bisection to relative_tolerance.
struct RaySearch {
  double initial_scale = 0.05;
  double max_scale = 100.0;
  double relative_tolerance = 1e-3;
  int max_midpoints = 60;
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

/// A 2-D recovery map: initial states x = x_base with x[axis_x], x[axis_y] on a grid, plus
/// the boundary traced along `boundary_rays` rays of the plane at equal angles (in the
/// coordinates scaled by the grid's half-widths, so the angles cover the picture evenly).
struct SliceRequest {
  int axis_x = kPitch, axis_y = kPitchRate;
  double x_min = -0.3, x_max = 0.3, y_min = -3.0, y_max = 3.0;
  int nx = 21, ny = 21;
  int boundary_rays = 16;  ///< 0 = none
  State base = State::Zero();
};
struct Slice {
  SliceRequest request;
  std::vector<double> xs, ys;           ///< grid coordinates
  std::vector<std::uint8_t> recovered;  ///< ny rows of nx: recovered[j * nx + i] at (xs[i], ys[j])
  std::vector<RayLimit> boundary;       ///< directions in the plane (other components 0)
};
Slice recovery_slice(const RecoverySimulator& sim, const SliceRequest& request,
                     const RaySearch& search, int jobs);

/// A Monte-Carlo estimate of the region's volume inside the box [low, high] (components with
/// low = high are fixed, not sampled; the volume is that of the sampled components).
struct VolumeRequest {
  State low = State::Zero(), high = State::Zero();
  long samples = 200;
  std::uint64_t seed = 1;
  double confidence = 0.95;  ///< of the Wilson score interval
};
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
