#pragma once
// The keys shared by the controller kinds that read sensors (lqg.cpp, complementary.cpp):
// the sensor set, and the estimator's geometry from the design robot (twip/estimation/).
#include <string>

#include "kind.hpp"
#include "twip/estimation/lqg.hpp"
#include "twip/estimation/sensors.hpp"

namespace twip {

/// What every sensing kind holds besides its own options.
struct SensingOptions {
  /// Defaults: a MEMS IMU 5 cm above the axle (gyro 0.005 rad/s, accelerometer 0.05 m/s^2
  /// per sample) and 1024-count motor encoders.
  SensorSet sensors;
  long sensor_seed = 1;  ///< the sensors' noise stream (SensorSet::seed)
  SensingOptions();
  /// sensors with seed = sensor_seed.
  SensorSet sensor_set() const;
};

/// imu_height, gyro_noise, gyro_bias, gyro_bias_walk, accel_noise, encoder_counts,
/// gyro_period, accel_period, encoder_period, sensor_delay, sensor_seed.
schema::Section<SensingOptions> sensing_keys();
/// The estimator's geometry: r, D and g of the robot the spec is designed on
/// (ControllerSpec::design_robot), so the filter's model is the design model's robot.
EstimatorGeometry estimator_geometry(const ControllerSpec& spec);
/// Throws InputError (source, the spec's key) for a value out of range (a sweep's), and for a
/// sample period or delay that is not a whole number of the spec's control_dt.
void validate_sensing(const SensingOptions& o, const ControllerSpec& spec,
                      const std::string& source);
/// The keys every sensing kind starts with: the lqr weights Q, R, then sensing_keys().
template <class O>
schema::Section<O> lqr_and_sensing_keys() {
  schema::Section<O> keys = schema::nested<O>(lqr_weight_keys(), &O::lqr);
  for (auto& key : schema::nested<O>(sensing_keys(), &O::sensing)) keys.push_back(key);
  return keys;
}
/// validate_lqr_weights and validate_sensing.
void validate_lqr_and_sensing(const LqrWeights& lqr, const SensingOptions& sensing,
                              const ControllerSpec& spec, const std::string& source);
/// Throws InputError (source, control_dt) unless the spec is sampled: sensors are read at
/// control instants.
void require_sampled(const ControllerSpec& spec, const std::string& source);


}  // namespace twip
