// The complementary pitch filter and wheel odometry (twip/estimation/complementary.hpp):
// fixed points derived in docs/estimation.md, odometry within a count, closed loops on reduced.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "twip/controllers/lqi.hpp"
#include "twip/controllers/state_feedback.hpp"
#include "twip/design/control_design.hpp"
#include "twip/estimation/complementary.hpp"
#include "twip/models/models.hpp"
#include "twip/sim/simulate.hpp"

namespace twip {
namespace {

constexpr double kT = 0.005;
constexpr double kTwoPi = 6.283185307179586;

GainMatrix lqr_gain_of(const LinearModel& model) {
  Eigen::VectorXd q(6), r(2);
  q << 400, 4, 100, 1, 100, 1;  // the lqr kind's Bryson weights
  r << 1.0 / 144, 1.0 / 144;
  return lqr(model.A, model.B, q.asDiagonal().toDenseMatrix(), r.asDiagonal().toDenseMatrix()).K;
}

ComplementaryController filter(const SensorSet& sensors, bool compensate, double tau = 0.5,
                               double saturation_V = 0.0, double velocity_filter_s = 0.02) {
  const auto plant = make_plant("reduced", RobotParams{});
  const LinearModel model = plant->linearize();
  ControllerOptions options;
  options.sample_period_s = kT;
  options.saturation_V = saturation_V;
  return ComplementaryController(
      "cf", design_complementary(model, ComplementaryTuning{tau, compensate, velocity_filter_s},
                                 sensors, EstimatorGeometry{}, kT),
      std::make_shared<StateFeedback>("lqr", lqr_gain_of(model), options), sensors, options);
}

/// The filter fed constant readings m for `steps` control steps from its start: z after.
Eigen::VectorXd run_on(const ComplementaryController& cf, const Readings& m, long steps) {
  Eigen::VectorXd z = cf.start_from_readings(m, Eigen::VectorXd::Zero(5));
  for (long k = 0; k < steps; ++k)
    z = cf.update_from_readings(k * kT, m, z, Input::Zero(), kT);
  return z;
}

/// Readings of the robot held at rest (y' = 0) on flat ground.
Readings at_rest(const State& y, const SensorSet& sensors) {
  const double r = EstimatorGeometry{}.wheel_radius_m, D = EstimatorGeometry{}.wheel_track_m;
  return ideal_readings(y, State::Zero(), (y[kS] + 0.5 * D * y[kHeading]) / r,
                        (y[kS] - 0.5 * D * y[kHeading]) / r, sensors, 9.81, 0.0);
}

TEST(Complementary, AtRestTiltedThePitchEstimateConvergesToTheTruePitchExactly) {
  SensorSet sensors;  // ideal: no noise, no bias, no quantization
  State y = State::Zero();
  y[kPitch] = 0.1;
  y[kS] = 0.3;
  y[kHeading] = 0.2;
  // The accelerometer pitch atan2(g sin th, g cos th) = th is exact: th is the fixed point of
  // th = a (th + 0) + (1 - a) th; the error decays as a^k, a = 0.5/0.505: a^4000 ~ 5e-18.
  for (double accel_period : {0.0, 3 * kT}) {
    sensors.accel_period_s = accel_period;
    const ComplementaryController cf = filter(sensors, false);
    const Readings m = at_rest(y, sensors);
    Eigen::VectorXd z = Eigen::VectorXd::Zero(5);  // no start: from pitch 0, so it must converge
    for (long k = 0; k < 4000; ++k) z = cf.update_from_readings(k * kT, m, z, Input::Zero(), kT);
    EXPECT_NEAR(z[0], 0.1, 1e-14);
    const State x = cf.estimate(4000 * kT, m, z);
    EXPECT_NEAR(x[kS], 0.3, 1e-14);  // odometry with the true pitch, no quantization
    EXPECT_NEAR(x[kHeading], 0.2, 1e-14);
    EXPECT_NEAR(x[kV], 0.0, 1e-12);
  }
}

TEST(Complementary, AGyroBiasBTiltsThePitchEstimateByBTimesTau) {
  // Fixed point of e = a (e + T_a b) + (1 - a) 0 with a = tau/(tau + T_a): e = tau b exactly
  // at the accelerometer's sample instants, for any accelerometer period T_a.
  const double b = 0.01, tau = 0.4;
  SensorSet sensors;
  sensors.gyro_bias_radps = b;
  State y = State::Zero();
  y[kPitch] = -0.05;
  for (int n : {1, 4}) {
    sensors.accel_period_s = n * kT;
    const ComplementaryController cf = filter(sensors, false, tau);
    const Readings ideal = at_rest(y, sensors);
    SensorNoise noise(sensors);
    Eigen::VectorXd z = cf.start_from_readings(noise.sample(0.0, ideal), Eigen::VectorXd::Zero(5));
    for (long k = 0; k < 8000; ++k)  // a^(8000/n) <= 0.93^2000: converged to round-off
      z = cf.update_from_readings(k * kT, noise.sample(k * kT, ideal), z, Input::Zero(), kT);
    // z holds the estimate of step 7999; the last accelerometer sample was at step 7996 or 7999.
    const long last_sample = 7999 - 7999 % n;
    const double pitch_at_sample = z[0] - static_cast<double>(7999 - last_sample) * kT * b;
    EXPECT_NEAR(pitch_at_sample - y[kPitch], tau * b, 1e-12) << "n = " << n;
  }
}

TEST(Complementary, OdometryIsWithinOneCountOfTheTrueDistanceAndHeading) {
  SensorSet sensors;
  sensors.encoder_counts_per_rev = 1024;
  const EstimatorGeometry geometry;
  const double count = kTwoPi / 1024, r = geometry.wheel_radius_m, D = geometry.wheel_track_m;
  double worst_s = 0.0, worst_heading = 0.0;
  for (int i = 0; i < 2000; ++i) {  // states over a few metres, turns and tilts
    State y = State::Zero();
    y[kS] = -3.0 + 0.00311 * i;
    y[kHeading] = -2.0 + 0.00217 * i;
    y[kPitch] = 0.3 * std::sin(0.1 * i);
    const Readings m = at_rest(y, sensors);
    const Odometry odo = odometry(m[kEncoderR], m[kEncoderL], y[kPitch], geometry);
    worst_s = std::max(worst_s, std::abs(odo.s_m - y[kS]));
    worst_heading = std::max(worst_heading, std::abs(odo.heading_rad - y[kHeading]));
  }
  // Each encoder errs by at most half a count (centre of the count): s by r count / 2, the
  // heading by r (count/2 + count/2) / D = r count / D; both above 0: quantization is on.
  EXPECT_LE(worst_s, 0.5 * r * count * (1 + 1e-9));
  EXPECT_GT(worst_s, 0.4 * r * count);
  EXPECT_LE(worst_heading, r * count / D * (1 + 1e-9));
  EXPECT_GT(worst_heading, 0.4 * r * count / D);
}

struct LoopRun {
  Trajectory trajectory;
  double rms_pitch_error = 0.0;  ///< of the estimate at the control instants, first 1 s
  double rms_voltage_settled = 0.0;  ///< of V_R over t >= 2 s (the noise through K)
};

LoopRun recover(bool compensate, double velocity_filter_s = 0.02) {
  SensorSet sensors;
  sensors.gyro_noise_radps = 0.005;
  sensors.accel_noise_mps2 = 0.05;
  sensors.encoder_counts_per_rev = 1024;
  sensors.seed = 5;
  const ComplementaryController cf = filter(sensors, compensate, 0.5, 12.0, velocity_filter_s);
  const auto plant = make_plant("reduced", RobotParams{});
  Scenario scenario;
  scenario.initial_state[kPitch] = 0.1;
  scenario.duration_s = 4.0;
  scenario.output_period_s = kT;
  LoopRun run{simulate(*plant, cf, scenario)};
  double sum = 0.0;
  int n = 0;
  for (const Observation& o : run.trajectory.samples)  // z[0] after step k = pitch estimate k
    if (o.t_s <= 1.0) sum += std::pow(o.z[0] - o.y[kPitch], 2), ++n;
  run.rms_pitch_error = std::sqrt(sum / n);
  sum = 0.0, n = 0;
  for (const Observation& o : run.trajectory.samples)
    if (o.t_s >= 2.0) sum += o.voltages[0] * o.voltages[0], ++n;
  run.rms_voltage_settled = std::sqrt(sum / n);
  return run;
}

TEST(Complementary, ClosedLoopOnReducedRecoversFromATenthOfARadianAt12V) {
  const LoopRun compensated = recover(true), ignored = recover(false);
  for (const LoopRun* run : {&compensated, &ignored}) {
    EXPECT_EQ(run->trajectory.status, RunStatus::ok) << run->trajectory.reason;
    EXPECT_LT(std::abs(run->trajectory.samples.back().y[kPitch]), 0.01);
  }
  // During the recovery v' + h pitch'' is metres per second squared: read as tilt by a filter
  // that ignores it, it costs pitch accuracy the compensated filter keeps.
  EXPECT_LT(compensated.rms_pitch_error, ignored.rms_pitch_error);
  std::printf("rms pitch error over the first 1 s: compensated %.3g rad, ignored %.3g rad\n",
              compensated.rms_pitch_error, ignored.rms_pitch_error);
}

TEST(Complementary, TheVelocityLowPassCutsTheEncoderQuantizationNoiseInTheCommand) {
  // A count step differenced over 5 ms is r (2 pi/1024) / T = 0.063 m/s of v, which K_v
  // turns into volts; the 20 ms low-pass (b = 0.2) spreads each step over ~4 samples and, for
  // white steps, passes b / (2 - b) of their variance: about a third of the std (measured
  // 0.91 V -> 0.29 V rms; the settled robot crosses counts rarely, so it is no white noise).
  const LoopRun raw = recover(true, 0.0), filtered = recover(true);
  EXPECT_EQ(raw.trajectory.status, RunStatus::ok) << raw.trajectory.reason;
  EXPECT_LT(filtered.rms_voltage_settled, 0.6 * raw.rms_voltage_settled);
  std::printf("settled rms V_R: raw difference %.3g V, 20 ms low-pass %.3g V\n",
              raw.rms_voltage_settled, filtered.rms_voltage_settled);
}

/// Final s error (m) on a 2 degree slope after 8 s at 12 V, the filter compensating, with the
/// plain LQR gain or with LQI (integral_weight 1000, the lqi kind's default) on the estimate.
double final_s_error_on_slope(bool integral) {
  const auto plant = make_plant("reduced", RobotParams{});
  const LinearModel model = plant->linearize();
  SensorSet sensors;
  sensors.gyro_noise_radps = 0.005;
  sensors.accel_noise_mps2 = 0.05;
  sensors.encoder_counts_per_rev = 1024;
  ControllerOptions options;
  options.sample_period_s = kT;
  options.saturation_V = 12.0;
  Eigen::Matrix<double, 6, 1> q;
  q << 400, 4, 100, 1, 100, 1;
  std::shared_ptr<const Controller> law;
  if (integral)
    law = std::make_shared<Lqi>("lqi", lqi_gain(model, q.asDiagonal().toDenseMatrix(), 1000.0,
                                                Eigen::Matrix2d::Identity() / 144.0),
                                true, options);
  else
    law = std::make_shared<StateFeedback>("lqr", lqr_gain_of(model), options);
  const ComplementaryController cf(
      "cf", design_complementary(model, ComplementaryTuning{}, sensors, EstimatorGeometry{}, kT),
      law, sensors, options);
  Scenario scenario;
  scenario.ground_slope_rad = 0.0349065850;
  scenario.duration_s = 8.0;
  const Trajectory traj = simulate(*plant, cf, scenario);
  EXPECT_EQ(traj.status, RunStatus::ok) << traj.reason;
  return traj.samples.back().y[kS];
}

TEST(Complementary, WithIntegralActionOnTheEstimateTheSlopeOffsetVanishes) {
  const double plain = final_s_error_on_slope(false), integral = final_s_error_on_slope(true);
  // LQR balances the slope's pull with K_s s: centimetres (measured -7.5 cm). LQI drives the
  // odometry's s to 0, so the true s is off by the odometry's r |pitch estimate - pitch|,
  // below r alpha = 1.8 mm if the filter took the accelerometer's tilt from the vertical
  // (pitch - alpha) alone, plus noise: 5 mm (measured 0.2 mm).
  EXPECT_GT(std::abs(plain), 0.03);
  EXPECT_LT(std::abs(integral), 0.005);
  std::printf("final s on a 2 deg slope: lqr %.4g m, lqi %.4g m\n", plain, integral);
}

}  // namespace
}  // namespace twip
