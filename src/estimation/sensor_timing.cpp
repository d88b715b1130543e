#include "twip/estimation/sensor_timing.hpp"

#include <cmath>
#include <numeric>
#include <stdexcept>

#include "twip/format.hpp"

namespace twip {

long SensorSchedule::hyperperiod() const {
  return std::lcm(std::lcm(gyro, accel), encoder);
}

FreshChannels SensorSchedule::fresh(long k) const {
  FreshChannels fresh{};
  const bool gyro_due = k % gyro == 0, accel_due = k % accel == 0, encoder_due = k % encoder == 0;
  fresh[kGyroPitch] = fresh[kGyroYaw] = gyro_due;
  fresh[kAccelX] = fresh[kAccelY] = fresh[kAccelZ] = accel_due;
  fresh[kEncoderR] = fresh[kEncoderL] = encoder_due;
  return fresh;
}

long whole_control_periods(double value_s, double control_period_s) {
  if (!(control_period_s > 0.0) || !std::isfinite(value_s) || !(value_s >= 0.0)) return -1;
  const double ratio = value_s / control_period_s;
  if (ratio > 1e9) return -1;
  const double whole = std::round(ratio);
  if (value_s > 0.0 && whole == 0.0) return -1;  // e.g. 1e-12 s: not 0 (every instant), no multiple
  if (std::abs(ratio - whole) > 1e-9 * std::max(1.0, whole)) return -1;
  return static_cast<long>(whole);
}

namespace {

/// Control periods per sample of a sensor period (0 = every instant), or throws.
long divisor(const char* key, double period_s, double control_period_s) {
  const long n = whole_control_periods(period_s, control_period_s);
  if (n < 0)
    throw std::invalid_argument(std::string(key) + " " + format_number(period_s) +
                                ": must be 0 or a positive whole multiple of the control period " +
                                format_number(control_period_s));
  return n == 0 ? 1 : n;
}

}  // namespace

SensorSchedule sensor_schedule(const SensorSet& sensors, double control_period_s) {
  SensorSchedule schedule;
  schedule.gyro = divisor("gyro_period", sensors.gyro_period_s, control_period_s);
  schedule.accel = divisor("accel_period", sensors.accel_period_s, control_period_s);
  schedule.encoder = divisor("encoder_period", sensors.encoder_period_s, control_period_s);
  schedule.delay = whole_control_periods(sensors.delay_s, control_period_s);
  if (schedule.delay < 0)
    throw std::invalid_argument("sensor_delay " + format_number(sensors.delay_s) +
                                ": must be a whole multiple (>= 0) of the control period " +
                                format_number(control_period_s));
  return schedule;
}

SampledSensors::SampledSensors(const SensorSet& sensors, double control_period_s)
    : schedule_(sensor_schedule(sensors, control_period_s)), noise_(sensors) {}

Readings SampledSensors::read(long k, double t_s, const Readings& ideal) {
  const Readings drawn = noise_.sample(t_s, ideal);
  const FreshChannels fresh = schedule_.fresh(k);
  for (int i = 0; i < kReadingCount; ++i)
    if (fresh[i]) held_[i] = drawn[i];
  queue_.push_back(held_);
  // Front = the sample of step max(k - delay, 0): drop older ones once delay + 1 are queued.
  while (static_cast<long>(queue_.size()) > schedule_.delay + 1) queue_.pop_front();
  return queue_.front();
}

}  // namespace twip
