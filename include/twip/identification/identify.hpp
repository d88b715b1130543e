#pragma once
/// @file Grey-box identification of robot-file keys from logs (docs/identification.md).
///
/// Method: prediction error. With the full state logged, each log interval [t_k, t_k+1] is
/// predicted from the measured state at t_k with the logged voltages held, integrating the
/// model's own derivative (Plant::derivative_at) with fixed-step RK4; the residuals are the
/// measured minus the predicted state at t_k+1, per measured channel. Without it (sensor
/// channels, part of the state), an extended Kalman filter with the same physics runs through
/// the log and the residuals are its innovations. Each is weighted by its channel's residual
/// scale; Ceres Solver (Levenberg-Marquardt, central-difference Jacobian) minimizes their
/// squares over the fitted keys, each scaled by its nominal value.
#include <array>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "twip/identification/log.hpp"
#include "twip/models/models.hpp"
#include "twip/models/robot_params.hpp"

namespace twip {

/// What to fit: the model whose physics predicts, the nominal robot (the start and the
/// scale of every fitted key) and the keys (any robot_param_fields() key).
struct IdentificationProblem {
  std::string model = "exact";
  RobotParams nominal;
  ModelOptions options;
  std::vector<std::string> fit_keys;
  std::string source = "command line";  ///< names the keys in messages ("--fit")
  int threads = 1;                      ///< worker threads for the residuals (same result for any)
  /// identification_predictors(): "auto" (one-step for a log with v, pitch, pitch_rate and
  /// heading_rate, Kalman for any other), "one-step", "kalman" (every log).
  std::string predictor = "auto";
  /// The IMU's height above the axle on the chassis axis, m: needed to predict logged
  /// accelerometer channels (NaN: a log with them is refused).
  double imu_height_m = std::numeric_limits<double>::quiet_NaN();
};

/// The predictor names, declared once (the CLI's --predictor, Python's predictor=, the docs).
const std::array<const char*, 3>& identification_predictors();

/// The prediction quality of one log, per channel: NRMSE = RMS(measured minus predicted at
/// t_k+1) / RMS(measured change from t_k), so 0 is a perfect prediction and 1 no better than
/// "the channel stays where it is" (for the Kalman predictor: its innovations).
struct PredictionFit {
  std::string log;
  std::vector<std::string> channels;
  std::vector<double> nrmse;
  long intervals = 0;
};

/// An unseparable combination of fitted keys: a right-singular vector of the scaled
/// Jacobian whose singular value is below the verdict's threshold.
struct Unidentifiable {
  std::vector<std::string> keys;    ///< the keys with a weight of at least 0.1 in it
  Eigen::VectorXd direction;        ///< in relative changes (dp_i / p_i nominal), unit norm
  std::string combination;          ///< e.g. "motor_torque_constant/motor_resistance only"
  double singular_value_ratio = 0;  ///< s_i / s_max
};

struct IdentificationResult {
  std::vector<std::string> keys, units;
  Eigen::VectorXd nominal, estimate, standard_error;  ///< SE NaN where not identifiable
  Eigen::MatrixXd covariance, correlation;            ///< of the estimates, SI units
  Eigen::VectorXd singular_values;                    ///< of the scaled, weighted Jacobian
  std::vector<Unidentifiable> unidentifiable;
  bool identifiable = true;
  std::string method;                     ///< "one-step", "kalman" or "one-step and kalman"
  std::vector<std::string> channels;      ///< the residual channels (state or reading names)
  std::vector<double> channel_weights;    ///< residual scale of each channel (its unit)
  double noise_variance = 0;              ///< of the weighted residuals, sigma^2 = SSR/(N-p)
  long residuals = 0;
  int iterations = 0;
  std::string termination;
  RobotParams fitted;
  std::vector<PredictionFit> fit, validation;
};

/// Fits problem.fit_keys to `logs` and judges the fit on `validation` logs too. Throws
/// InputError naming problem.source for an unknown or repeated key, a key whose nominal value
/// is 0 (no scale: give it a value in the robot file), and for logs without a usable interval;
/// SimulationError when the model cannot predict (non-finite state).
IdentificationResult identify(const IdentificationProblem& problem,
                              const std::vector<IdentificationLog>& logs,
                              const std::vector<IdentificationLog>& validation = {});

/// The prediction quality of `robot` on `log` with the problem's model, options and
/// predictor (the NRMSE of PredictionFit; the Kalman predictor's channel noise its innovation RMS).
PredictionFit prediction_fit(const IdentificationProblem& problem, const RobotParams& robot,
                             const IdentificationLog& log);

/// The log's first state as the Kalman predictor estimates it for problem.nominal (the
/// initial state fitted to the whole log with the keys fixed; s and heading 0 where nothing
/// sees them). What `twip compare` starts a run of a log without the full state from.
State initial_state_estimate(const IdentificationProblem& problem, const IdentificationLog& log);

/// {"keys": [{key, unit, nominal, estimate, standard_error}], "correlation", "singular_values",
/// "identifiable", "unidentifiable": [...], "noise", "fit", "validation", "iterations", ...}.
nlohmann::json to_json(const IdentificationResult& result);

/// The robot file of `robot` (robot-file format, twip/io/robot_file.hpp): every required key,
/// and the optional ones that are not 0, with `header` as a comment first.
std::string robot_file_text(const RobotParams& robot, const std::string& header);

}  // namespace twip
