#pragma once
// The sensor set the sensing tests share: the lqg kind's example hardware.
#include <cstdint>

#include "twip/estimation/sensors.hpp"

namespace twip::testing {

/// Realistic IMU noise (gyro 0.005 rad/s, accelerometer 0.05 m/s^2 per sample, 5 cm above the
/// axle) and 1024-count encoders, on noise stream `seed`.
inline SensorSet noisy_sensors(std::uint64_t seed) {
  SensorSet sensors;
  sensors.gyro_noise_radps = 0.005;
  sensors.accel_noise_mps2 = 0.05;
  sensors.encoder_counts_per_rev = 1024;
  sensors.imu_height_m = 0.05;
  sensors.seed = seed;
  return sensors;
}

}  // namespace twip::testing
