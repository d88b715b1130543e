// Issue 22, records: the format version of experiment.json (resume and merge refuse another),
// the typed reader the reports use, sweep parameters resolved once to typed slots, the
// chattering metric's window, the reports' supply flag and the paper verdicts' reasons, and
// the message for noisy sensors on a continuous controller (the README example's).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../src/experiment/records/experiment_record.hpp"
#include "../src/experiment/reports/report.hpp"
#include "test_support.hpp"
#include "twip/experiment/experiment.hpp"
#include "twip/experiment/run_plan.hpp"
#include "twip/io/results.hpp"
#include "twip/sim/metrics.hpp"
#include "twip/types.hpp"

namespace twip {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::expect_input_error;
using testing::source_file;

/// A scratch folder per test, removed afterwards.
class ExperimentRecords : public ::testing::Test {
 protected:
  fs::path dir;
  void SetUp() override {
    dir = fs::temp_directory_path() /
          ("twip_records_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  void TearDown() override { fs::remove_all(dir); }
  fs::path write(const std::string& name, const std::string& text) const {
    std::ofstream(dir / name) << text;
    return dir / name;
  }
  /// Two short continuous runs on reduced: what the format tests need, in well under a second.
  fs::path tiny_study() const {
    return write("tiny.yaml", "name: tiny\nrobot: " + source_file("models/paper.yaml") +
                                  "\nmodels: [reduced]\nscenario: {x0: {pitch: 0.05}, duration: 0.2}\n"
                                  "controllers: [{name: lqr, type: lqr}, {name: pp, type: pp}]\n"
                                  "sweeps: [{param: payload.mass, values: [0, 0.1]}]\n"
                                  "bisection: {param: scenario.x0.pitch, low: 0, high: 0.3, "
                                  "tolerance: 0.2}\n");
  }
};

// ------------------------------------------------------------------ format version

TEST_F(ExperimentRecords, ExperimentJsonCarriesTheFormatVersionAndOnlyTheKindsOwnKeys) {
  const Experiment e = load_experiment(tiny_study().string());
  const json j = json::parse(dump_experiment(e));
  EXPECT_EQ(j.at("format_version"), kOutputFormatVersion);
  EXPECT_EQ(kOutputFormatVersion, 2);
  // lqr: the 8 shared keys and Q, R; version 1 wrote 35 (every kind's at its defaults).
  EXPECT_EQ(j.at("controllers").at(0).size(), 10u) << j.at("controllers").at(0).dump();
  EXPECT_TRUE(j.at("controllers").at(0).contains("Q"));
  EXPECT_FALSE(j.at("controllers").at(0).contains("poles"));
  EXPECT_FALSE(j.at("controllers").at(0).contains("integral_weight"));
  EXPECT_TRUE(j.at("controllers").at(1).contains("poles"));
  EXPECT_FALSE(j.at("controllers").at(1).contains("Q"));
}

TEST_F(ExperimentRecords, ResumeOfAFolderOfAnotherFormatVersionIsRefusedNamingBoth) {
  const fs::path study = tiny_study();
  const auto first = testing::run_cli({"run", study.string(), "-o", "out", "--no-report", "--quiet"}, dir);
  ASSERT_EQ(first.exit_code, 0) << testing::describe(first);
  const std::string runs = testing::slurp_existing(dir / "out/runs.csv");
  // The same folder as a version-1 twip wrote it: no format_version key.
  json old = json::parse(testing::slurp_existing(dir / "out/experiment.json"));
  old.erase("format_version");
  std::ofstream(dir / "out/experiment.json") << old.dump(2) << "\n";
  const auto resumed = testing::run_cli({"run", study.string(), "-o", "out", "--resume", "--quiet"}, dir);
  EXPECT_EQ(resumed.exit_code, 2) << testing::describe(resumed);
  for (const char* fragment : {"out/experiment.json", "format_version", "format version 1",
                               "this twip writes format version 2", "without --resume"})
    EXPECT_NE(resumed.err.find(fragment), std::string::npos) << fragment << "\n" << resumed.err;
  EXPECT_EQ(testing::slurp(dir / "out/runs.csv"), runs);  // nothing touched
  // A later version is refused the same way; the folder's own version resumes.
  old["format_version"] = 3;
  std::ofstream(dir / "out/experiment.json") << old.dump(2) << "\n";
  const auto newer = testing::run_cli({"run", study.string(), "-o", "out", "--resume", "--quiet"}, dir);
  EXPECT_EQ(newer.exit_code, 2);
  EXPECT_NE(newer.err.find("format version 3"), std::string::npos) << newer.err;
}

TEST_F(ExperimentRecords, MergeOfShardsOfAnotherFormatVersionIsRefusedBeforeWriting) {
  const fs::path study = tiny_study();
  for (const char* shard : {"1/2", "2/2"}) {
    const std::string name = std::string("s") + shard[0];
    const auto r = testing::run_cli({"run", study.string(), "-o", name, "--shard", shard,
                                     "--no-report", "--quiet"}, dir);
    ASSERT_EQ(r.exit_code, 0) << testing::describe(r);
    json j = json::parse(testing::slurp_existing(dir / name / "experiment.json"));
    j.erase("format_version");
    std::ofstream(dir / name / "experiment.json") << j.dump(2) << "\n";
  }
  const auto merged = testing::run_cli({"merge", "-o", "m", "s1", "s2", "--quiet"}, dir);
  EXPECT_EQ(merged.exit_code, 2) << testing::describe(merged);
  EXPECT_NE(merged.err.find("format version 1"), std::string::npos) << merged.err;
  EXPECT_FALSE(fs::exists(dir / "m/runs.csv"));
}

// ------------------------------------------------------------------ the typed reader

TEST_F(ExperimentRecords, TheReportsRecordReadsBackWhatDumpExperimentWrote) {
  const Experiment e = load_experiment(tiny_study().string());
  const report::ExperimentRecord r =
      report::read_experiment_record(json::parse(dump_experiment(e)), "experiment.json");
  EXPECT_EQ(r.format_version, kOutputFormatVersion);
  EXPECT_EQ(r.name, "tiny");
  EXPECT_EQ(r.source, e.source);
  EXPECT_EQ(r.report, "study");
  EXPECT_EQ(r.seed, 1u);
  EXPECT_EQ(r.points, 2);
  EXPECT_EQ(r.models, std::vector<std::string>{"reduced"});
  ASSERT_EQ(r.scenarios.size(), 1u);
  EXPECT_EQ(r.scenarios[0].name, "default");
  EXPECT_EQ(r.scenarios[0].x0[kPitch], 0.05);
  EXPECT_EQ(r.scenarios[0].duration_s, 0.2);
  EXPECT_EQ(r.controller_names(), (std::vector<std::string>{"lqr", "pp"}));
  EXPECT_EQ(r.controllers[1].type, "pp");
  EXPECT_FALSE(r.controllers[0].design_point);
  EXPECT_EQ(r.sweep_params, std::vector<std::string>{"payload.mass"});
  EXPECT_FALSE(r.random_sampling);
  ASSERT_EQ(r.bisections.size(), 1u);
  EXPECT_EQ(r.bisections[0].param, "scenario.x0.pitch");
  EXPECT_EQ(r.bisections[0].high, 0.3);
  EXPECT_EQ(r.bisections[0].tolerance, 0.2);
  EXPECT_TRUE(r.bisections[0].bisects("default"));
}

TEST_F(ExperimentRecords, TheReaderNamesAMissingOrMistypedKeyWithItsPath) {
  const Experiment e = load_experiment(tiny_study().string());
  json j = json::parse(dump_experiment(e));
  j["controllers"][1].erase("control_dt");
  expect_input_error([&] { report::read_experiment_record(j, "out/experiment.json"); },
                     {"out/experiment.json", "controllers[1].control_dt", "missing",
                      "format version 2"});
  j = json::parse(dump_experiment(e));
  j["scenarios"][0]["duration"] = "long";
  expect_input_error([&] { report::read_experiment_record(j, "e.json"); },
                     {"scenarios[0].duration", "wrong type"});
}

TEST_F(ExperimentRecords, TheLinearizationsRecordHoldsEveryPairingOfTheStudy) {
  const auto run = testing::run_cli({"run", tiny_study().string(), "-o", "out", "--no-report", "--quiet"}, dir);
  ASSERT_EQ(run.exit_code, 0) << testing::describe(run);
  const report::LinearizationsRecord r = report::read_linearizations_record(
      json::parse(testing::slurp_existing(dir / "out/linearizations.json")), "l.json");
  ASSERT_EQ(r.models.size(), 1u);
  EXPECT_EQ(r.models[0].model, "reduced");
  EXPECT_EQ(r.models[0].A.size(), 6u);
  EXPECT_EQ(r.models[0].B.at(0).size(), 2u);
  ASSERT_EQ(r.designs.size(), 2u);  // lqr and pp on reduced, at upright rest
  for (const report::DesignEntry& d : r.designs) {
    SCOPED_TRACE(d.controller);
    EXPECT_EQ(d.model, "reduced");
    EXPECT_EQ(d.K.size(), 2u);
    EXPECT_EQ(d.K.at(1).size(), 6u);
    EXPECT_FALSE(d.design_point.has_value());
    ASSERT_EQ(d.closed_loop_poles.size(), 6u);
    // Continuous control: the verdict's rate (closed_loop_rate) and the poles (poles_json)
    // are two fields of the same loop; the reader must pair them from the same entry. Both
    // are eig(A - B K), so they agree to rounding (1e-9 relative is generous).
    double largest = -INFINITY;
    for (const auto& p : d.closed_loop_poles) largest = std::max(largest, p[0]);
    ASSERT_TRUE(d.closed_loop_max_real_1ps.has_value());
    EXPECT_NEAR(*d.closed_loop_max_real_1ps, largest, 1e-9 * std::abs(largest));
    EXPECT_LT(largest, 0.0);
  }
  expect_input_error([] { report::read_linearizations_record(json{{"models", json::object()}}, "l.json"); },
                     {"l.json", "designs", "missing"});
}

// ------------------------------------------------------------------ sweep parameters

TEST(SweepParameters, ResolveOnceToATypedSlotWithTheDeclaredUnit) {
  RobotParams robot;
  Payload payload;
  Scenario scenario;
  scenario.disturbances.resize(1);
  scenario.disturbances[0].kind = Disturbance::Kind::impulse;
  ControllerSpec pismc, pp;
  pismc.type = "pismc";
  pp.type = "pp";
  const ParameterTarget target{robot, payload, scenario, pismc};

  const Parameter mass("robot.chassis_mass", "f.yaml", "sweeps[0].param");
  EXPECT_EQ(mass.unit(), "kg");
  mass.apply(1.5, target);
  EXPECT_EQ(robot.chassis_mass, 1.5);
  Parameter("payload.height", "f", "k").apply(0.2, target);
  EXPECT_EQ(payload.height_m, 0.2);
  const Parameter noise("scenario.measurement.noise.pitch_rate", "f", "k");
  EXPECT_EQ(noise.unit(), "rad/s");
  noise.apply(0.02, target);
  EXPECT_EQ(scenario.measurement.noise_std[kPitchRate], 0.02);
  const Parameter offset("scenario.voltage_offset.L", "f", "k");
  EXPECT_EQ(offset.unit(), "V");
  offset.apply(-1.0, target);
  EXPECT_EQ(scenario.voltage_offset_V[kVL], -1.0);
  const Parameter impulse("scenario.disturbances[0].impulse", "f", "k");
  EXPECT_EQ(impulse.unit(), "N s");
  impulse.apply(0.3, target);
  EXPECT_EQ(scenario.disturbances[0].impulse_Ns, 0.3);

  // A kind's parameter: set on pismc, nothing on pp; the eta unit and the poles' are kept.
  const Parameter layer("controller.boundary_layer", "f", "k");
  EXPECT_TRUE(layer.kind_parameter());
  layer.apply(0.25, target);
  EXPECT_EQ(pismc.kind<PismcOptions>().boundary_layer, 0.25);
  EXPECT_TRUE(layer.reaches(target));
  const ParameterTarget on_pp{robot, payload, scenario, pp};
  EXPECT_FALSE(layer.reaches(on_pp));
  EXPECT_EQ(Parameter("controller.eta", "f", "k").unit(), "1/s");
  EXPECT_EQ(Parameter("controller.balance_poles[2]", "f", "k").unit(), "1/s");
  EXPECT_FALSE(Parameter("controller.control_dt", "f", "k").kind_parameter());
}

TEST(SweepParameters, BadNamesAndValuesAreRefusedWithTheKeyAndTheDerivedHelp) {
  expect_input_error([] { Parameter("robot.chasis_mass", "f.yaml", "sweeps[1].param"); },
                     {"f.yaml", "sweeps[1].param", "robot.chasis_mass", "unknown parameter",
                      "robot.<model-file key>", "scenario.reference[i]", "controller.design_point"});
  expect_input_error([] { Parameter("scenario.disturbances[0].nope", "f", "bisection.param"); },
                     {"bisection.param", "unknown parameter"});
  RobotParams robot;
  Payload payload;
  Scenario scenario;  // no disturbances, no reference
  ControllerSpec lqr;
  lqr.type = "lqr";
  const ParameterTarget target{robot, payload, scenario, lqr};
  expect_input_error(
      [&] { Parameter("scenario.disturbances[2].t", "f", "sweeps[0].param").apply(1.0, target); },
      {"sweeps[0].param", "scenario.disturbances[2].t", "no such element"});
  expect_input_error([&] { Parameter("robot.com_height", "f", "k").apply(NAN, target); },
                     {"k", "must be finite"});
  ReferencePoint p;
  lqr.options.reference.points = {p};
  const Parameter ramp("scenario.reference[0].ramp", "f", "k");
  ramp.apply(1.0, target);
  EXPECT_TRUE(lqr.options.reference.points[0].ramp);
  expect_input_error([&] { ramp.apply(0.5, target); }, {"k", "0.5", "0 (false) or 1 (true)"});
}

// ------------------------------------------------------------------ chattering

/// A trajectory of `n` samples 10 ms apart whose V_R is `volts(t)`.
Trajectory sampled(int n, const std::function<double(double)>& volts) {
  Trajectory t;
  for (int k = 0; k < n; ++k) {
    Observation o;
    o.t_s = 0.01 * k;
    o.voltages[kVR] = volts(o.t_s);
    t.samples.push_back(o);
  }
  return t;
}

TEST(MetricsChattering, IsEmptyWhenTheLastSecondHoldsTheWholeRun) {
  // A smooth 1 s transient (exponential decay from 30 V): the old definition reported
  // max |V - mean| over the whole run, about 25 V, as chattering.
  const auto decay = [](double t) { return 30.0 * std::exp(-5.0 * t); };
  EXPECT_FALSE(compute_metrics(sampled(101, decay)).chattering_amplitude_V.has_value());
  EXPECT_FALSE(compute_metrics(sampled(50, decay)).chattering_amplitude_V.has_value());
}

TEST(MetricsChattering, MeasuresTheOscillationAboutTheMeanInTheLastSecond) {
  // 3 s: a transient up to 40 V, then +-0.5 V alternating about 2 V from t = 1 s. The
  // window [2, 3] s holds 100 or 101 samples (its start meets a sample up to rounding), so
  // the mean is 2 V within 0.5/100 V and the largest |V - mean| 0.5 V within that; a window
  // reaching the transient would give about 38 V.
  const auto volts = [](double t) {
    if (t < 1.0) return 40.0 * (1.0 - t);
    return 2.0 + (static_cast<long>(std::lround(t * 100)) % 2 == 0 ? 0.5 : -0.5);
  };
  const RunMetrics m = compute_metrics(sampled(301, volts));
  ASSERT_TRUE(m.chattering_amplitude_V.has_value());
  EXPECT_NEAR(*m.chattering_amplitude_V, 0.5, 0.5 / 100 + 1e-12);
  // A run 1.01 s long: the window starts after the first sample, so it is measured.
  EXPECT_TRUE(compute_metrics(sampled(102, volts)).chattering_amplitude_V.has_value());
}

// ------------------------------------------------------------------ report slips

RunRecord run_of(const std::string& model, RecordStatus status, bool recovered,
                 double peak_V, std::optional<double> supply_ratio) {
  RunRecord r;
  r.model = model;
  r.controller = "pp";
  r.scenario = "tilt";
  r.status = status;
  r.recovered = recovered;
  r.metrics = RunMetrics{};
  r.metrics->peak_abs_voltage_V = peak_V;
  r.metrics->supply_demand_ratio = supply_ratio;
  return r;
}

TEST(ReportSupply, FlagsRecoveriesAboveTheSupplyOrTheDefault24V) {
  report::Inputs in;
  in.runs = {run_of("reduced", RecordStatus::ok, true, 30.0, std::nullopt),   // > 24 V
             run_of("reduced", RecordStatus::ok, true, 23.9, std::nullopt),   // within
             run_of("reduced", RecordStatus::ok, true, 30.0, 0.5),            // own supply 60 V
             run_of("full", RecordStatus::ok, true, 11.0, 1.1),               // above its own
             run_of("full", RecordStatus::fell, false, 900.0, std::nullopt)};  // over, not recovered
  for (size_t i = 0; i < in.runs.size(); ++i) in.runs[i].run = static_cast<long>(i);
  EXPECT_EQ(report::kDefaultSupply_V, 24.0);
  EXPECT_TRUE(report::over_supply(in.runs[0]));
  EXPECT_FALSE(report::over_supply(in.runs[1]));
  EXPECT_FALSE(report::over_supply(in.runs[2]));
  EXPECT_TRUE(report::over_supply(in.runs[3]));
  EXPECT_NEAR(*report::supply_load(in.runs[4]), 37.5, 1e-12);
  const std::string table = report::outcome_section(in, {"pp"}, {"reduced", "full"});
  // runs, recovered, recovered over supply, ok, fell, ...
  EXPECT_NE(table.find("| pp | reduced | 3 | 3 | 1 | 3 | 0 |"), std::string::npos) << table;
  EXPECT_NE(table.find("| pp | full | 2 | 1 | 1 | 1 | 1 |"), std::string::npos) << table;
  const std::string supply = report::supply_section(in);
  EXPECT_NE(supply.find("2 runs checked against the robot's `motor_supply_voltage`"), std::string::npos) << supply;
  EXPECT_NE(supply.find("3 runs whose robot gives no `motor_supply_voltage`, checked against a default 24 V"),
            std::string::npos) << supply;
  EXPECT_NE(supply.find("**3 runs demanded more than the supply, 2 of them counted as recovered**"),
            std::string::npos) << supply;
  EXPECT_NE(supply.find("- run 0 (reduced / pp / tilt): ok, recovered, peak 30 V = 1.25 x 24 V"),
            std::string::npos) << supply;
  EXPECT_NE(supply.find("- run 3 (full / pp / tilt): ok, recovered, demand 1.1 x the supply"),
            std::string::npos) << supply;
}

TEST(PaperReport, AVerdictOnARunThatDidNotFinishOkSaysWhy) {
  report::Inputs in;
  in.record.source = "paper.yaml";
  in.record.report = "paper";
  in.record.models = {"full"};
  in.record.scenarios = {{"tilt", {0, 0, 0.2, 0, 0, 0}, 10.0}};
  in.record.controllers = {{"pp", "pp", 0.0, false}};
  RunRecord lifted = run_of("full", RecordStatus::lifted, false, 10.0, std::nullopt);
  lifted.metrics->pitch_overshoot_rad = 0.276;
  lifted.reason = "a wheel lifted at t = 0.12 s (|N| = 1.5)";  // a bare | would end the cell
  in.runs = {lifted};
  const std::string md = report::paper_report_markdown(in);
  EXPECT_NE(md.find("| pole-placement tilt overshoot about 0.3 rad | full | 0.276 rad | **not reproduced** | "
                    "the run lifted (a wheel lifted at t = 0.12 s (\\|N\\| = 1.5)); rule: 0.25-0.35 rad |"),
            std::string::npos) << md;
}

// ------------------------------------------------------------------ the README example

TEST_F(ExperimentRecords, NoisySensorsOnAContinuousControllerNameTheControllerNotTheSweep) {
  // The README's example had pp and lqr without control_dt and a scenario with measurement
  // noise; the message blamed the first sweep value ("impossible value for payload.mass").
  const fs::path f = write(
      "noisy.yaml", "name: noisy\nrobot: " + source_file("models/paper.yaml") +
                        "\nmodels: [reduced]\ncontrollers:\n"
                        "  - {name: fast, type: pismc, control_dt: 0.001}\n"
                        "  - {name: balance, type: pp}\n"
                        "scenarios:\n  - {name: tilt}\n"
                        "  - {name: push, measurement: {noise: {pitch: 0.002}, delay: 0.005}}\n"
                        "sweeps: [{param: payload.mass, values: [0, 0.5]}]\n");
  try {
    load_experiment(f.string());
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    const std::string message = e.what();
    std::cout << "[  message ] " << message << "\n";
    for (const char* fragment : {"noisy.yaml", "scenarios[1].measurement", "controllers[1] (balance, type pp)",
                                 "has no control_dt", "give controllers[1] a control_dt > 0"})
      EXPECT_NE(message.find(fragment), std::string::npos) << fragment << ": " << message;
    EXPECT_EQ(message.find("payload.mass"), std::string::npos) << message;
  }
  // A control_dt sweep that reaches 0 is still refused at that value.
  const fs::path dt = write(
      "dt.yaml", "name: dt\nrobot: " + source_file("models/paper.yaml") +
                     "\nmodels: [reduced]\ncontrollers: [{name: pp, type: pp, control_dt: 0.005}]\n"
                     "scenario: {measurement: {noise: {pitch: 0.002}}}\n"
                     "sweeps: [{param: controller.control_dt, values: [0.01, 0]}]\n");
  expect_input_error([&] { load_experiment(dt.string()); },
                     {"sweeps[0].values", "impossible value for controller.control_dt",
                      "need a sampled controller"});
}

}  // namespace
}  // namespace twip
