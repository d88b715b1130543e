#pragma once
/// @file Many runs of one specification at once (twip.simulate_many, issue 28 part 5): each
/// run the run pipeline's stages with its own initial state and robot, on worker threads.
///
/// Run i is exactly run_pipeline() of `base` with scenario.initial_state = initial_states[i]
/// (when given) and robot = robots[i] (when given): the same design (on its own robot unless
/// the controller's design_robot says otherwise), controller, plant and metrics. Designs and
/// controller builds run SLICOT, one thread at a time (a lock of this call); with no robots
/// given the design is made once. Results do not depend on the number of threads.
#include <atomic>
#include <functional>
#include <vector>

#include "twip/experiment/run_pipeline.hpp"

namespace twip {

struct BatchSpecification {
  RunSpecification base;
  std::vector<State> initial_states;  ///< empty, or one per run
  std::vector<RobotParams> robots;    ///< empty, or one per run
  int jobs = 0;                       ///< threads; 0 = usable_cpus()
};

/// The number of runs: the size of initial_states or robots (equal when both are given).
/// @throws InputError naming `source` when both are empty or their sizes differ.
long batch_size(const BatchSpecification& batch, const std::string& source);

/// Runs every run and hands each to `done(i, run)` on the thread that ran it (at most `jobs`
/// at a time, in no particular order): the caller keeps what it needs, so memory stays that of
/// `jobs` trajectories. The first exception of any run (InputError of an impossible design,
/// Interrupted when `stop` is set, ...) stops the others and is rethrown here after every
/// thread has joined.
void run_batch(const BatchSpecification& batch, const std::atomic<bool>* stop,
               const std::function<void(long, MeasuredRun&&)>& done);

}  // namespace twip
