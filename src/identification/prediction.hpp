#pragma once
/// @file The predictors of identification (internal to src/identification/): every usable
/// interval of a fully logged state predicted from its measured start with the voltages held,
/// and the Kalman predictor (kalman.hpp) through logs without the full state.
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "kalman.hpp"
#include "twip/identification/log.hpp"
#include "twip/models/models.hpp"

namespace twip::identification {

/// RK4's largest step inside a log interval, s. The robot's fastest open-loop mode is its
/// pitch instability (|lambda| ~ 10 1/s for the paper robot); RK4's local error (lambda h)^5
/// / 120 is then ~1e-12 relative, far below any log's noise or the 1e-8 accuracy of the
/// runs that generate the tests' logs. A fixed step keeps the prediction a smooth function
/// of the parameters, which the central-difference Jacobian needs (an adaptive integrator's
/// step choices are not).
inline constexpr double kMaxSubstep_s = 1e-3;

/// Interval k of `log` predicted from `y0` by RK4 on plant.derivative_at, with its voltages
/// (held, or linear from row k's to row k + 1's: the log's voltage_hold) and load.
State predict_log_interval(const Plant& plant, const IdentificationLog& log, size_t k, const State& y0);

/// Which predictor a log gets (IdentificationProblem::predictor, identification_predictors()).
enum class PredictorChoice { automatic, one_step, kalman };

/// The residuals of identification over all logs: one-step prediction of every usable
/// interval of a log with the four prediction channels (has_prediction_channels), the Kalman
/// predictor's innovations through any other log (or through every log, PredictorChoice::kalman).
/// Entries are grouped in clusters (an interval, a filter row): the residuals of one cluster
/// share its unmeasured disturbance, those of different clusters do not (the covariance's).
class Predictor {
 public:
  /// Throws InputError naming a log that the choice cannot predict (one-step without the
  /// prediction channels; a Kalman log whose channels leave the state undetermined).
  Predictor(std::string model, ModelOptions options, const RobotParams& nominal,
            const std::vector<const IdentificationLog*>& logs, PredictorChoice choice,
            double imu_height_m);
  long size() const { return static_cast<long>(entry_channel_.size()); }
  long clusters() const { return static_cast<long>(cluster_start_.size()); }
  /// The channel (kalman.hpp kChannelCount numbering) of each residual entry.
  int channel(long entry) const { return entry_channel_[static_cast<size_t>(entry)]; }
  /// Where each cluster's entries start, then size().
  std::vector<long> interval_starts() const;
  /// The channels of any entry, ascending.
  const std::vector<int>& channels() const { return channels_; }
  /// The Kalman logs' initial states, estimated with the keys (KalmanLog::initial_states(),
  /// log after log): their starting values (scaled).
  std::vector<double> initial_guess() const;
  /// The first state of the first Kalman log for the scaled initial states `scaled_x0`
  /// (initial_guess()'s layout). Requires a Kalman log.
  State first_kalman_state(const double* scaled_x0) const { return kalman_.front().initial_state(scaled_x0); }
  /// residual[e] = (measured - predicted) / weight[channel] for `robot` and the Kalman logs'
  /// initial states `scaled_x0` (initial_guess()'s layout), using `threads` threads (each its
  /// own plant; the same numbers for any count). False when the model gave a non-finite
  /// prediction (a trial step of the solver outside the physical range).
  bool residuals(const RobotParams& robot, const ChannelWeights& weight, const double* scaled_x0,
                 int threads, double* residual) const;
  /// RMS of each channel's measured change over a predicted step (the NRMSE denominator),
  /// 0 if absent.
  ChannelWeights change_rms() const;
  /// "one-step", "kalman" or "one-step and kalman": the methods these logs got.
  std::string method() const;

 private:
  struct Interval {
    const IdentificationLog* log;
    size_t k;
    long first_entry;
  };
  void predict_range(const Plant& plant, const ChannelWeights& weight, size_t begin, size_t end,
                     double* residual, bool& finite) const;
  std::string model_;
  ModelOptions options_;
  std::vector<Interval> intervals_;
  std::vector<KalmanLog> kalman_;
  std::vector<int> entry_channel_;
  std::vector<long> cluster_start_;
  std::vector<int> channels_;
};

}  // namespace twip::identification
