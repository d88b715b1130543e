#pragma once
// The runner's parallel loop and its progress line: units (a group of runs, one bisection)
// run on worker threads and reach one sink in unit order.
#include <chrono>
#include <functional>
#include <ostream>
#include <string>
#include <vector>

#include "run_worker.hpp"

namespace twip {

/// "runs 120/1000 (12%), 3 not ok, 4.1 s, ETA 30 s" at most every two seconds, and at the end.
class Progress {
 public:
  Progress(std::ostream& log, std::string what, long total, bool enabled)
      : log_(log), what_(std::move(what)), total_(total), enabled_(enabled) {}
  void add(long done_units, long failures);
  long failures() const { return failures_; }

 private:
  using Clock = std::chrono::steady_clock;
  std::ostream& log_;
  std::string what_;
  long total_, done_ = 0, failures_ = 0;
  bool enabled_;
  Clock::time_point start_ = Clock::now(), last_ = Clock::now();
};

/// What one unit hands the sink: the records of a group's runs, or of one bisection (none
/// when the unit has nothing to do).
struct UnitOutput {
  std::vector<RunRecord> runs;
  std::vector<BisectionRecord> bisections;
};

/// Runs units 0..count-1 on `jobs` threads and hands their outputs to `sink` in unit order, so
/// the output is the same for any number of threads. Workers stay at most `window` units
/// ahead of the sink: memory is bounded whatever the number of units. When the context's
/// stop flag is set, no unit starts and running ones end (Interrupted); the units finished so
/// far still reach the sink, in order. Returns false when interrupted. An exception from a
/// unit other than Interrupted (a trajectory file that cannot be written, bad_alloc) or from
/// the sink stops every worker and is rethrown here once they have joined: an exception must
/// never leave a std::thread (std::terminate: no message, temporary files left behind).
bool run_units(const RunContext& context, long count, int jobs,
               const std::function<UnitOutput(Worker&, long)>& unit,
               const std::function<void(const UnitOutput&)>& sink);

}  // namespace twip
