// `twip trim`, `twip linearize --about` and `twip design` as black boxes (TWIP_CLI), and the
// sampled loop's exact discretization against closed forms.
#include <cmath>
#include <algorithm>
#include <complex>

#include <Eigen/Dense>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "test_support.hpp"
#include "twip/design/control_design.hpp"
#include "twip/design/sampled_loop.hpp"
#include "twip/models/robot_params.hpp"

namespace twip {
namespace {

using testing::describe;
using testing::RunResult;

RunResult twip_cli(const std::vector<std::string>& args) {
  return testing::run_cli(args, std::filesystem::temp_directory_path());
}

nlohmann::json json_of(const RunResult& r) {
  EXPECT_EQ(r.exit_code, 0) << describe(r);
  return r.exit_code == 0 ? nlohmann::json::parse(r.out) : nlohmann::json{};
}

void expect_refused(const std::vector<std::string>& args, const std::vector<std::string>& fragments) {
  const RunResult r = twip_cli(args);
  EXPECT_EQ(r.exit_code, 2) << describe(r);
  EXPECT_TRUE(r.out.empty()) << r.out;
  for (const std::string& f : fragments)
    EXPECT_NE(r.err.find(f), std::string::npos) << "lacks " << f << ": " << r.err;
}

TEST(TrimCommand, NamesEveryStateAndInputAndMeetsTheClosedForm) {
  const RobotParams p;
  const nlohmann::json t = json_of(twip_cli({"trim", "--model", "reduced", "--v", "0.5", "--json"}));
  // Straight driving on flat ground: V = k_e v / r, upright (docs/models.md, Trim).
  const double volts = p.motor_back_emf_constant * 0.5 / p.wheel_radius;
  EXPECT_NEAR(t["input"]["V_R"].get<double>(), volts, 1e-10);
  EXPECT_NEAR(t["input"]["V_L"].get<double>(), volts, 1e-10);
  EXPECT_NEAR(t["state"]["pitch"].get<double>(), 0.0, 1e-10);
  EXPECT_EQ(t["state"]["v"].get<double>(), 0.5);
  for (const char* name : {"s", "pitch_rate", "heading", "heading_rate"})
    EXPECT_EQ(t["state"][name].get<double>(), 0.0) << name;
  EXPECT_LE(t["residual"].get<double>(), 1e-12);
}

TEST(TrimCommand, RefusesBadInputWithExitTwo) {
  expect_refused({"trim", "--model", "nosuch"}, {"--model", "nosuch"});
  expect_refused({"trim", "--model", "reduced", "--slope", "0.1", "--heading-rate", "1"},
                 {"no equilibrium of the reduced model", "turn on a slope"});
  expect_refused({"trim", "--model", "reduced", "--slope", "2"}, {"|slope| < pi/2"});
  expect_refused({"trim", "--model", "reduced", "--v", "fast"}, {"--v", "fast"});
}

TEST(LinearizeCommand, AboutATrimIsInDeviationCoordinatesWithTheTrim) {
  const nlohmann::json rest = json_of(twip_cli({"linearize", "--model", "reduced", "--json"}));
  EXPECT_FALSE(rest.contains("trim"));  // unchanged output without --about
  const nlohmann::json lin = json_of(
      twip_cli({"linearize", "--model", "reduced", "--about", "slope=0.0523599", "--json"}));
  ASSERT_TRUE(lin.contains("trim"));
  EXPECT_GT(lin["trim"]["state"]["pitch"].get<double>(), 0.0523599);  // leans uphill beyond alpha
  // On a slope the leaning chassis still has a pitch stiffness M_p g l cos(pitch - alpha)
  // (through the mass matrix); at rest it is M_p g l: the entry changes, slightly.
  const double at_rest = rest["A"][kPitchRate][kPitch].get<double>();
  const double on_slope = lin["A"][kPitchRate][kPitch].get<double>();
  EXPECT_NE(at_rest, on_slope);
  EXPECT_NEAR(on_slope, at_rest, 0.05 * at_rest);
  expect_refused({"linearize", "--model", "reduced", "--about", "speed=1"},
                 {"--about", "speed", "unknown key"});
}

TEST(DesignCommand, PrintsGainEigenvaluesRanksAndLyapunovVerdict) {
  const nlohmann::json pp = json_of(twip_cli({"design", "--model", "reduced", "--controller", "pp",
                                              "--balance-poles", "-1,-9,-50,-80",
                                              "--heading-poles", "-100,-150", "--json"}));
  // Pole placement: the closed-loop eigenvalues are the requested poles (SB01BD is backward
  // stable; the decoupled blocks are well conditioned, so 1e-6 relative).
  std::vector<double> poles;
  for (const auto& z : pp["closed_loop_eigenvalues"]) poles.push_back(z[0].get<double>());
  const std::vector<double> expected{-150, -100, -80, -50, -9, -1};
  ASSERT_EQ(poles.size(), 6u);
  for (size_t i = 0; i < 6; ++i) EXPECT_NEAR(poles[i], expected[i], 1e-6 * std::abs(expected[i]));
  EXPECT_EQ(pp["controllability_rank"].get<int>(), 6);
  EXPECT_EQ(pp["K"].size(), 2u);
  const nlohmann::json sm = json_of(twip_cli({"design", "--model", "paper", "--controller", "pismc", "--json"}));
  EXPECT_TRUE(sm["lyapunov"]["P_positive_definite"].get<bool>());
  ASSERT_TRUE(sm.contains("sampled"));  // pismc runs at 1 kHz by default
  EXPECT_TRUE(sm["sampled"]["stable"].get<bool>());
}

TEST(DesignCommand, LqrAtAnOperatingPointUsesThatLinearization) {
  const nlohmann::json rest = json_of(twip_cli({"design", "--model", "reduced", "--controller", "lqr",
                                                "--Q", "400,4,100,1,100,1", "--R", "0.01,0.01", "--json"}));
  const nlohmann::json turn = json_of(twip_cli({"design", "--model", "reduced", "--controller", "lqr",
                                                "--about", "v=0.5,slope=0.0523599", "--control-dt",
                                                "0.001", "--delay", "0.0025", "--json"}));
  ASSERT_TRUE(turn.contains("trim"));
  EXPECT_NE(rest["K"], turn["K"]);
  EXPECT_TRUE(turn["sampled"]["stable"].get<bool>());
  // 2.5 periods of delay: 6 states plus (2 + 1) held inputs of 2 each.
  EXPECT_EQ(turn["sampled"]["closed_loop_eigenvalues"].size(), 12u);
  expect_refused({"design", "--model", "reduced", "--controller", "pp", "--Q", "1,1,1,1,1,1"},
                 {"--Q", "applies to --controller lqr"});
  expect_refused({"design", "--model", "reduced", "--controller", "lqr", "--R", "1,0"},
                 {"--R", "must be > 0"});
  expect_refused({"design", "--model", "reduced"}, {"--controller", "required"});
  expect_refused({"design", "--model", "reduced", "--controller", "lqr", "--delay", "0.01"},
                 {"--delay", "needs a sampled controller (--control-dt > 0)"});
}

/// Whether every eigenvalue of `subset` (JSON [[re, im], ...]) is one of `all`'s, to `tol`.
void expect_contains(const nlohmann::json& all, const nlohmann::json& subset, double tol) {
  for (const auto& e : subset) {
    double nearest = 1e9;
    for (const auto& a : all)
      nearest = std::min(nearest, std::hypot(a[0].get<double>() - e[0].get<double>(),
                                             a[1].get<double>() - e[1].get<double>()));
    EXPECT_LT(nearest, tol) << e;
  }
}

TEST(DesignCommand, LqgPrintsItsKalmanFilterAndTheWholeLoopSeparates) {
  const nlohmann::json j = json_of(twip_cli({"design", "--model", "reduced", "--controller", "lqg", "--json"}));
  const nlohmann::json& k = j["kalman"];
  ASSERT_EQ(k["M"].size(), 6u);
  EXPECT_EQ(k["M"][0].size(), 5u);  // five reading rows
  EXPECT_EQ(k["estimator_eigenvalues"].size(), 6u);
  EXPECT_EQ(k["hyperperiod"], 1);
  // Separation: the whole loop (plant + sensors + filter + K, analysis code) has the sampled
  // LQR eigenvalues (design layer's sampled_closed_loop_eigenvalues) and the estimator's
  // (eig(Phi - L C) here); 1e-8: eigenvalues of a 19-state non-normal matrix.
  expect_contains(j["loop"]["sampled_eigenvalues"], j["sampled"]["closed_loop_eigenvalues"], 1e-8);
  expect_contains(j["loop"]["sampled_eigenvalues"], k["estimator_eigenvalues"], 1e-8);
  EXPECT_TRUE(j["loop"]["sampled_stable"].get<bool>());
  EXPECT_TRUE(j["loop"]["continuous_eigenvalues"].is_null());  // lqg runs sampled only
}

TEST(DesignCommand, LqiAndComplementaryPrintWhatTheyDesign) {
  const nlohmann::json lqi = json_of(twip_cli({"design", "--model", "reduced", "--controller", "lqi", "--json"}));
  ASSERT_EQ(lqi["integral_gain"].size(), 2u);
  // LQI's continuous loop has 7 eigenvalues, the augmented design's, all stable.
  ASSERT_EQ(lqi["loop"]["continuous_eigenvalues"].size(), 7u);
  for (const auto& e : lqi["loop"]["continuous_eigenvalues"]) EXPECT_LT(e[0].get<double>(), 0.0);
  const nlohmann::json c = json_of(twip_cli({"design", "--model", "reduced", "--controller",
                                             "complementary", "--control-dt", "0.005", "--json"}));
  // a = tau / (tau + T_a): the default 0.5 s crossover at 5 ms; b = T_e / (20 ms + T_e).
  EXPECT_NEAR(c["complementary"]["accel_weight_a"].get<double>(), 0.5 / 0.505, 1e-15);
  EXPECT_NEAR(c["complementary"]["velocity_weight_b"].get<double>(), 0.005 / 0.025, 1e-15);
  EXPECT_TRUE(c["loop"]["sampled_stable"].get<bool>());
}

TEST(Cli, EverySubcommandHasItsOwnHelp) {
  for (const std::string command : {"trim", "linearize", "design", "simulate", "run", "merge", "animate"}) {
    const RunResult r = twip_cli({command, "--help"});
    EXPECT_EQ(r.exit_code, 0) << command << describe(r);
    EXPECT_NE(r.out.find("twip " + command), std::string::npos) << r.out;
    EXPECT_EQ(r.out.find("twip run EXPERIMENT") != std::string::npos, command == "run") << command;
  }
}

std::vector<std::complex<double>> sorted_roots(const Eigen::VectorXcd& z) {
  std::vector<std::complex<double>> v(z.data(), z.data() + z.size());
  std::sort(v.begin(), v.end(), [](auto a, auto b) { return std::abs(a) < std::abs(b); });
  return v;
}

TEST(SampledLoop, DelayedIntegratorHasTheClosedFormCharacteristicPolynomial) {
  // x' = b u (an integrator), u_k = -k x(t_k - d). Phi = 1, Gamma(h) = b h.
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(1, 1), B(1, 1), K(1, 1);
  B << 2.0;
  K << 30.0;
  const double T = 0.01, bk = 2.0 * 30.0;
  // No delay: z = 1 - b k T.
  const auto none = sampled_closed_loop_eigenvalues(A, B, K, T, 0.0);
  ASSERT_EQ(none.size(), 1);
  EXPECT_NEAR(none[0].real(), 1 - bk * T, 1e-14);
  // Half a period, d = T/2 (n = 0, tau = T/2): z^2 - (1 - b k (T - tau)) z + b k tau = 0 with
  // z^2's extra root from the held input.
  const double tau = T / 2;
  const auto half = sorted_roots(sampled_closed_loop_eigenvalues(A, B, K, T, tau));
  const double p1 = -(1 - bk * (T - tau)), p0 = bk * tau;
  for (const auto& z : half) EXPECT_NEAR(std::abs(z * z + p1 * z + p0), 0.0, 1e-13) << z;
  // One whole period, d = T: z^2 - z + b k T = 0 (plus a zero root of the empty held part).
  for (const auto& z : sorted_roots(sampled_closed_loop_eigenvalues(A, B, K, T, T)))
    if (std::abs(z) > 1e-12) EXPECT_NEAR(std::abs(z * z - z + bk * T), 0.0, 1e-13) << z;
}

TEST(SampledLoop, NoDelayIsTheZeroOrderHoldLoop) {
  Eigen::MatrixXd A(2, 2), B(2, 1), K(1, 2);
  A << 0, 1, 20, -1;
  B << 0, 3;
  K << 40, 5;
  const Discretization d = discretize_zoh(A, B, 0.005);
  const auto expected = sorted_roots((d.Phi - d.Gamma * K).eigenvalues());
  const auto got = sorted_roots(sampled_closed_loop_eigenvalues(A, B, K, 0.005, 0.0));
  for (size_t i = 0; i < 2; ++i) EXPECT_NEAR(std::abs(got[i] - expected[i]), 0.0, 1e-14);
}

}  // namespace
}  // namespace twip
