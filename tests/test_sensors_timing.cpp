// Sensors at their own rates (sample-and-hold), the sensor delay, and the LQG filter's
// periodic gains when only some rows are fresh (twip/estimation/sensor_timing.hpp,
// periodic_kalman.hpp).
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "twip/design/control_design.hpp"
#include "twip/errors.hpp"
#include "twip/estimation/lqg.hpp"
#include "twip/estimation/sensor_timing.hpp"
#include "twip/models/models.hpp"
#include "twip/sim/metrics.hpp"
#include "twip/sim/simulate.hpp"

#include "sensor_support.hpp"

namespace twip {
namespace {

constexpr double kT = 0.005;

SensorSet noisy_sensors() { return testing::noisy_sensors(3); }

TEST(SensorTiming, EachSensorIsFreshEveryNthStepAndThePatternRepeatsWithTheLcm) {
  SensorSet s;
  s.gyro_period_s = kT;           // every step
  s.accel_period_s = 2 * kT;
  s.encoder_period_s = 3 * kT;
  s.delay_s = 4 * kT;
  const SensorSchedule schedule = sensor_schedule(s, kT);
  EXPECT_EQ(schedule.gyro, 1);
  EXPECT_EQ(schedule.accel, 2);
  EXPECT_EQ(schedule.encoder, 3);
  EXPECT_EQ(schedule.delay, 4);
  EXPECT_EQ(schedule.hyperperiod(), 6);
  for (long k = 0; k < 12; ++k) {
    const FreshChannels fresh = schedule.fresh(k);
    EXPECT_TRUE(fresh[kGyroPitch] && fresh[kGyroYaw]);
    EXPECT_EQ(fresh[kAccelX], k % 2 == 0);
    EXPECT_EQ(fresh[kAccelZ], k % 2 == 0);
    EXPECT_EQ(fresh[kEncoderR], k % 3 == 0);
    EXPECT_EQ(fresh[kEncoderL], k % 3 == 0);
  }
  EXPECT_TRUE(sensor_schedule(SensorSet{}, kT).every_instant());
}

TEST(SensorTiming, APeriodOrDelayThatIsNoWholeNumberOfControlPeriodsIsRefusedByName) {
  SensorSet s;
  s.gyro_period_s = 0.003;
  try {
    sensor_schedule(s, kT);
    FAIL() << "0.003 s is no multiple of 5 ms";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("gyro_period 0.003"), std::string::npos) << e.what();
  }
  s = SensorSet{};
  s.delay_s = 0.0075;
  EXPECT_THROW(sensor_schedule(s, kT), std::invalid_argument);
  // 3 * 0.001 is not exactly 0.003 in binary: round-off must not refuse it.
  s = SensorSet{};
  s.encoder_period_s = 3 * 0.001;
  EXPECT_EQ(sensor_schedule(s, 0.001).encoder, 3);
}

/// Distinct readings per step, so a held or delayed one is recognized exactly.
Readings ideal_at(long k) {
  Readings m;
  for (int i = 0; i < kReadingCount; ++i) m[i] = 100.0 * i + static_cast<double>(k);
  return m;
}

TEST(SensorTiming, AStaleChannelHoldsItsLastSampleAndADelayedReadingIsTheOneOfDelayEarlier) {
  SensorSet s = noisy_sensors();
  s.accel_period_s = 2 * kT;
  s.encoder_period_s = 3 * kT;
  SampledSensors undelayed(s, kT);
  s.delay_s = 3 * kT;
  SampledSensors delayed(s, kT);
  std::vector<Readings> seen;
  for (long k = 0; k < 30; ++k) {
    const double t = static_cast<double>(k) * kT;
    seen.push_back(undelayed.read(k, t, ideal_at(k)));
    const Readings late = delayed.read(k, t, ideal_at(k));
    // Exactly (the same noise stream, the same sample): bit for bit.
    EXPECT_EQ(late, seen[static_cast<size_t>(std::max(k - 3, 0L))]) << "k = " << k;
  }
  // Hold: the encoder reading of step 7 is the one sampled at step 6 (no noise on encoders),
  // the accelerometer's of step 7 the one of step 6 (noise included: the same draw).
  EXPECT_EQ(seen[7][kEncoderR], ideal_at(6)[kEncoderR]);
  EXPECT_EQ(seen[8][kEncoderL], ideal_at(6)[kEncoderL]);
  EXPECT_EQ(seen[7][kAccelX], seen[6][kAccelX]);
  EXPECT_NE(seen[7][kGyroPitch], seen[6][kGyroPitch]);  // the gyro is fresh at every step
}

/// A controller that reads sensors, commands 0 V and records the readings it is given.
class RecordingController final : public Controller {
 public:
  RecordingController(SensorSet sensors, ControllerOptions options)
      : Controller(std::move(options)), sensors_(sensors) {}
  std::string name() const override { return "recorder"; }
  Input law(double, const State&, const Eigen::VectorXd&) const override { return Input::Zero(); }
  const SensorSet* sensors() const override { return &sensors_; }
  Input law_from_readings(double, const Eigen::VectorXd&, const Eigen::VectorXd&) const override {
    return Input::Zero();
  }
  Eigen::VectorXd update_from_readings(double, const Eigen::VectorXd& readings,
                                       const Eigen::VectorXd& z, const Input&,
                                       double) const override {
    seen.push_back(readings);
    return z;
  }
  mutable std::vector<Eigen::VectorXd> seen;

 private:
  SensorSet sensors_;
};

std::vector<Eigen::VectorXd> readings_seen_in_loop(double delay_s) {
  SensorSet s = noisy_sensors();
  s.delay_s = delay_s;
  ControllerOptions options;
  options.sample_period_s = kT;
  const RecordingController recorder(s, options);
  const auto plant = make_plant("reduced", RobotParams{});
  Scenario scenario;
  scenario.initial_state[kPitch] = 0.05;  // open loop: it starts to fall, every reading moves
  scenario.duration_s = 0.2;
  scenario.output_period_s = kT;
  const Trajectory traj = simulate(*plant, recorder, scenario);
  EXPECT_EQ(traj.status, RunStatus::ok) << traj.reason;
  return recorder.seen;
}

TEST(SensorTiming, TheLoopHandsAControllerTheReadingsSampledDelayEarlierExactly) {
  const std::vector<Eigen::VectorXd> now = readings_seen_in_loop(0.0);
  const std::vector<Eigen::VectorXd> late = readings_seen_in_loop(3 * kT);
  ASSERT_EQ(now.size(), late.size());
  ASSERT_GT(now.size(), 40u);
  for (size_t k = 0; k < now.size(); ++k)  // 0 V in both runs: the same trajectory
    EXPECT_EQ(late[k], now[k < 3 ? 0 : k - 3]) << "k = " << k;
  EXPECT_NE(now[10], now[7]);  // the delay is visible
}

TEST(SensorTiming, AScenarioStateMeasurementIsStillRefusedForASensorController) {
  ControllerOptions options;
  options.sample_period_s = kT;
  const RecordingController recorder(noisy_sensors(), options);
  const auto plant = make_plant("reduced", RobotParams{});
  Scenario scenario;
  scenario.measurement.delay_s = kT;
  try {
    simulate(*plant, recorder, scenario, "file.yaml");
    FAIL() << "refused";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("sensor_delay"), std::string::npos) << e.what();
  }
  SensorSet bad = noisy_sensors();
  bad.encoder_period_s = 0.007;
  const RecordingController odd(bad, options);
  EXPECT_THROW(simulate(*plant, odd, Scenario{}, "file.yaml"), InputError);
}

// ---------------------------------------------------------------- the LQG filter's gains

LqgDesign lqg_design(const SensorSet& sensors) {
  const auto plant = make_plant("reduced", RobotParams{});
  const LinearModel model = plant->linearize();
  Eigen::VectorXd q(6), r(2);
  q << 400, 4, 100, 1, 100, 1;
  r << 1.0 / 144, 1.0 / 144;
  const GainMatrix K =
      lqr(model.A, model.B, q.asDiagonal().toDenseMatrix(), r.asDiagonal().toDenseMatrix()).K;
  return design_lqg(model, K, kT, sensors, EstimatorGeometry{}, ProcessNoise{});
}

/// The filter's W and V as design_lqg forms them (ProcessNoise defaults).
Eigen::MatrixXd process_W(const LqgDesign& d) {
  const ProcessNoise noise;
  return noise.input_V * noise.input_V * d.plant.Gamma * d.plant.Gamma.transpose() +
         Eigen::MatrixXd(noise.state.cwiseAbs2().asDiagonal());
}

TEST(LqgSensorRates, AllSensorsAtTheControlRateGiveSlicotsGainExactly) {
  SensorSet s = noisy_sensors();
  const LqgDesign implicit = lqg_design(s);
  s.gyro_period_s = s.accel_period_s = s.encoder_period_s = kT;  // the same, spelt out
  const LqgDesign spelt = lqg_design(s);
  ASSERT_EQ(implicit.phase_gains.size(), 1u);
  ASSERT_EQ(spelt.phase_gains.size(), 1u);
  EXPECT_EQ(implicit.phase_gains[0], implicit.filter.M);  // bit for bit: today's gain
  EXPECT_EQ(spelt.phase_gains[0], spelt.filter.M);
  // The recursion itself started at SLICOT's P: one sweep, P reproduced and M recomputed to
  // round-off (the Riccati residual of SB02OD, ~1e-16 relative; 1e-10 leaves room for the
  // conditioning of C P C^T + V, whose encoder rows are ~1e6 times the gyro's).
  const Eigen::MatrixXd V = reading_variances(s).asDiagonal();
  const PeriodicKalman k = periodic_kalman(spelt.plant.Phi, spelt.sensors.C, process_W(spelt), V,
                                           spelt.filter.P, {std::vector<bool>(5, true)});
  EXPECT_EQ(k.hyperperiods, 1);
  EXPECT_LT((k.M[0] - spelt.filter.M).norm(), 1e-10 * spelt.filter.M.norm());
}

TEST(LqgSensorRates, ThePeriodicGainsAreTheTimeVaryingFiltersLimitAndIgnoreStaleRows) {
  SensorSet s = noisy_sensors();
  s.encoder_period_s = 2 * kT;
  s.accel_period_s = 3 * kT;
  const LqgDesign d = lqg_design(s);
  ASSERT_EQ(d.phase_gains.size(), 6u);
  // Stale rows (accel_x row 2 off phase 0 and 3, encoder rows 3, 4 at odd phases): zero gain.
  for (int p = 0; p < 6; ++p) {
    EXPECT_EQ(d.phase_gains[p].col(2).isZero(0.0), p % 3 != 0) << p;
    EXPECT_EQ(d.phase_gains[p].col(3).isZero(0.0), p % 2 != 0) << p;
    EXPECT_EQ(d.phase_gains[p].col(4).isZero(0.0), p % 2 != 0) << p;
  }
  // An independent time-varying Kalman filter (standard form P+ = (I - M C) P) from the
  // prior, 3000 steps: its gain converges to the periodic one of the same phase (the slowest
  // estimator pole ~0.974 per step: 0.974^3000 ~ 1e-34, so only round-off is left).
  const Eigen::MatrixXd W = process_W(d), V = reading_variances(s).asDiagonal();
  const Eigen::MatrixXd C = d.sensors.C;
  Eigen::MatrixXd P = ProcessNoise{}.prior.cwiseAbs2().asDiagonal();
  for (long k = 0; k <= 3000; ++k) {
    const FreshChannels fresh = d.schedule.fresh(k);
    std::vector<bool> rows;
    for (int channel : SensorLinearization::channels) rows.push_back(fresh[channel]);
    const Eigen::MatrixXd M = fresh_rows_gain(P, C, V, rows);
    if (k >= 2994)
      EXPECT_LT((M - d.phase_gains[k % 6]).norm(), 1e-8 * M.norm()) << "k = " << k;
    P = d.plant.Phi * (Eigen::MatrixXd::Identity(6, 6) - M * C) * P * d.plant.Phi.transpose() + W;
    P = 0.5 * (P + P.transpose());
  }
}

TEST(LqgSensorRates, AHeldEncoderReadingDoesNotMoveTheEstimateAFreshOneDoes) {
  SensorSet s = noisy_sensors();
  s.encoder_period_s = 2 * kT;
  ControllerOptions options;
  options.sample_period_s = kT;
  const LqgController lqg("lqg", lqg_design(s), s, options);
  Eigen::VectorXd z = Eigen::VectorXd::Zero(8);
  Eigen::VectorXd m = Eigen::VectorXd::Zero(kReadingCount);
  Eigen::VectorXd m_moved = m;
  m_moved[kEncoderR] = m_moved[kEncoderL] = 0.5;  // a wheel angle the prediction did not expect
  EXPECT_EQ(lqg.filtered(1 * kT, m_moved, z), lqg.filtered(1 * kT, m, z));  // stale at step 1
  EXPECT_GT((lqg.filtered(2 * kT, m_moved, z) - lqg.filtered(2 * kT, m, z)).norm(), 1e-3);
}

TEST(LqgSensorRates, TheStudyRunnersDemandRecorderForwardsTheFirstReadingStart) {
  // Without it the runner's LQG started from x = 0 and fell from 0.1 rad at 12 V (the fault
  // docs/estimation.md "First reading" describes), while `twip simulate` recovered.
  ControllerOptions options;
  options.sample_period_s = kT;
  const LqgController lqg("lqg", lqg_design(noisy_sensors()), noisy_sensors(), options);
  const DemandRecorder recorder(lqg, Scenario{});
  Eigen::VectorXd m = Eigen::VectorXd::Zero(kReadingCount);
  m[kAccelX] = -0.98;  // tilted about 0.1 rad
  m[kAccelZ] = 9.76;
  const Eigen::VectorXd z = Eigen::VectorXd::Zero(8);
  EXPECT_EQ(recorder.start_from_readings(m, z), lqg.start_from_readings(m, z));
  EXPECT_GT(lqg.start_from_readings(m, z).norm(), 0.05);
}

TEST(LqgSensorRates, RecoversFromATenthOfARadianWithSlowEncodersAndAccelerometer) {
  SensorSet s = noisy_sensors();
  s.encoder_period_s = 2 * kT;
  s.accel_period_s = 2 * kT;
  ControllerOptions options;
  options.sample_period_s = kT;
  options.saturation_V = 12.0;
  const LqgController lqg("lqg", lqg_design(s), s, options);
  const auto plant = make_plant("reduced", RobotParams{});
  Scenario scenario;
  scenario.initial_state[kPitch] = 0.1;
  scenario.duration_s = 3.0;
  const Trajectory traj = simulate(*plant, lqg, scenario);
  EXPECT_EQ(traj.status, RunStatus::ok) << traj.reason;
  // Settled: the noise keeps |pitch| at the mrad level (LqgNonlinear), 0.01 rad is the bound
  // the all-rates test uses.
  EXPECT_LT(std::abs(traj.samples.back().y[kPitch]), 0.01);
}

}  // namespace
}  // namespace twip
