#pragma once
/// @file Loop analysis of an N-periodic sampled loop (sensors at different rates: the
/// compensator's update changes with the phase k mod N, Loop::phases). docs/control.md,
/// "Periodic loops".
///
/// input:  a sampled Loop (period T, delay d, phases 1..N; N = 1 is the LTI loop)
/// output: stability from the monodromy (the product of the N closed-loop step matrices);
///         gain margins by a real factor on one broken motor input (the other closed) and
///         phase margins by a complex factor e^{j phi}, both searched on the monodromy's
///         spectral radius (bounded scans, bisection); the critical measurement delay
///         (critical_measurement_delay_s, periodic-aware); disk margins and sensitivity peaks
///         of the lifted loop at the hyperperiod (LTI in lambda = z^N, inputs u_0..u_{N-1}),
///         with one independent factor per motor *and per phase*: a guaranteed lower bound on
///         the disk margin of the time-invariant per-motor perturbation.
#include <limits>
#include <vector>

#include <Eigen/Core>

#include "twip/analysis/loop_analysis.hpp"

namespace twip {

/// The loop broken at the motor inputs, step of phase p: xi_{k+1} = A xi_k + B w_k with w the
/// plant's applied input, the compensator's command u_k = U xi_k (closed: w = u; a factor
/// diag(f) at the inputs: w = diag(f) u). xi = [x, readings chain, z] as closed_loop_matrix.
struct LoopStep {
  Eigen::MatrixXd A;
  Eigen::MatrixXd B;
  Eigen::MatrixXd U;
};
/// One step per phase (one for a time-invariant sampled loop). Throws std::invalid_argument
/// for a continuous loop.
std::vector<LoopStep> loop_steps(const Loop& loop);

/// prod_{p = N-1..0} (A_p + B_p diag(factors) U_p): the monodromy under input factors
/// (dim m, complex: a phase rotation makes it complex).
Eigen::MatrixXcd monodromy(const std::vector<LoopStep>& steps, const Eigen::VectorXcd& factors);

/// Search bounds, all finite: every loop here is bounded work.
struct PeriodicSearch {
  double gain_ratio = 1.01;  ///< scan step of the real factor (geometric)
  double gain_max = 1e3;     ///< scan up to this factor and down to 1 / gain_max
  double phase_step_rad = 0.25 * 3.14159265358979323846 / 180.0;  ///< scan step of phi
  int points_per_decade = 200;  ///< frequency grid of the lifted loop (as the LTI loop's)
};

/// What the monodromy and the lifted loop give per motor input (the other loop closed).
struct PeriodicInputMargins {
  /// Real factors nearest 1 where the spectral radius reaches 1; NaN: none within
  /// [1 / gain_max, gain_max] (the scan could miss an unstable interval narrower than a step).
  double gain_margin_upper = std::numeric_limits<double>::quiet_NaN();
  double gain_margin_lower = std::numeric_limits<double>::quiet_NaN();
  /// Smallest |phi| (rad) of e^{j phi} on this input at which it reaches 1; inf: none in
  /// [-pi, pi].
  double phase_margin_rad = std::numeric_limits<double>::infinity();
  /// Lower bound (unstructured over phases) of the symmetric disk margin of this input.
  double disk_margin_lower_bound = 0.0;
  double sensitivity_peak = 0.0;    ///< lifted sigma_max((I + l_i)^-1), the l2 gain
  double complementary_peak = 0.0;  ///< lifted sigma_max(l_i (I + l_i)^-1)
};

struct PeriodicMargins {
  int hyperperiod = 1;            ///< N, control steps
  double spectral_radius = 0.0;   ///< of the nominal monodromy
  bool stable = false;            ///< spectral_radius < 1
  double closed_loop_rate = 0.0;  ///< log(spectral_radius) / (N T), 1/s
  std::vector<PeriodicInputMargins> per_input;
  /// Lower bounds of the skewed MIMO disk margins (sigma = -1, 0, +1): one independent
  /// factor per motor and phase (2N scalar blocks), 1 / max over the circle of a D-scaled
  /// upper bound of mu (any scaling is an upper bound; Osborne balancing chooses it).
  std::array<double, 3> skewed_disk_margin_lower_bound{0.0, 0.0, 0.0};
  double unstructured_disk_margin = 0.0;  ///< 1 / max sigma_max(S_lifted - I/2)
  double sensitivity_peak = 0.0;
  double complementary_peak = 0.0;
};

/// The analysis above (margins only when stable). Throws std::invalid_argument for a
/// continuous loop.
PeriodicMargins periodic_margins(const Loop& loop, const PeriodicSearch& search = {});

/// The lifted loop at the hyperperiod, broken at the inputs: Lambda(lambda) (mN x mN) with
/// inputs ordered [w_0; ...; w_{N-1}], so the loop closes as w = -Lambda w.
std::function<Eigen::MatrixXcd(double)> lifted_loop_transfer(const Loop& loop);

/// An upper bound of mu over independent complex scalars on the diagonal: min of
/// sigma_max(M) and sigma_max(D M D^-1) at Osborne's balancing D (exact for 2 x 2).
double mu_scalar_upper_bound(const Eigen::MatrixXcd& M);

}  // namespace twip
