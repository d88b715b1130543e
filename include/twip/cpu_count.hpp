#pragma once
// The number of CPUs this process may use: the default thread count of `twip run` and
// twip.run_experiment (docs/cluster.md). Unlike std::thread::hardware_concurrency it honours
// CPU affinity (taskset, Slurm's task binding) and a cgroup CPU quota (containers, Slurm's
// cgroup limits), so jobs on shared nodes do not oversubscribe.

namespace twip {

/// min(CPUs in the affinity mask, ceil(cgroup quota / period)), at least 1.
int usable_cpus();

}  // namespace twip
