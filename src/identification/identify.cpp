/// @file Grey-box identification with Ceres (twip/identification/identify.hpp).
#include "twip/identification/identify.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <ceres/ceres.h>
#include <Eigen/SVD>

#include "prediction.hpp"
#include "twip/errors.hpp"
#include "twip/format.hpp"
#include "verdict.hpp"

namespace twip {
namespace {

using identification::OneStepPredictor;
using Weights = std::array<double, 6>;

/// The fitted keys' table entries; refuses unknown, repeated and zero-valued keys.
std::vector<const ParamField*> fit_fields(const IdentificationProblem& problem) {
  if (problem.fit_keys.empty())
    throw input_error(problem.source, "--fit", "", "name at least one robot-file key to fit");
  std::vector<const ParamField*> fields;
  for (const std::string& key : problem.fit_keys) {
    const ParamField* field = find_robot_param(key);
    if (!field) throw input_error(problem.source, "--fit", key, unknown_robot_param_problem(key));
    if (std::find(fields.begin(), fields.end(), field) != fields.end())
      throw input_error(problem.source, "--fit", key, "a key named twice");
    if (!(problem.nominal.*field->member != 0.0))
      throw input_error(problem.source, "--fit", key,
                        "its nominal value is 0: the fit scales each key by its nominal value, "
                        "so give it a nonzero starting value in the robot file");
    fields.push_back(field);
  }
  return fields;
}

/// The robot with fitted key i at theta[i] times its nominal value.
RobotParams robot_at(const RobotParams& nominal, const std::vector<const ParamField*>& fields,
                     const double* theta) {
  RobotParams robot = nominal;
  for (size_t i = 0; i < fields.size(); ++i)
    robot.*fields[i]->member = theta[i] * (nominal.*fields[i]->member);
  return robot;
}

/// Ceres' residual functor: all intervals of all logs in one block (one plant per thread
/// per evaluation, not one per interval).
struct PredictionResiduals {
  const OneStepPredictor& predictor;
  const RobotParams& nominal;
  const std::vector<const ParamField*>& fields;
  const Weights& weight;
  int threads;
  bool operator()(double const* const* theta, double* residual) const {
    return predictor.residuals(robot_at(nominal, fields, theta[0]), weight, threads, residual);
  }
};

struct Solved {
  Eigen::VectorXd residual;
  Eigen::MatrixXd jacobian;  ///< d residual / d theta (scaled keys)
  int iterations = 0;
  std::string termination;
};

/// Levenberg-Marquardt from theta (updated in place), then the residuals and the Jacobian
/// at the optimum (the same central differences the solver used).
Solved solve(const OneStepPredictor& predictor, const IdentificationProblem& problem,
             const std::vector<const ParamField*>& fields, const Weights& weight,
             std::vector<double>& theta) {
  using Cost = ceres::DynamicNumericDiffCostFunction<PredictionResiduals, ceres::CENTRAL>;
  auto* cost = new Cost(new PredictionResiduals{predictor, problem.nominal, fields, weight, problem.threads});
  cost->AddParameterBlock(static_cast<int>(theta.size()));
  cost->SetNumResiduals(static_cast<int>(predictor.size()));
  ceres::Problem ceres_problem;
  ceres_problem.AddResidualBlock(cost, nullptr, theta.data());
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.max_num_iterations = 100;
  // Tight: a noise-free log's optimum is a near-zero cost, reached to ~1e-10 in the keys.
  options.function_tolerance = 1e-14;
  options.parameter_tolerance = 1e-12;
  options.gradient_tolerance = 1e-16;
  options.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &ceres_problem, &summary);
  Solved out;
  out.iterations = static_cast<int>(summary.iterations.size());
  out.termination = ceres::TerminationTypeToString(summary.termination_type);
  if (summary.termination_type == ceres::FAILURE || summary.termination_type == ceres::USER_FAILURE)
    throw SimulationError("identification: the solver failed: " + summary.message);
  double total = 0.0;
  std::vector<double> r;
  ceres::CRSMatrix crs;
  ceres_problem.Evaluate(ceres::Problem::EvaluateOptions(), &total, &r, nullptr, &crs);
  out.residual = Eigen::Map<Eigen::VectorXd>(r.data(), static_cast<Eigen::Index>(r.size()));
  out.jacobian = Eigen::MatrixXd::Zero(crs.num_rows, crs.num_cols);
  for (int row = 0; row < crs.num_rows; ++row)
    for (int j = crs.rows[static_cast<size_t>(row)]; j < crs.rows[static_cast<size_t>(row) + 1]; ++j)
      out.jacobian(row, crs.cols[static_cast<size_t>(j)]) = crs.values[static_cast<size_t>(j)];
  return out;
}

/// Each channel's residual RMS (in its unit) from weighted residuals.
Weights channel_rms(const OneStepPredictor& predictor, const Eigen::VectorXd& r, const Weights& w) {
  Weights sum{}, count{};
  for (long e = 0; e < predictor.size(); ++e) {
    const auto c = static_cast<size_t>(predictor.channel(e));
    sum[c] += std::pow(r[e] * w[c], 2);
    count[c] += 1;
  }
  for (size_t c = 0; c < 6; ++c) sum[c] = count[c] > 0 ? std::sqrt(sum[c] / count[c]) : 0.0;
  return sum;
}

std::vector<const IdentificationLog*> pointers(const std::vector<IdentificationLog>& logs) {
  std::vector<const IdentificationLog*> out;
  for (const IdentificationLog& log : logs) out.push_back(&log);
  return out;
}

/// The one-step predictor starts each interval from the measured state, which has no gap
/// angle: a robot with gear backlash cannot be predicted from a log (docs/identification.md).
void refuse_play(const RobotParams& robot, const std::string& source) {
  if (robot.gear_backlash != 0.0)
    throw input_error(source, "gear_backlash", format_number(robot.gear_backlash),
                      "identification predicts from the logged state, which has no gear gap "
                      "angle; identify with gear_backlash 0 (a play in the data shows as a worse "
                      "validation NRMSE, docs/identification.md)");
}

}  // namespace

PredictionFit prediction_fit(const std::string& model, const RobotParams& robot,
                             const ModelOptions& options, const IdentificationLog& log) {
  refuse_play(robot, log.source);
  const OneStepPredictor predictor(model, options, {&log});
  Weights ones;
  ones.fill(1.0);
  Eigen::VectorXd r(predictor.size());
  if (!predictor.residuals(robot, ones, 1, r.data()))
    throw SimulationError(log.source + ": the " + model + " model's prediction is not finite");
  const Weights rms = channel_rms(predictor, r, ones), change = predictor.change_rms();
  PredictionFit fit{log.source, {}, {}, predictor.intervals()};
  for (int c : predictor.channels()) {
    fit.channels.push_back(state_names()[static_cast<size_t>(c)]);
    const double d = change[static_cast<size_t>(c)];
    fit.nrmse.push_back(d > 0 ? rms[static_cast<size_t>(c)] / d : 0.0);
  }
  return fit;
}

IdentificationResult identify(const IdentificationProblem& problem,
                              const std::vector<IdentificationLog>& logs,
                              const std::vector<IdentificationLog>& validation) {
  const std::vector<const ParamField*> fields = fit_fields(problem);
  refuse_play(problem.nominal, problem.source);  // also --fit gear_backlash (its start is not 0)
  make_plant(problem.model, problem.nominal, problem.options, "--model");  // names, options
  const OneStepPredictor predictor(problem.model, problem.options, pointers(logs));
  if (predictor.intervals() <= static_cast<long>(fields.size()))
    throw input_error(problem.source, "--log", logs.empty() ? "" : logs.front().source,
                      "too few usable intervals (" + std::to_string(predictor.intervals()) +
                          ") for " + std::to_string(fields.size()) + " keys");
  // Stage 1 weights each channel by its measured one-step change (units made comparable);
  // stage 2 by its residual RMS at the stage-1 optimum: the maximum-likelihood weights for
  // independent Gaussian channel errors of unknown variance (docs/identification.md).
  Weights weight = predictor.change_rms();
  for (double& w : weight) w = w > 0 ? w : 1.0;
  std::vector<double> theta(fields.size(), 1.0);
  Solved first = solve(predictor, problem, fields, weight, theta);
  const Weights rms = channel_rms(predictor, first.residual, weight);
  // The floor keeps a channel the model predicts exactly (noise-free logs) finite.
  for (size_t c = 0; c < 6; ++c) weight[c] = std::max(rms[c], 1e-9 * weight[c]);
  Solved second = solve(predictor, problem, fields, weight, theta);
  second.iterations += first.iterations;
  IdentificationResult result =
      identification::assess(fields, problem.nominal, theta, second.jacobian, second.residual,
                             predictor.interval_starts());
  result.iterations = second.iterations;
  result.termination = second.termination;
  for (int c : predictor.channels()) {
    result.channels.push_back(state_names()[static_cast<size_t>(c)]);
    result.channel_weights.push_back(weight[static_cast<size_t>(c)]);
  }
  result.fitted = robot_at(problem.nominal, fields, theta.data());
  validate_robot_params(result.fitted, "identification result");
  for (const IdentificationLog& log : logs)
    result.fit.push_back(prediction_fit(problem.model, result.fitted, problem.options, log));
  for (const IdentificationLog& log : validation)
    result.validation.push_back(prediction_fit(problem.model, result.fitted, problem.options, log));
  return result;
}

}  // namespace twip
