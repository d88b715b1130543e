// The Kalman predictor of identification (src/identification/kalman.hpp): logs of sensor
// channels and part of the state, made from closed-loop runs of a perturbed robot on `exact`
// by twip's sensor model (ideal_readings), fitted on `exact`.
#include <gtest/gtest.h>

#include <cmath>
#include <thread>

#include "identification_support.hpp"
#include "twip/identification/compare.hpp"
#include "twip/identification/identify.hpp"

namespace twip {
namespace {

using testing::expect_input_error;

constexpr double kImuHeight_m = 0.05;
const std::vector<std::string> kAllReadings{"gyro_pitch", "gyro_yaw", "accel_x", "accel_y",
                                            "accel_z", "encoder_R", "encoder_L"};

class KalmanIdentification : public testing::ScratchDirTest {
 protected:
  /// The sensor log of a `duration_s` LQR run of the perturbed robot, 200 Hz.
  IdentificationLog sensor_log(const std::string& name, const std::vector<std::string>& states,
                               const std::vector<std::string>& readings, double duration_s = 2.0,
                               const std::map<std::string, double>& noise = {}, std::uint64_t seed = 0,
                               double encoder_counts = 0.0) {
    const std::string trajectory = path(name + ".trajectory.csv").string();
    testing::write_closed_loop_log(testing::perturbed_robot(), duration_s, 0.005, 0.005, trajectory);
    const std::string file = path(name).string();
    testing::write_sensor_log(trajectory, testing::perturbed_robot(), states, readings, kImuHeight_m, file,
                              noise, seed, encoder_counts);
    return read_identification_log(file);
  }
  static IdentificationProblem problem(std::vector<std::string> keys) {
    IdentificationProblem p;
    p.model = "exact";
    // The log's robot, the fitted keys starting from the paper's values.
    p.nominal = testing::perturbed_robot();
    for (const std::string& key : keys)
      p.nominal.*find_robot_param(key)->member = paper_robot_params().*find_robot_param(key)->member;
    p.fit_keys = std::move(keys);
    p.threads = 2;
    p.imu_height_m = kImuHeight_m;
    return p;
  }
  static void expect_truth(const IdentificationResult& r, double tolerance) {
    const RobotParams truth = testing::perturbed_robot();
    for (size_t i = 0; i < r.keys.size(); ++i)
      EXPECT_NEAR(r.estimate[static_cast<Eigen::Index>(i)] / (truth.*find_robot_param(r.keys[i])->member), 1.0,
                  tolerance)
          << r.keys[i];
  }
};

// Noise-free sensors only (no state column): the log is the exact model's motion (adaptive
// integration to 1e-8, 12 digits) read through twip's sensor model, the filter the same
// physics by RK4 (local error ~1e-12): at the truth the innovations are ~1e-9 of the
// channels' change, so the five keys come out within ~1e-7; 1e-4 is the bound.
TEST_F(KalmanIdentification, NoiseFreeSensorLogRecoversTheRobot) {
  const IdentificationLog log = sensor_log("sensors.csv", {}, kAllReadings);
  ASSERT_FALSE(has_prediction_channels(log));
  const IdentificationResult r = identify(problem({"chassis_mass", "com_height", "chassis_pitch_inertia",
                                                   "motor_torque_constant", "motor_back_emf_constant"}),
                                          {log});
  EXPECT_EQ(r.method, "kalman");
  EXPECT_EQ(r.channels, kAllReadings);
  ASSERT_TRUE(r.identifiable) << to_json(r).dump(1);
  expect_truth(r, 1e-4);
  for (double e : r.fit.front().nrmse) EXPECT_LT(e, 1e-4);
}

// Part of the state: a tilt estimate and the encoders only (no rate, no speed); the gyro
// alone with the encoders (no tilt). Either determines the state through the dynamics.
TEST_F(KalmanIdentification, PartOfTheStateWithEncodersRecoversTheRobot) {
  for (const auto& [states, readings] :
       std::vector<std::pair<std::vector<std::string>, std::vector<std::string>>>{
           {{"pitch"}, {"encoder_R", "encoder_L"}}, {{}, {"gyro_pitch", "gyro_yaw", "encoder_R", "encoder_L"}}}) {
    const IdentificationLog log = sensor_log("part.csv", states, readings);
    const IdentificationResult r = identify(problem({"chassis_mass", "com_height", "motor_torque_constant"}), {log});
    ASSERT_TRUE(r.identifiable) << to_json(r).dump(1);
    expect_truth(r, 1e-4);
  }
}

// With the full state logged, "kalman" runs the filter on it instead of one-step prediction:
// the same truth (noise-free), by the other predictor.
TEST_F(KalmanIdentification, KalmanOnAFullStateLogAgreesWithOneStep) {
  const IdentificationLog log =
      sensor_log("state.csv", {"s", "v", "pitch", "pitch_rate", "heading", "heading_rate"}, {"gyro_pitch"});
  IdentificationProblem p = problem({"chassis_mass", "com_height", "motor_torque_constant"});
  const IdentificationResult one_step = identify(p, {log});
  EXPECT_EQ(one_step.method, "one-step");
  p.predictor = "kalman";
  const IdentificationResult kalman = identify(p, {log});
  EXPECT_EQ(kalman.method, "kalman");
  expect_truth(one_step, 1e-4);
  expect_truth(kalman, 1e-4);
}

// Sensor noise (gyro 5e-3 rad/s, accelerometer 0.05 m/s^2: a MEMS IMU at 200 Hz) and
// 1024-count encoders: the setting in which one-step prediction from noisy state estimates is
// biased (errors in variables). The logged voltages are the controller's on the true state,
// so the noise is independent of them and the prediction error estimate is consistent: over
// 8 seeds the estimates lie within 3 SEs with z-scores of right SEs (the helper's band).
TEST_F(KalmanIdentification, NoisySensorsGiveEstimatesWithinTheirStandardErrors) {
  const std::map<std::string, double> noise{{"gyro_pitch", 5e-3}, {"gyro_yaw", 5e-3}, {"accel_x", 0.05},
                                            {"accel_y", 0.05}, {"accel_z", 0.05}};
  IdentificationProblem p = problem({"chassis_mass", "com_height", "motor_torque_constant"});
  p.threads = 1;
  const RobotParams truth = testing::perturbed_robot();
  constexpr int kSeeds = 8;
  // The seeds' logs first, then their fits two at a time (each fit runs its one log's filter
  // on one thread): the test's 2 cores both work.
  std::vector<IdentificationLog> logs;
  for (int seed = 1; seed <= kSeeds; ++seed)
    logs.push_back(sensor_log("noisy" + std::to_string(seed) + ".csv", {}, kAllReadings, 1.5, noise,
                              static_cast<std::uint64_t>(seed), 1024));
  std::vector<IdentificationResult> results(kSeeds);
  std::vector<std::thread> pool;
  for (int half = 0; half < 2; ++half)
    pool.emplace_back([&, half] {
      for (int s = half; s < kSeeds; s += 2) results[static_cast<size_t>(s)] = identify(p, {logs[static_cast<size_t>(s)]});
    });
  for (std::thread& t : pool) t.join();
  testing::expect_z_scores_of_right_standard_errors(results, truth);
}

// compare on a sensor log: the run starts from the Kalman predictor's estimate of the first
// state and its sensor channels come from twip's sensor model. Noise-free, with the log's own
// robot and controller, the estimate is the true start (pitch 0.1, v 0.3, heading_rate 0.5)
// to the filter's accuracy (innovations ~1e-9 of the channels' change; 1e-6 absolute), and
// the run retraces the log: NRMSE below 1e-4 on every channel. The paper robot does not.
TEST_F(KalmanIdentification, CompareOnASensorLogStartsFromTheEstimatedState) {
  const std::string trajectory = path("plain.trajectory.csv").string();
  testing::write_closed_loop_log(testing::perturbed_robot(), 1.5, 0.005, 0.005, trajectory, Input::Zero());
  testing::write_sensor_log(trajectory, testing::perturbed_robot(), {}, kAllReadings, kImuHeight_m,
                            path("plain.csv").string());
  const IdentificationLog log = read_identification_log(path("plain.csv").string());
  IdentificationProblem p = problem({});
  p.nominal = testing::perturbed_robot();
  const State start = initial_state_estimate(p, log);
  EXPECT_NEAR(start[kPitch], 0.1, 1e-6);
  EXPECT_NEAR(start[kV], 0.3, 1e-6);
  EXPECT_NEAR(start[kHeadingRate], 0.5, 1e-6);
  EXPECT_NEAR(start[kPitchRate], 0.0, 1e-6);
  RunSpecification run = testing::lqr_run(testing::perturbed_robot());
  const Comparison same = compare_with_log(log, run, kImuHeight_m);
  EXPECT_EQ(same.channels, kAllReadings);
  for (double e : same.nrmse) EXPECT_LT(e, 1e-4);
  run.robot = paper_robot_params();
  run.controller.design_robot = run.robot;
  EXPECT_GT(compare_with_log(log, run, kImuHeight_m).nrmse[0], 1e-2);  // gyro_pitch
}

TEST_F(KalmanIdentification, UndeterminedStatesAndMissingSettingsAreRefused) {
  IdentificationProblem p = problem({"chassis_mass"});
  // The yaw gyro sees nothing of pitch and speed about upright.
  expect_input_error([&] { identify(p, {sensor_log("yaw.csv", {}, {"gyro_yaw"})}); },
                     {"yaw.csv: line 1", "columns", "do not determine v, pitch, pitch_rate", "log more"});
  const IdentificationLog accel = sensor_log("accel.csv", {}, {"gyro_pitch", "accel_x", "encoder_R", "encoder_L"});
  p.imu_height_m = std::nan("");
  expect_input_error([&] { identify(p, {accel}); }, {"accel.csv: line 1", "accel_x", "IMU's height", "--log-imu-height"});
  p = problem({"chassis_mass"});
  p.predictor = "one-step";
  expect_input_error([&] { identify(p, {accel}); }, {"accel.csv: line 1", "one-step", "needs v, pitch"});
  p.predictor = "ekf";
  expect_input_error([&] { identify(p, {accel}); }, {"predictor", "ekf", "auto, one-step or kalman"});
  // compare's accelerometer needs the height too.
  expect_input_error([&] { compare_with_log(accel, RunSpecification{}); }, {"accel.csv: line 1", "accel_x", "IMU's height"});
}

}  // namespace
}  // namespace twip
