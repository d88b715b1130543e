#pragma once
/// @file Loop analysis: the loop transfer of a linear plant under a linear (possibly dynamic,
/// possibly sampled) controller, broken at the motor inputs, and its margins. Free functions
/// over Eigen matrices; docs/control.md "Loop analysis" gives the definitions.
///
/// Loop: plant x' = A x + B u (n states, m inputs), controller from the measured state
/// (tracking error) e to u, negative feedback u = -(D e + C_c z). Broken at the inputs,
/// L = C_K P with P = (sI - A)^-1 B (m x m), so the loop closes as u = -L u.
/// Sampled (period T > 0): zero-order hold, measurement delay d >= 0 exactly (not rounded
/// to the grid) as the runner does (twip/sim/simulate.hpp), evaluated on z = e^{j w T} up to
/// the Nyquist frequency pi / T.
#include <array>
#include <complex>
#include <functional>
#include <limits>
#include <vector>

#include <Eigen/Core>

#include "twip/controllers/linear_part.hpp"
#include "twip/controllers/pismc.hpp"

namespace twip {

/// The linear part of PISMC: pismc_compensator (twip/controllers/pismc.hpp).

/// A plant, its measured outputs and its controller, continuous (period_s = 0) or sampled.
/// The controller reads m = C_m x + D_m u (dim p): with C_m empty (0 x 0) m is the state x
/// (state feedback), else e.g. the sensors' SensorLinearization rows. Sampled, the reading
/// used at t_k is taken at t_k - d with the input then held: m_k = C_m x(t_k - d) +
/// D_m u[k - l - 1] (d = l T + tau, 0 <= tau < T), as the runner's sensors are read.
struct Loop {
  Eigen::MatrixXd A;  ///< plant, n x n
  Eigen::MatrixXd B;  ///< plant, n x m
  LinearCompensator controller;  ///< from m (dim p) to u
  double period_s = 0.0;  ///< zero-order-hold period T (s); 0 = continuous
  double delay_s = 0.0;   ///< measurement delay d (s), sampled loops only; >= 0
  Eigen::MatrixXd C_m;    ///< measured outputs, p x n; empty = the state (p = n)
  Eigen::MatrixXd D_m;    ///< p x m, or empty = 0
  /// Sampled only: an N-periodic compensator (LinearPart::phases; `controller` = phases[0]).
  /// Empty = time invariant. A periodic loop has no transfer function: periodic_loop.hpp.
  std::vector<LinearCompensator> phases;
};

/// True for a sampled loop whose compensator has N >= 2 phases.
bool is_periodic(const Loop& loop);

/// The loop's C_m (identity for the state) and D_m (zero when empty).
Eigen::MatrixXd measured_output_matrix(const Loop& loop);
Eigen::MatrixXd measured_feedthrough(const Loop& loop);

/// Throws std::invalid_argument on inconsistent sizes, non-finite entries, T < 0, d < 0, a
/// delay with continuous control, or a continuous algebraic loop I + D_c D_m singular.
void validate_loop(const Loop& loop);

/// L(jw) (continuous) or L(e^{jwT}) (sampled), broken at the inputs (dim m x m);
/// w in rad/s (sampled: 0 <= w <= pi/T).
Eigen::MatrixXcd loop_transfer(const Loop& loop, double omega_radps);
/// The same as a function of w, with the discretization computed once (validates the loop).
/// Where the resolvent is singular (a pole on the axis: w = 0 with an integrator) it returns
/// a matrix of NaN.
std::function<Eigen::MatrixXcd(double)> loop_transfer_function(const Loop& loop);

/// The closed loop's state matrix: continuous [[A - B D, -B C], [B_c, A_c]]; sampled, the
/// exact discretization with the delay chain (its eigenvalues decide stability: |lambda| < 1);
/// an N-periodic loop's monodromy, the product of its N step matrices (eigenvalues per N T).
Eigen::MatrixXd closed_loop_matrix(const Loop& loop);

/// Slowest closed-loop rate (1/s): max Re eig (continuous), max log|eig| / T (sampled;
/// periodic: log of the monodromy's spectral radius / (N T));
/// < 0 means stable.
double closed_loop_rate(const Loop& loop);

/// Margins of one scalar loop l(w) (negative feedback 1 + l = 0).
struct ScalarMargins {
  /// Gain factors k (the loop times k) at which the closed loop reaches the stability
  /// boundary, nearest to 1: upper > 1 (inf: none), lower < 1 (0: none). Exact for a
  /// nominally stable loop: stability can change only where l(jw) = -1/k.
  double gain_margin_upper = std::numeric_limits<double>::infinity();
  double gain_margin_lower = 0.0;
  /// Smallest |arg l(j w_c) + pi| (rad, wrapped to [0, pi]) over the gain crossovers |l| = 1
  /// (inf: no crossover), and that crossover (rad/s; nan: none).
  double phase_margin_rad = std::numeric_limits<double>::infinity();
  double crossover_radps = std::numeric_limits<double>::quiet_NaN();
  /// Smallest extra pure delay (s) that destabilizes: min over crossovers of the phase lag
  /// that brings l to -1, (arg l + pi) mod 2 pi, divided by w_c (inf: no crossover).
  double delay_margin_s = std::numeric_limits<double>::infinity();
  /// Symmetric disk margin alpha = 1 / max_w |S - T| / 2 = 1 / max_w |1/(1 + l) - 1/2|
  /// (Seiler, Packard, Gahinet 2020, skew sigma = 0).
  double disk_margin = std::numeric_limits<double>::infinity();
  /// Peaks max_w |S| and |T| (S = 1/(1 + l), T = l/(1 + l)).
  double sensitivity_peak = 0.0;
  double complementary_peak = 0.0;
};

/// A frequency interval and grid: log-spaced points_per_decade points on [low, high], plus the
/// endpoints; crossovers are refined by bisection and peaks by golden section to relative
/// 1e-12 in w, so margins are accurate to ~1e-9 relative (the loop is smooth in w).
struct FrequencyGrid {
  double low_radps = 0.0;   ///< > 0
  double high_radps = 0.0;  ///< > low
  int points_per_decade = 200;
  /// Whether l is real at `high` (sampled loops at pi / T): then it is a phase-crossover
  /// candidate itself.
  bool real_at_high = false;
};

/// Margins of a scalar loop over a grid. w = 0 is checked too when l(0) is finite (a real
/// negative l(0) is a phase crossover).
ScalarMargins scalar_margins(const std::function<std::complex<double>(double)>& l,
                             const FrequencyGrid& grid);

/// The default grid of a loop: continuous [1e-4, 1e3 * max(1, |eig A|, |eig A_cl|)] rad/s,
/// sampled [1e-4, pi / T] rad/s.
FrequencyGrid default_grid(const Loop& loop);

/// Margins of a loop: each input broken with the other loops closed, and all at once.
struct LoopMargins {
  bool stable = false;           ///< nominal closed loop stable (margins mean nothing if not)
  double closed_loop_rate = 0.0; ///< closed_loop_rate(loop), 1/s
  std::vector<ScalarMargins> per_input;  ///< input i broken, the others closed (dim m)
  /// MIMO symmetric disk margin for independent simultaneous perturbations of every input:
  /// 1 / max_w mu(S - I/2), mu over diagonal complex perturbations (for m = 2, mu equals its
  /// D-scaled upper bound, in closed form). Its gain interval is [(2 - a)/(2 + a),
  /// (2 + a)/(2 - a)] and its phase margin 2 atan(a/2) (disk_gain_margin, disk_phase_margin).
  double disk_margin = 0.0;
  /// Skewed MIMO disk margins (Seiler, Packard, Gahinet 2020, eq. for D(alpha, sigma)):
  /// alpha_sigma = 1 / max_w mu(S + (sigma - 1)/2 I) for sigma = -1, 0, +1 (index 0, 1, 2;
  /// sigma = 0 is disk_margin). sigma = +1 is 1/||S||_mu: for LQR, sigma_max(S) <= 1, so
  /// alpha >= 1 and its gain interval [1/(1 + alpha), 1/(1 - alpha)] contains [0.5, inf).
  std::array<double, 3> skewed_disk_margin{0.0, 0.0, 0.0};
  /// 1 / max_w sigma_max(S - I/2): the same for a full (coupling) perturbation; <= disk_margin.
  double unstructured_disk_margin = 0.0;
  double sensitivity_peak = 0.0;   ///< max_w sigma_max((I + L)^-1)
  double complementary_peak = 0.0; ///< max_w sigma_max(L (I + L)^-1)
  /// The same extra delay in every channel (e.g. a measurement delay): min over the
  /// crossovers of the eigenvalues of L of their phase lag to -1 over w (s).
  double common_delay_margin_s = std::numeric_limits<double>::infinity();
};

/// l_i = L_ii - L_io (I + L_oo)^-1 L_oi: the loop broken at input i, the others closed.
std::complex<double> loop_at_input(const Eigen::MatrixXcd& L, Eigen::Index i);

LoopMargins loop_margins(const Loop& loop);
LoopMargins loop_margins(const Loop& loop, const FrequencyGrid& grid);

/// (upper) gain factor (2 + a)/(2 - a) of a symmetric disk margin a (inf for a >= 2); the
/// lower factor is its inverse.
double disk_gain_margin(double disk_margin);
/// 2 atan(a / 2), rad (pi/2 at a = 2, the limit for larger a).
double disk_phase_margin_rad(double disk_margin);

/// What a disk margin alpha of skew sigma guarantees: stability for every simultaneous
/// perturbation of the loops by factors f in the disk D(alpha, sigma) =
/// {(2 + alpha (1 - sigma) d) / (2 - alpha (1 + sigma) d) : |d| <= 1} (one independent f per
/// input for the MIMO mu-margin): the real gains [gain_lower, gain_upper] (upper inf when
/// alpha (1 + sigma) >= 2) and the pure phases |phi| <= phase_rad, each alone. Nothing
/// outside the disk is guaranteed, and nothing is said against a gain and a phase change
/// that leave the disk together.
struct DiskGuarantee {
  double gain_lower = 1.0;
  double gain_upper = 1.0;
  double phase_rad = 0.0;
};
DiskGuarantee disk_guarantee(double alpha, double skew);

/// For a sampled loop: the smallest total measurement delay (s) at which the exact
/// discretization becomes unstable, by scanning in steps of T/4 from loop.delay_s up to
/// max_delay_s and bisecting to 1e-9 T (inf when it stays stable up to max_delay_s).
double critical_measurement_delay_s(const Loop& loop, double max_delay_s);

/// The loop's frequency response on its grid: w (rad/s) and L (m x m) at each.
struct FrequencyResponse {
  std::vector<double> omega_radps;
  std::vector<Eigen::MatrixXcd> L;
};
FrequencyResponse frequency_response(const Loop& loop, const FrequencyGrid& grid);

}  // namespace twip
