#pragma once
/// @file Measured vs model: the controller run on the model from a log's initial state, the
/// run sampled at the log's instants, NRMSE per measured channel (docs/identification.md).
#include <string>
#include <vector>

#include <Eigen/Core>

#include "twip/experiment/run_pipeline.hpp"
#include "twip/identification/log.hpp"

namespace twip {

struct Comparison {
  std::vector<std::string> channels;  ///< the log's measured state channels
  Eigen::VectorXd t_s;                ///< the log's instants the run covers
  Eigen::MatrixXd measured, simulated;  ///< one row per instant, one column per channel
  /// RMS(measured - simulated) / RMS(measured - its mean), per channel: 0 perfect, 1 no
  /// better than the mean (NaN for a channel that never moves).
  std::vector<double> nrmse;
  PipelineRun run;  ///< the simulated run (its trajectory, metrics, description)
};

/// Runs `spec` (its model, robot, controller; its scenario's initial state, duration and
/// output period are replaced: the log's first measured state, unmeasured channels 0, the
/// log's span, and min(0.01 s, the log's median interval)) through run_pipeline, then
/// interpolates the run linearly onto the log's instants. A run that falls or diverges
/// before the log ends is compared over the part it covers; its status says so. The log's
/// reference and disturbances are not in the log format: the run follows the controller's
/// own reference, without disturbances.
Comparison compare_with_log(const IdentificationLog& log, RunSpecification spec);

}  // namespace twip
