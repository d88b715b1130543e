#include "run_units.hpp"

#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <map>
#include <mutex>
#include <thread>

namespace twip {

void Progress::add(long done_units, long failures) {
  done_ += done_units;
  failures_ += failures;
  const auto now = Clock::now();
  if (!enabled_ || (done_ < total_ && now - last_ < std::chrono::seconds(2))) return;
  last_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  char line[160];
  std::snprintf(line, sizeof line, "twip: %s %ld/%ld (%.0f%%), %ld not ok, %.1f s", what_.c_str(),
                done_, total_, 100.0 * done_ / std::max(1L, total_), failures_, elapsed);
  log_ << line;
  if (done_ < total_ && done_ > 0)
    log_ << ", ETA " << std::lround(elapsed / done_ * (total_ - done_)) << " s";
  log_ << "\n" << std::flush;
}

namespace {

/// The shared state of one run_units call: workers take units, the calling thread delivers.
class UnitLoop {
 public:
  UnitLoop(const RunContext& context, long count, int jobs,
           const std::function<UnitOutput(Worker&, long)>& unit,
           const std::function<void(const UnitOutput&)>& sink)
      : context_(context), count_(count), window_(32L * jobs), running_(jobs), unit_(unit), sink_(sink) {}

  /// A worker thread: units until none is left, the stop flag or a failure.
  void work() {
    try {
      Worker worker(context_);
      for (long k; take(k);) {
        UnitOutput out = unit_(worker, k);
        std::lock_guard<std::mutex> lock(mutex_);
        done_.emplace(k, std::move(out));
        changed_.notify_all();
      }
    } catch (const Interrupted&) {
    } catch (...) {
      fail(std::current_exception());
    }
    std::lock_guard<std::mutex> lock(mutex_);
    --running_;
    changed_.notify_all();
  }

  /// The calling thread: outputs to the sink in unit order. True when every unit arrived.
  bool deliver_in_order() {
    for (UnitOutput out; next_in_order(out);) {
      deliver(out);
      std::lock_guard<std::mutex> lock(mutex_);
      ++written_;
      changed_.notify_all();
    }
    return written_ == count_;
  }

  /// After the join: rethrows a failure, else delivers units finished after a gap.
  void finish() {
    if (failure_) std::rethrow_exception(failure_);
    for (const auto& [k, out] : done_) deliver(out);  // finished after the gap, still in order
    if (failure_) std::rethrow_exception(failure_);
  }

 private:
  bool stopped() const { return context_.stop && context_.stop->load(); }

  bool take(long& k) {
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait(lock, [&] {
      return next_ >= count_ || next_ < written_ + window_ || stopped() || failure_;
    });
    if (next_ >= count_ || stopped() || failure_) return false;
    k = next_++;
    return true;
  }

  bool next_in_order(UnitOutput& out) {
    if (written_ >= count_) return false;
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait(lock, [&] { return done_.count(written_) > 0 || running_ == 0 || failure_; });
    if (failure_ || !done_.count(written_)) return false;  // failed, or interrupted before this unit
    out = std::move(done_[written_]);
    done_.erase(written_);
    return true;
  }

  void deliver(const UnitOutput& out) {
    try {
      sink_(out);
    } catch (...) {
      fail(std::current_exception());
    }
  }

  void fail(std::exception_ptr e) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!failure_) failure_ = std::move(e);
    changed_.notify_all();
  }

  const RunContext& context_;
  const long count_, window_;
  int running_;
  const std::function<UnitOutput(Worker&, long)>& unit_;
  const std::function<void(const UnitOutput&)>& sink_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::map<long, UnitOutput> done_;
  long next_ = 0, written_ = 0;
  std::exception_ptr failure_;  // the first one, from a worker or the sink; guarded by mutex_
};

}  // namespace

bool run_units(const RunContext& context, long count, int jobs,
               const std::function<UnitOutput(Worker&, long)>& unit,
               const std::function<void(const UnitOutput&)>& sink) {
  UnitLoop loop(context, count, jobs, unit, sink);
  std::vector<std::thread> threads;
  threads.reserve(jobs);
  for (int i = 0; i < jobs; ++i) threads.emplace_back([&loop] { loop.work(); });
  const bool complete = loop.deliver_in_order();
  for (auto& t : threads) t.join();
  loop.finish();
  return complete;
}

}  // namespace twip
