#pragma once
/// @file Scalar metrics of a trajectory (the paper reproduction's table).
#include <optional>

#include "twip/sim/simulate.hpp"

namespace twip {

/// Times are s, angles rad, positions m, voltages V. An empty optional means "never".
struct RunMetrics {
  std::optional<double> pitch_first_zero_crossing_s;  ///< first sign change of pitch
  double pitch_overshoot_rad = 0.0;   ///< max |pitch| after the first crossing (opposite side)
  std::optional<double> pitch_settling_001rad_s;  ///< from then on |pitch| <= 0.01 rad
  std::optional<double> pitch_settling_2pct_s;    ///< from then on |pitch| <= 2% of |pitch(0)|
  double peak_abs_s_m = 0.0;
  std::optional<double> s_settling_1cm_s;  ///< from then on |s - s_final_ref| <= 1 cm (ref 0)
  std::optional<double> s_settling_1mm_s;
  double peak_abs_voltage_V = 0.0;
  /// Voltage oscillation about its mean over the last second: max |V - mean| (both motors).
  double chattering_amplitude_V = 0.0;
  double max_slip_mps = 0.0;
  double max_constraint_error = 0.0;
  bool fell = false;
  bool diverged = false;
  double final_time_s = 0.0;
};

RunMetrics compute_metrics(const Trajectory& trajectory);

}  // namespace twip
