// LQG (IMU + encoders, twip/estimation/lqg.hpp) on the nonlinear models: the filter's first
// reading must be used with the prior's gain (LqgDesign::initial_gain), or a zero initial
// estimate 0.1 rad off decays only with the slowest estimator pole (~0.2 s) and the robot falls.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "twip/controllers/lqi.hpp"
#include "twip/design/control_design.hpp"
#include "twip/estimation/lqg.hpp"
#include "twip/models/models.hpp"
#include "twip/sim/simulate.hpp"
#include "integral_action_support.hpp"

#include "sensor_support.hpp"

namespace twip {
namespace {

SensorSet noisy_sensors() { return testing::noisy_sensors(7); }

/// LQG at T = 5 ms with the lqr kind's Bryson weights on `model`'s linearization.
LqgDesign lqg_design(const Plant& plant, double T) {
  const LinearModel model = plant.linearize();
  Eigen::VectorXd q(6), r(2);
  q << 400, 4, 100, 1, 100, 1;
  r << 1.0 / 144, 1.0 / 144;
  const GainMatrix K =
      lqr(model.A, model.B, q.asDiagonal().toDenseMatrix(), r.asDiagonal().toDenseMatrix()).K;
  return design_lqg(model, K, T, noisy_sensors(), EstimatorGeometry{}, ProcessNoise{});
}

struct LqgRun {
  Trajectory trajectory;
  double max_pitch_error_after_1s = 0.0;  ///< max |x_k+1|k - x_k+1| of pitch over t >= 1 s
  double max_state_error_after_2s = 0.0;  ///< max over all six states, t >= 2 s
};

/// From 0.1 rad at rest, 12 V supply, 3 s; the samples are the control instants, and the
/// stored z of sample k is the prediction x_k+1|k of sample k + 1's true state.
LqgRun recover(const std::string& model, const SensorSet& sensors_read) {
  const double T = 0.005;
  const auto plant = make_plant(model, RobotParams{});
  ControllerOptions options;
  options.sample_period_s = T;
  options.saturation_V = 12.0;
  const LqgController lqg("lqg", lqg_design(*plant, T), sensors_read, options);
  Scenario scenario;
  scenario.initial_state[kPitch] = 0.1;
  scenario.duration_s = 3.0;
  scenario.output_period_s = T;
  LqgRun run{simulate(*plant, lqg, scenario)};
  const auto& samples = run.trajectory.samples;
  for (std::size_t k = 0; k + 1 < samples.size(); ++k) {
    const State error = samples[k].z.head<6>() - samples[k + 1].y;
    if (samples[k + 1].t_s >= 1.0)
      run.max_pitch_error_after_1s =
          std::max(run.max_pitch_error_after_1s, std::abs(error[kPitch]));
    if (samples[k + 1].t_s >= 2.0)
      run.max_state_error_after_2s =
          std::max(run.max_state_error_after_2s, error.cwiseAbs().maxCoeff());
  }
  return run;
}

TEST(LqgNonlinear, RecoversFromATenthOfARadianOnReducedAndFullWithSensorNoise) {
  const double T = 0.005;
  const auto reduced = make_plant("reduced", RobotParams{});
  // The filter's own steady-state a priori pitch std sqrt(P_pitch): after 1 s the transient of
  // the start has decayed (slowest estimator pole |z| ~ 0.974: 0.974^200 < 1e-2), so the error
  // is the filter's noise error; 5 sigma bounds a 400-sample maximum of a Gaussian (p ~ 2e-4),
  // and the linearization error of the settled robot (|pitch| < 0.01 rad) is far below it.
  const double pitch_sigma = std::sqrt(lqg_design(*reduced, T).filter.P(kPitch, kPitch));
  for (const char* model : {"reduced", "full"}) {
    const LqgRun run = recover(model, noisy_sensors());
    EXPECT_EQ(run.trajectory.status, RunStatus::ok) << model << ": " << run.trajectory.reason;
    EXPECT_LT(std::abs(run.trajectory.samples.back().y[kPitch]), 0.01) << model;
    EXPECT_LT(run.max_pitch_error_after_1s, 5.0 * pitch_sigma) << model;
    std::printf("%s: pitch sigma %.3g rad, max pitch error after 1 s %.3g rad\n", model,
                pitch_sigma, run.max_pitch_error_after_1s);
  }
}

TEST(LqgNonlinear, WithoutNoiseTheEstimateConvergesToTheTrueState) {
  SensorSet ideal;  // no noise, no quantization; the filter is still the noisy design's
  ideal.imu_height_m = noisy_sensors().imu_height_m;
  for (const char* model : {"reduced", "full"}) {
    const LqgRun run = recover(model, ideal);
    EXPECT_EQ(run.trajectory.status, RunStatus::ok) << model << ": " << run.trajectory.reason;
    // The only error left is the linearization's, O(|x|^2) of a state that decays to ~1e-4
    // by 2 s; 1e-5 (state units) is 1e-4 of the start.
    EXPECT_LT(run.max_state_error_after_2s, 1e-5) << model;
    std::printf("%s: noise-free max state error after 2 s %.3g\n", model,
                run.max_state_error_after_2s);
  }
}

/// The true and the estimated s at the end of a run.
struct FinalPosition {
  double s_m = 0.0, estimate_m = 0.0;
};

/// At the end of a 20 s LQG run from rest on reduced, noise-free readings of the noisy
/// design (the steady state is then deterministic), with or without integral action.
FinalPosition final_position_lqg(const Scenario& scenario, bool integral) {
  const double T = 0.005;
  const auto plant = make_plant("reduced", RobotParams{});
  const LinearModel model = plant->linearize();
  const Eigen::Matrix<double, 6, 6> Q = testing::bryson_Q();
  const Eigen::Matrix2d R = testing::bryson_R();
  const LqiGain lqi = lqi_gain(model, Q, 1000.0, R);
  const GainMatrix K = integral ? lqi.K : GainMatrix(lqr(model.A, model.B, Q, R).K);
  LqgDesign d = design_lqg(model, K, T, noisy_sensors(), EstimatorGeometry{}, ProcessNoise{});
  if (integral) d.integral = LqgIntegral{lqi.integral_gain, true};
  SensorSet ideal;
  ideal.imu_height_m = noisy_sensors().imu_height_m;
  ControllerOptions options;
  options.sample_period_s = T;
  const LqgController controller(integral ? "lqg-i" : "lqg", d, ideal, options);
  const Trajectory t = simulate(*plant, controller, scenario);
  EXPECT_EQ(t.status, RunStatus::ok) << t.reason;
  return {t.samples.back().y[kS], t.samples.back().z[kS]};
}

TEST(LqgNonlinear, IntegralActionZeroesTheEstimatedOffsetNotTheFiltersBias) {
  // On a slope (0.05 rad) and under a constant chassis torque (0.05 N m) the LQG-I
  // integrator drives the *estimate* s_k|k to the reference (at 20 s within 5 % of LQG's
  // offset: the integrator's slowest mode, as in test_lqi). The filter is designed for flat
  // ground and no load, so its accelerometer row misreads the disturbed equilibrium
  // (measured: pitch estimate 0.016 rad for a true 0.088 rad on the slope); s comes from the
  // encoders' s/r - pitch, so the pitch bias is an s bias the integrator cannot see: the true
  // offset stays millimetres (measured 2.5 mm and -2.7 mm, LQG 8.3 mm and 11.7 mm). Zero true
  // error would need the disturbance in the filter's model (not done).
  for (const Scenario& scenario : testing::constant_disturbances()) {
    const FinalPosition lqg = final_position_lqg(scenario, false);
    const FinalPosition lqgi = final_position_lqg(scenario, true);
    std::printf("LQG s %.4g m; LQG-I s %.4g m, estimate %.4g m\n", lqg.s_m, lqgi.s_m,
                lqgi.estimate_m);
    EXPECT_GT(std::abs(lqg.s_m), 0.005);
    EXPECT_LT(std::abs(lqgi.estimate_m), 0.05 * std::abs(lqg.s_m));
    EXPECT_LT(std::abs(lqgi.s_m), 0.5 * std::abs(lqg.s_m));
    EXPECT_GT(std::abs(lqgi.s_m - lqgi.estimate_m), 1e-3);  // the filter's bias, unseen
  }
}

}  // namespace
}  // namespace twip
