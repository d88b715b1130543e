// The runner's pieces called directly (the subprocess tests are in test_study_cli.cpp):
// Worker::run_group on an experiment built in code, the pole-split run count, report sections
// on hand-made records, and merge_shards on shard folders.
#include <cmath>
#include <sstream>

#include <gtest/gtest.h>

#include "../src/experiment/runner/pole_split_phase.hpp"
#include "../src/experiment/reports/report.hpp"
#include "../src/experiment/runner/run_worker.hpp"
#include "test_support.hpp"
#include "twip/design/control_design.hpp"
#include "twip/experiment/experiment.hpp"
#include "twip/types.hpp"

namespace twip {
namespace {

/// reduced and full with a pole-placement controller from 0.1 rad, plus a controller whose
/// gain is zero (the robot falls) and a model no plant exists for (error).
struct TinyExperiment {
  Experiment e;
  std::unique_ptr<RunPlan> plan;
  RunContext context;

  TinyExperiment() {
    e.source = "test";
    e.name = "tiny";
    e.models = {"reduced", "full", "no_such_model"};
    NamedScenario tilt;
    tilt.name = "tilt";
    tilt.scenario.initial_state[kPitch] = 0.1;
    tilt.scenario.duration_s = 1.0;
    e.scenarios = {tilt};
    ControllerSpec pp, zero;
    zero.label = "zero";
    e.controllers = {pp, zero};
    plan = std::make_unique<RunPlan>(e);
    context.experiment = &e;
    context.plan = plan.get();
    context.compare_with_full = true;
    for (const std::string model : {"reduced", "full"})
      context.nominal_linearizations[model] = make_plant(model, e.robot, e.model_options, "test")->linearize();
    for (const ControllerSpec& spec : e.controllers) {
      std::vector<DesignedController> per_model;
      for (const std::string& model : e.models) {
        DesignedController d;
        d.design_model = "reduced";
        d.design = context.nominal_linearizations.at("reduced");
        d.K = spec.label == "zero" ? GainMatrix::Zero() : design_gain(spec, d.design, "test");
        per_model.push_back(d);
      }
      context.designed.push_back(per_model);
    }
  }

  /// The trajectory run_group simulates for (controller, model), simulated here on its own.
  Trajectory simulate_alone(int controller, const std::string& model) const {
    const RunSetup setup = plan->setup(plan->group(controller));
    const auto plant = make_plant(model, e.robot, e.model_options, "test");
    const DesignedController& d = context.designed[controller][0];
    const auto c = build_controller_with_gain(setup.controller, d.K, d.design, "test");
    return simulate(*plant, *c, setup.scenario, "test");
  }
};

TEST(RunWorker, RunGroupGivesStatusesRecoveryAndDiffsAgainstFull) {
  TinyExperiment t;
  ASSERT_EQ(t.plan->group_count(), 2);
  Worker worker(t.context);
  const std::vector<RunRecord> pp = worker.run_group(t.plan->group(0));
  ASSERT_EQ(pp.size(), 3u);
  for (int m = 0; m < 3; ++m) {
    EXPECT_EQ(pp[m].run, m);
    EXPECT_EQ(pp[m].model, t.e.models[m]);
    EXPECT_EQ(pp[m].controller, "pp");
    EXPECT_EQ(pp[m].scenario, "tilt");
  }
  EXPECT_EQ(pp[0].status, RecordStatus::ok) << pp[0].reason;
  EXPECT_EQ(pp[1].status, RecordStatus::ok) << pp[1].reason;
  EXPECT_TRUE(pp[0].recovered && pp[1].recovered) << "pp settles 0.1 rad within 1 s";
  ASSERT_TRUE(pp[0].closed_loop_max_real_1ps);
  EXPECT_LT(*pp[0].closed_loop_max_real_1ps, 0.0);
  // The unknown model: an error record, no metrics, no rate, no diffs, no trajectory.
  EXPECT_EQ(pp[2].status, RecordStatus::error);
  EXPECT_NE(pp[2].reason.find("no_such_model"), std::string::npos) << pp[2].reason;
  EXPECT_FALSE(pp[2].metrics || pp[2].closed_loop_max_real_1ps || pp[2].rms_diff_vs_full);
  EXPECT_FALSE(pp[2].recovered);
  // full has no diffs against itself; reduced's are the hand computation over the samples.
  EXPECT_FALSE(pp[1].rms_diff_vs_full || pp[1].max_diff_vs_full);
  ASSERT_TRUE(pp[0].rms_diff_vs_full && pp[0].max_diff_vs_full);
  const Trajectory reduced = t.simulate_alone(0, "reduced"), full = t.simulate_alone(0, "full");
  ASSERT_EQ(reduced.samples.size(), full.samples.size());
  for (int i = 0; i < 6; ++i) {
    double sum_sq = 0.0, peak = 0.0;
    for (size_t k = 0; k < reduced.samples.size(); ++k) {
      const double d = std::abs(reduced.samples[k].y[i] - full.samples[k].y[i]);
      sum_sq += d * d;
      peak = std::max(peak, d);
    }
    const double rms = std::sqrt(sum_sq / static_cast<double>(reduced.samples.size()));
    // Same sums in the same order: equal up to rounding of the summation (1e-12 relative).
    EXPECT_NEAR((*pp[0].rms_diff_vs_full)[i], rms, 1e-12 * std::max(rms, 1e-300)) << state_names()[i];
    EXPECT_EQ((*pp[0].max_diff_vs_full)[i], peak) << state_names()[i];
  }
  EXPECT_GT((*pp[0].max_diff_vs_full)[kPitch], 0.0) << "two formulations differ at rounding level";
  EXPECT_EQ(pp[0].steps, reduced.stats.steps);
  // The zero gain: the robot falls, not recovered.
  const std::vector<RunRecord> zero = worker.run_group(t.plan->group(1));
  EXPECT_EQ(zero[0].status, RecordStatus::fell) << zero[0].reason;
  EXPECT_FALSE(zero[0].recovered);
  EXPECT_EQ(zero[0].run, 3);
  ASSERT_TRUE(zero[0].metrics);
  EXPECT_TRUE(zero[0].metrics->fell);
}

TEST(RunWorker, DiffsAgainstCoverOnlyTheCommonSamples) {
  Trajectory a, b;
  for (int k = 0; k < 3; ++k) {
    Observation o;
    o.y[kS] = k;
    a.samples.push_back(o);
  }
  b.samples.resize(2);  // zero states
  const auto d = diffs_against(a, b);
  ASSERT_TRUE(d);
  EXPECT_EQ(d->first[kS], std::sqrt((0.0 + 1.0) / 2.0));
  EXPECT_EQ(d->second[kS], 1.0);
  EXPECT_EQ(d->second[kPitch], 0.0);
  EXPECT_FALSE(diffs_against(a, Trajectory{}));
}

TEST(PoleSplitPhase, RunsTotalCountsEverySplitOfEveryModel) {
  Experiment e;
  e.models = {"paper", "reduced", "full"};
  // Six distinct real poles: C(6, 2) = 15 ways to pick the heading pair, per model (the old
  // interrupted.json said 6 per model).
  EXPECT_EQ(pole_split_run_count(e), 45);
  e.models = {"reduced"};
  EXPECT_EQ(pole_split_run_count(e), 15);
}

// ------------------------------------------------------------------ report sections

RunRecord record(const std::string& model, RecordStatus status, bool recovered, double rate) {
  RunRecord r;
  r.model = model, r.controller = "pp", r.scenario = "tilt", r.status = status;
  r.recovered = recovered;
  if (status != RecordStatus::error) r.closed_loop_max_real_1ps = rate, r.metrics = RunMetrics{};
  r.reason = status == RecordStatus::ok ? "" : "it " + std::string(to_string(status));
  return r;
}

TEST(ReportSections, OutcomeTableCountsAHandMadeRecordSet) {
  report::Inputs in;
  in.runs = {record("reduced", RecordStatus::ok, true, -2.0),
             record("reduced", RecordStatus::ok, false, -0.5),
             record("reduced", RecordStatus::fell, false, 0.3),
             record("reduced", RecordStatus::error, false, 0.0),
             record("full", RecordStatus::saturated, false, NAN),
             record("full", RecordStatus::diverged, false, -1.0)};
  for (size_t i = 0; i < in.runs.size(); ++i) in.runs[i].run = static_cast<long>(i);
  const std::string table = report::outcome_section(in, {"pp"}, {"reduced", "full"});
  // runs, recovered, recovered over supply, ok, fell, diverged, saturated, lifted, slipped,
  // invalid recoveries, error, linearly stable
  EXPECT_NE(table.find("| pp | reduced | 4 | 1 | 0 | 2 | 1 | 0 | 0 | 0 | 0 | 0 | 1 | 2 |\n"), std::string::npos) << table;
  EXPECT_NE(table.find("| pp | full | 2 | 0 | 0 | 0 | 0 | 1 | 1 | 0 | 0 | 0 | 0 | 1 |\n"), std::string::npos) << table;
  const std::string failures = report::failures_section(in);
  EXPECT_NE(failures.find("did not finish ok (4, first 25 listed)"), std::string::npos) << failures;
  EXPECT_NE(failures.find("- run 2 (reduced / pp / tilt, point 0): fell — it fell\n"), std::string::npos)
      << failures;
  in.runs.resize(2);
  EXPECT_EQ(report::failures_section(in), "");
}

// ------------------------------------------------------------------ merge

class MergeShards : public testing::ScratchDirTest {
 protected:
  Experiment two_groups() {
    write("tiny.yaml", "name: tiny\nrobot: " + testing::source_file("models/paper.yaml") +
                           "\nmodels: [reduced]\ncontrollers:\n  - {name: pp, type: pp}\n"
                           "  - {name: lqr, type: lqr}\nscenarios:\n  - {name: tilt, duration: 0.3}\n");
    return load_experiment(path("tiny.yaml").string());
  }
  void run(const Experiment& e, const std::string& dir, int shard, int shards) {
    RunOptions options;
    options.jobs = 1;
    options.shard_index = shard;
    options.shard_count = shards;
    options.write_report = false;
    options.progress = false;
    std::ostringstream log;
    run_experiment(e, path(dir).string(), log, options);
  }
};

TEST_F(MergeShards, TwoShardsMergeToTheUnshardedTablesAndDamagedRowsAreRefused) {
  const Experiment e = two_groups();
  run(e, "one", 1, 1);
  run(e, "s1", 1, 2);
  run(e, "s2", 2, 2);
  std::ostringstream log;
  merge_shards({path("s2").string(), path("s1").string()}, path("merged").string(), log);
  EXPECT_EQ(testing::slurp_existing(path("merged/runs.csv")), testing::slurp_existing(path("one/runs.csv")));
  const std::vector<RunRecord> merged = read_run_records(path("merged/runs.csv").string());
  ASSERT_EQ(merged.size(), 2u);
  EXPECT_EQ(merged[0].controller, "pp");
  EXPECT_EQ(merged[1].controller, "lqr");
  // A damaged status in the second shard: refused with its file, row and column; no table.
  std::string runs = testing::slurp_existing(path("s2/runs.csv"));
  const size_t ok = runs.find(",ok,");
  ASSERT_NE(ok, std::string::npos);
  runs.replace(ok, 4, ",exploded,");
  write("s2/runs.csv", runs);
  testing::expect_input_error(
      [&] { merge_shards({path("s1").string(), path("s2").string()}, path("bad").string(), log); },
      {"s2/runs.csv: row 1, status: exploded", "expected ok, fell"});
  EXPECT_FALSE(std::filesystem::exists(path("bad/runs.csv")));
}

}  // namespace
}  // namespace twip
