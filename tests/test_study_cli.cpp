// End-to-end studies through the CLI: jobs-invariance, shard/merge equivalence byte for byte,
// reproducing one run, failing runs recorded, and an independent check of a bisection.
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "test_support.hpp"
#include "../src/experiment/reports/report.hpp"
#include "twip/controllers/state_feedback.hpp"
#include "twip/io/table.hpp"
#include "twip/models/models.hpp"
#include "twip/sim/metrics.hpp"
#include "twip/sim/simulate.hpp"

namespace {

namespace fs = std::filesystem;
using twip::testing::slurp;
using twip::testing::slurp_existing;
using twip::testing::describe;
using twip::testing::RunResult;
using twip::testing::source_file;

/// Two models (so the diff-against-full columns exist), a payload sweep, two scenarios with a
/// seeded noisy sensor, a bisection: every code path of the table writers, small and short.
const char* kSmallStudy = R"(name: small
robot: ROBOT
models: [reduced, full]
controllers:
  - {name: lqr, type: lqr, control_dt: 0.002}
  - {name: pp, type: pp, control_dt: 0.002, saturation: 40}
scenarios:
  - {name: tilt, x0: {pitch: 0.15}, duration: 0.6, sample_dt: 0.01}
  - name: push
    duration: 0.8
    sample_dt: 0.01
    measurement: {noise: {pitch: 0.002, pitch_rate: 0.02}, delay: 0.003}
    disturbances: [{type: impulse, t: 0.1, impulse: 0.05, height: 0.07}]
sweeps:
  - {param: payload.mass, values: [0, 0.7]}
seed: 11
bisection: {param: "scenario.disturbances[0].impulse", low: 0, high: 1, tolerance: 0.2, scenarios: [push]}
trajectories: all
)";

class StudyCli : public twip::testing::ScratchDirTest {
 protected:
  void SetUp() override {
    ScratchDirTest::SetUp();
    std::string text = kSmallStudy;
    text.replace(text.find("ROBOT"), 5, source_file("models/paper.yaml"));
    write("small.yaml", text);
  }
  RunResult run(const std::vector<std::string>& args) { return twip::testing::run_cli(args, dir_); }
  void run_ok(const std::vector<std::string>& args) {
    const RunResult r = run(args);
    ASSERT_EQ(r.exit_code, 0) << describe(r);
  }
};

TEST_F(StudyCli, JobsDoNotChangeAnyResultByte) {
  run_ok({"run", "small.yaml", "-o", "one", "--jobs", "1"});
  run_ok({"run", "small.yaml", "-o", "three", "--jobs", "3"});
  for (const char* file : {"runs.csv", "bisection.csv", "report.md", "experiment.json",
                           "linearizations.json", "trajectories/push_full_pp_p1.csv"})
    EXPECT_EQ(slurp_existing(path("one") / file), slurp_existing(path("three") / file)) << file;
  const twip::Table runs = twip::read_csv_file(path("one/runs.csv"));
  EXPECT_EQ(runs.rows.size(), 2u * 2 * 2 * 2);  // points x scenarios x controllers x models
  EXPECT_GE(runs.column("max_diff_vs_full_pitch"), 0);
  EXPECT_GE(runs.column("payload.mass"), 0);
}

TEST_F(StudyCli, ShardsMergeToTheUnshardedBytes) {
  run_ok({"run", "small.yaml", "-o", "whole", "--jobs", "2"});
  for (const char* shard : {"1/3", "2/3", "3/3"}) {
    const std::string dir = std::string("shard") + shard[0];
    run_ok({"run", "small.yaml", "-o", dir, "--shard", shard, "--jobs", "1"});
    EXPECT_FALSE(fs::exists(path(dir) / "report.md")) << "a shard writes no report";
  }
  run_ok({"merge", "-o", "merged", "shard3", "shard1", "shard2"});  // any order
  for (const char* file : {"runs.csv", "bisection.csv", "report.md", "experiment.json",
                           "trajectories/tilt_reduced_lqr_p0.csv"})
    EXPECT_EQ(slurp_existing(path("whole") / file), slurp_existing(path("merged") / file)) << file;

  // A missing shard, a shard given twice, another experiment: refused, naming what is wrong.
  RunResult r = run({"merge", "-o", "bad1", "shard1", "shard2"});
  EXPECT_EQ(r.exit_code, 2) << describe(r);
  EXPECT_NE(r.err.find("missing"), std::string::npos) << r.err;
  r = run({"merge", "-o", "bad2", "shard1", "shard1", "shard2", "shard3"});
  EXPECT_EQ(r.exit_code, 2) << describe(r);
  EXPECT_NE(r.err.find("two shards"), std::string::npos) << r.err;
  run_ok({"run", "small.yaml", "-o", "other", "--shard", "1/3", "--set", "chassis_mass=1.2"});
  r = run({"merge", "-o", "bad3", "other", "shard2", "shard3"});
  EXPECT_EQ(r.exit_code, 2) << describe(r);
  EXPECT_NE(r.err.find("different experiment"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(path("bad3/runs.csv")));
}

TEST_F(StudyCli, OneRunIsReproducedFromFileIndexAndSeed) {
  run_ok({"run", "small.yaml", "-o", "all", "--jobs", "2", "--no-report"});
  const twip::Table all = twip::read_csv_file(path("all/runs.csv"));
  const size_t pick = 13;  // push scenario, point 1, noisy sensor
  ASSERT_EQ(all.cell(pick, "scenario"), "push");
  run_ok({"run", "small.yaml", "-o", "one", "--run", "13"});
  const twip::Table one = twip::read_csv_file(path("one/runs.csv"));
  bool found = false;
  for (size_t r = 0; r < one.rows.size(); ++r)
    if (one.cell(r, "run") == "13") {
      found = true;
      EXPECT_EQ(one.rows[r], all.rows[pick]);
    }
  EXPECT_TRUE(found);
  EXPECT_TRUE(fs::exists(path("one") / all.cell(pick, "trajectory")));
  const RunResult r = run({"run", "small.yaml", "-o", "x", "--run", "9999"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--run"), std::string::npos);
}

TEST_F(StudyCli, SeedChangesTheNoiseAndOnlyTheNoisyRuns) {
  run_ok({"run", "small.yaml", "-o", "a", "--jobs", "2", "--no-report"});
  std::string text = slurp(path("small.yaml"));
  text.replace(text.find("seed: 11"), 8, "seed: 12");
  write("small.yaml", text);
  run_ok({"run", "small.yaml", "-o", "b", "--jobs", "2", "--no-report"});
  const twip::Table a = twip::read_csv_file(path("a/runs.csv"));
  const twip::Table b = twip::read_csv_file(path("b/runs.csv"));
  // Otherwise the comparison below would pass on no rows or absent columns ("" == "").
  ASSERT_EQ(a.rows.size(), 2u * 2 * 2 * 2);  // points x scenarios x controllers x models
  ASSERT_EQ(b.rows.size(), a.rows.size());
  ASSERT_GE(a.column("scenario"), 0);
  ASSERT_GE(a.column("rms_voltage_V"), 0);
  ASSERT_GE(b.column("rms_voltage_V"), 0);
  size_t noisy_rows = 0;
  for (size_t r = 0; r < a.rows.size(); ++r) {
    const bool noisy = a.cell(r, "scenario") == "push";
    noisy_rows += noisy;
    EXPECT_FALSE(a.cell(r, "rms_voltage_V").empty()) << "row " << r;
    EXPECT_EQ(a.cell(r, "rms_voltage_V") == b.cell(r, "rms_voltage_V"), !noisy) << "row " << r;
  }
  EXPECT_EQ(noisy_rows, a.rows.size() / 2) << "half the runs are in the noisy push scenario";
}

TEST_F(StudyCli, ImpossibleSweepPointsAreRecordedAsErrorsNotDropped) {
  // Each value alone is possible (yaw 0.00805 <= pitch 0.0041 + roll 0.004); together with
  // pitch 0.004, yaw 0.00805 > 0.004 + 0.004 breaks the triangle inequality of the inertia.
  write("err.yaml", "name: err\nrobot: " + source_file("models/paper.yaml") +
                        "\nmodels: [reduced]\ncontrollers: [{name: lqr, type: lqr}]\n"
                        "scenario: {x0: {pitch: 0.1}, duration: 0.5}\nsweeps:\n"
                        "  - {param: robot.chassis_yaw_inertia, values: [0.00018, 0.00805]}\n"
                        "  - {param: robot.chassis_pitch_inertia, values: [0.0041, 0.004]}\n");
  const RunResult r = run({"run", "err.yaml", "-o", "out"});
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  const twip::Table t = twip::read_csv_file(path("out/runs.csv"));
  ASSERT_EQ(t.rows.size(), 4u);
  EXPECT_EQ(t.cell(0, "status"), "ok");
  EXPECT_EQ(t.cell(3, "status"), "error");
  EXPECT_NE(t.cell(3, "reason").find("triangle"), std::string::npos) << t.cell(3, "reason");
  EXPECT_TRUE(t.cell(3, "pitch_overshoot_rad").empty()) << "no metrics for a run that never ran";
  const std::string report = slurp(path("out/report.md"));
  EXPECT_NE(report.find("error"), std::string::npos);
}

TEST_F(StudyCli, BisectionLimitRecoversAndJustAboveItDoesNot) {
  // Largest initial tilt a 12 V LQR recovers from, bisected to 1 %; then checked by two
  // independent simulations at the bracket ends through the library.
  write("bis.yaml", "name: bis\nrobot: " + source_file("models/paper.yaml") +
                        "\nmodels: [reduced]\ncontrollers: [{name: lqr, type: lqr, saturation: 12}]\n"
                        "scenario: {duration: 4}\n"
                        "bisection: {param: scenario.x0.pitch, low: 0.01, high: 1.0, tolerance: 0.01}\n");
  run_ok({"run", "bis.yaml", "-o", "out"});
  const twip::Table t = twip::read_csv_file(path("out/bisection.csv"));
  ASSERT_EQ(t.rows.size(), 1u);
  ASSERT_EQ(t.cell(0, "outcome"), "converged") << t.cell(0, "failure_at_smallest_failed");
  const double ok = *t.number(0, "largest_recovered"), bad = *t.number(0, "smallest_failed");
  EXPECT_LE(bad - ok, 0.01 * bad);
  std::cout << "[  figure  ] largest tilt recovered with 12 V LQR: " << ok << " rad\n";

  auto plant = twip::make_plant("reduced", twip::paper_robot_params(), {}, "test");
  twip::ControllerOptions options;
  options.saturation_V = 12;
  const twip::StateFeedback lqr("lqr", twip::testing::default_lqr_gain(plant->linearize()), options);
  auto recovered_from = [&](double pitch) {
    twip::Scenario s;
    s.duration_s = 4;
    s.initial_state[twip::kPitch] = pitch;
    const twip::Trajectory traj = twip::simulate(*plant, lqr, s);
    const twip::RunMetrics m = twip::compute_metrics(traj);
    return traj.status == twip::RunStatus::ok && m.pitch_settling_001rad_s.has_value();
  };
  EXPECT_TRUE(recovered_from(ok));
  EXPECT_FALSE(recovered_from(bad));
}

TEST_F(StudyCli, TwoSearchesEachBisectTheirOwnScenarioAndTheReportComparesToTheFirstController) {
  // The largest push on one scenario and the largest tilt on another, for two controllers:
  // each row has its search's param, and the report's share column is the ratio of the rows'
  // limits (recomputed here from bisection.csv).
  write("two.yaml", "name: two\nrobot: " + source_file("models/paper.yaml") +
                        "\nmodels: [reduced]\ncontrollers:\n  - {name: lqr, type: lqr, saturation: 12}\n"
                        "  - {name: pp, type: pp, saturation: 12}\n"
                        "scenarios:\n  - {name: tilt, duration: 3}\n"
                        "  - {name: push, duration: 3, disturbances: [{type: impulse, t: 0.5, impulse: 0.1, height: 0.07}]}\n"
                        "bisection:\n"
                        "  - {param: \"scenario.disturbances[0].impulse\", low: 0, high: 2, tolerance: 0.05, scenarios: [push]}\n"
                        "  - {param: scenario.x0.pitch, low: 0.01, high: 1.0, tolerance: 0.05, scenarios: [tilt]}\n");
  run_ok({"run", "two.yaml", "-o", "out"});
  const twip::Table t = twip::read_csv_file(path("out/bisection.csv"));
  ASSERT_EQ(t.rows.size(), 4u);  // (tilt, push) x (lqr, pp)
  std::map<std::pair<std::string, std::string>, double> limit;
  for (size_t r = 0; r < t.rows.size(); ++r) {
    EXPECT_EQ(t.cell(r, "param"), t.cell(r, "scenario") == "push" ? "scenario.disturbances[0].impulse"
                                                                   : "scenario.x0.pitch");
    ASSERT_EQ(t.cell(r, "outcome"), "converged") << t.cell(r, "failure_at_smallest_failed");
    limit[{t.cell(r, "scenario"), t.cell(r, "controller")}] = *t.number(r, "largest_recovered");
  }
  const std::string report = slurp(path("out/report.md"));
  EXPECT_NE(report.find("## Largest recoverable `scenario.disturbances[0].impulse`"), std::string::npos);
  EXPECT_NE(report.find("## Largest recoverable `scenario.x0.pitch`"), std::string::npos);
  EXPECT_NE(report.find("| of lqr's |"), std::string::npos);
  for (const char* scenario : {"tilt", "push"}) {
    const double share = 100 * limit[{scenario, "pp"}] / limit[{scenario, "lqr"}];
    const std::string cell = "| " + std::string(scenario) + " | pp | reduced | " +
                             twip::report::num(limit[{scenario, "pp"}], 4) + " | " +
                             twip::report::num(share, 3) + " % |";
    EXPECT_NE(report.find(cell), std::string::npos) << cell << "\n" << report;
    EXPECT_NE(report.find("| " + std::string(scenario) + " | lqr | reduced | " +
                          twip::report::num(limit[{scenario, "lqr"}], 4) + " | 100 % |"),
              std::string::npos);
  }
}

TEST_F(StudyCli, RunFlagsAreChecked) {
  for (const auto& [args, fragment] : std::vector<std::pair<std::vector<std::string>, std::string>>{
           {{"run", "small.yaml", "--shard", "3/2"}, "--shard"},
           {{"run", "small.yaml", "--shard", "0/2"}, "--shard"},
           {{"run", "small.yaml", "--shard", "a/b"}, "I/N"},
           {{"run", "small.yaml", "--jobs", "0"}, "--jobs"},
           {{"run", "small.yaml", "--jobs", "1.5"}, "--jobs"},
           {{"merge", "shard1"}, "-o"}}) {
    const RunResult r = run(args);
    EXPECT_EQ(r.exit_code, 2) << describe(r);
    EXPECT_NE(r.err.find(fragment), std::string::npos) << r.err;
  }
  const RunResult dump = run({"run", "small.yaml", "--dump"});
  ASSERT_EQ(dump.exit_code, 0) << describe(dump);
  EXPECT_EQ(nlohmann::json::parse(dump.out)["counts"]["runs"], 16);
  EXPECT_TRUE(listing().count("small.yaml") && listing().size() == 1) << "--dump writes nothing";
}

}  // namespace
