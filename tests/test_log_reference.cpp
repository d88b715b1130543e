// A log's reference columns (s_ref, v_ref, heading_ref, heading_rate_ref): read as held from
// each row to the next, turned into the reference a comparison run follows
// (twip/identification/compare.hpp reference_from_log), the same in the CLI and the library.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include <nlohmann/json.hpp>

#include "identification_support.hpp"
#include "twip/errors.hpp"
#include "twip/identification/compare.hpp"

namespace twip {
namespace {

/// A log text: t, V_R, V_L, the prediction channels at 0, then the given extra columns.
std::string log_text(const std::string& extra_header, const std::vector<std::string>& extra_rows,
                     double dt = 0.01) {
  std::ostringstream out;
  out << "t,V_R,V_L,v,pitch,pitch_rate,heading_rate," << extra_header << "\n";
  for (size_t k = 0; k < extra_rows.size(); ++k)
    out << k * dt << ",0,0,0,0,0,0," << extra_rows[k] << "\n";
  return out.str();
}

// Points only where v_ref or heading_rate_ref change, s and heading their integrals: the
// reference at any instant is the held rates' closed-form integral (exact up to the rounding
// of a few additions: 1e-15).
TEST(LogReference, HeldRatesBecomeOnePointPerChange) {
  const IdentificationLog log = parse_identification_log(
      log_text("v_ref,heading_rate_ref", {"0,0", "0,0", "0.5,0", "0.5,0", "0.5,0.2", "0,0.2", "0,0.2"}), "r.csv");
  const std::optional<Reference> r = reference_from_log(log);
  ASSERT_TRUE(r.has_value());
  ASSERT_EQ(r->points.size(), 4u);  // t = 0, 0.02 (v), 0.04 (heading_rate), 0.05 (v)
  // Each a millionth of the shortest interval (1e-8 s) before its row: a control instant within
  // round-off of the row sees the logged value.
  EXPECT_NEAR(r->points[1].t_s, 0.02 - 1e-8, 1e-15);
  EXPECT_NEAR(r->points[3].t_s, 0.05 - 1e-8, 1e-15);
  // s: 0.5 m/s from 0.02 s to 0.05 s = 0.015 m; heading: 0.2 rad/s from 0.04 s on (both
  // intervals shifted alike, so exact but for rounding).
  const State at = r->at(0.06);
  EXPECT_NEAR(at[kS], 0.015, 1e-15);
  EXPECT_NEAR(at[kHeading], 0.2 * (0.02 + 1e-8), 1e-15);
  EXPECT_EQ(at[kV], 0.0);
  EXPECT_EQ(at[kHeadingRate], 0.2);
  // A log without reference columns: the controller's own reference.
  EXPECT_FALSE(reference_from_log(parse_identification_log(log_text("x", {"0", "0", "0"}), "n.csv")));
}

// s_ref that is v_ref's integral (to the log's printed digits) adds no point; a step beyond
// kReferenceStepTolerance does. Without s_ref the reference starts at the log's first s.
TEST(LogReference, PositionColumnsStepOnlyWhereTheyLeaveTheIntegral) {
  const IdentificationLog follows = parse_identification_log(
      log_text("s_ref,v_ref", {"1,0.5", "1.005,0.5", "1.01,0.5", "1.0150000001,0.5"}), "s.csv");
  const std::optional<Reference> r = reference_from_log(follows);
  ASSERT_EQ(r->points.size(), 1u);
  EXPECT_EQ(r->points[0].s_m, 1.0);
  const IdentificationLog steps = parse_identification_log(
      log_text("s_ref,v_ref", {"1,0.5", "1.005,0.5", "1.2,0.5", "1.205,0.5"}), "s.csv");
  const std::optional<Reference> q = reference_from_log(steps);
  ASSERT_EQ(q->points.size(), 2u);
  EXPECT_EQ(q->points[1].s_m, 1.2);
  EXPECT_NEAR(q->at(0.03)[kS], 1.205 + 0.5e-8, 1e-15);
  const IdentificationLog started = parse_identification_log(
      "t,V_R,V_L,s,v,pitch,pitch_rate,heading,heading_rate,v_ref\n"
      "0,0,0,2.5,0,0,0,0.3,0,0.1\n0.01,0,0,2.5,0,0,0,0.3,0,0.1\n0.02,0,0,2.5,0,0,0,0.3,0,0.1\n",
      "started.csv");
  const State first = reference_from_log(started)->at(0.0);
  EXPECT_EQ(first[kS], 2.5);
  EXPECT_EQ(first[kHeading], 0.3);
}

TEST(LogReference, MisnamedReferenceColumnsAndTooManyChangesAreRefused) {
  const auto refused = [](const std::string& text, const std::string& expected) {
    try {
      reference_from_log(parse_identification_log(text, "bad.csv"));
      ADD_FAILURE() << "accepted; expected " << expected;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
    }
  };
  refused(log_text("V_Ref", {"0", "0", "0"}), "did you mean v_ref (m/s)?");
  refused(log_text("heading_rate_ref [deg/s]", {"0", "0", "0"}),
          "heading_rate_ref: deg/s: wrong unit: the log's heading_rate_ref is in rad/s");
  std::vector<std::string> alternating;
  for (size_t k = 0; k <= kMaxReferencePoints + 1; ++k) alternating.push_back(k % 2 ? "0.1" : "0");
  refused(log_text("v_ref", alternating, 0.001), "bad.csv: reference columns: 10002 changes");
}

/// The closed-loop run a logged reference drives: LQR at 200 Hz tracking a drive, a turn and
/// a stop, stepping at sample instants (so the log's held rates are the reference exactly).
class LoggedReference : public testing::ScratchDirTest {
 protected:
  static Reference drive() {
    Reference r;
    r.points = {{0.0}, {1.0, std::nullopt, 0.4}, {2.0, std::nullopt, 0.4, std::nullopt, 0.5},
                {3.0, std::nullopt, 0.0}};
    return r;
  }
  void SetUp() override {
    ScratchDirTest::SetUp();
    run_.model = "exact";
    run_.controller.type = "lqr";
    run_.controller.design_robot = run_.robot;
    run_.controller.options.sample_period_s = 0.005;
    RunSpecification logged = run_;
    logged.scenario.scenario.duration_s = 4.0;
    logged.scenario.scenario.output_period_s = 0.005;
    logged.scenario.scenario.initial_state[kPitch] = 0.05;
    logged.scenario.reference = drive();  // replaces the controller's, as in an experiment file
    const PipelineRun done = run_pipeline(logged);
    ASSERT_EQ(done.run.trajectory.status, RunStatus::ok) << done.run.trajectory.reason;
    write_trajectory_csv(done.run.trajectory, path("plain.csv").string());
    // The same log with the commanded rates as columns, from the reference's definition.
    std::istringstream plain(testing::slurp(path("plain.csv")));
    std::string line, with = "";
    std::getline(plain, line);
    with += line + ",v_ref,heading_rate_ref\n";
    while (std::getline(plain, line)) {
      const double t = std::stod(line.substr(0, line.find(',')));
      const double v = t >= 1.0 && t < 3.0 ? 0.4 : 0.0, w = t >= 2.0 && t < 3.0 ? 0.5 : 0.0;
      with += line + "," + std::to_string(v) + "," + std::to_string(w) + "\n";
    }
    write("with_reference.csv", with);
  }
  RunSpecification run_;
};

// With the reference columns the comparison replays the drive and reproduces the log (NRMSE
// at the log's 12 printed digits, as an unexcited log is reproduced: < 1e-5); without them
// the model balances in place while the log drives, and v's NRMSE is of order 1. The CLI
// prints the library's numbers and names the columns it followed.
TEST_F(LoggedReference, CompareFollowsTheLoggedReference) {
  const Comparison with = compare_with_log(read_identification_log(path("with_reference.csv").string()), run_);
  const Comparison without = compare_with_log(read_identification_log(path("plain.csv").string()), run_);
  EXPECT_EQ(with.reference_columns, (std::vector<std::string>{"v_ref", "heading_rate_ref"}));
  EXPECT_TRUE(without.reference_columns.empty());
  for (int i : {kS, kV, kPitch, kHeading, kHeadingRate}) EXPECT_LT(with.nrmse[static_cast<size_t>(i)], 1e-5) << i;
  EXPECT_GT(without.nrmse[kV], 0.5);
  EXPECT_GT(without.nrmse[kHeading], 0.5);
  const testing::RunResult cli = testing::run_cli(
      {"compare", path("with_reference.csv").string(), "--model", "exact", "--controller", "lqr",
       "--control-dt", "0.005", "--json"},
      dir_);
  ASSERT_EQ(cli.exit_code, 0) << testing::describe(cli);
  const nlohmann::json out = nlohmann::json::parse(cli.out);
  EXPECT_EQ(out["reference"], nlohmann::json({"v_ref", "heading_rate_ref"}));
  EXPECT_EQ(out["nrmse"]["v"].get<double>(), with.nrmse[kV]);
}

}  // namespace
}  // namespace twip
