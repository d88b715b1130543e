#pragma once
/// @file When the robot's sensors are sampled and how late their readings arrive.
///
/// A real embedded loop runs at the control period T; each sensor is read every n-th control
/// instant (n >= 1 whole), and the software holds a sensor's last sample until the next one
/// (docs/estimation.md, "Sample rates and delay"). Readings may reach the controller d whole
/// control periods after they were sampled (a bus or a filter's latency).
///
/// input:  SensorSet periods and delay (s), control period T (s), control step k = t_k / T
/// output: which channels are fresh at step k; the readings the controller sees at step k
#include <array>
#include <deque>
#include <string>

#include "twip/estimation/sensors.hpp"

namespace twip {

/// Fresh (newly sampled) flag of each Readings channel.
using FreshChannels = std::array<bool, kReadingCount>;

/// The sensor timing in whole control periods.
struct SensorSchedule {
  long gyro = 1;     ///< control periods per gyro sample (both axes)
  long accel = 1;    ///< per accelerometer sample (three axes)
  long encoder = 1;  ///< per encoder sample (both wheels)
  long delay = 0;    ///< control periods between a sample and its use
  /// lcm of the three sample divisors: the sampling pattern repeats with this many steps.
  long hyperperiod() const;
  /// (control step k >= 0) => the channels sampled at step k (those whose divisor divides k):
  /// all at k = 0.
  FreshChannels fresh(long k) const;
  /// True when every sensor is sampled at every control instant.
  bool every_instant() const { return gyro == 1 && accel == 1 && encoder == 1; }
};

/// (value in s, control period T > 0 in s) => value / T when it is a whole number >= 0 within
/// round-off (1e-9 relative), else -1.
long whole_control_periods(double value_s, double control_period_s);

/// (sensors, T > 0 in s) => the schedule; a period 0 means every control instant.
/// Throws std::invalid_argument "gyro_period 0.003: must be 0 or a positive whole multiple of
/// the control period 0.005" (the key of SensorSet's field) when a period or the delay is not.
SensorSchedule sensor_schedule(const SensorSet& sensors, double control_period_s);

/// The sensor hardware as the loop runs it: noise (SensorNoise), sample-and-hold at each
/// sensor's own rate and the delay queue. Sample k of SensorNoise is drawn at every control
/// instant; a channel not due keeps its last sample (and discards the draw), so a set with all
/// periods 0 and no delay gives exactly the readings of SensorNoise alone.
class SampledSensors {
 public:
  SampledSensors(const SensorSet& sensors, double control_period_s);
  /// (control step k = 0, 1, ... in order, its instant t in s, ideal readings at t) => the
  /// readings the controller sees at step k: those sampled at step max(k - delay, 0).
  Readings read(long k, double t_s, const Readings& ideal);
  const SensorSchedule& schedule() const { return schedule_; }

 private:
  SensorSchedule schedule_;
  SensorNoise noise_;
  Readings held_ = Readings::Zero();  ///< each channel's last sample
  std::deque<Readings> queue_;        ///< sampled readings not yet seen, oldest first
};

}  // namespace twip
