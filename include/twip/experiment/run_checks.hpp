#pragma once
/// @file The checks of run options shared by `twip run` and twip.run_experiment.
#include <string>

namespace twip {

/// The most worker threads a run takes (`--jobs`, twip.run_experiment's jobs).
inline constexpr int kMaxJobs = 1024;

/// The one check of a worker-thread count: 0 (all cores) or 1..kMaxJobs; InputError
/// "source: key: value: ..." otherwise.
void check_jobs(long jobs, const std::string& source, const std::string& key);

}  // namespace twip
