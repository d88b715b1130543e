// The `twip` command line as a black box: each test runs the built executable (TWIP_CLI) in a
// fresh temporary directory and checks exit status, stdout, stderr and the files it leaves,
// against the contract of its usage text (src/cli/main.cpp).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <stdlib.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "twip/experiment/controller_spec.hpp"
#include "twip/models/models.hpp"
#include "twip/models/reduced_models.hpp"
#include "twip/models/robot_params.hpp"
#include "twip/types.hpp"
#include "test_support.hpp"
#include "twip/io/table.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

using twip::testing::describe;
using twip::testing::run_cli;
using twip::testing::RunResult;
using twip::testing::source_file;

const std::string kCanonicalHeader = "t,s,v,pitch,pitch_rate,heading,heading_rate,x,y,V_R,V_L";

/// A CSV as written by the CLI: header names and numeric rows.
struct Csv {
  std::string header;
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;

  size_t col(const std::string& name) const {
    const auto it = std::find(columns.begin(), columns.end(), name);
    if (it == columns.end()) throw std::runtime_error("no column " + name + " in " + header);
    return static_cast<size_t>(it - columns.begin());
  }
  double at(size_t row, const std::string& name) const { return rows.at(row).at(col(name)); }
  std::vector<double> column(const std::string& name) const {
    std::vector<double> v;
    const size_t c = col(name);
    for (const auto& r : rows) v.push_back(r.at(c));
    return v;
  }
};

Csv read_csv(const fs::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path.string());
  Csv csv;
  std::getline(in, csv.header);
  std::stringstream h(csv.header);
  for (std::string name; std::getline(h, name, ',');) csv.columns.push_back(name);
  for (std::string line; std::getline(in, line);) {
    std::vector<double> row;
    std::stringstream l(line);
    for (std::string cell; std::getline(l, cell, ',');) {
      size_t used = 0;
      row.push_back(std::stod(cell, &used));
      if (used != cell.size()) throw std::runtime_error("bad cell '" + cell + "' in " + line);
    }
    if (row.size() != csv.columns.size())
      throw std::runtime_error("row has " + std::to_string(row.size()) + " cells: " + line);
    csv.rows.push_back(row);
  }
  return csv;
}

Eigen::MatrixXd matrix_from_json(const json& j) {
  Eigen::MatrixXd m(j.size(), j.at(0).size());
  for (size_t i = 0; i < j.size(); ++i) {
    EXPECT_EQ(j[i].size(), static_cast<size_t>(m.cols())) << "ragged row " << i;
    for (size_t k = 0; k < j[i].size(); ++k) m(i, k) = j[i][k].get<double>();
  }
  return m;
}

/// Entry-wise |a - b| <= rel * |b| + abs, with the first offending entry in the message.
::testing::AssertionResult matrices_near(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                                         double rel, double abs) {
  if (a.rows() != b.rows() || a.cols() != b.cols())
    return ::testing::AssertionFailure() << "shape " << a.rows() << "x" << a.cols() << " vs "
                                         << b.rows() << "x" << b.cols();
  for (int i = 0; i < a.rows(); ++i)
    for (int k = 0; k < a.cols(); ++k)
      if (!(std::abs(a(i, k) - b(i, k)) <= rel * std::abs(b(i, k)) + abs))
        return ::testing::AssertionFailure()
               << "entry (" << i << "," << k << "): " << a(i, k) << " vs " << b(i, k);
  return ::testing::AssertionSuccess();
}

/// A scratch directory per test (the CLI's working directory), removed afterwards.
class CliTest : public twip::testing::ScratchDirTest {
 protected:
  /// An experiment of one reduced-model run with `controllers` (YAML list items) must be refused
  /// with exit 2, a message holding every fragment, and nothing written under out/.
  void expect_refused_experiment(const std::string& controllers,
                                 const std::vector<std::string>& fragments) {
    write("refused.yaml", "name: refused\n"
                          "robot: " + source_file("models/paper.yaml") + "\n"
                          "models: [reduced]\n"
                          "scenario: {x0: {pitch: 0.1}, duration: 0.2}\n"
                          "controllers:\n" + controllers);
    const RunResult r = run({"run", "refused.yaml", "-o", "out"});
    EXPECT_EQ(r.exit_code, 2) << describe(r);
    for (const std::string& fragment : fragments)
      EXPECT_NE(r.err.find(fragment), std::string::npos) << "lacks " << fragment << ": " << r.err;
    EXPECT_FALSE(fs::exists(path("out"))) << "partial output left behind";
  }

  RunResult run(const std::vector<std::string>& args) { return run_cli(args, dir_); }


  json linearize(const std::vector<std::string>& extra) {
    std::vector<std::string> args{"linearize"};
    args.insert(args.end(), extra.begin(), extra.end());
    args.push_back("--json");
    const RunResult r = run(args);
    EXPECT_EQ(r.exit_code, 0) << describe(r);
    try {
      return json::parse(r.out);
    } catch (const std::exception& e) {
      ADD_FAILURE() << "stdout is not JSON: " << e.what() << "\n" << describe(r);
      return json::object();
    }
  }

};

twip::LinearModel reduced_linearization(const twip::RobotParams& p = twip::paper_robot_params()) {
  return twip::ReducedDynamics{p}.linearization();
}

// =============================================================================== linearize

using CliLinearize = CliTest;

TEST_F(CliLinearize, PaperJsonHasCanonicalNamesAndShapes) {
  const json j = linearize({"--model", "paper"});
  ASSERT_TRUE(j.is_object());
  EXPECT_EQ(j.at("states"),
            json({"s", "v", "pitch", "pitch_rate", "heading", "heading_rate"}));
  EXPECT_EQ(j.at("inputs"), json({"V_R", "V_L"}));
  const Eigen::MatrixXd A = matrix_from_json(j.at("A"));
  const Eigen::MatrixXd B = matrix_from_json(j.at("B"));
  ASSERT_EQ(A.rows(), 6);
  ASSERT_EQ(A.cols(), 6);
  ASSERT_EQ(B.rows(), 6);
  ASSERT_EQ(B.cols(), 2);
  // Kinematic rows: s' = v, pitch' = pitch_rate, heading' = heading_rate, exactly.
  for (const auto& [row, col] : {std::pair{twip::kS, twip::kV}, {twip::kPitch, twip::kPitchRate},
                                 {twip::kHeading, twip::kHeadingRate}}) {
    EXPECT_EQ(A(row, col), 1.0) << row;
    EXPECT_EQ(A.row(row).cwiseAbs().sum(), 1.0) << "row " << row << " has other entries";
    EXPECT_EQ(B.row(row).cwiseAbs().sum(), 0.0) << "row " << row;
  }
  // Upright is unstable: gravity feeds pitch into pitch acceleration.
  EXPECT_GT(A(twip::kPitchRate, twip::kPitch), 10.0);
  // The paper model is the printed (2.1)-(2.2) mapped to canonical coordinates.
  // Tolerance: the JSON dump is full precision, so only last-bit round-trip noise remains.
  const twip::LinearModel paper = twip::PaperDynamics{twip::paper_robot_params()}.linearization();
  EXPECT_TRUE(matrices_near(A, paper.A, 1e-15, 0.0));
  EXPECT_TRUE(matrices_near(B, paper.B, 1e-15, 0.0));
}

TEST_F(CliLinearize, ReducedEqualsLibraryLinearization) {
  const json j = linearize({"--model", "reduced"});
  EXPECT_EQ(j.at("states"),
            json({"s", "v", "pitch", "pitch_rate", "heading", "heading_rate"}));
  EXPECT_EQ(j.at("inputs"), json({"V_R", "V_L"}));
  const Eigen::MatrixXd A = matrix_from_json(j.at("A"));
  const Eigen::MatrixXd B = matrix_from_json(j.at("B"));
  EXPECT_EQ(A(twip::kS, twip::kV), 1.0);
  EXPECT_EQ(A(twip::kPitch, twip::kPitchRate), 1.0);
  EXPECT_EQ(A(twip::kHeading, twip::kHeadingRate), 1.0);
  // Equal voltages drive forward and pitch back; V_R > V_L turns left (CONVENTIONS).
  EXPECT_GT(B(twip::kV, twip::kVR), 0.0);
  EXPECT_LT(B(twip::kPitchRate, twip::kVR), 0.0);
  EXPECT_GT(B(twip::kHeadingRate, twip::kVR), 0.0);
  EXPECT_EQ(B(twip::kHeadingRate, twip::kVL), -B(twip::kHeadingRate, twip::kVR));
  const twip::LinearModel lin = reduced_linearization();
  // Tolerance: the dump prints every double to full precision; 1e-15 relative covers any
  // last-bit round-trip noise and nothing more.
  EXPECT_TRUE(matrices_near(A, lin.A, 1e-15, 0.0));
  EXPECT_TRUE(matrices_near(B, lin.B, 1e-15, 0.0));
}

TEST_F(CliLinearize, SetChassisMassChangesA) {
  const json base = linearize({"--model", "reduced"});
  const json heavy = linearize({"--model", "reduced", "--set", "chassis_mass=2"});
  const Eigen::MatrixXd A0 = matrix_from_json(base.at("A"));
  const Eigen::MatrixXd A2 = matrix_from_json(heavy.at("A"));
  // A heavier chassis changes the gravity coupling by far more than round-off.
  EXPECT_GT(std::abs(A2(twip::kPitchRate, twip::kPitch) - A0(twip::kPitchRate, twip::kPitch)),
            1.0);
  twip::RobotParams p = twip::paper_robot_params();
  p.chassis_mass = 2.0;
  const twip::LinearModel lin = reduced_linearization(p);
  // Tolerance: full-precision JSON round trip.
  EXPECT_TRUE(matrices_near(A2, lin.A, 1e-15, 0.0));
  EXPECT_TRUE(matrices_near(matrix_from_json(heavy.at("B")), lin.B, 1e-15, 0.0));
}

TEST_F(CliLinearize, ParamsFileEqualsDefault) {
  for (const std::string model : {"reduced", "paper"}) {
    const json by_default = linearize({"--model", model});
    const json from_file =
        linearize({"--model", model, "--params", source_file("models/paper.yaml")});
    // Exact: the file's decimals parse to the same doubles as the built-in paper values.
    EXPECT_EQ(from_file, by_default) << model;
    EXPECT_FALSE(from_file.empty());
  }
}

TEST_F(CliLinearize, FullModelMatchesReducedAtUprightRest) {
  const json j = linearize({"--model", "full"});
  EXPECT_EQ(j.at("states"),
            json({"s", "v", "pitch", "pitch_rate", "heading", "heading_rate"}));
  const Eigen::MatrixXd A = matrix_from_json(j.at("A"));
  const Eigen::MatrixXd B = matrix_from_json(j.at("B"));
  const twip::LinearModel lin = reduced_linearization();
  ASSERT_EQ(A.rows(), 6);
  ASSERT_EQ(B.cols(), 2);
  // Tolerance: at upright rest both are the same physics; the full model's Jacobian is
  // numerical, so 1e-5 relative on entries above 1e-6, 1e-6 absolute on (near-)zero ones.
  for (int i = 0; i < 6; ++i) {
    for (int k = 0; k < 6; ++k) {
      const double ref = lin.A(i, k);
      const double tol = std::abs(ref) > 1e-6 ? 1e-5 * std::abs(ref) : 1e-6;
      EXPECT_NEAR(A(i, k), ref, tol) << "A(" << i << "," << k << ")";
    }
    for (int k = 0; k < 2; ++k) {
      const double ref = lin.B(i, k);
      const double tol = std::abs(ref) > 1e-6 ? 1e-5 * std::abs(ref) : 1e-6;
      EXPECT_NEAR(B(i, k), ref, tol) << "B(" << i << "," << k << ")";
    }
  }
}

// The mujoco contact options are flags too: each one reaches the plant (the linearization
// through the CLI equals the library's with the same options, bit for bit: same code, same
// doubles) and changes it (a stiffer, shorter-step contact moves the A entries), and a
// --mujoco-* flag on another model is refused rather than ignored.
TEST_F(CliLinearize, MujocoContactFlagsReachThePlant) {
  const std::vector<std::string> flags{"--model", "mujoco", "--mujoco-timestep", "0.0005",
                                       "--mujoco-solref", "0.005,1", "--mujoco-friction", "1.5"};
  const json j = linearize(flags);
  twip::ModelOptions options;
  options.mujoco.timestep_s = 0.0005;
  options.mujoco.solref = {0.005, 1.0};
  options.mujoco.friction = 1.5;
  const twip::LinearModel lin = twip::make_plant("mujoco", twip::paper_robot_params(), options)->linearize();
  EXPECT_TRUE(matrices_near(matrix_from_json(j.at("A")), lin.A, 0, 0));
  EXPECT_TRUE(matrices_near(matrix_from_json(j.at("B")), lin.B, 0, 0));
  const Eigen::MatrixXd A_default = matrix_from_json(linearize({"--model", "mujoco"}).at("A"));
  EXPECT_GT((A_default - lin.A).cwiseAbs().maxCoeff(), 1e-9) << "the flags changed nothing";

  const RunResult other = run({"linearize", "--model", "full", "--mujoco-friction", "2", "--json"});
  EXPECT_EQ(other.exit_code, 2) << describe(other);
  EXPECT_NE(other.err.find("--mujoco-friction: 2: applies to --model mujoco only"), std::string::npos)
      << other.err;
  const RunResult bad = run({"linearize", "--model", "mujoco", "--mujoco-solimp", "0.9,0.95", "--json"});
  EXPECT_EQ(bad.exit_code, 2) << describe(bad);
  EXPECT_NE(bad.err.find("--mujoco-solimp: 0.9,0.95: expected 3 comma-separated numbers"),
            std::string::npos) << bad.err;
}

// =============================================================================== simulate

using CliSimulate = CliTest;

TEST_F(CliSimulate, PolePlacementRecoversFromTilt) {
  const RunResult r = run({"simulate", "--model", "reduced", "--controller", "pp", "--x0",
                           "pitch=0.1", "--duration", "2", "-o", "F.csv"});
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_EQ(listing(), (std::set<std::string>{"F.csv", "F.csv.json"}))  // the CSV and its sidecar
      << "temporary files left behind";
  const Csv csv = read_csv(path("F.csv"));
  EXPECT_EQ(csv.header.substr(0, kCanonicalHeader.size()), kCanonicalHeader);
  // Extra columns may follow, separated by a comma.
  if (csv.header.size() > kCanonicalHeader.size())
    EXPECT_EQ(csv.header[kCanonicalHeader.size()], ',') << csv.header;
  ASSERT_EQ(csv.rows.size(), 201u);  // t = 0, 0.01, ..., 2 (default sample-dt 0.01 s)
  EXPECT_EQ(csv.at(0, "t"), 0.0);
  EXPECT_EQ(csv.at(0, "pitch"), 0.1);
  EXPECT_EQ(csv.at(0, "s"), 0.0);
  EXPECT_EQ(csv.at(0, "heading"), 0.0);
  for (size_t k = 0; k < csv.rows.size(); ++k)
    // Tolerance: %.12g printing of k * 0.01.
    ASSERT_NEAR(csv.at(k, "t"), 0.01 * k, 1e-9) << "row " << k;
  EXPECT_EQ(csv.rows.back()[csv.col("t")], 2.0);
  // Bound: the closed loop's slowest pole is -1/s; the residue measured 3.4e-4 rad at 2 s.
  EXPECT_LT(std::abs(csv.rows.back()[csv.col("pitch")]), 1e-3);
  // Symmetric start: equal voltages, no turning at all.
  for (const auto& row : csv.rows) {
    ASSERT_EQ(row[csv.col("V_R")], row[csv.col("V_L")]);
    ASSERT_EQ(row[csv.col("heading")], 0.0);
  }
  // The controller acts: a forward lean needs forward (positive) voltage at t = 0.
  EXPECT_GT(csv.at(0, "V_R"), 1.0);
}

TEST_F(CliSimulate, NoControllerFallsWithExit3AndStillWritesCsv) {
  const RunResult r = run({"simulate", "--model", "reduced", "--controller", "none", "--x0",
                           "pitch=0.1", "--duration", "5", "-o", "fall.csv"});
  EXPECT_EQ(r.exit_code, 3) << describe(r);
  EXPECT_NE(r.err.find("fell"), std::string::npos) << r.err;
  ASSERT_TRUE(fs::exists(path("fall.csv"))) << describe(r);
  EXPECT_EQ(listing(), (std::set<std::string>{"fall.csv", "fall.csv.json"}));
  const Csv csv = read_csv(path("fall.csv"));
  ASSERT_GE(csv.rows.size(), 2u);
  EXPECT_EQ(csv.at(0, "pitch"), 0.1);
  const double last_pitch = csv.rows.back()[csv.col("pitch")];
  EXPECT_GT(std::abs(last_pitch), 1.2);  // the default stop limit, rad
  EXPECT_GT(last_pitch, 0.0);            // leaning forward, it falls forward
  EXPECT_LT(csv.rows.back()[csv.col("t")], 5.0);  // stopped early
  for (const auto& row : csv.rows) ASSERT_EQ(row[csv.col("V_R")], 0.0);
}

TEST_F(CliSimulate, StopPitchFlagSetsTheFallLimit) {
  const RunResult r = run({"simulate", "--model", "reduced", "--controller", "none", "--x0",
                           "pitch=0.1", "--duration", "5", "--stop-pitch", "0.5", "-o", "f.csv"});
  EXPECT_EQ(r.exit_code, 3) << describe(r);
  const Csv csv = read_csv(path("f.csv"));
  const double last = std::abs(csv.rows.back()[csv.col("pitch")]);
  EXPECT_GT(last, 0.5);
  EXPECT_LT(last, 1.2);  // stopped at the new limit, not the default one
}

TEST_F(CliSimulate, VoltageOffsetStepsInAtFrom) {
  const RunResult r = run({"simulate", "--model", "reduced", "--controller", "lqr", "--x0",
                           "pitch=0.1", "--voltage-offset", "R=2,L=-2,from=0.5", "--duration", "1",
                           "--sample-dt", "0.01", "-o", "off.csv"});
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  const Csv csv = read_csv(path("off.csv"));
  ASSERT_EQ(csv.rows.size(), 101u);
  bool saw_step = false;
  for (size_t k = 0; k < csv.rows.size(); ++k) {
    const double t = csv.at(k, "t");
    const double diff = csv.at(k, "V_R") - csv.at(k, "V_L");
    if (t < 0.5 - 1e-9) {
      // Bound: a pure pitch start keeps heading at round-off level (measured ~1e-13 rad).
      ASSERT_LT(std::abs(csv.at(k, "heading")), 1e-9) << "t=" << t;
      ASSERT_LT(std::abs(diff), 1e-6) << "t=" << t;  // same: no differential command
    } else if (t < 0.5 + 1e-9) {
      saw_step = true;
      // At the step instant heading is still ~0, so V_R - V_L is the offset alone.
      // Tolerance: LQR heading feedback on a ~1e-13 rad heading, plus %.12g printing.
      EXPECT_NEAR(diff, 4.0, 1e-6) << "t=" << t;
      EXPECT_LT(std::abs(csv.at(k, "heading")), 1e-9);
    }
  }
  EXPECT_TRUE(saw_step) << "no sample at t = 0.5";
  // V_R > V_L turns left: heading grows positive (measured 0.023 rad at 1 s).
  EXPECT_GT(csv.rows.back()[csv.col("heading")], 5e-3);
}

TEST_F(CliSimulate, ControlDtHoldsVoltagePiecewiseConstant) {
  const RunResult r = run({"simulate", "--model", "reduced", "--controller", "pp", "--x0",
                           "pitch=0.1", "--control-dt", "0.01", "--sample-dt", "0.001",
                           "--duration", "0.1", "-o", "zoh.csv"});
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  const Csv csv = read_csv(path("zoh.csv"));
  ASSERT_EQ(csv.rows.size(), 101u);
  std::map<long, std::vector<double>> by_interval;  // control interval index => V_R samples
  for (size_t k = 0; k < csv.rows.size(); ++k)
    by_interval[static_cast<long>(std::floor(csv.at(k, "t") / 0.01 + 1e-6))].push_back(
        csv.at(k, "V_R"));
  ASSERT_EQ(by_interval.size(), 11u);  // [0, 0.01), ..., [0.09, 0.1), {0.1}
  for (const auto& [interval, values] : by_interval) {
    for (double v : values) EXPECT_EQ(v, values.front()) << "interval " << interval;
    if (interval > 0)
      // The command changes at each instant: the plant moved in 10 ms.
      EXPECT_GT(std::abs(values.front() - by_interval[interval - 1].front()), 1e-3) << interval;
  }
  EXPECT_EQ(by_interval[0].size(), 10u);
}

TEST_F(CliSimulate, GainFileEqualToLqrGainReproducesLqr) {
  twip::ControllerSpec spec;
  spec.type = "lqr";
  const twip::GainMatrix K = twip::design_gain(spec, reduced_linearization(), "test");
  json rows = json::array();
  for (int i = 0; i < 2; ++i) {
    json row = json::array();
    for (int c = 0; c < 6; ++c) row.push_back(K(i, c));
    rows.push_back(row);
  }
  write("K.json", json{{"K", rows}}.dump());
  const std::vector<std::string> common{"simulate",   "--model", "reduced",    "--x0",
                                        "pitch=0.1,heading=0.05", "--duration", "1"};
  std::vector<std::string> a = common, b = common;
  a.insert(a.end(), {"--controller", "lqr", "-o", "lqr.csv"});
  b.insert(b.end(), {"--controller", "gains:K.json", "-o", "gains.csv"});
  const RunResult ra = run(a), rb = run(b);
  ASSERT_EQ(ra.exit_code, 0) << describe(ra);
  ASSERT_EQ(rb.exit_code, 0) << describe(rb);
  const Csv lqr = read_csv(path("lqr.csv")), gains = read_csv(path("gains.csv"));
  ASSERT_EQ(lqr.rows.size(), 101u);
  ASSERT_EQ(gains.rows.size(), lqr.rows.size());
  for (const std::string col : {"s", "pitch", "heading", "V_R", "V_L"})
    for (size_t k = 0; k < lqr.rows.size(); ++k)
      // Tolerance: the CLI designs on the plant's own linearization, the test on the analytic
      // one; they agree to round-off, which the adaptive integrator may amplify slightly.
      ASSERT_NEAR(gains.at(k, col), lqr.at(k, col), 1e-8 * (1 + std::abs(lqr.at(k, col))))
          << col << " row " << k;
  // And the controller did something: it balances and turns back toward heading 0.
  EXPECT_LT(std::abs(gains.rows.back()[gains.col("heading")]), 0.05);
  EXPECT_LT(std::abs(gains.rows.back()[gains.col("pitch")]), 0.05);
}

TEST_F(CliSimulate, FullModelLqrBalancesShortRun) {
  const RunResult r = run({"simulate", "--model", "full", "--controller", "lqr", "--x0",
                           "pitch=0.05", "--duration", "0.5", "-o", "full.csv"});
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  const Csv csv = read_csv(path("full.csv"));
  EXPECT_EQ(csv.header.substr(0, kCanonicalHeader.size()), kCanonicalHeader);
  ASSERT_EQ(csv.rows.size(), 51u);
  // Tolerance: the full model reports its initial state through its own kinematics.
  EXPECT_NEAR(csv.at(0, "pitch"), 0.05, 1e-12);
  EXPECT_EQ(csv.rows.back()[csv.col("t")], 0.5);
  // Bound: LQR brings 0.05 rad to about 0.01 rad in 0.5 s (measured -0.0096).
  EXPECT_LT(std::abs(csv.rows.back()[csv.col("pitch")]), 0.02);
  // No turn was commanded: heading stays at round-off level.
  for (const auto& row : csv.rows) ASSERT_LT(std::abs(row[csv.col("heading")]), 1e-6);
}

// ================================================================ bad input: exit 2, no file

struct BadCase {
  std::string name;
  std::vector<std::pair<std::string, std::string>> files;  ///< written into the scratch dir
  std::vector<std::string> args;
  /// Each must appear in stderr; "a|b" means either a or b.
  std::vector<std::string> fragments;
};

std::string paper_yaml_with(const std::string& key, const std::string& value) {
  std::ifstream in(source_file("models/paper.yaml"));
  std::string out;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind(key + ":", 0) == 0) line = key + ": " + value;
    out += line + "\n";
  }
  return out;
}

std::vector<std::string> sim(std::vector<std::string> extra) {
  std::vector<std::string> args{"simulate", "--model", "reduced", "--duration", "0.2"};
  args.insert(args.end(), extra.begin(), extra.end());
  return args;
}

void PrintTo(const BadCase& c, std::ostream* os) { *os << c.name; }

class CliBadInput : public CliTest, public ::testing::WithParamInterface<BadCase> {};

TEST_P(CliBadInput, ExitsTwoNamingTheProblemAndWritesNothing) {
  const BadCase& c = GetParam();
  std::set<std::string> before;
  for (const auto& [name, text] : c.files) {
    write(name, text);
    before.insert(name);
  }
  const RunResult r = run(c.args);
  EXPECT_EQ(r.exit_code, 2) << describe(r);
  EXPECT_EQ(r.err.rfind("twip: error: ", 0), 0u) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  std::cout << "[  stderr  ] " << r.err;
  for (const std::string& fragment : c.fragments) {
    bool found = false;
    std::stringstream alternatives(fragment);
    for (std::string alt; std::getline(alternatives, alt, '|');)
      found = found || r.err.find(alt) != std::string::npos;
    EXPECT_TRUE(found) << "stderr lacks \"" << fragment << "\": " << r.err;
  }
  // No output (nor a temporary file, nor a directory) may be left behind.
  EXPECT_EQ(listing(), before);
}

std::string case_name(const ::testing::TestParamInfo<BadCase>& info) { return info.param.name; }

INSTANTIATE_TEST_SUITE_P(
    CliFlags, CliBadInput,
    ::testing::Values(
        BadCase{"UnknownModel", {}, {"simulate", "--model", "bogus", "-o", "o.csv"},
                {"--model", "bogus", "unknown model"}},
        BadCase{"UnknownModelLinearize", {}, {"linearize", "--model", "bogus", "--json"},
                {"--model", "bogus"}},
        BadCase{"UnknownDesignModel", {}, sim({"--controller", "pp", "--design-model", "bogus",
                                                "-o", "o.csv"}),
                {"--design-model", "bogus"}},
        // Model options are named by their flag, with the model's limits.
        BadCase{"AccuracyOutOfRange", {}, sim({"--accuracy", "1.5", "-o", "o.csv"}),
                {"command line: --accuracy: 1.5: must be in (0, 1)"}},
        BadCase{"AccuracyBelowFullModelLimit",
                {},
                {"linearize", "--model", "full", "--accuracy", "1e-16", "--json"},
                {"command line: --accuracy: 1e-16: must be in [1e-14, 1) for the full model"}},
        BadCase{"UnknownIntegrator",
                {},
                {"linearize", "--model", "full", "--integrator", "euler", "--json"},
                {"command line: --integrator: euler: unknown; expected one of rk-merson"}},
        BadCase{"UnknownIntegratorForFullDesignModel", {},
                sim({"--controller", "lqr", "--design-model", "full", "--integrator", "euler",
                     "-o", "o.csv"}),
                {"command line: --integrator: euler: unknown"}},
        BadCase{"UnknownController", {}, sim({"--controller", "bogus", "-o", "o.csv"}),
                {"--controller", "bogus", "unknown controller"}},
        BadCase{"UnknownFlag", {}, sim({"--bogus-flag", "1", "-o", "o.csv"}),
                {"--bogus-flag", "unknown option"}},
        BadCase{"UnknownCommand", {}, {"frobnicate"}, {"frobnicate", "unknown command"}},
        BadCase{"MissingOutput", {}, sim({"--controller", "pp"}), {"-o", "required"}},
        BadCase{"OutputFlagWithoutValue", {}, sim({"-o"}), {"-o", "needs a value"}},
        BadCase{"MissingModel", {}, {"simulate", "-o", "o.csv"}, {"--model", "required"}},
        BadCase{"SetTypo", {}, sim({"--set", "chasis_mass=1", "-o", "o.csv"}),
                {"--set", "chasis_mass", "did you mean chassis_mass"}},
        BadCase{"SetNegativeMass", {}, sim({"--set", "chassis_mass=-1", "-o", "o.csv"}),
                {"--set", "chassis_mass", "-1", "> 0"}},
        BadCase{"SetNanMass", {}, sim({"--set", "chassis_mass=nan", "-o", "o.csv"}),
                {"--set", "chassis_mass", "nan", "finite"}},
        BadCase{"X0NotANumber", {}, sim({"--x0", "pitch=abc", "-o", "o.csv"}),
                {"--x0", "pitch", "abc"}},
        BadCase{"X0UnknownKey", {}, sim({"--x0", "tilt=0.1", "-o", "o.csv"}),
                {"--x0", "tilt", "unknown key"}},
        BadCase{"X0NoEquals", {}, sim({"--x0", "pitch", "-o", "o.csv"}), {"--x0", "pitch"}},
        BadCase{"VoltageOffsetNotANumber", {}, sim({"--voltage-offset", "R=abc", "-o", "o.csv"}),
                {"--voltage-offset", "R", "abc"}},
        BadCase{"NegativeDuration",
                {},
                {"simulate", "--model", "reduced", "--duration", "-1", "-o", "o.csv"},
                {"--duration|duration", ": -1:"}},
        BadCase{"DurationNotANumber",
                {},
                {"simulate", "--model", "reduced", "--duration", "abc", "-o", "o.csv"},
                {"--duration", "abc"}},
        BadCase{"ZeroSampleDt", {}, sim({"--sample-dt", "0", "-o", "o.csv"}),
                {"--sample-dt|sample_dt", ": 0:"}},
        BadCase{"NegativeControlDt", {}, sim({"--control-dt", "-0.01", "-o", "o.csv"}),
                {"--control-dt|control_dt", "-0.01"}},
        // The value must be shown as written: std::to_string would print "-0.000000".
        BadCase{"TinyNegativeControlDtShownAsWritten",
                {},
                sim({"--control-dt", "-1e-7", "-o", "o.csv"}),
                {"--control-dt|control_dt", "-1e-7|-1e-07"}},
        BadCase{"StopPitchBeyondPi", {}, sim({"--stop-pitch", "4", "-o", "o.csv"}),
                {"--stop-pitch|stop_pitch", ": 4:"}},
        BadCase{"ModelFileNegativeInertia",
                {{"neg.yaml", paper_yaml_with("chassis_pitch_inertia", "-0.0041")}},
                sim({"--params", "neg.yaml", "-o", "o.csv"}),
                {"neg.yaml", "chassis_pitch_inertia", "-0.0041"}},
        BadCase{"ModelFileTriangleInequality",
                {{"tri.yaml", paper_yaml_with("chassis_roll_inertia", "0.01")}},
                sim({"--params", "tri.yaml", "-o", "o.csv"}),
                {"tri.yaml", "chassis_roll_inertia", "0.01", "triangle"}},
        BadCase{"ModelFileMissing", {}, sim({"--params", "absent.yaml", "-o", "o.csv"}),
                {"absent.yaml"}},
        BadCase{"OutputInMissingDirectory",
                {},
                sim({"--controller", "pp", "-o", "no_such_dir/o.csv"}),
                {"no_such_dir/o.csv"}},
        BadCase{"RunExperimentWithoutControllers",
                {{"nc.yaml", "name: nc\nrobot: " + source_file("models/paper.yaml") +
                                 "\nmodels: [reduced]\n"}},
                {"run", "nc.yaml", "-o", "out"},
                {"nc.yaml", "controllers"}},
        BadCase{"RunMissingExperiment", {}, {"run", "absent_experiment.yaml", "-o", "out"},
                {"absent_experiment.yaml"}}),
    case_name);

INSTANTIATE_TEST_SUITE_P(
    CliGainFiles, CliBadInput,
    ::testing::Values(
        BadCase{"RowOfFive",
                {{"g.json", R"({"K": [[1,2,3,4,5,6], [1,2,3,4,5]]})"}},
                sim({"--controller", "gains:g.json", "-o", "o.csv"}),
                {"g.json", "K[1]", "6 numbers"}},
        BadCase{"NonNumber",
                {{"g.json", R"({"K": [[1,2,3,4,5,6], [1,2,3,"x",5,6]]})"}},
                sim({"--controller", "gains:g.json", "-o", "o.csv"}),
                {"g.json", "K[1][3]", "\"x\""}},
        BadCase{"MissingK",
                {{"g.json", R"({"G": [[1,2,3,4,5,6], [1,2,3,4,5,6]]})"}},
                sim({"--controller", "gains:g.json", "-o", "o.csv"}),
                {"g.json", ": K:"}},
        BadCase{"ThreeRows",
                {{"g.json", R"({"K": [[1,2,3,4,5,6], [1,2,3,4,5,6], [1,2,3,4,5,6]]})"}},
                sim({"--controller", "gains:g.json", "-o", "o.csv"}),
                {"g.json", ": K:", "2 rows"}},
        BadCase{"MalformedJson",
                {{"g.json", R"({"K": [[1,2,3,4,5,6], [1,2,3,4,5,6])"}},
                sim({"--controller", "gains:g.json", "-o", "o.csv"}),
                {"g.json", "JSON"}},
        BadCase{"Missing", {}, sim({"--controller", "gains:absent.json", "-o", "o.csv"}),
                {"absent.json"}}),
    case_name);

// ==================================================================================== run

using CliRun = CliTest;
using CliUsage = CliTest;

TEST_F(CliRun, SmallExperimentWritesEveryOutput) {
  write("small.yaml", "name: small\n"
                      "robot: " + source_file("models/paper.yaml") + "\n"
                      "models: [reduced]\n"
                      "scenario: {x0: {pitch: 0.1}, duration: 1}\n"
                      "controllers:\n"
                      "  - {name: pp, type: pp}\n"
                      "  - {name: lqr, type: lqr}\n");
  const RunResult r = run({"run", "small.yaml", "-o", "out"});
  ASSERT_EQ(r.exit_code, 0) << describe(r);

  std::ifstream report(path("out/report.md"));
  const std::string markdown((std::istreambuf_iterator<char>(report)),
                             std::istreambuf_iterator<char>());
  EXPECT_FALSE(markdown.empty());
  EXPECT_NE(markdown.find("lqr"), std::string::npos);

  const twip::Table runs = twip::read_csv_file(path("out/runs.csv"));
  ASSERT_EQ(runs.rows.size(), 2u);
  std::set<std::string> controllers;
  for (size_t r = 0; r < runs.rows.size(); ++r) {
    EXPECT_EQ(runs.cell(r, "status"), "ok");
    EXPECT_EQ(runs.cell(r, "model"), "reduced");
    EXPECT_EQ(runs.cell(r, "run"), std::to_string(r));
    controllers.insert(runs.cell(r, "controller"));
    const std::string csv_name = runs.cell(r, "trajectory");
    ASSERT_TRUE(fs::exists(path("out/" + csv_name))) << csv_name;
    const Csv csv = read_csv(path("out/" + csv_name));
    EXPECT_EQ(csv.header.substr(0, kCanonicalHeader.size()), kCanonicalHeader);
    EXPECT_EQ(csv.at(0, "pitch"), 0.1);
    EXPECT_EQ(csv.rows.back()[csv.col("t")], 1.0);
    EXPECT_EQ(runs.number(r, "final_time_s"), 1.0);
    EXPECT_EQ(runs.cell(r, "recovered"), "1");
  }
  EXPECT_EQ(controllers, (std::set<std::string>{"pp", "lqr"}));
  EXPECT_TRUE(fs::exists(path("out/trajectories/reduced_pp.csv")));
  EXPECT_TRUE(fs::exists(path("out/trajectories/reduced_lqr.csv")));

  std::ifstream lin_in(path("out/linearizations.json"));
  const json lin = json::parse(lin_in);
  const twip::LinearModel ref = reduced_linearization();
  // Tolerance: full-precision JSON round trip.
  EXPECT_TRUE(matrices_near(matrix_from_json(lin.at("models").at("reduced").at("A")), ref.A, 1e-15, 0.0));
  const json& design = lin.at("designs").at(1);  // designs in (controller, model) order
  EXPECT_EQ(design.at("controller"), "lqr");
  const Eigen::MatrixXd K = matrix_from_json(design.at("K"));
  EXPECT_EQ(K.rows(), 2);
  EXPECT_EQ(K.cols(), 6);
  // No temporary files anywhere in the output.
  for (const std::string& name : listing())
    EXPECT_EQ(name.find(".tmp."), std::string::npos) << name;
}

TEST_F(CliRun, BadExperimentExitsTwoBeforeCreatingOutput) {
  expect_refused_experiment("  - {name: pp, type: pp}\n  - {name: sm, type: pismc, eta: -5}\n",
                            {"refused.yaml", "controllers[1].eta", "-5"});
}

/// A controller whose spec is only impossible at design time (3 balance poles) or whose gain
/// file is missing is bad input too: exit 2, and nothing of the run may be left behind.
TEST_F(CliRun, DesignTimeSpecErrorExitsTwoWithoutPartialOutput) {
  expect_refused_experiment(
      "  - {name: pp, type: pp}\n  - {name: few, type: pp, balance_poles: [-1, -2, -3]}\n",
      {"refused.yaml", "controllers[1].balance_poles: [-1, -2, -3]"});
}

TEST_F(CliRun, MissingGainFileExitsTwoWithoutPartialOutput) {
  expect_refused_experiment("  - {name: g, type: gains, gains: absent_gains.json}\n",
                            {"refused.yaml", "controllers[0].gains", "absent_gains.json"});
}

TEST_F(CliUsage, NoArgumentsPrintsUsageAndExitsTwo) {
  const RunResult r = run({});
  EXPECT_EQ(r.exit_code, 2) << describe(r);
  EXPECT_NE(r.out.find("twip simulate"), std::string::npos) << r.out;
  const RunResult help = run({"--help"});
  EXPECT_EQ(help.exit_code, 0) << describe(help);
  EXPECT_EQ(help.out, r.out);
}

}  // namespace
