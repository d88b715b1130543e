#pragma once
/// @file The Kalman predictor of identification (internal to src/identification/): for a log
/// without the full state, an extended Kalman filter runs through the log with the model's
/// own physics, and the residuals are its innovations (docs/identification.md, "The Kalman
/// predictor").
///
/// input:  the log's voltages and logged channels (states and sensor readings), the plant
/// output: per usable row, measured minus predicted (before that row's update), per channel
#include <array>
#include <vector>

#include "twip/identification/log.hpp"
#include "twip/models/plant.hpp"

namespace twip::identification {

/// Residual channels: the six states (state_names() order), then the readings
/// (log_reading_columns() order).
inline constexpr int kChannelCount = 6 + kReadingCount;
using ChannelWeights = std::array<double, kChannelCount>;
/// A vector over a log's channels: at most kChannelCount, stored inline (the filter's inner
/// loop allocates nothing).
using ChannelVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kChannelCount, 1>;
/// The name of channel c: a state's or a reading column's.
const char* channel_name(int channel);

/// The state's scale, in its units: the estimated initial state is scaled by it, and after a
/// gap the filter's covariance grows by its square (the hold is not trusted across, so the
/// state there is as uncertain as a balancing robot's can be: 0.3 rad, 1 rad/s, 0.5 m/s, 0.5 m).
inline constexpr std::array<double, 6> kPriorStd{0.5, 0.5, 0.3, 1.0, 0.3, 1.0};
/// The filter's process noise: white accelerations on v, pitch_rate and heading_rate, per
/// sqrt(s) (m/s, rad/s). What a model leaves out (ground roughness, a cable, small unmodelled
/// friction) enters as such accelerations; this keeps the covariance from collapsing, so the
/// filter keeps weighting the measurements. At the truth of a noise-free log the innovations
/// are 0 whatever the gain: the estimate does not depend on it, only its efficiency does.
inline constexpr std::array<double, 3> kProcessNoiseDensity{1e-2, 5e-2, 5e-2};
/// The innovations of the first kSettle_s after a gap are not residuals: the filter is still
/// converging from its prior there, and that transient depends on the prior, not on the
/// physics. 0.5 s is ~5 time constants of the pitch instability. (At the log's start there is
/// no transient: the initial state is estimated with the keys.)
inline constexpr double kSettle_s = 0.5;

/// One log's filter: which channels it uses and where its residual entries go.
class KalmanLog {
 public:
  /// The channels used: every logged state and reading. Throws InputError naming the log when
  /// its channels leave v, pitch, pitch_rate or heading_rate undetermined (the linearization's
  /// observability about upright rest on `plant`), or when it logs the accelerometer and
  /// `imu_height_m` is not finite.
  KalmanLog(const IdentificationLog& log, const Plant& plant, double imu_height_m, long first_entry);
  long entries() const { return static_cast<long>(entry_channel_.size()); }
  /// The channel of each entry, and where each row's entries start (rows are the clusters).
  const std::vector<int>& entry_channels() const { return entry_channel_; }
  const std::vector<long>& row_starts() const { return row_start_; }
  const std::vector<int>& channels() const { return channels_; }
  /// The initial-state components estimated with the keys (the rest cannot be seen: s and
  /// heading without their columns or the encoders), and their starting values divided by
  /// kPriorStd (the logged state and the encoders at the first row, else 0: upright rest).
  const std::vector<int>& initial_states() const { return initial_states_; }
  std::vector<double> initial_guess() const;
  /// The initial state for `scaled_x0` (initial_states() order, divided by kPriorStd); the
  /// other components as guessed.
  State initial_state(const double* scaled_x0) const;
  /// The filter through the log on `plant` from the initial state `scaled_x0` (initial_states()
  /// order, divided by kPriorStd): residual[first_entry + e] = innovation / weight, with the
  /// measurement noise variance of channel c taken as weight[c]^2. False when the prediction
  /// or the covariance is not finite.
  bool residuals(const Plant& plant, const ChannelWeights& weight, const double* scaled_x0,
                 double* residual) const;
  /// Adds each used channel's squared measured changes from row to row over the residual rows
  /// to sum[c], and their count to count[c] (for the NRMSE denominator).
  void add_changes(ChannelWeights& sum, ChannelWeights& count) const;

 private:
  /// The used channels at state x; the accelerometer's under the voltages and load before.
  ChannelVector measure(const Plant& plant, const State& x, const Input& u_before,
                          const ExternalLoad& load_before, bool with_accel) const;
  const IdentificationLog& log_;
  double imu_height_m_;
  long first_entry_;
  std::vector<int> channels_;
  std::vector<int> initial_states_;
  State x0_guess_ = State::Zero();
  std::vector<bool> residual_row_;  ///< row k's innovations are residuals
  std::vector<int> entry_channel_;
  std::vector<long> row_start_;
};

/// The channel value of a log's row: a state or a reading.
double logged_value(const IdentificationLog& log, size_t row, int channel);

}  // namespace twip::identification
