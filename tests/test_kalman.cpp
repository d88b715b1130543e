// Steady-state discrete Kalman filter (discrete_kalman, SLICOT SB02OD) and LQG.
#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <vector>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "twip/controllers/lqi.hpp"
#include "twip/design/control_design.hpp"
#include "twip/estimation/lqg.hpp"
#include "twip/experiment/controller_spec.hpp"
#include "twip/models/reduced_models.hpp"
#include "twip/models/models.hpp"
#include "twip/sim/noise.hpp"
#include "twip/sim/simulate.hpp"
#include "integral_action_support.hpp"
#include "test_support.hpp"

namespace twip {
namespace {

/// The LQG of the reduced model at T = 5 ms: LQR with the lqr kind's Bryson weights, realistic
/// IMU noise and 1024-count encoders.
struct LinearLqg {
  LinearModel model = ReducedDynamics{RobotParams{}}.linearization();
  SensorSet sensors;
  LqgDesign design;
  double T = 0.005;
  LinearLqg() {
    sensors.gyro_noise_radps = 0.005;
    sensors.accel_noise_mps2 = 0.05;
    sensors.encoder_counts_per_rev = 1024;
    sensors.imu_height_m = 0.08;
    Eigen::VectorXd q(6), r(2);
    q << 400, 4, 100, 1, 100, 1;
    r << 1.0 / 144, 1.0 / 144;
    const GainMatrix K =
        lqr(model.A, model.B, q.asDiagonal().toDenseMatrix(), r.asDiagonal().toDenseMatrix()).K;
    design = design_lqg(model, K, T, sensors, EstimatorGeometry{}, ProcessNoise{});
  }
  Eigen::MatrixXd W() const {
    const ProcessNoise noise;
    return noise.input_V * noise.input_V * design.plant.Gamma * design.plant.Gamma.transpose() +
           Eigen::MatrixXd(noise.state.cwiseAbs2().asDiagonal());
  }
  Eigen::MatrixXd V() const { return reading_variances(sensors).asDiagonal(); }
  /// The readings vector whose filter channels are `rows` (the rest zero).
  static Readings readings(const Eigen::Matrix<double, 5, 1>& rows) {
    Readings m = Readings::Zero();
    for (int i = 0; i < 5; ++i) m[SensorLinearization::channels[i]] = rows[i];
    return m;
  }
};

/// The Riccati right-hand side Phi P Phi^T - Phi P C^T (C P C^T + V)^-1 C P Phi^T + W.
Eigen::MatrixXd riccati_step(const Eigen::MatrixXd& Phi, const Eigen::MatrixXd& C,
                             const Eigen::MatrixXd& W, const Eigen::MatrixXd& V,
                             const Eigen::MatrixXd& P) {
  const Eigen::MatrixXd S = C * P * C.transpose() + V;
  return Phi * P * Phi.transpose() -
         Phi * P * C.transpose() * S.ldlt().solve(C * P * Phi.transpose()) + W;
}

TEST(Kalman, SlicotsSolutionIsTheFixedPointOfTheFiltersOwnRecursion) {
  const LinearLqg lqg;
  const KalmanResult& f = lqg.design.filter;
  const Eigen::MatrixXd& Phi = lqg.design.plant.Phi;
  const Eigen::MatrixXd C = lqg.design.sensors.C;
  // Residual of the equation itself, relative to P: rounding of a few 6x6 products, 1e-12.
  const Eigen::MatrixXd residual = riccati_step(Phi, C, lqg.W(), lqg.V(), f.P) - f.P;
  EXPECT_LT(residual.norm() / f.P.norm(), 1e-10);
  // The covariance recursion from P0 = W converges to it (estimator poles |z| < 1: the error
  // contracts geometrically; 20,000 steps reach rounding level).
  Eigen::MatrixXd P = lqg.W();
  for (int k = 0; k < 20000; ++k) P = riccati_step(Phi, C, lqg.W(), lqg.V(), P);
  EXPECT_LT((P - f.P).norm() / f.P.norm(), 1e-8);
  // The gains are the ones of that P.
  const Eigen::MatrixXd S = C * f.P * C.transpose() + lqg.V();
  EXPECT_LT((f.M * S - f.P * C.transpose()).norm() / (f.P * C.transpose()).norm(), 1e-12);
  EXPECT_LT((f.L - Phi * f.M).norm() / f.L.norm(), 1e-15);
  EXPECT_LT(f.estimator_poles.cwiseAbs().maxCoeff(), 1.0);
}

/// The closed loop of the LQG controller's own update on the exact sampled linear plant, as
/// a matrix on (x_k, z_k) = (state, [x_k|k-1, u_{k-1}] (, xi_k)): the controller is linear
/// (reference at rest, no saturation), so its columns are its responses to unit vectors.
Eigen::MatrixXd closed_loop(const LinearLqg& lqg, const LqgController& controller) {
  const LqgDesign& d = lqg.design;
  const int n = 6 + controller.state_dim();
  Eigen::MatrixXd M(n, n);
  for (int j = 0; j < n; ++j) {
    const Eigen::VectorXd v = Eigen::VectorXd::Unit(n, j);
    const State x = v.head<6>();
    const Eigen::VectorXd z = v.tail(n - 6);
    const Readings m =
        LinearLqg::readings(d.sensors.C * x + d.sensors.D * Input(z.segment<2>(6)));
    const Input u = controller.voltages_from_readings(0.0, m, z);
    M.col(j) << d.plant.Phi * x + d.plant.Gamma * u,
        controller.update_from_readings(0.0, m, z, u, lqg.T);
  }
  return M;
}

/// max over a of min over b |a - b|, both ways: the distance of two eigenvalue sets.
double set_distance(const Eigen::VectorXcd& a, const Eigen::VectorXcd& b) {
  double worst = 0.0;
  for (int pass = 0; pass < 2; ++pass) {
    const Eigen::VectorXcd& from = pass ? b : a;
    const Eigen::VectorXcd& to = pass ? a : b;
    for (int i = 0; i < from.size(); ++i)
      worst = std::max(worst, (to.array() - from[i]).abs().minCoeff());
  }
  return worst;
}

TEST(Kalman, LqgClosedLoopPolesAreTheLqrAndEstimatorPoles) {
  const LinearLqg lqg;
  ControllerOptions options;
  options.sample_period_s = lqg.T;
  const LqgController controller("lqg", lqg.design, lqg.sensors, options);
  const Eigen::MatrixXd loop = closed_loop(lqg, controller);
  Eigen::VectorXcd expected(14);
  const LqgDesign& d = lqg.design;
  expected << Eigen::EigenSolver<Eigen::MatrixXd>(d.plant.Phi - d.plant.Gamma * d.K).eigenvalues(),
      d.filter.estimator_poles, 0.0, 0.0;  // the two zeros: the stored u_{k-1}
  const Eigen::VectorXcd achieved = Eigen::EigenSolver<Eigen::MatrixXd>(loop).eigenvalues();
  // Simple eigenvalues of modulus <= 1 of a 14x14 matrix with entries up to ~1e3 (K): their
  // rounding is ~1e-13; the two zeros form a defective-free block (the u row is a function
  // of (x, e) only), so they are as accurate.
  EXPECT_LT(set_distance(achieved, expected), 1e-10);
  EXPECT_LT(achieved.cwiseAbs().maxCoeff(), 1.0);
}

/// Sample covariance of the a priori estimation error x_k - x_k|k-1 after `steps` steps of
/// `runs` independent runs of the LQG loop (controller `controller`, the filter gain it holds)
/// on the sampled linear plant of `lqg`, with w ~ N(0, W) and Gaussian reading noise
/// v ~ N(0, V), from x_0 = x_0|-1 = 0.
Eigen::MatrixXd monte_carlo_error_covariance(const LinearLqg& lqg, const LqgController& controller,
                                             int runs, int steps) {
  const LqgDesign& d = lqg.design;
  const ProcessNoise noise;
  const Eigen::VectorXd sigma_v = reading_variances(lqg.sensors).cwiseSqrt();
  Eigen::MatrixXd sum = Eigen::MatrixXd::Zero(6, 6);
  for (int run = 0; run < runs; ++run) {
    State x = State::Zero();
    Eigen::VectorXd z = Eigen::VectorXd::Zero(controller.state_dim());
    const auto normal = [run](int k, int channel) {
      return standard_normal(static_cast<std::uint64_t>(run), static_cast<std::uint64_t>(k),
                             channel);
    };
    for (int k = 0; k < steps; ++k) {
      Eigen::Matrix<double, 5, 1> v;
      for (int i = 0; i < 5; ++i) v[i] = sigma_v[i] * normal(k, i);
      const Readings m =
          LinearLqg::readings(d.sensors.C * x + d.sensors.D * Input(z.segment<2>(6)) + v);
      const Input u = controller.voltages_from_readings(0.0, m, z);
      z = controller.update_from_readings(0.0, m, z, u, lqg.T);
      State w = noise.input_V * d.plant.Gamma * Input(normal(k, 5), normal(k, 6));
      for (int i = 0; i < 6; ++i) w[i] += noise.state[i] * normal(k, 7 + i);
      x = d.plant.Phi * x + d.plant.Gamma * u + w;
    }
    const State error = x - z.head<6>();
    sum += error * error.transpose();
  }
  return sum / runs;
}

TEST(Kalman, LqgWithIntegralActionKeepsTheSeparationOfTheAugmentedLoop) {
  // LQG-I: the LQI gain [K k_i] on the filtered state, xi_k+1 = xi_k + T s_k|k. With
  // e = x - x_k|k-1 the loop is block-triangular in ((x, xi), e, u_{k-1}): its eigenvalues are
  // those of the sampled augmented LQI loop [Phi 0; T e_s^T 1] - [Gamma; 0] [K k_i], the
  // estimator poles and the two zeros of the stored input.
  LinearLqg lqg;
  const Eigen::Matrix<double, 6, 6> Q = testing::bryson_Q();
  const Eigen::Matrix2d R = testing::bryson_R();
  const LqiGain lqi = lqi_gain(lqg.model, Q, 1000.0, R);
  lqg.design.K = lqi.K;
  lqg.design.integral = LqgIntegral{lqi.integral_gain, true};
  ControllerOptions options;
  options.sample_period_s = lqg.T;
  const LqgController controller("lqg-i", lqg.design, lqg.sensors, options);
  ASSERT_EQ(controller.state_dim(), 9);
  const LqgDesign& d = lqg.design;
  Eigen::MatrixXd Phi_a = Eigen::MatrixXd::Zero(7, 7), Gamma_a = Eigen::MatrixXd::Zero(7, 2);
  Phi_a.topLeftCorner<6, 6>() = d.plant.Phi;
  Phi_a(6, kS) = lqg.T;
  Phi_a(6, 6) = 1.0;
  Gamma_a.topRows<6>() = d.plant.Gamma;
  Eigen::MatrixXd K_a(2, 7);
  K_a << lqi.K, lqi.integral_gain;
  Eigen::VectorXcd expected(15);
  expected << Eigen::EigenSolver<Eigen::MatrixXd>(Phi_a - Gamma_a * K_a).eigenvalues(),
      d.filter.estimator_poles, 0.0, 0.0;
  const Eigen::VectorXcd achieved =
      Eigen::EigenSolver<Eigen::MatrixXd>(closed_loop(lqg, controller)).eigenvalues();
  // As for LQG above (entries up to ~1e3, simple eigenvalues): rounding ~1e-13.
  EXPECT_LT(set_distance(achieved, expected), 1e-10);
  EXPECT_LT(achieved.cwiseAbs().maxCoeff(), 1.0);
}

TEST(Kalman, MonteCarloEstimationErrorHasThePredictedCovariance) {
  // After 400 steps (the slowest estimator pole |z| ~ 0.99 has decayed to 2%, and
  // x_0|-1 = x_0 = 0 starts the error at 0 < P) the a priori error of 1500 independent runs
  // has covariance P. Each diagonal's sample variance has relative standard deviation
  // sqrt(2/1500) = 3.7%; the bound is 5 of them, 18%. The transient's deficit of order
  // 0.98^... is far below that (see the assertion on its decay).
  const LinearLqg lqg;
  ControllerOptions options;
  options.sample_period_s = lqg.T;
  const LqgController controller("lqg", lqg.design, lqg.sensors, options);
  const int runs = 1500, steps = 400;
  ASSERT_LT(std::pow(lqg.design.filter.estimator_poles.cwiseAbs().maxCoeff(), steps), 0.05);
  const Eigen::MatrixXd covariance = monte_carlo_error_covariance(lqg, controller, runs, steps);
  for (int i = 0; i < 6; ++i)
    EXPECT_NEAR(covariance(i, i), lqg.design.filter.P(i, i), 0.18 * lqg.design.filter.P(i, i))
        << state_names()[i];
}

/// The steady a priori error covariance of a filter with any update gain M' (not the Kalman
/// one): e' = Phi (I - M' C) e + w - Phi M' v, so S = F S F^T + W + Phi M' V M'^T Phi^T,
/// F = Phi (I - M' C); solved by iterating (F stable) to rounding level.
Eigen::MatrixXd error_covariance_of_gain(const LinearLqg& lqg, const Eigen::MatrixXd& M) {
  const Eigen::MatrixXd& Phi = lqg.design.plant.Phi;
  const Eigen::MatrixXd C = lqg.design.sensors.C;
  const Eigen::MatrixXd F = Phi * (Eigen::MatrixXd::Identity(6, 6) - M * C);
  const Eigen::MatrixXd Q = lqg.W() + Phi * M * lqg.V() * M.transpose() * Phi.transpose();
  Eigen::MatrixXd S = Q;
  for (int k = 0; k < 20000; ++k) S = F * S * F.transpose() + Q;
  return S;
}

TEST(Kalman, MonteCarloWithAWrongGainIsOutsideTheBoundTheKalmanGainMeets) {
  // The same Monte-Carlo with the update gain halved (M' = M / 2: the filter trusts its
  // readings half as much as it should). The Kalman gain minimizes every diagonal of the
  // error covariance, so M' must give a larger one: its own covariance S (closed form above)
  // exceeds P by more than the 18 % bound on some state (measured: 1.3 to 8.8 times P), and
  // the sample covariance lands there, not on P. 600 runs keep it fast: relative standard
  // deviation sqrt(2/600) = 5.8 %, 5 of them 29 %, still far below S's distance from P.
  // This is the test that turns red with a wrong Kalman gain.
  const LinearLqg lqg;
  LinearLqg wrong;
  wrong.design.filter.M *= 0.5;
  wrong.design.filter.L *= 0.5;
  for (Eigen::MatrixXd& M : wrong.design.phase_gains) M *= 0.5;  // the gains the update uses
  const Eigen::MatrixXd S = error_covariance_of_gain(lqg, wrong.design.filter.M);
  const Eigen::MatrixXd& P = lqg.design.filter.P;
  ControllerOptions options;
  options.sample_period_s = lqg.T;
  const LqgController controller("lqg wrong gain", wrong.design, wrong.sensors, options);
  const int runs = 600, steps = 400;
  const Eigen::MatrixXd covariance = monte_carlo_error_covariance(lqg, controller, runs, steps);
  // Optimality of the Kalman gain: S - P is positive semidefinite (rounding 1e-12 relative).
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(S - P).eigenvalues().minCoeff(),
            -1e-10 * P.norm());
  int outside = 0;
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(covariance(i, i), S(i, i), 0.29 * S(i, i)) << state_names()[i];
    if (std::abs(covariance(i, i) - P(i, i)) > 0.18 * P(i, i)) ++outside;
    std::printf("%s: P %.3g, S (M/2) %.3g, Monte-Carlo %.3g\n", state_names()[i].c_str(),
                P(i, i), S(i, i), covariance(i, i));
  }
  EXPECT_GE(outside, 1) << "a halved Kalman gain went unnoticed";
  EXPECT_GT(covariance.trace(), 1.18 * P.trace());
}

TEST(Kalman, TheLqgKindTakesTheFiltersGeometryFromTheDesignRobotAndBuildsLqgI) {
  // The encoder rows read (s +- D heading / 2) / r - pitch and the accelerometer row -g pitch:
  // with a 6 cm wheel, a 0.3 m track and g = 9.7 on the design robot, those are the filter's.
  ControllerSpec spec;
  spec.type = "lqg";
  spec.label = "lqg";
  spec.options.sample_period_s = 0.005;
  spec.design_robot.wheel_radius = 0.06;
  spec.design_robot.wheel_track = 0.3;
  spec.design_robot.gravity = 9.7;
  const LinearModel lin = make_plant("reduced", spec.design_robot)->linearize();
  const auto built = build_controller(spec, lin, "test");
  const auto& lqg = dynamic_cast<const LqgController&>(*built);
  const Eigen::MatrixXd& C = lqg.design().sensors.C;
  EXPECT_DOUBLE_EQ(C(3, kS), 1.0 / 0.06);               // encoder_R
  EXPECT_DOUBLE_EQ(C(3, kHeading), 0.3 / 2.0 / 0.06);
  // Every row, the accelerometer's g included, is that of the robot's geometry exactly.
  const SensorLinearization own = linearize_sensors(lin, *lqg.sensors(), 0.06, 0.3, 9.7);
  EXPECT_EQ((C - own.C).norm(), 0.0);
  EXPECT_GT((C - linearize_sensors(lin, *lqg.sensors(), 0.06, 0.3, 9.81).C).norm(), 0.05);
  EXPECT_EQ(lqg.state_dim(), 8);
  EXPECT_FALSE(lqg.design().integral);
  // integral_weight > 0: LQG-I, the LQI gain and one more state.
  spec.kind_options();  // the lqg defaults, then the integral weight
  double scratch = 0.0;
  *resolve_controller_parameter("integral_weight")->locate(spec, scratch) = 1000.0;
  const auto integral = build_controller(spec, lin, "test");
  const auto& lqgi = dynamic_cast<const LqgController&>(*integral);
  EXPECT_EQ(lqgi.state_dim(), 9);
  ASSERT_TRUE(lqgi.design().integral);
  const Eigen::Matrix<double, 6, 6> Q = testing::bryson_Q();
  const Eigen::Matrix2d R = testing::bryson_R();
  const LqiGain expected = lqi_gain(lin, Q, 1000.0, R);
  EXPECT_LT((lqgi.design().K - expected.K).norm(), 1e-9 * expected.K.norm());
  EXPECT_LT((lqgi.design().integral->gain - expected.integral_gain).norm(),
            1e-9 * expected.integral_gain.norm());
}

TEST(Kalman, RefusesASensorSetWithoutNoise) {
  // Noise-free gyros and accelerometer make V singular: no Kalman filter exists.
  const LinearLqg lqg;
  SensorSet ideal;
  EXPECT_THROW(design_lqg(lqg.model, lqg.design.K, 0.005, ideal, EstimatorGeometry{},
                          ProcessNoise{}),
               std::invalid_argument);
}

TEST(Kalman, TheLoopRefusesASensorControllerWithoutSamplingOrWithStateNoise) {
  const LinearLqg lqg;
  ControllerOptions options;  // continuous
  const LqgController continuous("lqg", lqg.design, lqg.sensors, options);
  const auto plant = make_plant("reduced", RobotParams{});
  testing::expect_input_error([&] { simulate(*plant, continuous, Scenario{}); },
                              {"control_dt", "reads sensors", "control_dt > 0"});
  options.sample_period_s = lqg.T;
  const LqgController sampled("lqg", lqg.design, lqg.sensors, options);
  Scenario noisy;
  noisy.measurement.noise_std[kPitch] = 0.01;
  testing::expect_input_error([&] { simulate(*plant, sampled, noisy); },
                              {"measurement", "noise.pitch 0.01", "do not apply"});
}

}  // namespace
}  // namespace twip
