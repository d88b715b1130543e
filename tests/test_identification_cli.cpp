// `twip identify` and `twip compare` (src/cli/identify_command.cpp, compare_command.cpp): the
// CLI gives the library's numbers, writes the fitted robot file, refuses bad logs with exit 2.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "identification_support.hpp"
#include "twip/identification/compare.hpp"
#include "twip/identification/identify.hpp"
#include "twip/io/robot_file.hpp"

namespace twip {
namespace {

class IdentificationCli : public testing::ScratchDirTest {
 protected:
  void SetUp() override {
    ScratchDirTest::SetUp();
    testing::write_closed_loop_log(testing::perturbed_robot(), 1.0, 0.005, 0.005, path("log.csv").string());
  }
};

TEST_F(IdentificationCli, IdentifyPrintsTheLibraryResultAndWritesTheFittedRobot) {
  const testing::RunResult cli = testing::run_cli(
      {"identify", "--model", "exact", "--log", path("log.csv").string(), "--fit",
       "chassis_mass,motor_torque_constant,motor_resistance", "--set", "com_height=0.078", "--set",
       "chassis_pitch_inertia=0.0039", "--set", "motor_back_emf_constant=0.0065", "--json", "-o",
       path("fitted.yaml").string()},
      dir_);
  ASSERT_EQ(cli.exit_code, 0) << testing::describe(cli);
  IdentificationProblem problem;
  problem.nominal = paper_robot_params();  // with the --set keys: the log's robot's
  problem.nominal.com_height = 0.078;
  problem.nominal.chassis_pitch_inertia = 0.0039;
  problem.nominal.motor_back_emf_constant = 0.0065;
  problem.fit_keys = {"chassis_mass", "motor_torque_constant", "motor_resistance"};
  const IdentificationResult lib = identify(problem, {read_identification_log(path("log.csv").string())});
  const nlohmann::json out = nlohmann::json::parse(cli.out);
  // One function, thread-count-independent residuals: the same doubles.
  for (size_t i = 0; i < 3; ++i)
    EXPECT_EQ(out["keys"][i]["estimate"].get<double>(), lib.estimate[static_cast<Eigen::Index>(i)]);
  EXPECT_FALSE(out["identifiable"].get<bool>());
  EXPECT_EQ(out["unidentifiable"][0]["combination"],
            "only motor_torque_constant/motor_resistance is determined, not each");
  const RobotParams fitted = load_robot_params(path("fitted.yaml").string());
  EXPECT_EQ(fitted.chassis_mass, lib.fitted.chassis_mass);  // the file round-trips the double
  EXPECT_EQ(fitted.motor_resistance, lib.fitted.motor_resistance);
}

TEST_F(IdentificationCli, BadLogsAndKeysExitTwoNamingThem) {
  write("bad.csv", "t,V_R,V_L,v,Pitch,pitch_rate,heading_rate\n0,0,0,0,0,0,0\n");
  const testing::RunResult bad_log = testing::run_cli(
      {"identify", "--model", "exact", "--log", path("bad.csv").string(), "--fit", "chassis_mass"}, dir_);
  EXPECT_EQ(bad_log.exit_code, 2);
  EXPECT_NE(bad_log.err.find("bad.csv: line 1: column: Pitch"), std::string::npos) << bad_log.err;
  const testing::RunResult bad_key = testing::run_cli(
      {"identify", "--model", "exact", "--log", path("log.csv").string(), "--fit", "chasis_mass"}, dir_);
  EXPECT_EQ(bad_key.exit_code, 2);
  EXPECT_NE(bad_key.err.find("--fit: chasis_mass: unknown key; did you mean chassis_mass?"), std::string::npos)
      << bad_key.err;
  const testing::RunResult compare_bad = testing::run_cli(
      {"compare", path("bad.csv").string(), "--model", "exact", "--controller", "lqr"}, dir_);
  EXPECT_EQ(compare_bad.exit_code, 2);
}

// The log is the true robot's LQR run (no voltage offset: the log format carries none):
// compare with the true robot and the same controller reproduces it (NRMSE at the integrator's 1e-8 level, 1e-5 leaves room for the log's 12
// digits and the linear interpolation between identical sample instants, which is exact);
// with the paper's robot the motion differs visibly.
TEST_F(IdentificationCli, CompareReproducesTheLogOnlyWithTheTrueRobot) {
  testing::write_closed_loop_log(testing::perturbed_robot(), 1.0, 0.005, 0.005,
                                 path("plain.csv").string(), Input::Zero());
  const IdentificationLog log = read_identification_log(path("plain.csv").string());
  RunSpecification run = testing::lqr_run(testing::perturbed_robot());
  const Comparison same = compare_with_log(log, run);
  ASSERT_EQ(same.channels.size(), 6u);
  for (double e : {same.nrmse[1], same.nrmse[2], same.nrmse[3]}) EXPECT_LT(e, 1e-5);
  run.robot = paper_robot_params();
  run.controller.design_robot = run.robot;
  EXPECT_GT(compare_with_log(log, run).nrmse[2], 1e-2);
  const testing::RunResult cli = testing::run_cli(
      {"compare", path("plain.csv").string(), "--model", "exact", "--controller", "lqr", "--control-dt",
       "0.005", "--json", "-o", path("side_by_side.csv").string(), "--plot", path("compare.png").string()},
      dir_);
  ASSERT_EQ(cli.exit_code, 0) << testing::describe(cli);
  const Comparison paper = compare_with_log(log, run);
  const nlohmann::json out = nlohmann::json::parse(cli.out);
  EXPECT_EQ(out["nrmse"]["pitch"].get<double>(), paper.nrmse[2]);
  EXPECT_NE(testing::slurp(path("side_by_side.csv")).find("t,s_measured,s_simulated,v_measured"),
            std::string::npos);
  // The figure: a PNG, and beside it its data, the same numbers as the comparison's.
  EXPECT_EQ(testing::slurp(path("compare.png")).substr(0, 8), "\x89PNG\r\n\x1a\n");
  const nlohmann::json figure = nlohmann::json::parse(testing::slurp(path("compare.png.json")));
  EXPECT_EQ(figure["nrmse"], out["nrmse"]);
  ASSERT_EQ(figure["comparison"]["channels"].size(), paper.channels.size());
  EXPECT_EQ(figure["comparison"]["simulated"][2].get<std::vector<double>>().back(),
            paper.simulated(paper.simulated.rows() - 1, 2));
}

}  // namespace
}  // namespace twip

namespace twip {
namespace {

// A log run with an excitation: replayed (the same keys and seed, so the same bits at the same
// control instants) the model reproduces it to the log's 10 printed digits and the integrator's
// tolerance, as an unexcited log is reproduced above (1e-5); without it, the simulated run
// lacks the measured run's 1.5 V PRBS and the pitch NRMSE is of order 1.
TEST_F(IdentificationCli, CompareReplaysTheLogsExcitation) {
  const std::string excitation = "prbs:amplitude=1.5,bit_period=0.02,seed=7,from=0.1";
  const testing::RunResult logged = testing::run_cli(
      {"simulate", "--model", "exact", "--controller", "lqr", "--control-dt", "0.005", "--sample-dt",
       "0.005", "--x0", "pitch=0.05", "--excitation", excitation, "--duration", "3", "-o",
       path("excited.csv").string()},
      dir_);
  ASSERT_EQ(logged.exit_code, 0) << testing::describe(logged);
  const std::vector<std::string> compare{"compare", path("excited.csv").string(), "--model", "exact",
                                         "--controller", "lqr", "--control-dt", "0.005", "--json"};
  std::vector<std::string> replayed = compare;
  replayed.insert(replayed.end(), {"--excitation", excitation});
  const testing::RunResult with = testing::run_cli(replayed, dir_), without = testing::run_cli(compare, dir_);
  ASSERT_EQ(with.exit_code, 0) << testing::describe(with);
  ASSERT_EQ(without.exit_code, 0) << testing::describe(without);
  const nlohmann::json a = nlohmann::json::parse(with.out), b = nlohmann::json::parse(without.out);
  for (const char* channel : {"v", "pitch", "pitch_rate"}) {
    EXPECT_LT(a["nrmse"][channel].get<double>(), 1e-5) << channel;
    EXPECT_GT(b["nrmse"][channel].get<double>(), 0.1) << channel;
  }
  // Refused as simulate refuses it: a bad key names --excitation.
  replayed.back() = "prbs:amplitude=-1";
  const testing::RunResult bad = testing::run_cli(replayed, dir_);
  EXPECT_EQ(bad.exit_code, 2) << testing::describe(bad);
  EXPECT_NE(bad.err.find("amplitude"), std::string::npos) << bad.err;
}

}  // namespace
}  // namespace twip
