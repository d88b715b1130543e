#pragma once
// The number of CPUs this process may use: the default thread count of `twip run` and
// twip.run_experiment (docs/cluster.md). Unlike std::thread::hardware_concurrency it honours
// CPU affinity (taskset, Slurm's task binding) and a cgroup CPU quota (containers, Slurm's
// cgroup limits), so jobs on shared nodes do not oversubscribe.

#include <string>

namespace twip {

/// min(CPUs in the affinity mask, cgroup_cpu_quota() when there is one), at least 1.
int usable_cpus();

/// ceil(quota / period) of the tightest CPU limit of the process's cgroup and its ancestors
/// (v2 cpu.max; v1 cpu.cfs_quota_us / cpu.cfs_period_us); 0 when there is none or it cannot
/// be read. The paths are parameters for the tests.
int cgroup_cpu_quota(const std::string& proc_cgroup = "/proc/self/cgroup",
                     const std::string& cgroup_mount = "/sys/fs/cgroup");

}  // namespace twip
