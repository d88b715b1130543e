#include "twip/estimation/sensors.hpp"

#include "twip/estimation/sensor_rows_at_trim.hpp"

#include <cmath>

#include "twip/sim/noise.hpp"

namespace twip {
namespace {

constexpr double kTwoPi = 6.283185307179586;

/// Noise channels of standard_normal: 0..4 the white noise of gyro (2) and accelerometer (3),
/// 5..6 the gyro bias walk; apart from the state channels of Measurement (0..5) by the seed.
constexpr int kBiasWalkChannel = 5;

/// The motor angle phi - pitch at the centre of its count (error uniform in +-half a count).
double encoder_angle(double motor_angle_rad, double counts_per_rev) {
  if (!(counts_per_rev > 0.0)) return motor_angle_rad;
  const double count = kTwoPi / counts_per_rev;
  return (std::floor(motor_angle_rad / count) + 0.5) * count;
}

}  // namespace

Eigen::Vector3d specific_force(const State& y, const State& y_dot, double h, double g,
                               double slope) {
  const double th = y[kPitch], th_rate = y[kPitchRate], w = y[kHeadingRate], v = y[kV];
  const double v_dot = y_dot[kV], th_acc = y_dot[kPitchRate], w_dot = y_dot[kHeadingRate];
  const double c = std::cos(th), s = std::sin(th);
  // Gravity in the yaw frame (a1, a2, a3): (-g sin al cos de, g sin al sin de, -g cos al).
  const double g1 = -g * std::sin(slope) * std::cos(y[kHeading]);
  const double g2 = g * std::sin(slope) * std::sin(y[kHeading]);
  const double g3 = -g * std::cos(slope);
  // Acceleration of P in the yaw frame: O's (v' a1 + v w a2) plus the mount point's relative,
  // Coriolis, Euler and centripetal terms (docs/estimation.md).
  const double a1 = v_dot - h * w * w * s;
  const double a2 = v * w + 2.0 * h * th_rate * w * c + h * w_dot * s;
  // Plus h th'' e1 - h th'^2 e3 from the chassis' own rotation; e1 = c a1 - s a3, e3 = s a1 + c a3.
  return {(a1 - g1) * c - (0.0 - g3) * s + h * th_acc,
          a2 - g2,
          (a1 - g1) * s + (0.0 - g3) * c - h * th_rate * th_rate};
}

Readings ideal_readings(const State& y, const State& y_dot, double wheel_angle_R_rad,
                        double wheel_angle_L_rad, const SensorSet& sensors, double gravity_mps2,
                        double ground_slope_rad) {
  Readings m;
  m[kGyroPitch] = y[kPitchRate];
  m[kGyroYaw] = y[kHeadingRate] * std::cos(y[kPitch]);
  m.segment<3>(kAccelX) =
      specific_force(y, y_dot, sensors.imu_height_m, gravity_mps2, ground_slope_rad);
  m[kEncoderR] = encoder_angle(wheel_angle_R_rad - y[kPitch], sensors.encoder_counts_per_rev);
  m[kEncoderL] = encoder_angle(wheel_angle_L_rad - y[kPitch], sensors.encoder_counts_per_rev);
  return m;
}

SensorNoise::SensorNoise(const SensorSet& sensors)
    : sensors_(sensors), bias_(Eigen::Vector2d::Constant(sensors.gyro_bias_radps)) {}

Readings SensorNoise::sample(double t_s, const Readings& ideal) {
  const std::uint64_t k = count_++;
  if (k > 0 && sensors_.gyro_bias_walk != 0.0) {
    const double step = sensors_.gyro_bias_walk * std::sqrt(t_s - last_t_s_);
    for (int i = 0; i < 2; ++i)
      bias_[i] += step * standard_normal(sensors_.seed, k, kBiasWalkChannel + i);
  }
  last_t_s_ = t_s;
  Readings m = ideal;
  for (int i = kGyroPitch; i <= kGyroYaw; ++i) {
    m[i] += bias_[i];
    if (sensors_.gyro_noise_radps != 0.0)
      m[i] += sensors_.gyro_noise_radps * standard_normal(sensors_.seed, k, i);
  }
  if (sensors_.accel_noise_mps2 != 0.0)
    for (int i = kAccelX; i <= kAccelZ; ++i)
      m[i] += sensors_.accel_noise_mps2 * standard_normal(sensors_.seed, k, i);
  return m;
}

SensorLinearization linearize_sensors(const LinearModel& model, const SensorSet& sensors,
                                      double r, double D, double g) {
  SensorLinearization lin;
  upright_sensor_rows(model.A, model.B, sensors.imu_height_m, r, D, g, lin.C, lin.D);
  return lin;
}

SensorLinearization linearize_sensors_at(const LinearModel& model, const SensorSet& sensors,
                                         double r, double D, double g,
                                         const SensorOperatingPoint& at) {
  // At a steady motion v' = pitch'' = heading'' = 0 and pitch' = 0; the rows are the partial
  // derivatives of gyro_yaw = w cos th and of specific_force's a_x there, the accelerations
  // through the model's rows (docs/estimation.md, "Readings about a trim").
  SensorLinearization lin = linearize_sensors(model, sensors, r, D, g);
  const double th = at.y[kPitch], w = at.y[kHeadingRate], de = at.y[kHeading];
  const double h = sensors.imu_height_m, al = at.slope_rad, c = std::cos(th), s = std::sin(th);
  lin.C(1, kHeadingRate) = c;
  lin.C(1, kPitch) = -w * s;
  lin.C.row(2) = c * model.A.row(kV) + h * model.A.row(kPitchRate);
  lin.D.row(2) = c * model.B.row(kV) + h * model.B.row(kPitchRate);
  lin.C(2, kPitch) += -h * w * w * std::cos(2.0 * th) -
                      g * (std::sin(al) * std::cos(de) * s + std::cos(al) * c);
  lin.C(2, kHeadingRate) += -2.0 * h * w * s * c;
  lin.C(2, kHeading) += -g * std::sin(al) * std::sin(de) * c;
  return lin;
}

Eigen::Matrix<double, 5, 1> reading_variances(const SensorSet& sensors) {
  const double count = sensors.encoder_counts_per_rev > 0.0
                           ? kTwoPi / sensors.encoder_counts_per_rev : 0.0;
  const double gyro = sensors.gyro_noise_radps * sensors.gyro_noise_radps;
  const double encoder = count * count / 12.0;
  Eigen::Matrix<double, 5, 1> variances;
  variances << gyro, gyro, sensors.accel_noise_mps2 * sensors.accel_noise_mps2, encoder, encoder;
  return variances;
}

}  // namespace twip
