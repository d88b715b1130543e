// Loop analysis (twip/analysis/loop_analysis.hpp) against closed forms and against simulation.
#include <cmath>
#include <iostream>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "test_support.hpp"
#include "twip/analysis/loop_analysis.hpp"
#include "twip/controllers/state_feedback.hpp"
#include "twip/design/control_design.hpp"
#include "twip/models/models.hpp"
#include "twip/sim/simulate.hpp"

namespace twip {
namespace {

using testing::default_lqr_gain;

constexpr double kPi = 3.14159265358979323846;

/// x1' = x2, x2' = -a x2 + u with u = -[k 0] x: L(s) = k / (s (s + a)).
Loop integrator_lag_loop(double k, double a) {
  Loop loop;
  loop.A = (Eigen::Matrix2d() << 0, 1, 0, -a).finished();
  loop.B = Eigen::Vector2d(0, 1);
  loop.controller = state_feedback_compensator((Eigen::RowVector2d() << k, 0).finished());
  return loop;
}

/// Companion form of 1/(s + 1)^3 with u = -[k 0 0] x: L(s) = k / (s + 1)^3.
Loop triple_lag_loop(double k) {
  Loop loop;
  loop.A = (Eigen::Matrix3d() << 0, 1, 0, 0, 0, 1, -1, -3, -3).finished();
  loop.B = Eigen::Vector3d(0, 0, 1);
  loop.controller = state_feedback_compensator((Eigen::RowVector3d() << k, 0, 0).finished());
  return loop;
}

LinearModel reduced_linearization() {
  return make_plant("reduced", paper_robot_params())->linearize();
}

// The margins are refined to relative 1e-13 in w; a smooth loop then gives them to ~1e-9.
// 1e-8 relative leaves room for the log/exp round-off of the bisection.
constexpr double kTight = 1e-8;

TEST(LoopAnalysis, IntegratorPlusLagHasTheClosedFormPhaseMarginAndNoGainMargin) {
  for (const auto& [k, a] : {std::pair{1.0, 1.0}, {10.0, 2.0}, {400.0, 5.0}}) {
    const LoopMargins m = loop_margins(integrator_lag_loop(k, a));
    ASSERT_TRUE(m.stable);
    // |L(j w_c)| = 1: w_c^2 (w_c^2 + a^2) = k^2; phase -90 deg - atan(w_c / a).
    const double wc = std::sqrt((-a * a + std::sqrt(std::pow(a, 4) + 4 * k * k)) / 2);
    const double pm = std::atan(a / wc);
    const ScalarMargins& l = m.per_input[0];
    EXPECT_NEAR(l.crossover_radps, wc, kTight * wc);
    EXPECT_NEAR(l.phase_margin_rad, pm, kTight * pm);
    EXPECT_NEAR(l.delay_margin_s, pm / wc, kTight * pm / wc);
    EXPECT_TRUE(std::isinf(l.gain_margin_upper));  // the phase never reaches -180 deg
    EXPECT_EQ(l.gain_margin_lower, 0.0);
    // One input: the MIMO numbers are the loop's own.
    EXPECT_NEAR(m.common_delay_margin_s, l.delay_margin_s, kTight * l.delay_margin_s);
  }
}

TEST(LoopAnalysis, TripleLagHasGainMarginEightOverK) {
  for (double k : {0.5, 2.0, 7.0}) {
    const ScalarMargins l = loop_margins(triple_lag_loop(k)).per_input[0];
    // Phase -180 deg at w = sqrt(3), where |L| = k / 8.
    EXPECT_NEAR(l.gain_margin_upper, 8.0 / k, kTight * 8.0 / k);
    EXPECT_EQ(l.gain_margin_lower, 0.0);
  }
  EXPECT_FALSE(loop_margins(triple_lag_loop(8.5)).stable);  // beyond the gain margin
}

TEST(LoopAnalysis, DiskMarginOfIntegratorPlusLagIsTheClosedForm) {
  // |S - 1/2|^2 = (1 + 4 k u / ((k - u)^2 + a^2 u)) / 4, u = w^2, largest at u = k:
  // alpha = 2 / sqrt(1 + 4 k / a^2).
  for (const auto& [k, a] : {std::pair{1.0, 1.0}, {10.0, 2.0}}) {
    const ScalarMargins l = loop_margins(integrator_lag_loop(k, a)).per_input[0];
    const double alpha = 2.0 / std::sqrt(1.0 + 4.0 * k / (a * a));
    EXPECT_NEAR(l.disk_margin, alpha, kTight * alpha);
    // The disk's gain and phase margins are guaranteed ones: never above the exact margins.
    EXPECT_LE(disk_phase_margin_rad(l.disk_margin), l.phase_margin_rad);
  }
  // L = k / s: |S - 1/2| = 1/2 at every w, alpha = 2, the largest a disk can be.
  Loop integrator;
  integrator.A = Eigen::MatrixXd::Zero(1, 1);
  integrator.B = Eigen::MatrixXd::Ones(1, 1);
  integrator.controller = state_feedback_compensator(Eigen::MatrixXd::Constant(1, 1, 3.0));
  EXPECT_NEAR(loop_margins(integrator).disk_margin, 2.0, 1e-12);
  EXPECT_NEAR(disk_phase_margin_rad(2.0), kPi / 2, 1e-15);
  EXPECT_TRUE(std::isinf(disk_gain_margin(2.0)));
}

TEST(LoopAnalysis, TwoDecoupledLoopsGiveTheSmallerDiskMarginAndMuIgnoresInputScaling) {
  // Plant: two independent integrator-plus-lag channels, K = diag rows.
  const auto two_channel = [](double k1, double k2, double scale) {
    Loop loop;
    loop.A = Eigen::MatrixXd::Zero(4, 4);
    loop.A.topLeftCorner(2, 2) << 0, 1, 0, -1;
    loop.A.bottomRightCorner(2, 2) << 0, 1, 0, -2;
    loop.B = Eigen::MatrixXd::Zero(4, 2);
    loop.B(1, 0) = 1, loop.B(3, 1) = 1;
    Eigen::MatrixXd K = Eigen::MatrixXd::Zero(2, 4);
    K(0, 0) = k1, K(1, 2) = k2;
    K(0, 2) = 0.3, K(1, 0) = 0.2;  // couples the channels
    // Input scaling u = S u': B' = B S, K' = S^-1 K leaves the loop's physics unchanged but
    // scales L's off-diagonal entries; mu over diagonal perturbations does not see it.
    const Eigen::Matrix2d S = Eigen::Vector2d(scale, 1.0).asDiagonal();
    loop.B = loop.B * S;
    loop.controller = state_feedback_compensator(S.inverse() * K);
    return loop;
  };
  const LoopMargins base = loop_margins(two_channel(1.0, 10.0, 1.0));
  const LoopMargins scaled = loop_margins(two_channel(1.0, 10.0, 50.0));
  ASSERT_TRUE(base.stable);
  EXPECT_NEAR(scaled.disk_margin, base.disk_margin, 1e-8 * base.disk_margin);
  EXPECT_LE(base.unstructured_disk_margin, base.disk_margin * (1 + 1e-12));
  EXPECT_LT(scaled.unstructured_disk_margin, base.unstructured_disk_margin);
  // Decoupled (no cross gains): mu of a diagonal matrix is its largest entry, so the MIMO disk
  // margin is the smaller loop-at-a-time one, each the closed form 2 / sqrt(1 + 4 k / a^2).
  Loop diagonal = two_channel(1.0, 10.0, 1.0);
  diagonal.controller.D(0, 2) = 0, diagonal.controller.D(1, 0) = 0;
  const double alpha1 = 2.0 / std::sqrt(1.0 + 4.0), alpha2 = 2.0 / std::sqrt(1.0 + 40.0 / 4.0);
  EXPECT_NEAR(loop_margins(diagonal).disk_margin, std::min(alpha1, alpha2), kTight);
}

TEST(LoopAnalysis, PureDelayMarginIsWhereTheExactlySampledLoopWithThatDelayTurnsUnstable) {
  // The continuous delay margin PM / w_c against the eigenvalues of the exact ZOH
  // discretization with a measurement delay: a fast hold (T = 1e-3 s, w_c T ~ 0.02) adds a
  // lag of ~T/2, so the critical delay is PM / w_c - T/2 up to O((w_c T)^2 T).
  const Loop continuous = integrator_lag_loop(400.0, 5.0);
  const double margin = loop_margins(continuous).per_input[0].delay_margin_s;
  Loop sampled = continuous;
  sampled.period_s = 1e-3;
  const double critical = critical_measurement_delay_s(sampled, 1.0);
  EXPECT_NEAR(critical, margin - sampled.period_s / 2, 0.05 * sampled.period_s);
}

TEST(LoopAnalysis, PismcInsideItsBoundaryLayerAddsTheReachingPoles) {
  // On its design model, sigma' = C B (u + K e) = -(eta^2 / phi) sigma inside the layer, so
  // the closed loop's poles are eig(A - B K) and -eta^2/phi twice.
  const LinearModel lin = reduced_linearization();
  PismcDesign d{lin.A, lin.B, default_lqr_gain(lin), paper_sliding_surface(), 10.0, 2.0};
  Loop loop{lin.A, lin.B, pismc_compensator(d, 0.0)};
  Eigen::VectorXd got = closed_loop_matrix(loop).eigenvalues().real();
  Eigen::VectorXd want(8);
  want << Eigen::MatrixXd(lin.A - lin.B * d.K).eigenvalues().real(), -50.0, -50.0;
  std::sort(got.data(), got.data() + 8);
  std::sort(want.data(), want.data() + 8);
  // Eigenvalues of a non-normal 8x8 matrix: 1e-6 relative to the fastest.
  for (int i = 0; i < 8; ++i) EXPECT_NEAR(got[i], want[i], 1e-6 * std::abs(want[0])) << i;
  // phi = 0: the equivalent control, the margins of K itself.
  d.boundary_layer = 0.0;
  EXPECT_EQ(pismc_compensator(d, 0.001).D, Eigen::MatrixXd(d.K));
}

TEST(LoopAnalysis, SampledLoopWithoutDelayIsTheDesignLayersZohLoop) {
  const LinearModel lin = reduced_linearization();
  const GainMatrix K = default_lqr_gain(lin);
  for (double T : {0.001, 0.01}) {
    const Loop loop{lin.A, lin.B, state_feedback_compensator(K), T, 0.0};
    EXPECT_NEAR(closed_loop_rate(loop), closed_loop_rate(lin.A, lin.B, K, T), 1e-9) << T;
  }
}

/// The nonlinear reduced model under LQR sampled with period T, its measurement delayed by d,
/// from a small tilt and turn: true when the motion has died down (the last second's peak
/// |pitch| and |heading_rate| below a tenth of the initial 0.01), false when it grew or fell.
bool recovers_in_simulation(double period_s, double delay_s) {
  auto plant = make_plant("reduced", paper_robot_params());
  ControllerOptions options;
  options.sample_period_s = period_s;
  const StateFeedback lqr("lqr", default_lqr_gain(plant->linearize()), options);
  Scenario scenario;
  scenario.initial_state[kPitch] = 0.01;
  scenario.initial_state[kHeadingRate] = 0.01;
  scenario.duration_s = 20.0;
  scenario.measurement.delay_s = delay_s;
  const Trajectory t = simulate(*plant, lqr, scenario);
  if (t.status != RunStatus::ok) return false;
  double last = 0.0;
  for (const Observation& o : t.samples)
    if (o.t_s > scenario.duration_s - 1.0)
      last = std::max({last, std::abs(o.y[kPitch]), std::abs(o.y[kHeadingRate])});
  return last < 1e-3;
}

TEST(LoopAnalysis, PredictedDelayMarginOfTheSampledLoopIsWhereTheSimulatedRobotStopsRecovering) {
  const double T = 0.01;
  const LinearModel lin = reduced_linearization();
  const Loop loop{lin.A, lin.B, state_feedback_compensator(default_lqr_gain(lin)), T, 0.0};
  const LoopMargins m = loop_margins(loop);
  ASSERT_TRUE(m.stable);
  const double critical = critical_measurement_delay_s(loop, 1.0);
  // Bisection over the measurement delay on the nonlinear model to a bracket of T/8.
  double low = 0.0, high = 4.0 * m.common_delay_margin_s;
  ASSERT_TRUE(recovers_in_simulation(T, low));
  ASSERT_FALSE(recovers_in_simulation(T, high));
  while (high - low > T / 8) {
    const double mid = (low + high) / 2;
    (recovers_in_simulation(T, mid) ? low : high) = mid;
  }
  const double simulated = (low + high) / 2;
  std::cout << "[ measured ] sampled LQR at " << T << " s on reduced: predicted delay margin "
            << m.common_delay_margin_s << " s, exact critical delay " << critical
            << " s, simulated " << simulated << " s\n";
  // The phase-based margin treats a fractional extra delay as e^{-j w d}, exact only for
  // whole periods: within one period (the brief's bound). The eigenvalue one is exact for the
  // linearization; the simulation's bracket (T/8) and its 20 s decay test bound the rest.
  EXPECT_NEAR(m.common_delay_margin_s, simulated, T);
  EXPECT_NEAR(critical, simulated, T / 4);
}

TEST(LoopAnalysis, ContinuousLqrHasKalmansGuaranteedMargins) {
  // R = rho I: (I + L)^H (I + L) >= I at every w (the return-difference inequality), so
  // sigma_max(S) <= 1, each input tolerates gain factors in (1/2, inf) and 60 deg of phase.
  const LinearModel lin = reduced_linearization();
  const LoopMargins m = loop_margins({lin.A, lin.B, state_feedback_compensator(default_lqr_gain(lin))});
  ASSERT_TRUE(m.stable);
  EXPECT_LE(m.sensitivity_peak, 1.0 + 1e-9);  // the peak is |S| -> 1 as w -> inf
  for (const ScalarMargins& l : m.per_input) {
    EXPECT_LT(l.gain_margin_lower, 0.5);
    EXPECT_TRUE(std::isinf(l.gain_margin_upper));
    EXPECT_GE(l.phase_margin_rad, kPi / 3);
  }
}

class MarginsCli : public testing::ScratchDirTest {};

TEST_F(MarginsCli, PrintsTheSampledLoopsMarginsAndRefusesADelayWithoutSampling) {
  const auto r = testing::run_cli({"margins", "--model", "reduced", "--controller", "lqr",
                                   "--control-dt", "0.01", "--json", "--bode", "bode.csv"},
                                  dir_);
  ASSERT_EQ(r.exit_code, 0) << testing::describe(r);
  const nlohmann::json j = nlohmann::json::parse(r.out);
  // The same loop as the simulated delay bisection above: its exact critical delay.
  const LinearModel lin = reduced_linearization();
  const Loop loop{lin.A, lin.B, state_feedback_compensator(default_lqr_gain(lin)), 0.01, 0.0};
  EXPECT_NEAR(j["sampled"]["critical_measurement_delay_s"].get<double>(),
              critical_measurement_delay_s(loop, 1.0), 1e-9);
  EXPECT_TRUE(j["continuous"]["per_input"]["V_R"]["gain_margin_upper"].is_null());  // infinite
  EXPECT_NE(testing::slurp_existing(dir_ / "bode.csv").find("sampled,"), std::string::npos);
  const auto bad = testing::run_cli(
      {"margins", "--model", "reduced", "--controller", "lqr", "--delay", "0.01"}, dir_);
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--delay: 0.01: a measurement delay needs a sampled controller"),
            std::string::npos)
      << bad.err;
}

TEST(LoopAnalysis, RefusesInconsistentLoops) {
  Loop loop = integrator_lag_loop(1.0, 1.0);
  loop.delay_s = 0.01;  // a delay without sampling
  EXPECT_THROW(loop_margins(loop), std::invalid_argument);
  loop = integrator_lag_loop(1.0, 1.0);
  loop.controller.D = Eigen::MatrixXd::Ones(1, 3);
  EXPECT_THROW(loop_margins(loop), std::invalid_argument);
}

TEST(LoopAnalysis, SkewedDisksShowLqrsHalfToInfinityGuaranteeTheSymmetricDiskHides) {
  const LinearModel lin = reduced_linearization();
  const GainMatrix K = default_lqr_gain(lin);
  const LoopMargins m = loop_margins({lin.A, lin.B, state_feedback_compensator(K)});
  ASSERT_TRUE(m.stable);
  EXPECT_EQ(m.skewed_disk_margin[1], m.disk_margin);
  // sigma = +1 is 1/max mu(S) >= 1/max sigma_max(S) >= 1 (Kalman's inequality); the grid's
  // peak is refined to ~1e-9, so 1e-9 below 1 is still the guarantee.
  EXPECT_GE(m.skewed_disk_margin[2], 1.0 - 1e-9);
  const DiskGuarantee up = disk_guarantee(m.skewed_disk_margin[2], 1.0);
  EXPECT_LE(up.gain_lower, 0.5 + 1e-9);
  EXPECT_GT(up.gain_upper, 1e6);
  // The symmetric disk's gain range is narrow (0.41-2.47) ...
  const DiskGuarantee symmetric = disk_guarantee(m.disk_margin, 0.0);
  EXPECT_NEAR(symmetric.gain_upper, 2.47, 0.01);
  EXPECT_NEAR(symmetric.gain_lower, 1.0 / symmetric.gain_upper, 1e-12);
  // ... but the loop is not lost just outside it: simultaneous motor gains (1000, 1000) and
  // (0.55, 1000) keep eig(A - B diag(k1, k2) K) in the left half plane (inside the +1 disk).
  for (const auto& [k1, k2] : {std::pair{1000.0, 1000.0}, {0.55, 1000.0}, {3.0, 0.6}}) {
    const Eigen::Matrix2d G = Eigen::Vector2d(k1, k2).asDiagonal();
    EXPECT_LT(Eigen::MatrixXd(lin.A - lin.B * G * K).eigenvalues().real().maxCoeff(), 0.0) << k1 << " " << k2;
  }
}

TEST(LoopAnalysis, DiskGuaranteesHaveTheirClosedForms) {
  for (double a : {0.3, 0.8, 1.5}) {
    const DiskGuarantee s0 = disk_guarantee(a, 0.0), sp = disk_guarantee(a, 1.0), sm = disk_guarantee(a, -1.0);
    // Closed forms of D(alpha, sigma) on the real axis (d = -1, +1) and the unit circle.
    EXPECT_NEAR(s0.gain_upper, disk_gain_margin(a), 1e-14);
    EXPECT_NEAR(s0.phase_rad, disk_phase_margin_rad(a), 1e-14);
    EXPECT_NEAR(sp.gain_lower, 1.0 / (1.0 + a), 1e-14);
    if (a < 1.0) EXPECT_NEAR(sp.gain_upper, 1.0 / (1.0 - a), 1e-12);
    else EXPECT_TRUE(std::isinf(sp.gain_upper));
    EXPECT_NEAR(sm.gain_lower, std::max(0.0, 1.0 - a), 1e-14);
    EXPECT_NEAR(sm.gain_upper, 1.0 + a, 1e-14);
    // The phase on the boundary: e^{j phi} with |2 (f - 1) / (a ((1 - s) + (1 + s) f))| = 1.
    for (const auto& [sigma, g] : {std::pair{1.0, sp}, {-1.0, sm}, {0.0, s0}}) {
      const std::complex<double> f = std::polar(1.0, g.phase_rad);
      if (g.phase_rad < kPi - 1e-9)
        EXPECT_NEAR(std::abs(2.0 * (f - 1.0) / (a * ((1.0 - sigma) + (1.0 + sigma) * f))), 1.0, 1e-12);
    }
  }
}

TEST_F(MarginsCli, AnUnstableLoopHasAVerdictAndNoMargins) {
  // The 100 Hz LQR loops' critical measurement delay is ~18 ms: 50 ms is beyond it.
  const auto r = testing::run_cli({"margins", "--model", "reduced", "--controller", "lqr",
                                   "--control-dt", "0.01", "--delay", "0.05", "--json"},
                                  dir_);
  ASSERT_EQ(r.exit_code, 0) << testing::describe(r);
  const nlohmann::json s = nlohmann::json::parse(r.out)["sampled"];
  EXPECT_EQ(s["verdict"], "unstable");
  EXPECT_FALSE(s["stable"].get<bool>());
  EXPECT_TRUE(s["per_input"].is_null());
  EXPECT_TRUE(s["mimo"].is_null());
  EXPECT_TRUE(s["critical_measurement_delay_s"].is_null());  // not the given delay echoed
  const auto far = testing::run_cli({"margins", "--model", "reduced", "--controller", "lqr",
                                     "--control-dt", "0.01", "--delay", "1.5"}, dir_);
  EXPECT_EQ(far.exit_code, 2);
  EXPECT_NE(far.err.find("--delay: 1.5: must be at most 100 --control-dt"), std::string::npos) << far.err;
}

TEST_F(MarginsCli, AboutDesignsAndAnalysesAtTheTrim) {
  // The slope trim of MarginsAtTrim: the gain designed there has MIMO disk margin 0.845
  // (0.846 at rest), the trim pitch 0.0925 rad.
  const auto r = testing::run_cli({"margins", "--model", "reduced", "--controller", "lqr",
                                   "--about", "slope=0.05235987755982988", "--json"},
                                  dir_);
  ASSERT_EQ(r.exit_code, 0) << testing::describe(r);
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["trim"]["pitch"].get<double>(), 0.0925, 5e-5);
  EXPECT_NEAR(j["continuous"]["mimo"]["disk_margin"].get<double>(), 0.845, 5e-4);
  const auto bad = testing::run_cli({"margins", "--model", "reduced", "--controller", "lqr",
                                     "--about", "speed=1"}, dir_);
  EXPECT_EQ(bad.exit_code, 2) << testing::describe(bad);
  EXPECT_NE(bad.err.find("--about"), std::string::npos) << bad.err;
}

}  // namespace
}  // namespace twip
