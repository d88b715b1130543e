// Keys of the sensor set and the estimator geometry from the design robot, shared by the
// sensing controller kinds.
#include "sensing_keys.hpp"

#include <cmath>

#include "twip/errors.hpp"
#include "twip/estimation/sensor_timing.hpp"
#include "twip/format.hpp"

namespace twip {
namespace {

using O = SensingOptions;

/// A number of the sensor set (a member of SensorSet), >= 0.
schema::Key<O> sensor_number(const std::string& name, double SensorSet::*member,
                             const std::string& unit, const std::string& doc) {
  return {name, unit, doc, false,
          [member](const schema::Field& f, O& o) {
            const double v = f.number();
            if (!(v >= 0)) f.fail("must be >= 0");
            o.sensors.*member = v;
          },
          [member](const O& o) { return nlohmann::json(o.sensors.*member); }, {},
          [member](O& o, long index) { return index < 0 ? &(o.sensors.*member) : nullptr; }};
}

/// The sensor set's numbers by key (each >= 0); the timing ones (sensor_timing.hpp) are also
/// a whole number of control periods.
struct SensorNumber {
  const char* name;
  double SensorSet::*member;
  const char* unit;
  const char* doc;
  bool whole_control_periods = false;
};
constexpr SensorNumber kSensorNumbers[] = {
    {"imu_height", &SensorSet::imu_height_m, "m",
     "IMU on the chassis axis, this far above the axle, >= 0"},
    {"gyro_noise", &SensorSet::gyro_noise_radps, "rad/s",
     "white-noise std of each gyro axis per sample, >= 0"},
    {"gyro_bias", &SensorSet::gyro_bias_radps, "rad/s",
     "initial bias of both gyro axes, >= 0 (the filters do not estimate it)"},
    {"gyro_bias_walk", &SensorSet::gyro_bias_walk, "rad/s/sqrt(s)", "gyro bias random walk, >= 0"},
    {"accel_noise", &SensorSet::accel_noise_mps2, "m/s^2",
     "white-noise std of each accelerometer axis per sample, >= 0"},
    {"encoder_counts", &SensorSet::encoder_counts_per_rev, "",
     "encoder counts per motor revolution; 0 = unquantized"},
    {"gyro_period", &SensorSet::gyro_period_s, "s",
     "gyro sample period: 0 (every control instant) or a whole multiple of control_dt; held "
     "between samples", true},
    {"accel_period", &SensorSet::accel_period_s, "s",
     "accelerometer sample period: 0 or a whole multiple of control_dt; held between samples",
     true},
    {"encoder_period", &SensorSet::encoder_period_s, "s",
     "encoder sample period: 0 or a whole multiple of control_dt; held between samples", true},
    {"sensor_delay", &SensorSet::delay_s, "s",
     "the controller at t sees the readings sampled at t - sensor_delay: a whole multiple of "
     "control_dt, >= 0 (the filters do not compensate it)", true}};

}  // namespace

SensingOptions::SensingOptions() {
  sensors.gyro_noise_radps = 0.005;
  sensors.accel_noise_mps2 = 0.05;
  sensors.encoder_counts_per_rev = 1024;
}

SensorSet SensingOptions::sensor_set() const {
  SensorSet s = sensors;
  s.seed = static_cast<std::uint64_t>(sensor_seed);
  return s;
}

schema::Section<O> sensing_keys() {
  schema::Section<O> keys;
  for (const SensorNumber& n : kSensorNumbers)
    keys.push_back(sensor_number(n.name, n.member, n.unit, n.doc));
  keys.push_back(schema::whole_number<O>("sensor_seed", &O::sensor_seed, 0, 1L << 53,
                                         "seed of the sensors' noise stream"));
  return keys;
}

EstimatorGeometry estimator_geometry(const ControllerSpec& spec) {
  const RobotParams& robot = spec.design_robot;
  return {robot.wheel_radius, robot.wheel_track, robot.gravity};
}

void validate_sensing(const SensingOptions& o, const ControllerSpec& spec,
                      const std::string& source) {
  for (const SensorNumber& number : kSensorNumbers) {
    const double v = o.sensors.*number.member;
    if (!std::isfinite(v) || !(v >= 0))
      throw input_error(source, key_of(spec, number.name), format_number(v), "must be >= 0");
  }
  // A fraction of a count (0.5, 1e-300) is no encoder: its quantum would exceed a revolution.
  const double counts = o.sensors.encoder_counts_per_rev;
  if (counts != 0.0 && !(counts >= 1.0 && counts <= 1e9 && std::floor(counts) == counts))
    throw input_error(source, key_of(spec, "encoder_counts"), format_number(counts),
                      "must be 0 (unquantized) or a whole number of counts per revolution from 1 to 1e9");
  const double T = spec.options.sample_period_s;
  if (!(T > 0.0)) return;  // require_sampled refuses it when built
  for (const SensorNumber& number : kSensorNumbers) {
    const double v = o.sensors.*number.member;
    if (number.whole_control_periods && whole_control_periods(v, T) < 0)
      throw input_error(source, key_of(spec, number.name), format_number(v),
                        "must be 0 or a whole multiple of control_dt " + format_number(T) +
                            " (sensors are read at control instants)");
  }
}

void validate_lqr_and_sensing(const LqrWeights& lqr, const SensingOptions& sensing,
                              const ControllerSpec& spec, const std::string& source) {
  validate_lqr_weights(lqr, spec, source);
  validate_sensing(sensing, spec, source);
}

void require_sampled(const ControllerSpec& spec, const std::string& source) {
  if (!(spec.options.sample_period_s > 0.0))
    throw input_error(source, key_of(spec, "control_dt"), format_number(spec.options.sample_period_s),
                      spec.type + " reads sensors at control instants: needs control_dt > 0");
}

}  // namespace twip
