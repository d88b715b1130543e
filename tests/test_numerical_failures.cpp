// Numerical failure paths: each run built to fail in one way is stopped and recorded with its
// status and reason; the experiment goes on with the others, and no NaN reaches the results.
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "test_support.hpp"
#include "twip/experiment/experiment.hpp"
#include "twip/io/table.hpp"

namespace {

using twip::testing::source_file;

class NumericalFailure : public twip::testing::ScratchDirTest {};

TEST_F(NumericalFailure, EveryFailureIsRecordedAndTheStudyGoesOn) {
  // absurd: K = 1e9 everywhere (closed-loop rates ~1e9 1/s: the integrators' step size
  // underflows or the law turns non-finite); starved: a 0.05 V supply (a thousandth of what
  // a 5 deg recovery needs), pinned at the limit; tilt90: past the 1.2 rad fall limit.
  write("k.json", R"({"K": [[1e9, 1e9, 1e9, 1e9, 1e9, 1e9], [1e9, 1e9, 1e9, 1e9, 1e9, 1e9]]})");
  write("nf.yaml", "name: nf\nrobot: " + source_file("models/paper.yaml") +
                       "\nmodels: [reduced, full]\ncontrollers:\n"
                       "  - {name: lqr, type: lqr}\n"
                       "  - {name: absurd, type: gains, gains: k.json}\n"
                       "  - {name: starved, type: lqr, saturation: 0.05, control_dt: 0.001}\n"
                       "scenarios:\n"
                       "  - {name: tilt5, x0: {pitch: 0.0873}, duration: 1, max_saturated: 0.1}\n"
                       "  - {name: tilt90, x0: {pitch: 1.5708}, duration: 1}\n");
  std::ostringstream log;
  const twip::Experiment e = twip::load_experiment(path("nf.yaml").string());
  const int not_ok = twip::run_experiment(e, path("out").string(), log);
  EXPECT_EQ(not_ok, 10);
  const twip::Table t = twip::read_csv_file(path("out/runs.csv"));
  ASSERT_EQ(t.rows.size(), 12u) << "no run is dropped";
  auto row = [&](const std::string& model, const std::string& ctrl, const std::string& scenario) {
    for (size_t r = 0; r < t.rows.size(); ++r)
      if (t.cell(r, "model") == model && t.cell(r, "controller") == ctrl &&
          t.cell(r, "scenario") == scenario)
        return r;
    ADD_FAILURE() << "no row " << model << "/" << ctrl << "/" << scenario;
    return size_t{0};
  };
  for (const char* model : {"reduced", "full"}) {
    EXPECT_EQ(t.cell(row(model, "lqr", "tilt5"), "status"), "ok");
    EXPECT_EQ(t.cell(row(model, "absurd", "tilt5"), "status"), "diverged");
    EXPECT_NE(t.cell(row(model, "absurd", "tilt5"), "reason").find("integration failed"),
              std::string::npos);
    EXPECT_EQ(t.cell(row(model, "starved", "tilt5"), "status"), "saturated");
    EXPECT_NE(t.cell(row(model, "starved", "tilt5"), "reason").find("0.05 V supply limit"),
              std::string::npos);
    for (const char* ctrl : {"lqr", "starved"}) {
      EXPECT_EQ(t.cell(row(model, ctrl, "tilt90"), "status"), "fell");
      EXPECT_NE(t.cell(row(model, ctrl, "tilt90"), "reason").find("fall limit 1.2 rad"),
                std::string::npos);
    }
  }
  // No NaN or inf in any numeric cell: failed runs report what they measured before failing.
  // Every cell that reads as a number in full (strtod also reads "nan", "-nan", "inf",
  // "-inf", "infinity") must be finite; text cells (names, status, paths) do not read as one.
  size_t numeric_cells = 0;
  for (size_t r = 0; r < t.rows.size(); ++r)
    for (size_t c = 0; c < t.header.size(); ++c) {
      const std::string& cell = t.rows[r][c];
      if (t.header[c] == "reason" || cell.empty()) continue;
      char* end = nullptr;
      const double value = std::strtod(cell.c_str(), &end);
      if (end != cell.c_str() + cell.size()) continue;
      ++numeric_cells;
      EXPECT_TRUE(std::isfinite(value)) << t.header[c] << " row " << r << ": " << cell;
    }
  // At least run, group, point and seed of each of the 12 rows are numbers.
  EXPECT_GE(numeric_cells, 12u * 4) << "the numeric columns were not found";
  const std::string text = twip::testing::slurp_existing(path("out/report.md"));
  // The outcome table counts them: absurd on reduced = 2 runs, 0 recovered (0 of them over
  // the supply), 2 diverged.
  EXPECT_NE(text.find("| absurd | reduced | 2 | 0 | 0 | 0 | 0 | 2 | 0 | 0 |"), std::string::npos)
      << text.substr(0, 3000);
  EXPECT_NE(text.find("| starved | full | 2 | 0 | 0 | 0 | 1 | 0 | 1 | 0 |"), std::string::npos);
}

TEST_F(NumericalFailure, AnAbsurdToleranceUnderflowsTheStepAndIsRecorded) {
  // accuracy 1e-300 asks the reduced model's Dormand-Prince for errors below the rounding of
  // the state: the step size underflows at once. The full model refuses it as bad input.
  write("tol.yaml", "name: tol\nrobot: " + source_file("models/paper.yaml") +
                        "\nmodels: [reduced]\nmodel_options: {accuracy: 1e-300}\n"
                        "controllers: [{name: lqr, type: lqr}]\nscenario: {x0: {pitch: 0.1}, duration: 1}\n");
  std::ostringstream log;
  twip::RunOptions options;
  options.write_report = false;
  twip::run_experiment(twip::load_experiment(path("tol.yaml").string()), path("out").string(), log,
                       options);
  const twip::Table t = twip::read_csv_file(path("out/runs.csv"));
  ASSERT_EQ(t.rows.size(), 1u);
  EXPECT_EQ(t.cell(0, "status"), "diverged");
  EXPECT_NE(t.cell(0, "reason").find("step size underflow"), std::string::npos) << t.cell(0, "reason");

  write("tol_full.yaml", "name: tol\nrobot: " + source_file("models/paper.yaml") +
                             "\nmodels: [full]\nmodel_options: {accuracy: 1e-300}\n"
                             "controllers: [{name: lqr, type: lqr}]\n");
  twip::testing::expect_input_error(
      [&] { twip::load_experiment(path("tol_full.yaml").string()); },
      {"tol_full.yaml", "model_options", "accuracy", "1e-300", "full model"});
}

}  // namespace
