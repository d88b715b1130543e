// IMU and encoder models (twip/estimation/sensors.hpp) against physics computed another way.
#include <cmath>

#include <gtest/gtest.h>

#include "twip/design/trim.hpp"
#include "twip/estimation/sensors.hpp"
#include "twip/models/models.hpp"

namespace twip {
namespace {

constexpr double kPi = 3.14159265358979323846;

/// The world position of the IMU point P for configuration q = (x, y, heading, pitch):
/// O = (x, y, r) + h (sin(pitch) a1 + cos(pitch) a3), pure geometry (docs/conventions.md).
Eigen::Vector3d imu_point(const Eigen::Vector4d& q, double r, double h) {
  const Eigen::Vector3d a1(std::cos(q[2]), std::sin(q[2]), 0.0), a3(0.0, 0.0, 1.0);
  return Eigen::Vector3d(q[0], q[1], r) + h * (std::sin(q[3]) * a1 + std::cos(q[3]) * a3);
}

/// The specific force at P computed without specific_force's kinematics: P'' as the second
/// central difference of P along the quadratic path q(e) = q + e q' + e^2/2 q'' (which has
/// the motion's first and second derivatives; x' = v cos heading, y' = v sin heading: O moves
/// along a1), minus gravity in the slope frame, projected on the chassis axes e1, e2, e3.
Eigen::Vector3d specific_force_by_differences(const State& y, const State& y_dot, double r,
                                              double h, double g, double slope) {
  const double de = y[kHeading], v = y[kV], w = y[kHeadingRate];
  const Eigen::Vector4d q(0.0, 0.0, de, y[kPitch]);
  const Eigen::Vector4d q_rate(v * std::cos(de), v * std::sin(de), w, y[kPitchRate]);
  const Eigen::Vector4d q_acc(y_dot[kV] * std::cos(de) - v * w * std::sin(de),
                              y_dot[kV] * std::sin(de) + v * w * std::cos(de),
                              y_dot[kHeadingRate], y_dot[kPitchRate]);
  // e = 1e-4 s: truncation e^2 |P''''| / 12 ~ 1e-8 |P''''|, rounding eps |P| / e^2 ~ 1e-9.
  const double e = 1e-4;
  const auto at = [&](double s) { return imu_point(q + s * q_rate + 0.5 * s * s * q_acc, r, h); };
  const Eigen::Vector3d acceleration = (at(e) - 2.0 * at(0.0) + at(-e)) / (e * e);
  const Eigen::Vector3d gravity(-g * std::sin(slope), 0.0, -g * std::cos(slope));
  const Eigen::Vector3d a1(std::cos(de), std::sin(de), 0.0), a2(-std::sin(de), std::cos(de), 0.0),
      a3(0.0, 0.0, 1.0);
  const double th = y[kPitch];
  const Eigen::Vector3d e1 = std::cos(th) * a1 - std::sin(th) * a3;
  const Eigen::Vector3d e3 = std::sin(th) * a1 + std::cos(th) * a3;
  const Eigen::Vector3d f = acceleration - gravity;
  return {f.dot(e1), f.dot(a2), f.dot(e3)};
}

TEST(Sensors, AccelerometerMatchesThePointsAccelerationInAGeneralMotion) {
  // A state far from equilibrium (tilted, pitching, turning, heading 0.7 rad) on a slope, with
  // the plant's own accelerations: every term (tangential h pitch'', centripetal h pitch'^2,
  // v w, Coriolis 2 h pitch' w, Euler h w') is nonzero, so any wrong sign shows.
  const RobotParams robot;
  for (const std::string model : {"reduced", "full"}) {
    const auto plant = make_plant(model, robot);
    State y;
    y << 0.0, 0.4, 0.3, -1.5, 0.7, 2.0;
    const double slope = 0.05, h = 0.12;
    ExternalLoad load;
    load.ground_slope_rad = slope;
    const State y_dot = plant->derivative_at(y, Input(3.0, -2.0), load);
    ASSERT_GT(std::abs(y_dot[kPitchRate]), 1.0) << model;
    ASSERT_GT(std::abs(y_dot[kHeadingRate]), 1.0) << model;
    const Eigen::Vector3d f = specific_force(y, y_dot, h, robot.gravity, slope);
    const Eigen::Vector3d expected =
        specific_force_by_differences(y, y_dot, robot.wheel_radius, h, robot.gravity, slope);
    // The differences' error (comment above) is below 1e-6 m/s^2 for these magnitudes.
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(f[i], expected[i], 1e-6) << model << " axis " << i;
  }
}

TEST(Sensors, AtRestOnASlopeTheAccelerometerReadsGravityRotatedByTheChassisAngle) {
  // The trim on a 3 deg slope: v' = pitch'' = 0 (residual 1e-12), so the reading is g turned
  // into the chassis frame, whose axis is tilted by pitch - slope from the true vertical.
  const RobotParams robot;
  for (const std::string model : {"reduced", "full"}) {
    const auto plant = make_plant(model, robot);
    TrimRequest request;
    request.point.slope_rad = 3.0 * kPi / 180.0;
    const Trim trim = find_trim(*plant, request);
    const State y_dot = plant->derivative_at(trim.y, trim.u, trim.load);
    SensorSet sensors;
    const Readings m = ideal_readings(trim.y, y_dot, 0.0, 0.0, sensors, robot.gravity,
                                      request.point.slope_rad);
    const double tilt = trim.y[kPitch] - request.point.slope_rad;
    // Trim residual 1e-12 m/s^2 (and h times 1e-12 rad/s^2): far below 1e-9.
    EXPECT_NEAR(m[kAccelX], -robot.gravity * std::sin(tilt), 1e-9) << model;
    EXPECT_NEAR(m[kAccelY], 0.0, 1e-9) << model;
    EXPECT_NEAR(m[kAccelZ], robot.gravity * std::cos(tilt), 1e-9) << model;
    EXPECT_EQ(m[kGyroPitch], 0.0);
    EXPECT_EQ(m[kGyroYaw], 0.0);
    EXPECT_GT(std::abs(tilt), 0.02) << model;  // the slope matters: the chassis leans uphill
  }
}

TEST(Sensors, InASteadyTurnTheLateralReadingIsTheCentripetalAcceleration) {
  // Steady circle, v = 0.5 m/s, w = 2 rad/s: the chassis leans in at constant pitch, so the
  // lateral specific force is v w (the IMU's own circle adds nothing laterally: its extra
  // radius term h w^2 sin(pitch) lies along a1), and the gyro's chassis axis sees w cos pitch.
  const RobotParams robot;
  for (const std::string model : {"reduced", "full"}) {
    const auto plant = make_plant(model, robot);
    TrimRequest request;
    request.point.v_mps = 0.5;
    request.point.heading_rate_radps = 2.0;
    const Trim trim = find_trim(*plant, request);
    const State y_dot = plant->derivative_at(trim.y, trim.u, trim.load);
    SensorSet sensors;
    sensors.imu_height_m = 0.1;
    const Readings m = ideal_readings(trim.y, y_dot, 0.0, 0.0, sensors, robot.gravity, 0.0);
    EXPECT_NEAR(m[kAccelY], 0.5 * 2.0, 1e-9) << model;
    const double th = trim.y[kPitch], h = 0.1;
    EXPECT_NEAR(m[kAccelX], -h * 4.0 * std::sin(th) * std::cos(th) - robot.gravity * std::sin(th),
                1e-9) << model;
    EXPECT_NEAR(m[kGyroYaw], 2.0 * std::cos(th), 1e-15) << model;
  }
}

TEST(Sensors, EncodersReadTheMotorAngleWithinHalfACountAndOdometryFollows) {
  // Motor angles phi - pitch over many turns both ways: the reading is the centre of its
  // count, so the error is at most half a count (2 pi / 1024 / 2), and s from the two
  // encoders and the pitch, r ((enc_R + enc_L)/2 + pitch), is within r times that.
  const RobotParams robot;
  SensorSet sensors;
  sensors.encoder_counts_per_rev = 1024;
  const double count = 2.0 * kPi / 1024;
  for (int k = -500; k <= 500; ++k) {
    const double s = 0.0137 * k, heading = 0.003 * k, pitch = 0.2 * std::sin(0.1 * k);
    State y = State::Zero();
    y[kPitch] = pitch;
    const double phi_R = (s + 0.5 * robot.wheel_track * heading) / robot.wheel_radius;
    const double phi_L = (s - 0.5 * robot.wheel_track * heading) / robot.wheel_radius;
    const Readings m = ideal_readings(y, State::Zero(), phi_R, phi_L, sensors, 9.81, 0.0);
    ASSERT_LE(std::abs(m[kEncoderR] - (phi_R - pitch)), 0.5 * count * (1 + 1e-9)) << k;
    ASSERT_LE(std::abs(m[kEncoderL] - (phi_L - pitch)), 0.5 * count * (1 + 1e-9)) << k;
    const double odometry = robot.wheel_radius * (0.5 * (m[kEncoderR] + m[kEncoderL]) + pitch);
    ASSERT_LE(std::abs(odometry - s), robot.wheel_radius * 0.5 * count * (1 + 1e-9)) << k;
  }
  // Quantization is real: a reading differs from the exact angle somewhere.
  const Readings one = ideal_readings(State::Zero(), State::Zero(), 0.3, 0.3, sensors, 9.81, 0.0);
  EXPECT_GT(std::abs(one[kEncoderR] - 0.3), 1e-6);
}

TEST(Sensors, GyroBiasWalksAndNoiseIsSeeded) {
  // Bias walk: after n samples at dt, b - b0 ~ N(0, walk^2 n dt); over 4000 seeds the sample
  // variance of the final bias is within 5 sigma = 5 sqrt(2/4000) = 11% of walk^2 t.
  SensorSet sensors;
  sensors.gyro_bias_radps = 0.01;
  sensors.gyro_bias_walk = 0.002;
  double sum = 0.0, sum_sq = 0.0;
  const int seeds = 4000, samples = 100;
  const double dt = 0.01;
  for (int seed = 0; seed < seeds; ++seed) {
    sensors.seed = static_cast<std::uint64_t>(seed);
    SensorNoise noise(sensors);
    Readings m = Readings::Zero();
    for (int k = 0; k < samples; ++k) m = noise.sample(k * dt, Readings::Zero());
    const double drift = m[kGyroPitch] - 0.01;
    sum += drift;
    sum_sq += drift * drift;
  }
  const double expected = 0.002 * 0.002 * (samples - 1) * dt;
  EXPECT_NEAR(sum_sq / seeds, expected, 0.11 * expected);
  EXPECT_NEAR(sum / seeds, 0.0, 5.0 * std::sqrt(expected / seeds));
  sensors.seed = 7;
  SensorNoise a(sensors), b(sensors);
  EXPECT_EQ(a.sample(0.0, Readings::Zero()), b.sample(0.0, Readings::Zero()));
}

}  // namespace
}  // namespace twip
