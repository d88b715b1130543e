// usable_cpus: sched_getaffinity and the cgroup (v2 cpu.max, v1 cpu.cfs_quota_us) CPU quota.
#include "twip/cpu_count.hpp"

#include <sched.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

namespace twip {
namespace {

/// The CPUs of the affinity mask (0 when it cannot be read).
int affinity_cpus() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof(set), &set) != 0) return 0;
  return CPU_COUNT(&set);
}

/// The process's cgroup path below the hierarchy root (v2: the "0::" line) from a
/// /proc/PID/cgroup file.
std::string cgroup_path(const std::string& proc_cgroup, const std::string& controller) {
  std::ifstream in(proc_cgroup);
  std::string line;
  while (std::getline(in, line)) {
    const size_t first = line.find(':'), second = line.find(':', first + 1);
    if (first == std::string::npos || second == std::string::npos) continue;
    const std::string list = line.substr(first + 1, second - first - 1);
    if (controller.empty() ? list.empty()
                           : ("," + list + ",").find("," + controller + ",") != std::string::npos)
      return line.substr(second + 1);
  }
  return "";
}

/// A number from a cgroup file (false for "max", garbage or none).
bool read_number(std::istream& in, double& value) {
  std::string word;
  if (!(in >> word)) return false;
  std::istringstream text(word);
  return static_cast<bool>(text >> value) && text.eof();
}

}  // namespace

int cgroup_cpu_quota(const std::string& proc_cgroup, const std::string& cgroup_mount) {
  int limit = 0;
  auto consider = [&limit](double quota, double period) {
    if (quota > 0 && period > 0) {
      const int cpus = std::max(1, static_cast<int>(std::ceil(quota / period - 1e-9)));
      limit = limit == 0 ? cpus : std::min(limit, cpus);
    }
  };
  // v2: cpu.max "QUOTA PERIOD" (or "max PERIOD") of the cgroup and each ancestor.
  for (std::string path = cgroup_path(proc_cgroup, ""); !path.empty();) {
    std::ifstream in(cgroup_mount + path + (path.back() == '/' ? "" : "/") + "cpu.max");
    double quota = 0, period = 0;
    if (read_number(in, quota) && read_number(in, period)) consider(quota, period);
    if (path == "/") break;
    path = path.substr(0, std::max<size_t>(1, path.rfind('/')));
  }
  // v1: cpu.cfs_quota_us (-1 = none) and cpu.cfs_period_us of the cpu controller's cgroup.
  const std::string v1 = cgroup_path(proc_cgroup, "cpu");
  for (const std::string root : {cgroup_mount + "/cpu,cpuacct", cgroup_mount + "/cpu"}) {
    std::ifstream quota(root + v1 + "/cpu.cfs_quota_us"), period(root + v1 + "/cpu.cfs_period_us");
    double q = 0, p = 0;
    if (read_number(quota, q) && read_number(period, p)) {
      consider(q, p);
      break;
    }
  }
  return limit;
}

int usable_cpus() {
  int cpus = affinity_cpus();
  if (cpus <= 0) cpus = static_cast<int>(std::thread::hardware_concurrency());
  const int quota = cgroup_cpu_quota();
  if (quota > 0) cpus = cpus > 0 ? std::min(cpus, quota) : quota;
  return std::max(1, cpus);
}

}  // namespace twip
