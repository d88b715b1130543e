#pragma once
/// @file Measured vs model: the controller run on the model from a log's initial state, the
/// run sampled at the log's instants, NRMSE per measured channel (docs/identification.md).
#include <limits>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "twip/experiment/run_pipeline.hpp"
#include "twip/identification/log.hpp"

namespace twip {

struct Comparison {
  std::vector<std::string> channels;  ///< the log's state channels, then its sensor channels
  Eigen::VectorXd t_s;                ///< the log's instants the run covers
  Eigen::MatrixXd measured, simulated;  ///< one row per instant, one column per channel
  /// RMS(measured - simulated) / RMS(measured - its mean), per channel: 0 perfect, 1 no
  /// better than the mean (NaN for a channel that never moves).
  std::vector<double> nrmse;
  PipelineRun run;  ///< the simulated run (its trajectory, metrics, description)
  /// The log's reference columns the run followed (log_reference_columns() names); empty:
  /// the controller's own reference.
  std::vector<std::string> reference_columns;
};

/// A logged step in s_ref or heading_ref: a value further than this (m or rad) from the
/// integral of v_ref or heading_rate_ref since the previous reference point. Far below any
/// commanded step, far above the rounding of a 12-digit log or a float32 integrator.
inline constexpr double kReferenceStepTolerance = 1e-6;

/// How early, in the log's shortest interval, a logged reference change takes effect: a
/// control instant within round-off of its row (instants accumulate rounding, 1e-14 s) sees
/// it, and 1e-6 intervals is far below any timing a controller resolves.
inline constexpr double kReferenceLead = 1e-6;

/// The reference the log's reference columns describe, times from the log's first row: v_ref
/// and heading_rate_ref held from each row to the next (as the voltages); s and heading their
/// integrals, stepping to s_ref / heading_ref where those are logged and differ from the
/// integral by more than kReferenceStepTolerance. Without s_ref (heading_ref) the reference
/// starts at the log's first s (heading), measured or 0: the robot starts on its reference.
/// One point per change, kReferenceLead intervals before its row. nullopt when the log has no reference column. Throws InputError
/// naming the log when it needs more than the scenario's 10000 reference points.
std::optional<Reference> reference_from_log(const IdentificationLog& log);

/// The scenario disturbances of the log's load columns (log_load_columns()): a force pulse and
/// a torque pulse per stretch of rows holding the same nonzero load, times from the log's first
/// row. Empty without load columns. Throws InputError naming the log beyond kMaxDisturbances.
std::vector<Disturbance> disturbances_from_log(const IdentificationLog& log);

/// Runs `spec` (its model, robot, controller; its scenario's initial state, duration and
/// output period are replaced: the log's first measured state, unmeasured channels 0, the
/// log's span, and min(0.01 s, the log's median interval)) through run_pipeline, then
/// interpolates the run linearly onto the log's instants. A run that falls or diverges
/// before the log ends is compared over the part it covers; its status says so. With reference
/// columns the run follows reference_from_log() (the scenario's reference: it replaces the
/// controller's), else the controller's own reference. The log's load columns become the run's
/// disturbances (disturbances_from_log; without them, the run has none). A log without the full state (v, pitch, pitch_rate, heading_rate) starts
/// from the Kalman predictor's estimate of its first state (initial_state_estimate, spec's
/// robot). Sensor channels are compared with twip's noise-free sensor model of the run
/// (ideal_readings; the accelerometer at `imu_height_m`, required when the log has one; each
/// encoder shifted to start at the logged value, its zero being arbitrary).
Comparison compare_with_log(const IdentificationLog& log, RunSpecification spec,
                            double imu_height_m = std::numeric_limits<double>::quiet_NaN());

}  // namespace twip
