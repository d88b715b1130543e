#pragma once
/// @file Robot sensors: a chassis IMU (gyro, accelerometer) and two wheel encoders.
///
/// Layout: twip/estimation/ holds what a real robot's software has — sensor models, filters,
/// estimating controllers; the simulate loop (src/sim/) only calls sensor_readings() with the
/// plant's state and accelerations. Equations and their derivation: docs/estimation.md.
///
/// input:  canonical state y, its derivative y' = Plant::derivative_at (v', pitch'',
///         heading''), wheel angles (Observation), ground slope, IMU height, gravity
/// output: Readings [gyro_pitch, gyro_yaw, accel_x, accel_y, accel_z, encoder_R, encoder_L]
///         (rad/s, rad/s, m/s^2 x3, rad, rad), chassis axes e1 (forward, normal to the
///         chassis axis), e2 = a2 (left), e3 (along the chassis axis, up).
#include <cstdint>

#include <Eigen/Core>

#include "twip/types.hpp"

namespace twip {

/// Index of each sensor channel in Readings.
enum ReadingIndex : int {
  kGyroPitch = 0,  ///< chassis angular velocity about e2 = pitch rate, rad/s
  kGyroYaw = 1,    ///< about e3 (the chassis axis): heading_rate cos(pitch), rad/s
  kAccelX = 2,     ///< specific force along e1, m/s^2
  kAccelY = 3,     ///< along e2
  kAccelZ = 4,     ///< along e3 (+g upright at rest)
  kEncoderR = 5,   ///< right motor angle phi_R - pitch, quantized, rad
  kEncoderL = 6,   ///< left motor angle phi_L - pitch, quantized, rad
  kReadingCount = 7
};
using Readings = Eigen::Matrix<double, kReadingCount, 1>;

/// The sensor hardware. Noise stds are per sample; 0 = ideal channel.
struct SensorSet {
  double imu_height_m = 0.05;          ///< IMU on the chassis axis, this far above the axle, m
  double gyro_noise_radps = 0.0;       ///< white noise std of each gyro axis, rad/s
  double gyro_bias_radps = 0.0;        ///< constant initial bias of both gyro axes, rad/s
  double gyro_bias_walk = 0.0;         ///< bias random walk, rad/s per sqrt(s)
  double accel_noise_mps2 = 0.0;       ///< white noise std of each accelerometer axis, m/s^2
  double encoder_counts_per_rev = 0.0; ///< counts per motor revolution; 0 = no quantization
  std::uint64_t seed = 0;              ///< noise stream (twip/sim/noise.hpp)
  /// Sample periods, s: each a whole number of control periods T; 0 = every control instant.
  /// Between its samples the loop holds a sensor's last sample (twip/estimation/sensor_timing.hpp).
  double gyro_period_s = 0.0;
  double accel_period_s = 0.0;
  double encoder_period_s = 0.0;
  /// The controller deciding at t_k sees the readings sampled at t_k - delay (a whole number of
  /// control periods, >= 0), or the first ones while t_k < delay; s.
  double delay_s = 0.0;
};

/// Specific force a_P - g at the IMU point P = O + h (sin pitch a1 + cos pitch a3), in chassis
/// axes (e1, e2, e3), m/s^2, exactly (no small-angle step): with theta = pitch, w =
/// heading_rate, heading delta, slope alpha (ground rises along +x, as ExternalLoad):
///   a_x = (v' - h w^2 sin th) cos th + h th'' + g sin(al) cos(de) cos th - g cos(al) sin th
///   a_y = v w + 2 h th' w cos th + h w' sin th - g sin(al) sin(de)
///   a_z = (v' - h w^2 sin th) sin th - h th'^2 + g sin(al) cos(de) sin th + g cos(al) cos th
Eigen::Vector3d specific_force(const State& y, const State& y_dot, double imu_height_m,
                               double gravity_mps2, double ground_slope_rad);

/// Noise-free readings: gyro [pitch_rate, heading_rate cos pitch], specific_force, and the
/// motor angles phi_i - pitch (wheel angles relative to the yaw frame, Observation), floored
/// to whole counts of 2 pi / counts_per_rev when quantized (the encoders read 0 at phi = pitch).
Readings ideal_readings(const State& y, const State& y_dot, double wheel_angle_R_rad,
                        double wheel_angle_L_rad, const SensorSet& sensors, double gravity_mps2,
                        double ground_slope_rad);

/// Noise on ideal readings, sample k (k = 0, 1, ... in the order sampled): white noise
/// std * standard_normal(seed, k, channel) on the gyro and accelerometer channels, plus the gyro
/// bias b_k (b_0 = gyro_bias, b_{k+1} = b_k + gyro_bias_walk sqrt(dt) n_k, its own channels).
/// Encoders are exact up to their quantization.
class SensorNoise {
 public:
  explicit SensorNoise(const SensorSet& sensors);
  /// (sample instant t in s, ideal readings) => measured readings.
  Readings sample(double t_s, const Readings& ideal);

 private:
  SensorSet sensors_;
  std::uint64_t count_ = 0;
  double last_t_s_ = 0.0;
  Eigen::Vector2d bias_;
};

/// The readings a Kalman filter uses, linearized about upright rest on flat ground:
/// m = C x + D u with x the canonical state, u the voltages held while the reading was taken.
/// Rows: gyro pitch, gyro yaw, accel_x (v' + h pitch'' - g pitch), encoder R, encoder L
/// ((s +- D/2 heading)/r - pitch). accel_y, accel_z have no first-order term there.
struct SensorLinearization {
  Eigen::Matrix<double, 5, 6> C;
  Eigen::Matrix<double, 5, 2> D;
  /// The channels of Readings in row order.
  static constexpr int channels[5] = {kGyroPitch, kGyroYaw, kAccelX, kEncoderR, kEncoderL};
};
/// The rows above about upright rest, written once over the scalar type (double here,
/// intervals for the sampled loop's certified robust bound): from the rows of x' = A x + B u
/// (A 6 x 6, B 6 x 2), the IMU's height (m), wheel radius r, track D (m) and gravity g.
template <class Scalar, class MatrixA, class MatrixB, class MatrixC, class MatrixD>
void upright_sensor_rows(const MatrixA& A, const MatrixB& B, double imu_height_m, Scalar r,
                         Scalar D, Scalar g, MatrixC& C, MatrixD& Dm) {
  C.setZero();
  Dm.setZero();
  C(0, kPitchRate) = Scalar(1.0);
  C(1, kHeadingRate) = Scalar(1.0);
  // a_x ~ v' + h pitch'' - g pitch: the accelerations are rows of x' = A x + B u.
  const Scalar h(imu_height_m);
  C.row(2) = A.row(kV) + h * A.row(kPitchRate);
  C(2, kPitch) -= g;
  Dm.row(2) = B.row(kV) + h * B.row(kPitchRate);
  for (int row = 3; row < 5; ++row) {
    const Scalar side(row == 3 ? 1.0 : -1.0);  // right wheel: + D/2 heading
    C(row, kS) = Scalar(1.0) / r;
    C(row, kHeading) = side * Scalar(0.5) * D / r;
    C(row, kPitch) = Scalar(-1.0);
  }
}

/// (continuous linearization about upright rest, sensors, r, D, g) => C, D of the rows above.
SensorLinearization linearize_sensors(const LinearModel& model, const SensorSet& sensors,
                                      double wheel_radius_m, double wheel_track_m,
                                      double gravity_mps2);
/// Per-sample noise variances of the rows above: gyro and accel stds squared, encoders
/// (2 pi / counts_per_rev)^2 / 12 (uniform quantization error); for the Kalman filter.
Eigen::Matrix<double, 5, 1> reading_variances(const SensorSet& sensors);

}  // namespace twip
