// The typed run records and their column tables: round trip, validation of damaged cells,
// agreement with the shared description src/io/run_columns.json that plot_results.py reads.
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <regex>
#include <set>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "test_support.hpp"
#include "twip/experiment/run_record.hpp"
#include "twip/types.hpp"

namespace twip {
namespace {

using testing::expect_input_error;

/// A record with every field set, values that need all 17 digits, and a reason to quote.
RunRecord full_record() {
  RunRecord r;
  r.run = 7, r.group = 3, r.point = 2, r.seed = 18446744073709551615ull;
  r.model = "reduced", r.controller = "lqr", r.design_model = "full", r.scenario = "kick";
  r.sweep_values = {0.1 + 0.2, -1e-300};
  r.status = RecordStatus::fell;
  r.reason = "fell: |pitch| = 1.2, at t = 0.3 s";
  r.recovered = false;
  r.closed_loop_max_real_1ps = -1.0 / 3.0;
  RunMetrics m;
  m.pitch_first_zero_crossing_s = std::nullopt;
  m.pitch_overshoot_rad = 2.0 / 3.0;
  m.pitch_settling_001rad_s = 1.25;
  m.peak_abs_voltage_V = 12.000000000000002;
  m.final_time_s = 0.30000000000000004;
  m.fell = true;
  r.metrics = m;
  r.rms_diff_vs_full = std::array<double, 6>{1e-17, 2.5, std::sqrt(2.0), 0, -0.0, 5e-324};
  r.max_diff_vs_full = std::array<double, 6>{1, 2, 3, 4, 5, 6};
  r.steps = 123456789012, r.failed_steps = 0, r.rhs_evaluations = 42;
  r.trajectory = "trajectories/kick_reduced_lqr_p2.csv";
  return r;
}

const RecordLayout kLayout{{"chassis_mass", "ground_slope"}, true};

/// Every field of two records, bit for bit (doubles compared by their bytes through ==, and
/// the sign of zero separately).
void expect_same(const RunRecord& a, const RunRecord& b) {
  EXPECT_EQ(a.run, b.run);
  EXPECT_EQ(a.group, b.group);
  EXPECT_EQ(a.point, b.point);
  EXPECT_EQ(a.seed, b.seed);
  EXPECT_EQ(std::tie(a.model, a.controller, a.design_model, a.scenario),
            std::tie(b.model, b.controller, b.design_model, b.scenario));
  EXPECT_EQ(a.sweep_values, b.sweep_values);
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.reason, b.reason);
  EXPECT_EQ(a.recovered, b.recovered);
  EXPECT_EQ(a.closed_loop_max_real_1ps, b.closed_loop_max_real_1ps);
  ASSERT_EQ(a.metrics.has_value(), b.metrics.has_value());
  if (a.metrics)
    for (const MetricColumn& c : metric_columns()) {
      if (c.value) EXPECT_EQ((*a.metrics).*c.value, (*b.metrics).*c.value) << c.name;
      else EXPECT_EQ((*a.metrics).*c.maybe, (*b.metrics).*c.maybe) << c.name;
    }
  EXPECT_EQ(a.rms_diff_vs_full, b.rms_diff_vs_full);
  EXPECT_EQ(a.max_diff_vs_full, b.max_diff_vs_full);
  if (a.rms_diff_vs_full && b.rms_diff_vs_full)
    EXPECT_EQ(std::signbit((*a.rms_diff_vs_full)[4]), std::signbit((*b.rms_diff_vs_full)[4]));
  EXPECT_EQ(std::tie(a.steps, a.failed_steps, a.rhs_evaluations, a.trajectory),
            std::tie(b.steps, b.failed_steps, b.rhs_evaluations, b.trajectory));
}

/// Written as CSV text, parsed, read back.
std::vector<RunRecord> round_trip(const std::vector<RunRecord>& records, std::string* csv = nullptr) {
  const Columns<RunRecord> columns = run_columns(kLayout);
  const std::string text = records_csv(columns, records);
  if (csv) *csv = text;
  const Table table = parse_csv(text, "runs.csv");
  EXPECT_EQ(run_layout_of(table.header, "runs.csv").sweep_params, kLayout.sweep_params);
  return read_records(columns, table, "runs.csv");
}

TEST(RunRecord, RoundTripIsBitIdenticalIncludingEmptyMetricsAndDiffs) {
  RunRecord error = full_record();
  error.status = RecordStatus::error;
  error.reason = "run robot: chassis_mass: -1: must be > 0\n(second line)";
  error.closed_loop_max_real_1ps.reset();
  error.metrics.reset();
  error.rms_diff_vs_full.reset();
  error.max_diff_vs_full.reset();
  error.trajectory.clear();
  std::string csv;
  const std::vector<RunRecord> back = round_trip({full_record(), error}, &csv);
  ASSERT_EQ(back.size(), 2u);
  expect_same(back[0], full_record());
  EXPECT_TRUE(back[0].metrics->fell) << "fell/diverged follow the status";
  expect_same(back[1], error);
  EXPECT_FALSE(back[1].metrics);
  // And the text again: what --resume and merge rewrite is the file they read.
  std::string again;
  round_trip(back, &again);
  EXPECT_EQ(again, csv);
}

TEST(RunRecord, HeaderIsTheDocumentedColumnOrder) {
  const std::vector<std::string> names = column_names(run_columns({{"a"}, false}));
  ASSERT_EQ(names.size(), 8u + 1 + 4 + metric_columns().size() + 4);
  EXPECT_EQ(names[7], "scenario");
  EXPECT_EQ(names[8], "a");
  EXPECT_EQ(names[9], "status");
  EXPECT_EQ(names.back(), "trajectory");
  const RecordLayout found = run_layout_of(column_names(run_columns(kLayout)), "x");
  EXPECT_EQ(found.sweep_params, kLayout.sweep_params);
  EXPECT_TRUE(found.diffs_vs_full);
  EXPECT_FALSE(run_layout_of(names, "x").diffs_vs_full);
  expect_input_error([] { run_layout_of({"run", "group"}, "s1/runs.csv"); },
                     {"s1/runs.csv", "header", "not the columns of a runs.csv"});
}

/// The CSV of full_record() with one cell replaced.
std::string with_cell(const std::string& column, const std::string& text) {
  const Columns<RunRecord> columns = run_columns(kLayout);
  Table t{column_names(columns), {record_cells(columns, full_record()), record_cells(columns, full_record())}};
  t.rows[1][static_cast<size_t>(t.column(column))] = text;
  return to_csv(t);
}

void expect_refused(const std::string& csv, const std::vector<std::string>& fragments) {
  expect_input_error(
      [&] {
        const Table t = parse_csv(csv, "out/runs.csv");
        read_records(run_columns(run_layout_of(t.header, "out/runs.csv")), t, "out/runs.csv");
      },
      fragments);
}

TEST(RunRecord, DamagedCellsAreRefusedWithFileRowAndColumn) {
  expect_refused(with_cell("pitch_overshoot_rad", "nan"),
                 {"out/runs.csv: row 2, pitch_overshoot_rad: nan: expected a finite number"});
  expect_refused(with_cell("status", "exploded"),
                 {"out/runs.csv: row 2, status: exploded: expected ok, fell, diverged, saturated, lifted, slipped or error"});
  expect_refused(with_cell("steps", "many"), {"out/runs.csv: row 2, steps: many: expected a whole number"});
  expect_refused(with_cell("chassis_mass", "1.1kg"), {"row 2, chassis_mass: 1.1kg: expected a number"});
  expect_refused(with_cell("recovered", "yes"), {"row 2, recovered", "expected 0 or 1"});
  expect_refused(with_cell("max_diff_vs_full_v", ""), {"row 2, max_diff_vs_full_v", "all be numbers or all be empty"});
  expect_refused(with_cell("peak_abs_voltage_V", ""), {"row 2, peak_abs_voltage_V: <empty>: expected a number"});
  // A file cut inside its last cell: the trajectory name lost its end.
  const std::string whole = records_csv(run_columns(kLayout), {full_record(), full_record()});
  const std::string cut = whole.substr(0, whole.size() - 10) + "\n";
  expect_refused(cut, {"out/runs.csv: row 2, trajectory: trajectories/kick_", "expected empty or trajectories/<name>.csv"});
  // Cut before the last cell: the row is short (the table itself refuses it).
  std::string short_row = with_cell("trajectory", "x");
  short_row = short_row.substr(0, short_row.rfind(",x"));
  expect_refused(short_row, {"out/runs.csv", "line 3", "cells", "like the header"});
}

TEST(BisectionRecord, RoundTripAndDamagedOutcome) {
  BisectionRecord b;
  b.group = 4, b.point = 1, b.seed = 9, b.model = "full", b.controller = "pp";
  b.design_model = "reduced", b.scenario = "push", b.sweep_values = {0.7};
  b.param = "payload_mass", b.largest_recovered = 0.1 + 0.2, b.iterations = 12;
  b.outcome = BisectionOutcome::fails_at_low, b.failure_at_smallest_failed = "fell: \"far\", x";
  const Columns<BisectionRecord> columns = bisection_columns({{"chassis_mass"}, false});
  const std::string csv = records_csv(columns, {b});
  const Table t = parse_csv(csv, "bisection.csv");
  const BisectionRecord back = read_records(bisection_columns(bisection_layout_of(t.header, "b")), t, "b").at(0);
  EXPECT_EQ(std::tie(back.group, back.point, back.seed, back.model, back.param, back.iterations),
            std::tie(b.group, b.point, b.seed, b.model, b.param, b.iterations));
  EXPECT_EQ(back.sweep_values, b.sweep_values);
  EXPECT_EQ(back.largest_recovered, b.largest_recovered);
  EXPECT_FALSE(back.smallest_failed);
  EXPECT_EQ(back.outcome, b.outcome);
  EXPECT_EQ(back.failure_at_smallest_failed, b.failure_at_smallest_failed);
  EXPECT_EQ(records_csv(columns, {back}), csv);
  Table bad = t;
  bad.rows[0][static_cast<size_t>(bad.column("outcome"))] = "gave_up";
  expect_input_error([&] { read_records(columns, bad, "out/bisection.csv"); },
                     {"out/bisection.csv: row 1, outcome: gave_up: expected converged, max_iterations, "
                      "fails_at_low, recovers_at_high or error"});
}

TEST(PoleSplitRecord, RoundTripOfPolesAndMetrics) {
  PoleSplitRecord p{"paper", {-100, -150}, {-1, -9, -50, -80}, RecordStatus::diverged, "x\ny", {}};
  p.metrics.max_slip_mps = 1.0 / 7.0;
  const std::string csv = records_csv(pole_split_columns(), {p});
  EXPECT_NE(csv.find(",-100 -150,-1 -9 -50 -80,diverged,"), std::string::npos) << csv;
  const PoleSplitRecord back = read_records(pole_split_columns(), parse_csv(csv, "p"), "p").at(0);
  EXPECT_EQ(back.heading_poles, p.heading_poles);
  EXPECT_EQ(back.balance_poles, p.balance_poles);
  EXPECT_EQ(back.metrics.max_slip_mps, p.metrics.max_slip_mps);
  EXPECT_TRUE(back.metrics.diverged);
  EXPECT_EQ(records_csv(pole_split_columns(), {back}), csv);
  Table bad = parse_csv(csv, "p");
  bad.rows[0][1] = "-100 fast";
  expect_input_error([&] { read_records(pole_split_columns(), bad, "pole_splits.csv"); },
                     {"pole_splits.csv: row 1, heading_poles: -100 fast", "finite numbers"});
}

// ------------------------------------------------------- the shared description (Python)

nlohmann::json shared_description() {
  std::ifstream in(testing::source_file("src/io/run_columns.json"));
  return nlohmann::json::parse(in);
}

std::vector<std::string> strings(const nlohmann::json& list) { return list.get<std::vector<std::string>>(); }

/// Every column name the description holds (the sweep columns aside).
std::set<std::string> described_names() {
  const nlohmann::json d = shared_description();
  std::set<std::string> names;
  for (const char* table : {"runs", "bisection"})
    for (const auto& [part, list] : d[table].items())
      for (const auto& n : list) names.insert(n.get<std::string>());
  for (const auto& n : d["pole_splits"]) names.insert(n.get<std::string>());
  return names;
}

TEST(RunColumns, MatchTheSharedDescription) {
  const nlohmann::json d = shared_description();
  for (const bool diffs : {false, true}) {
    std::vector<std::string> expected = strings(d["runs"]["before_sweeps"]);
    expected.insert(expected.end(), {"axis_a", "axis_b"});
    for (const char* part : {"after_sweeps", "diffs_vs_full", "last"}) {
      if (!diffs && std::string(part) == "diffs_vs_full") continue;
      const auto names = strings(d["runs"][part]);
      expected.insert(expected.end(), names.begin(), names.end());
    }
    EXPECT_EQ(column_names(run_columns({{"axis_a", "axis_b"}, diffs})), expected) << diffs;
  }
  std::vector<std::string> bisection = strings(d["bisection"]["before_sweeps"]);
  bisection.push_back("axis_a");
  for (const auto& n : strings(d["bisection"]["after_sweeps"])) bisection.push_back(n);
  EXPECT_EQ(column_names(bisection_columns({{"axis_a"}, false})), bisection);
  EXPECT_EQ(column_names(pole_split_columns()), strings(d["pole_splits"]));
  std::vector<std::string> statuses;
  for (RecordStatus s : {RecordStatus::ok, RecordStatus::fell, RecordStatus::diverged,
                         RecordStatus::saturated, RecordStatus::lifted, RecordStatus::slipped,
                         RecordStatus::error})
    statuses.emplace_back(to_string(s));
  EXPECT_EQ(statuses, strings(d["statuses"]));
}

TEST(RunColumns, ThePlotScriptNamesOnlyDescribedColumns) {
  const std::set<std::string> described = described_names();
  const std::string script = testing::slurp_existing(testing::source_file("src/io/plot_results.py"));
  const std::regex used(R"(COL\.([A-Za-z_][A-Za-z_0-9]*))");
  long uses = 0;
  for (auto it = std::sregex_iterator(script.begin(), script.end(), used); it != std::sregex_iterator(); ++it, ++uses)
    EXPECT_EQ(described.count((*it)[1].str()), 1u) << "plot_results.py uses COL." << (*it)[1].str();
  EXPECT_GT(uses, 20) << "the script reads its column names through COL";
  // No row indexed by a quoted name: every column name comes from the description.
  EXPECT_FALSE(std::regex_search(script, std::regex(R"(\br\[["'])"))) << "a literal column name in r[...]";
}

class PlotScript : public testing::ScratchDirTest {};

TEST_F(PlotScript, LoadsItsColumnNamesFromTheDescription) {
  // The script as the report runs it (/usr/bin/python3, with matplotlib): COL holds every
  // described name that is a Python identifier, each spelled as the column.
  const std::string out = path("names.txt").string();
  const std::string command = "cd '" + testing::source_file("src/io") +
                              "' && /usr/bin/python3 -c 'import plot_results as p; "
                              "print(\"\\n\".join(sorted(k + \"=\" + v for k, v in vars(p.COL).items())))' > '" +
                              out + "' 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << testing::slurp(out);
  std::string lines;
  for (const std::string& n : described_names())
    if (std::regex_match(n, std::regex("[A-Za-z_][A-Za-z_0-9]*"))) lines += n + "=" + n + "\n";
  EXPECT_EQ(testing::slurp(out), lines);
}

}  // namespace
}  // namespace twip
