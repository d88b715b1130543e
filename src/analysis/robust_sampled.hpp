#pragma once
// The sampled loop's certified robust bound (docs/robustness.md, "Lower bound for the sampled
// loop"): every loop of an interval box of robot parameters proven Schur stable.
#include <optional>
#include <vector>

#include "interval.hpp"
#include "interval_matrix.hpp"
#include "robust_polynomial.hpp"
#include "twip/analysis/robust_stability.hpp"
#include "twip/controllers/linear_part.hpp"

namespace twip::robust {

/// The request's sampled controller, fixed over the box (designed on the nominal robot):
/// its compensator per phase (one when time invariant), the sensors it reads (unset: the
/// state) and its own measurement delay.
struct SampledController {
  std::vector<LinearCompensator> phases;
  std::optional<SensorSet> sensors;
  double delay_s = 0.0;
};

/// The nominal robot's upright parameters with the request's varied keys set to `varied`
/// (in ranges' order): points, intervals or Duals.
template <class Scalar>
UprightParams<Scalar> params_with(const RobustRequest& r, const std::vector<Scalar>& varied) {
  UprightParams<Scalar> p = upright_params<Scalar>(r.nominal);
  for (size_t i = 0; i < r.ranges.size(); ++i) *upright_slot(p, r.ranges[i].key) = varied[i];
  return p;
}

/// For the static feedback K or the request's controller at sample_period_s (> 0).
SampledController sampled_controller(const RobustRequest& request);

/// Every sampled loop with the request's varied parameters in `box` (in ranges' order) is
/// Schur stable, proven: the zero-order hold of exact's upright linearization enclosed
/// (interval_matrix.hpp) in mean-value form, the loop's step matrix (sampled_step.hpp) and
/// the Stein test. Not proven: false (std::domain_error from an interval division is the
/// caller's "not proven" too).
struct SampledProof {
  bool proven = false;
  /// The parameter whose term of the mean-value form widens the enclosure most: where to
  /// split a sub-box not proven (the widest side would split parameters the loop hardly
  /// depends on, multiplying sub-boxes along them).
  size_t split = 0;
};
SampledProof sampled_loop_proven_stable(const RobustRequest& request,
                                        const SampledController& controller,
                                        const std::vector<interval::Interval>& box);

/// Every matrix of the enclosure M is Schur stable (|eig| < 1), proven by Stein's theorem in
/// the centre's modal coordinates: P from dlyap(mid M, I); P > 0 and P - M^T P M > 0 for
/// every M inside (positive_definite_proven on the interval evaluation).
bool schur_stable_proven(const interval::IMatrix& M);

}  // namespace twip::robust
