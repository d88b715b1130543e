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

/// This process's cgroup path below the hierarchy root (v2: the "0::" line).
std::string cgroup_path(const std::string& controller) {
  std::ifstream in("/proc/self/cgroup");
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

/// ceil(quota / period) of a cgroup's CPU limit, 0 for none (or unreadable). Looks at the
/// process's own cgroup and its ancestors, as the kernel applies each of them.
int quota_cpus() {
  int limit = 0;
  auto consider = [&limit](double quota, double period) {
    if (quota > 0 && period > 0) {
      const int cpus = std::max(1, static_cast<int>(std::ceil(quota / period - 1e-9)));
      limit = limit == 0 ? cpus : std::min(limit, cpus);
    }
  };
  for (std::string path = cgroup_path(""); !path.empty();) {  // v2
    std::ifstream in("/sys/fs/cgroup" + path + (path.back() == '/' ? "" : "/") + "cpu.max");
    std::string quota;
    double period = 0;
    if (in >> quota >> period && quota != "max") consider(std::stod(quota), period);
    if (path == "/") break;
    path = path.substr(0, std::max<size_t>(1, path.rfind('/')));
  }
  const std::string v1 = cgroup_path("cpu");
  for (const std::string root : {"/sys/fs/cgroup/cpu,cpuacct", "/sys/fs/cgroup/cpu"}) {
    std::ifstream quota(root + v1 + "/cpu.cfs_quota_us"), period(root + v1 + "/cpu.cfs_period_us");
    double q = 0, p = 0;
    if (quota >> q && period >> p) {
      consider(q, p);
      break;
    }
  }
  return limit;
}

}  // namespace

int usable_cpus() {
  int cpus = affinity_cpus();
  if (cpus <= 0) cpus = static_cast<int>(std::thread::hardware_concurrency());
  const int quota = quota_cpus();
  if (quota > 0) cpus = cpus > 0 ? std::min(cpus, quota) : quota;
  return std::max(1, cpus);
}

}  // namespace twip
