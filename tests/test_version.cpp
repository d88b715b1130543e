// The one version string (twip/version.hpp) everywhere it is shown, twip merge and --resume
// refusing folders of another version, and the default thread count (twip/cpu_count.hpp).
#include <sched.h>

#include <cstdlib>
#include <regex>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "test_support.hpp"
#include "twip/cpu_count.hpp"
#include "twip/version.hpp"

namespace {

using twip::testing::RunResult;

constexpr const char* kStudy = R"(name: tiny
robot: ROBOT
models: [reduced]
controllers:
  - {name: lqr, type: lqr, control_dt: 0.002}
scenarios:
  - {name: tilt, x0: {pitch: 0.1}, duration: 0.2, sample_dt: 0.01}
sweeps:
  - {param: payload.mass, values: [0, 0.5]}
)";

class Version : public twip::testing::ScratchDirTest {
 protected:
  RunResult run(const std::vector<std::string>& args) { return twip::testing::run_cli(args, dir_); }
  void write_study() {
    std::string text = kStudy;
    text.replace(text.find("ROBOT"), 5, twip::testing::source_file("models/paper.yaml"));
    write("tiny.yaml", text);
  }
  /// Rewrites twip_version in DIR/experiment.json as another twip would have written it.
  void pretend_other_version(const std::string& dir) {
    auto j = nlohmann::json::parse(twip::testing::slurp(path(dir + "/experiment.json")));
    j["twip_version"] = "0.0.1";
    write(dir + "/experiment.json", j.dump(2) + "\n");
  }
};

TEST_F(Version, IsOneWellFormedStringPrintedByTwipVersion) {
  const std::string v = twip::version();
  // X.Y.Z, then an optional PEP 440 local part (+N.gHASH, +gHASH, .dirty).
  EXPECT_TRUE(std::regex_match(v, std::regex(R"(\d+\.\d+\.\d+(\+[0-9a-z]+(\.[0-9a-z]+)*)?)"))) << v;
  const RunResult r = run({"--version"});
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  EXPECT_EQ(r.out, "twip " + v + "\n");
}

TEST_F(Version, ExperimentJsonCarriesItBesideTheFormatVersion) {
  write_study();
  const RunResult r = run({"run", "tiny.yaml", "-o", "out", "--quiet", "--no-report"});
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  const auto j = nlohmann::json::parse(twip::testing::slurp(path("out/experiment.json")));
  EXPECT_EQ(j["twip_version"], twip::version());
  EXPECT_TRUE(j.contains("format_version"));
  const RunResult dump = run({"run", "tiny.yaml", "--dump"});
  ASSERT_EQ(dump.exit_code, 0) << describe(dump);
  EXPECT_EQ(nlohmann::json::parse(dump.out)["twip_version"], twip::version());
}

TEST_F(Version, MergeRefusesShardsOfAnotherTwipVersionNamingBoth) {
  write_study();
  for (const char* shard : {"1/2", "2/2"})
    ASSERT_EQ(run({"run", "tiny.yaml", "--shard", shard, "-o", std::string("s") + shard[0],
                   "--quiet", "--no-report"})
                  .exit_code,
              0);
  pretend_other_version("s2");
  const RunResult r = run({"merge", "-o", "m2", "s1", "s2", "--quiet"});
  EXPECT_EQ(r.exit_code, 2) << describe(r);
  EXPECT_NE(r.err.find("twip_version"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("0.0.1"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(twip::version()), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(path("m2/runs.csv")));
}

TEST_F(Version, ResumeRefusesAFolderOfAnotherTwipVersion) {
  write_study();
  ASSERT_EQ(run({"run", "tiny.yaml", "-o", "out", "--quiet", "--no-report"}).exit_code, 0);
  pretend_other_version("out");
  const RunResult r = run({"run", "tiny.yaml", "-o", "out", "--resume", "--quiet"});
  EXPECT_EQ(r.exit_code, 2) << describe(r);
  EXPECT_NE(r.err.find("another twip version"), std::string::npos) << r.err;
}

TEST(UsableCpus, IsTheAffinityMaskAtMost) {
  cpu_set_t set;
  CPU_ZERO(&set);
  ASSERT_EQ(sched_getaffinity(0, sizeof(set), &set), 0);
  EXPECT_GE(twip::usable_cpus(), 1);
  EXPECT_LE(twip::usable_cpus(), CPU_COUNT(&set));
}

TEST_F(Version, CgroupQuotaIsTheTightestOfTheCgroupAndItsAncestors) {
  namespace fs = std::filesystem;
  // v2: /proc/self/cgroup "0::/job/step", cpu.max in the step and in the job.
  write("v2.cgroup", "0::/job/step\n");
  fs::create_directories(path("v2/job/step"));
  write("v2/job/step/cpu.max", "250000 100000\n");  // 2.5 CPUs -> 3
  EXPECT_EQ(twip::cgroup_cpu_quota(path("v2.cgroup"), path("v2")), 3);
  write("v2/job/cpu.max", "100000 100000\n");  // the job's 1 CPU is tighter
  EXPECT_EQ(twip::cgroup_cpu_quota(path("v2.cgroup"), path("v2")), 1);
  write("v2/job/cpu.max", "max 100000\n");
  write("v2/job/step/cpu.max", "max 100000\n");
  EXPECT_EQ(twip::cgroup_cpu_quota(path("v2.cgroup"), path("v2")), 0);  // no limit
  // v1: the cpu controller's cgroup, cfs quota / period; -1 = none; garbage is no limit.
  write("v1.cgroup", "5:memory:/x\n4:cpu,cpuacct:/slurm/job7\n0::/\n");
  fs::create_directories(path("v1/cpu,cpuacct/slurm/job7"));
  write("v1/cpu,cpuacct/slurm/job7/cpu.cfs_quota_us", "400000\n");
  write("v1/cpu,cpuacct/slurm/job7/cpu.cfs_period_us", "100000\n");
  EXPECT_EQ(twip::cgroup_cpu_quota(path("v1.cgroup"), path("v1")), 4);
  write("v1/cpu,cpuacct/slurm/job7/cpu.cfs_quota_us", "-1\n");
  EXPECT_EQ(twip::cgroup_cpu_quota(path("v1.cgroup"), path("v1")), 0);
  write("v1/cpu,cpuacct/slurm/job7/cpu.cfs_quota_us", "lots\n");
  EXPECT_EQ(twip::cgroup_cpu_quota(path("v1.cgroup"), path("v1")), 0);
  EXPECT_EQ(twip::cgroup_cpu_quota(path("missing"), path("v1")), 0);
}

TEST_F(Version, RunWithoutJobsUsesTheCpusTasksetAllows) {
  if (std::system("command -v taskset >/dev/null 2>&1") != 0) GTEST_SKIP() << "no taskset";
  write_study();
  const std::string command = "cd '" + dir_.string() +
                              "' && taskset -c 0 '" TWIP_CLI
                              "' run tiny.yaml -o out --no-report 2> log.txt";
  ASSERT_EQ(std::system(command.c_str()), 0) << twip::testing::slurp(path("log.txt"));
  const std::string log = twip::testing::slurp(path("log.txt"));
  EXPECT_NE(log.find(" on 1 thread\n"), std::string::npos) << log;
}

}  // namespace
