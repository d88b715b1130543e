#pragma once
/// @file The sensor rows (SensorLinearization) linearized at a steady motion instead of upright
/// rest: what loop analysis about a trim reads (docs/estimation.md, "Readings about a trim").
///
/// input:  the model's linearization at the trim, the sensors, r, D, g, the trim's state and
///         the ground slope
/// output: C, D of the five rows (gyro pitch, gyro yaw, accel_x, encoder R, encoder L) as
///         deviations from their values at the trim
#include "twip/estimation/sensors.hpp"

namespace twip {

/// Where readings are linearized: a steady motion's state (pitch, v, heading, heading_rate;
/// pitch_rate 0) on ground of slope (rad, ExternalLoad's sign); the default is upright rest on
/// flat ground, where linearize_sensors_at equals linearize_sensors.
struct SensorOperatingPoint {
  State y = State::Zero();
  double slope_rad = 0.0;
};

/// The rows at `at`: the derivatives of gyro_yaw = w cos(pitch) and of specific_force's a_x at
/// (y, accelerations 0), the accelerations v', pitch'' through the model's rows (model: the
/// linearization at that trim); gyro pitch and the encoders are linear already.
SensorLinearization linearize_sensors_at(const LinearModel& model, const SensorSet& sensors,
                                         double wheel_radius_m, double wheel_track_m,
                                         double gravity_mps2, const SensorOperatingPoint& at);

}  // namespace twip
