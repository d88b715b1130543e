#pragma once
// Experiment results handed from the runner to the report writers.
#include <string>
#include <vector>

#include "twip/experiment/experiment.hpp"
#include "twip/sim/metrics.hpp"

namespace twip::report {

struct RunRecord {
  std::string model;
  std::string controller;
  std::string status;  ///< ok, fell, diverged, error
  std::string reason;
  RunMetrics metrics;
  std::string trajectory_csv;  ///< relative to the output folder; empty if none
  IntegratorStats stats;
  std::vector<double> pitch_rad, s_m;  ///< at the output samples, for model comparisons
};

struct SplitRecord {
  std::string model;
  std::vector<double> balance_poles, heading_poles;
  std::string status;
  RunMetrics metrics;
};

struct DesignRecord {
  std::string model;       ///< the model run on
  std::string controller;
  std::string design_model;
  GainMatrix K;            ///< state-feedback part (the pismc K); zero for none
  Eigen::VectorXcd closed_loop_poles;  ///< eig(A_run - B_run K) on the run model's linearization
};

struct Results {
  const Experiment* experiment = nullptr;
  std::vector<std::pair<std::string, LinearModel>> linearizations;
  std::vector<DesignRecord> designs;
  std::vector<RunRecord> runs;
  std::vector<SplitRecord> splits;
  std::vector<std::string> figures;  ///< PNG files written, relative to the output folder
};

/// The paper-reproduction report: each claim of Nawawi et al. beside the measured figure.
std::string paper_report_markdown(const Results& results);
/// A generic report: linearizations, gains and the metrics table.
std::string generic_report_markdown(const Results& results);

}  // namespace twip::report
