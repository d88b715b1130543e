// Many runs of one specification on worker threads (twip/experiment/run_batch.hpp).
#include "twip/experiment/run_batch.hpp"

#include <algorithm>
#include <exception>
#include <mutex>
#include <optional>
#include <thread>

#include "twip/cpu_count.hpp"
#include "twip/errors.hpp"

namespace twip {

long batch_size(const BatchSpecification& batch, const std::string& source) {
  const size_t states = batch.initial_states.size(), robots = batch.robots.size();
  if (states == 0 && robots == 0)
    throw input_error(source, "initial_states, robots", "", "give at least one of them (one entry per run)");
  if (states > 0 && robots > 0 && states != robots)
    throw input_error(source, "robots", std::to_string(robots) + " robots",
                      "must be as many as the initial states (" + std::to_string(states) + ")");
  return static_cast<long>(std::max(states, robots));
}

namespace {

/// The shared state of one batch: the next run to take, the design lock, the first failure.
class Batch {
 public:
  Batch(const BatchSpecification& spec, const std::atomic<bool>* stop,
        const std::function<void(long, MeasuredRun&&)>& done)
      : spec_(spec), stop_(stop), done_(done), count_(batch_size(spec, spec.base.site.source)) {
    if (spec.robots.empty()) shared_design_ = design_for(spec.base);  // one design for all
  }

  void work() {
    for (long i = next_++; i < count_ && !failed_; i = next_++) try {
        run(i);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(failure_lock_);
        if (!failure_) failure_ = std::current_exception();
        failed_ = true;
      }
  }
  long count() const { return count_; }
  void abandon() { failed_ = true; }  // no run starts any more
  void rethrow() const {
    if (failure_) std::rethrow_exception(failure_);
  }

 private:
  DesignedController design_for(const RunSpecification& s) const {
    return design_controller(s.controller, s.model, s.robot, s.options,
                             s.scenario.scenario.ground_slope_rad, s.given_K, s.site);
  }
  void run(long i) {
    RunSpecification s = spec_.base;
    if (!spec_.initial_states.empty()) s.scenario.scenario.initial_state = spec_.initial_states[i];
    if (!spec_.robots.empty()) s.robot = spec_.robots[i];
    std::optional<DesignedController> own;
    if (!shared_design_) {
      const std::lock_guard<std::mutex> lock(design_lock_);  // SLICOT: one thread at a time
      own = design_for(s);
    }
    done_(i, run_designed(s, shared_design_ ? *shared_design_ : *own, &design_lock_, stop_).run);
  }

  const BatchSpecification& spec_;
  const std::atomic<bool>* stop_;
  const std::function<void(long, MeasuredRun&&)>& done_;
  const long count_;
  std::optional<DesignedController> shared_design_;
  std::atomic<long> next_{0};
  std::atomic<bool> failed_{false};
  std::mutex design_lock_, failure_lock_;
  std::exception_ptr failure_;
};

}  // namespace

void run_batch(const BatchSpecification& spec, const std::atomic<bool>* stop,
               const std::function<void(long, MeasuredRun&&)>& done) {
  Batch batch(spec, stop, done);
  const int jobs = static_cast<int>(std::min<long>(batch.count(), spec.jobs > 0 ? spec.jobs : usable_cpus()));
  std::vector<std::thread> threads;
  threads.reserve(static_cast<size_t>(jobs));
  try {
    for (int k = 0; k < jobs; ++k) threads.emplace_back([&batch] { batch.work(); });
  } catch (...) {  // no thread for a worker: the started ones must still be joined
    batch.abandon();
    for (std::thread& t : threads) t.join();
    throw;
  }
  for (std::thread& t : threads) t.join();
  batch.rethrow();
}

}  // namespace twip
