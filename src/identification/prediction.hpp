#pragma once
/// @file The one-step predictor of identification (internal to src/identification/): every
/// usable interval of the logs, predicted from its measured start with the voltages held.
#include <array>
#include <memory>
#include <string>
#include <vector>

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

/// The state at t0 + dt from y0 with u held, by RK4 on plant.derivative_at.
State predict_interval(const Plant& plant, const State& y0, const Input& u, double dt_s);

/// One residual entry per (usable interval, channel measured in its log).
class OneStepPredictor {
 public:
  OneStepPredictor(std::string model, ModelOptions options,
                   const std::vector<const IdentificationLog*>& logs);
  long size() const { return static_cast<long>(entries_.size()); }
  long intervals() const { return static_cast<long>(intervals_.size()); }
  /// The channel (state index) of each residual entry.
  int channel(long entry) const { return entries_[static_cast<size_t>(entry)].channel; }
  /// Where each interval's entries start, then size(): the residuals of one interval share its
  /// unmeasured disturbance, those of different intervals do not (the covariance's clusters).
  std::vector<long> interval_starts() const;
  /// The channels measured in any of the logs, ascending.
  const std::vector<int>& channels() const { return channels_; }
  /// residual[e] = (measured - predicted) / weight[channel] for `robot`, using `threads`
  /// threads (each its own plant; the same numbers for any count). False when the model
  /// gave a non-finite prediction (a trial step of the solver outside the physical range).
  bool residuals(const RobotParams& robot, const std::array<double, 6>& weight, int threads,
                 double* residual) const;
  /// RMS of each channel's measured one-step change (the NRMSE denominator), 0 if absent.
  std::array<double, 6> change_rms() const;

 private:
  struct Interval {
    const IdentificationLog* log;
    size_t k;
    long first_entry;
  };
  struct Entry {
    int channel;
  };
  void predict_range(const RobotParams& robot, const std::array<double, 6>& weight, size_t begin,
                     size_t end, double* residual, bool& finite) const;
  std::string model_;
  ModelOptions options_;
  std::vector<Interval> intervals_;
  std::vector<Entry> entries_;
  std::vector<int> channels_;
};

}  // namespace twip::identification
