#pragma once
// The process's CPU time (user + system, all threads), s: what the benchmarks report, since
// wall time on the shared machine measures the other builds as well.
#include <time.h>

namespace twip::bench {

inline double process_cpu_s() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

}  // namespace twip::bench
