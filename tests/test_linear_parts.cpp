// Controllers' linear parts (Controller::linear_part) against independent constructions: the
// LQG loop transfer from the documented filter equations (docs/estimation.md, lqg.hpp) in the
// z-domain, the separation principle, and each estimating controller's own update run step by
// step on the linear plant.
#include <algorithm>
#include <complex>
#include <vector>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "sensor_support.hpp"
#include "test_support.hpp"
#include "twip/analysis/margins_output.hpp"
#include "twip/analysis/pairing_margins.hpp"
#include "twip/controllers/lqi.hpp"
#include "twip/controllers/state_feedback.hpp"
#include "twip/controllers/trim_offset.hpp"
#include "twip/estimation/complementary.hpp"
#include "twip/estimation/lqg.hpp"
#include "twip/models/models.hpp"

namespace twip {
namespace {

using Complex = std::complex<double>;
constexpr double kT = 0.005;
/// Readings of 1e-5..1e-4 (rad/s, m/s^2, rad): small-signal, where the linearization holds.
/// (At readings of order 0.1 the complementary filter's atan2 and 1/cos terms, driven through
/// the open compensator for 70+ steps, reach 1.5 % of the command: a large-signal effect.)
constexpr double kReadingScale = 1e-3;

struct LqgSetup {
  LinearModel lin;
  std::unique_ptr<LqgController> controller;
};

/// The lqg kind's defaults by hand: Bryson LQR, the sensing tests' hardware, 5 ms.
LqgSetup lqg_on(const std::string& model, double integral_weight = 0.0) {
  LqgSetup s;
  s.lin = make_plant(model, paper_robot_params())->linearize();
  ControllerOptions options;
  options.sample_period_s = kT;
  const SensorSet sensors = testing::noisy_sensors(1);
  GainMatrix K = testing::default_lqr_gain(s.lin);
  std::optional<LqgIntegral> integral;
  if (integral_weight > 0.0) {
    const Eigen::Matrix<double, 6, 6> Q =
        (Eigen::Matrix<double, 6, 1>() << 400, 4, 100, 1, 100, 1).finished().asDiagonal();
    const LqiGain g = lqi_gain(s.lin, Q, integral_weight, Eigen::Matrix2d::Identity() / 144.0);
    K = g.K;
    integral = LqgIntegral{g.integral_gain, true};
  }
  LqgDesign d = design_lqg(s.lin, K, kT, sensors, {}, ProcessNoise{});
  d.integral = integral;
  s.controller = std::make_unique<LqgController>("lqg", d, sensors, options);
  return s;
}

/// L(z) from the documented equations, solved in the z-domain (no state-space realization):
/// x_f = x_p + M (m - C x_p - D z^-1 u), x_p = z^-1 (Phi x_f + Gamma u), u = -K x_f, so
/// [I - z^-1 ((I - M C)(Phi - Gamma K) + M D K)] x_f = M m, and the plant's readings
/// m = C (zI - Phi)^-1 Gamma u + z^-1 D u (taken at t_k under u_{k-1}).
Eigen::MatrixXcd documented_lqg_loop(const LqgDesign& d, double w) {
  const Complex z = std::exp(Complex(0, w * kT));
  const Eigen::MatrixXcd I6 = Eigen::MatrixXcd::Identity(6, 6);
  const Eigen::MatrixXcd M = d.filter.M.cast<Complex>(), C = d.sensors.C.cast<Complex>(),
                         D = d.sensors.D.cast<Complex>(), K = d.K.cast<Complex>(),
                         Phi = d.plant.Phi.cast<Complex>(), Gamma = d.plant.Gamma.cast<Complex>();
  const Eigen::MatrixXcd filter =
      (I6 - ((I6 - M * C) * (Phi - Gamma * K) + M * D * K) / z).partialPivLu().solve(M);
  const Eigen::MatrixXcd compensator = K * filter;
  const Eigen::MatrixXcd plant = C * (z * I6 - Phi).partialPivLu().solve(Gamma) + D / z;
  return compensator * plant;
}

TEST(LinearParts, LqgLoopTransferEqualsTheDocumentedFilterEquations) {
  const LqgSetup s = lqg_on("paper");
  const Loop loop = *controller_loop(*s.controller, s.lin, paper_robot_params(), kT, 0.0);
  for (double w : {0.01, 1.0, 45.5, 300.0, 600.0}) {
    const Eigen::MatrixXcd expected = documented_lqg_loop(s.controller->design(), w);
    // Two realizations of one rational matrix evaluated in double precision: agreement to
    // ~1e-12 of its size (the resolvents' condition numbers are below 1e3 on the circle).
    EXPECT_LT((loop_transfer(loop, w) - expected).norm(), 1e-9 * (1.0 + expected.norm())) << w;
  }
}

TEST(LinearParts, LqgClosedLoopHasTheSeparationPrincipleEigenvalues) {
  const LqgSetup s = lqg_on("reduced");
  const LqgDesign& d = s.controller->design();
  const Loop loop = *controller_loop(*s.controller, s.lin, paper_robot_params(), kT, 0.0);
  Eigen::VectorXcd got = closed_loop_matrix(loop).eigenvalues();
  const Eigen::MatrixXd L = d.plant.Phi * d.filter.M;
  std::vector<Complex> expected;
  for (const Eigen::MatrixXd& m :
       {Eigen::MatrixXd(d.plant.Phi - d.plant.Gamma * d.K), Eigen::MatrixXd(d.plant.Phi - L * d.sensors.C)}) {
    const Eigen::VectorXcd e = m.eigenvalues();
    expected.insert(expected.end(), e.data(), e.data() + e.size());
  }
  // Every separation eigenvalue appears in the closed loop (the rest are zeros of the
  // stored input and the reading chain). 1e-8: eigenvalues of a 19 x 19 non-normal matrix.
  for (const Complex& e : expected) {
    double nearest = 1e9;
    for (Eigen::Index i = 0; i < got.size(); ++i) nearest = std::min(nearest, std::abs(got[i] - e));
    EXPECT_LT(nearest, 1e-8) << e;
  }
  int zeros = 0;
  for (Eigen::Index i = 0; i < got.size(); ++i) zeros += std::abs(got[i]) < 1e-6;
  EXPECT_EQ(zeros, got.size() - 12);
}

/// The compensator driven by a sequence of readings gives the same commands as the
/// controller's own law_from_readings / update_from_readings (no saturation).
void expect_compensator_matches_the_controller(const Controller& c, int steps, double tolerance) {
  const LinearCompensator k = c.linear_part(kT)->compensator;
  Eigen::VectorXd z = Eigen::VectorXd::Zero(c.state_dim()), zc = Eigen::VectorXd::Zero(k.A.rows());
  for (int step = 0; step < steps; ++step) {
    const double t = step * kT;
    Readings r = Readings::Zero();
    Eigen::Matrix<double, 5, 1> m;
    m << 0.01 * std::sin(3 * t), 0.02 * std::cos(5 * t), 0.1 * std::sin(7 * t), 0.3 * t, 0.25 * t;
    m *= kReadingScale;
    for (int row = 0; row < 5; ++row) r[SensorLinearization::channels[row]] = m[row];
    r[kAccelZ] = 9.81;  // the operating point's reading (upright rest): no first-order term
    const Input u = c.law_from_readings(t, r, z);
    const Eigen::Vector2d uc = -(k.D * m + k.C * zc);
    EXPECT_LT((u - uc).norm(), tolerance * u.norm() + 1e-12) << c.name() << " step " << step;
    z = c.update_from_readings(t, r, z, u, kT);
    zc = k.A * zc + k.B * m;
  }
}

TEST(LinearParts, LqgCompensatorFollowsTheControllersOwnUpdateExactly) {
  // LQG is linear in its readings: the compensator and the controller differ by round-off
  // (1e-9 relative: 200 steps of 9-state products; 1e-12 V absolute near u = 0).
  expect_compensator_matches_the_controller(*lqg_on("reduced").controller, 200, 1e-9);
  expect_compensator_matches_the_controller(*lqg_on("reduced", 1000.0).controller, 200, 1e-9);
}

std::unique_ptr<ComplementaryController> complementary_on(const LinearModel& lin, bool integral) {
  ControllerOptions options;
  options.sample_period_s = kT;
  const SensorSet sensors = testing::noisy_sensors(1);
  std::shared_ptr<const Controller> law;
  if (integral) {
    const Eigen::Matrix<double, 6, 6> Q =
        (Eigen::Matrix<double, 6, 1>() << 400, 4, 100, 1, 100, 1).finished().asDiagonal();
    law = std::make_shared<Lqi>("lqi", lqi_gain(lin, Q, 1000.0, Eigen::Matrix2d::Identity() / 144.0),
                                true, options);
  } else {
    law = std::make_shared<StateFeedback>("lqr", testing::default_lqr_gain(lin), options);
  }
  return std::make_unique<ComplementaryController>(
      "complementary", design_complementary(lin, ComplementaryTuning{}, sensors, {}, kT), law,
      sensors, options);
}

TEST(LinearParts, ComplementaryCompensatorFollowsTheControllersOwnUpdate) {
  const LinearModel lin = make_plant("reduced", paper_robot_params())->linearize();
  // The controller's atan2(-(a_x - motion), a_z) and gyro_yaw / cos(pitch) are linearized in
  // the compensator: at kReadingScale their second- and third-order terms are below 1e-6 of
  // the command; 1e-3 relative leaves room for their growth through the compensator's own
  // dynamics over 200 steps, and is far below the 1e-2 a wrong linear term would leave.
  expect_compensator_matches_the_controller(*complementary_on(lin, false), 200, 1e-3);
  expect_compensator_matches_the_controller(*complementary_on(lin, true), 200, 1e-3);
}

TEST(LinearParts, LqiContinuousLoopIsKPlusTheIntegratorOnThePlant) {
  const LinearModel lin = make_plant("reduced", paper_robot_params())->linearize();
  const Eigen::Matrix<double, 6, 6> Q =
      (Eigen::Matrix<double, 6, 1>() << 400, 4, 100, 1, 100, 1).finished().asDiagonal();
  const LqiGain g = lqi_gain(lin, Q, 1000.0, Eigen::Matrix2d::Identity() / 144.0);
  const Lqi lqi("lqi", g, true, {});
  const Loop loop = *controller_loop(lqi, lin, paper_robot_params(), 0.0, 0.0);
  for (double w : {0.01, 1.0, 50.0}) {
    const Complex s(0, w);
    // u = -(K + k_i e_s^T / s) x: the integral of s's error, by hand.
    Eigen::MatrixXcd C = g.K.cast<Complex>();
    C.col(kS) += g.integral_gain.cast<Complex>() / s;
    const Eigen::MatrixXcd P =
        (s * Eigen::MatrixXcd::Identity(6, 6) - lin.A.cast<Complex>()).partialPivLu().solve(lin.B.cast<Complex>());
    const Eigen::MatrixXcd expected = C * P;
    // Same rational matrix, two evaluations: round-off of a 7-state resolvent.
    EXPECT_LT((loop_transfer(loop, w) - expected).norm(), 1e-10 * (1.0 + expected.norm())) << w;
  }
  // With the integrator the loop's poles are those of the augmented LQR design.
  Eigen::MatrixXd Aa = Eigen::MatrixXd::Zero(7, 7), Ba = Eigen::MatrixXd::Zero(7, 2), Ka(2, 7);
  Aa.topLeftCorner(6, 6) = lin.A, Aa(6, kS) = 1.0, Ba.topRows(6) = lin.B;
  Ka << g.K, g.integral_gain;
  EXPECT_NEAR(closed_loop_rate(loop), Eigen::MatrixXd(Aa - Ba * Ka).eigenvalues().real().maxCoeff(), 1e-9);
}

TEST(LinearParts, ATrimOffsetHasItsInnerControllersLinearPart) {
  const LinearModel lin = make_plant("reduced", paper_robot_params())->linearize();
  auto inner = complementary_on(lin, true);
  const LinearCompensator expected = inner->linear_part(kT)->compensator;
  const TrimOffset offset(std::move(inner), 0.05, Input(1.0, 2.0));
  const std::optional<LinearPart> part = offset.linear_part(kT);
  ASSERT_TRUE(part && part->sensors);
  EXPECT_EQ(part->compensator.A, expected.A);
  EXPECT_EQ(part->compensator.D, expected.D);
  EXPECT_FALSE(offset.linear_part(0.0));  // a sensor controller runs sampled only
}

TEST(LinearParts, SensorsAtDifferentRatesAreRefusedWithTheReason) {
  const LinearModel lin = make_plant("reduced", paper_robot_params())->linearize();
  SensorSet sensors = testing::noisy_sensors(1);
  sensors.encoder_period_s = 2 * kT;
  ControllerOptions options;
  options.sample_period_s = kT;
  const LqgController c("lqg", design_lqg(lin, testing::default_lqr_gain(lin), kT, sensors, {}, ProcessNoise{}),
                        sensors, options);
  try {
    c.linear_part(kT);
    FAIL() << "a periodic loop was analysed as time invariant";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("hyperperiod 2"), std::string::npos) << e.what();
  }
}

TEST(LinearParts, CliLqgMarginsAreThoseOfTheDocumentedLoop) {
  // twip margins on reduced at 5 ms with the lqg kind's defaults (Bryson LQR, the sensing
  // tests' hardware) against the margins of the z-domain loop built from the documented
  // equations, through the same scalar margin search.
  const testing::RunResult r = testing::run_cli(
      {"margins", "--model", "reduced", "--controller", "lqg", "--control-dt", "0.005", "--json"},
      std::filesystem::temp_directory_path());
  ASSERT_EQ(r.exit_code, 0) << testing::describe(r);
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["continuous"].is_null());  // lqg runs sampled only
  const LqgSetup s = lqg_on("reduced");
  const LqgDesign& d = s.controller->design();
  FrequencyGrid grid;
  grid.low_radps = 1e-4, grid.high_radps = 3.14159265358979323846 / kT, grid.real_at_high = true;
  const ScalarMargins m =
      scalar_margins([&d](double w) { return loop_at_input(documented_lqg_loop(d, w), 0); }, grid);
  const nlohmann::json& got = j["sampled"]["per_input"]["V_R"];
  // Both searches refine to ~1e-9 relative on the same grid; two realizations of the loop
  // differ by round-off, so 1e-7 relative.
  EXPECT_NEAR(got["gain_margin_lower"].get<double>(), m.gain_margin_lower, 1e-7 * m.gain_margin_lower);
  EXPECT_NEAR(got["gain_margin_upper"].get<double>(), m.gain_margin_upper, 1e-7 * m.gain_margin_upper);
  EXPECT_NEAR(got["phase_margin_deg"].get<double>(), m.phase_margin_rad * 57.29577951308232, 1e-6);
  EXPECT_NEAR(got["delay_margin_s"].get<double>(), m.delay_margin_s, 1e-7 * m.delay_margin_s);
  // The independent figures (issue 22), to their printed digits.
  EXPECT_NEAR(m.gain_margin_lower, 0.271, 0.0005);
  EXPECT_NEAR(m.gain_margin_upper, 10.33, 0.005);
  EXPECT_NEAR(m.phase_margin_rad * 57.29577951308232, 66.8, 0.05);
  EXPECT_NEAR(m.crossover_radps, 45.5, 0.05);
  EXPECT_NEAR(m.delay_margin_s, 0.0256, 0.00005);
  EXPECT_NEAR(j["sampled"]["mimo"]["disk_margin"].get<double>(), 0.783, 0.0005);
}

}  // namespace
}  // namespace twip
