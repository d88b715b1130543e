#pragma once
/// @file A controller's linearized compensator: what loop analysis closes around the plant
/// (twip/analysis/loop_analysis.hpp, docs/control.md "Loop analysis").
///
/// input:  the measured outputs m the controller reads (dim p): the canonical state (tracking
///         error) for state-feedback kinds, or the linearized sensor readings
///         m = C x + D u (SensorLinearization rows: gyro pitch, gyro yaw, accel_x, encoder R,
///         encoder L) for kinds that read sensors
/// output: u = -(D m + C z) (V), z' = A z + B m (continuous) or z[k+1] = A z[k] + B m[k]
///         (sampled, period T: the controller's own discrete update, its hold and the
///         delay of its measurements are the loop's)
#include <optional>

#include <Eigen/Core>

#include "twip/estimation/sensors.hpp"

namespace twip {

/// A linear controller from m (dim p) to u (dim 2): u = -(D m + C z), with its own state z
/// (dim nz >= 0): z' = A z + B m (continuous) or z[k+1] = A z[k] + B m[k] (sampled).
struct LinearCompensator {
  Eigen::MatrixXd A;  ///< nz x nz
  Eigen::MatrixXd B;  ///< nz x p
  Eigen::MatrixXd C;  ///< m x nz
  Eigen::MatrixXd D;  ///< m x p
};

/// u = -K e: no state. @param[in] K gain (dim m x n).
LinearCompensator state_feedback_compensator(const Eigen::MatrixXd& K);

/// A controller's linear part for one period T (0 = continuous).
struct LinearPart {
  LinearCompensator compensator;
  /// The sensors read (m = the SensorLinearization rows of the *plant* under them: the loop
  /// builds those from the run model), or unset: m is the canonical state.
  std::optional<SensorSet> sensors;
  /// The controller's own measurement delay (s), e.g. sensor_delay: added to the loop's.
  double delay_s = 0.0;
};

}  // namespace twip
