/// @file Grey-box identification with Ceres (twip/identification/identify.hpp).
#include "twip/identification/identify.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <ceres/ceres.h>
#include <Eigen/QR>
#include <Eigen/SVD>

#include "prediction.hpp"
#include "twip/errors.hpp"
#include "twip/format.hpp"
#include "verdict.hpp"

namespace twip {
namespace {

using identification::ChannelWeights;
using identification::Predictor;
using identification::PredictorChoice;
using Weights = ChannelWeights;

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
  const Predictor& predictor;
  const RobotParams& nominal;
  const std::vector<const ParamField*>& fields;
  const Weights& weight;
  int threads;
  /// theta[0]: the scaled keys, then the Kalman logs' scaled initial states.
  bool operator()(double const* const* theta, double* residual) const {
    return predictor.residuals(robot_at(nominal, fields, theta[0]), weight, theta[0] + fields.size(),
                               threads, residual);
  }
};

struct Solved {
  Eigen::VectorXd residual;
  Eigen::MatrixXd jacobian;  ///< d residual / d theta (scaled keys)
  int iterations = 0;
  std::string termination;
};

/// Levenberg-Marquardt from theta (the scaled keys, then the initial states; updated in
/// place), then the residuals and the Jacobian at the optimum (the same central differences
/// the solver used).
Solved solve(const Predictor& predictor, const IdentificationProblem& problem,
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
Weights channel_rms(const Predictor& predictor, const Eigen::VectorXd& r, const Weights& w) {
  Weights sum{}, count{};
  for (long e = 0; e < predictor.size(); ++e) {
    const auto c = static_cast<size_t>(predictor.channel(e));
    sum[c] += std::pow(r[e] * w[c], 2);
    count[c] += 1;
  }
  for (size_t c = 0; c < sum.size(); ++c) sum[c] = count[c] > 0 ? std::sqrt(sum[c] / count[c]) : 0.0;
  return sum;
}

/// Stage 1 weights each channel by its measured change over a predicted step (units made
/// comparable; 1 for a channel that never moves).
Weights change_weights(const Predictor& predictor) {
  Weights weight = predictor.change_rms();
  for (double& w : weight) w = w > 0 ? w : 1.0;
  return weight;
}

/// Stage 2 weights each channel by its residual RMS at the stage-1 optimum: the maximum-
/// likelihood weights for independent Gaussian channel errors of unknown variance (and the
/// Kalman predictor's measurement noise). The floor keeps a channel the model predicts
/// exactly (noise-free logs) finite.
Weights residual_weights(const Predictor& predictor, const Eigen::VectorXd& r, const Weights& w) {
  const Weights rms = channel_rms(predictor, r, w);
  Weights out;
  for (size_t c = 0; c < out.size(); ++c) out[c] = std::max(rms[c], 1e-9 * w[c]);
  return out;
}

/// The keys' columns of the Jacobian with the initial states' columns projected out
/// (Frisch-Waugh-Lovell): the keys' covariance, standard errors and verdict are then those
/// of the joint fit, with the initial states as nuisance parameters.
Eigen::MatrixXd keys_jacobian(const Eigen::MatrixXd& J, Eigen::Index keys) {
  const Eigen::MatrixXd Jk = J.leftCols(keys), Jn = J.rightCols(J.cols() - keys);
  if (Jn.cols() == 0) return Jk;
  const Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> nuisance(Jn);
  return Jk - Jn * nuisance.solve(Jk);
}

PredictorChoice predictor_choice(const IdentificationProblem& problem) {
  const auto& names = identification_predictors();
  for (size_t i = 0; i < names.size(); ++i)
    if (problem.predictor == names[i]) return static_cast<PredictorChoice>(i);
  throw input_error(problem.source, "predictor", problem.predictor,
                    std::string("expected ") + names[0] + ", " + names[1] + " or " + names[2]);
}

Predictor make_predictor(const IdentificationProblem& problem, const std::vector<const IdentificationLog*>& logs) {
  return Predictor(problem.model, problem.options, problem.nominal, logs, predictor_choice(problem),
                   problem.imu_height_m);
}

/// The Kalman logs' initial states fitted with the robot (problem.nominal) fixed, through the
/// fit's two weighting stages (the filter's gain depends on its channels' noise; one-step
/// predictions depend on neither), with the weights and residuals at the end.
struct InitialStates {
  std::vector<double> x0;
  Weights weight;
  Eigen::VectorXd residual;
};
InitialStates fit_initial_states(const Predictor& predictor, const IdentificationProblem& problem,
                                 const std::string& source) {
  InitialStates out{predictor.initial_guess(), change_weights(predictor), Eigen::VectorXd(predictor.size())};
  for (int stage = 0; stage < 2; ++stage) {
    if (stage == 1) out.weight = residual_weights(predictor, out.residual, out.weight);
    if (!out.x0.empty()) solve(predictor, problem, {}, out.weight, out.x0);
    if (!predictor.residuals(problem.nominal, out.weight, out.x0.data(), 1, out.residual.data()))
      throw SimulationError(source + ": the " + problem.model + " model's prediction is not finite");
  }
  return out;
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

const std::array<const char*, 3>& identification_predictors() {
  static const std::array<const char*, 3> names{"auto", "one-step", "kalman"};  // PredictorChoice order
  return names;
}

PredictionFit prediction_fit(const IdentificationProblem& problem, const RobotParams& robot,
                             const IdentificationLog& log) {
  refuse_play(robot, log.source);
  IdentificationProblem at = problem;
  at.nominal = robot;
  const Predictor predictor = make_predictor(at, {&log});
  const InitialStates fitted = fit_initial_states(predictor, at, log.source);
  const Weights rms = channel_rms(predictor, fitted.residual, fitted.weight), change = predictor.change_rms();
  PredictionFit fit{log.source, {}, {}, predictor.clusters()};
  for (int c : predictor.channels()) {
    fit.channels.push_back(identification::channel_name(c));
    const double d = change[static_cast<size_t>(c)];
    fit.nrmse.push_back(d > 0 ? rms[static_cast<size_t>(c)] / d : 0.0);
  }
  return fit;
}

State initial_state_estimate(const IdentificationProblem& problem, const IdentificationLog& log) {
  refuse_play(problem.nominal, log.source);
  IdentificationProblem at = problem;
  at.predictor = "kalman";
  const Predictor predictor = make_predictor(at, {&log});
  const InitialStates fitted = fit_initial_states(predictor, at, log.source);
  return predictor.first_kalman_state(fitted.x0.data());
}

IdentificationResult identify(const IdentificationProblem& problem,
                              const std::vector<IdentificationLog>& logs,
                              const std::vector<IdentificationLog>& validation) {
  const std::vector<const ParamField*> fields = fit_fields(problem);
  refuse_play(problem.nominal, problem.source);  // also --fit gear_backlash (its start is not 0)
  make_plant(problem.model, problem.nominal, problem.options, "--model");  // names, options
  const Predictor predictor = make_predictor(problem, pointers(logs));
  if (predictor.clusters() <= static_cast<long>(fields.size()))
    throw input_error(problem.source, "--log", logs.empty() ? "" : logs.front().source,
                      "too few usable intervals (" + std::to_string(predictor.clusters()) +
                          ") for " + std::to_string(fields.size()) + " keys");
  // Two weighting stages (docs/identification.md, "Scaling and weighting").
  Weights weight = change_weights(predictor);
  std::vector<double> theta(fields.size(), 1.0);
  const std::vector<double> x0 = predictor.initial_guess();
  theta.insert(theta.end(), x0.begin(), x0.end());
  Solved first = solve(predictor, problem, fields, weight, theta);
  weight = residual_weights(predictor, first.residual, weight);
  Solved second = solve(predictor, problem, fields, weight, theta);
  second.iterations += first.iterations;
  const auto keys = static_cast<Eigen::Index>(fields.size());
  theta.resize(fields.size());
  IdentificationResult result =
      identification::assess(fields, problem.nominal, theta, keys_jacobian(second.jacobian, keys),
                             second.residual, predictor.interval_starts());
  result.iterations = second.iterations;
  result.termination = second.termination;
  result.method = predictor.method();
  for (int c : predictor.channels()) {
    result.channels.push_back(identification::channel_name(c));
    result.channel_weights.push_back(weight[static_cast<size_t>(c)]);
  }
  result.fitted = robot_at(problem.nominal, fields, theta.data());
  validate_robot_params(result.fitted, "identification result");
  for (const IdentificationLog& log : logs)
    result.fit.push_back(prediction_fit(problem, result.fitted, log));
  for (const IdentificationLog& log : validation)
    result.validation.push_back(prediction_fit(problem, result.fitted, log));
  return result;
}

}  // namespace twip
