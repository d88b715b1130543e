#pragma once
/// @file The steady-state Kalman filter of sensors sampled at different rates: periodic gains.
///
/// When the sensors run at their own rates (twip/estimation/sensor_timing.hpp) only some rows
/// of m = C x + D u are fresh at a control step; the pattern repeats every N steps (the
/// hyperperiod). The filter updates with the fresh rows only, so its steady state is periodic:
/// one gain per phase p = k mod N. They come from the filter's own covariance recursion over
/// the hyperperiod, started at SLICOT's all-channel solution and run to periodic convergence
/// (the Kalman filter itself, not a second Riccati solver):
///   M_p = P_p C_pᵀ (C_p P_p C_pᵀ + V_p)⁻¹   (C_p, V_p the fresh rows; 0 columns elsewhere)
///   P⁺  = (I − M_p C) P_p (I − M_p C)ᵀ + M_p V M_pᵀ     (Joseph form: stays symmetric)
///   P_{p+1} = Φ P⁺ Φᵀ + W
#include <vector>

#include <Eigen/Core>

namespace twip {

struct PeriodicKalman {
  std::vector<Eigen::MatrixXd> M;  ///< update gain of phase p (n x rows), 0 on stale rows
  std::vector<Eigen::MatrixXd> P;  ///< a priori covariance at phase p (n x n)
  int hyperperiods = 0;            ///< recursion sweeps until periodic convergence
};

/// (Phi n x n, C rows x n, W n x n, V rows x rows diagonal, P0 the all-channel steady a priori
/// covariance, fresh[p][row] for p = 0..N-1) => the periodic steady-state filter. With N = 1
/// and every row fresh P0 is the fixed point: one sweep, M = P0 Cᵀ (C P0 Cᵀ + V)⁻¹.
/// Converged when the phase-0 covariance changes by <= 1e-13 of its largest entry over a
/// sweep; throws std::runtime_error after 100000 sweeps (undetectable pattern).
PeriodicKalman periodic_kalman(const Eigen::MatrixXd& Phi, const Eigen::MatrixXd& C,
                               const Eigen::MatrixXd& W, const Eigen::MatrixXd& V,
                               const Eigen::MatrixXd& P0,
                               const std::vector<std::vector<bool>>& fresh);

/// The update gain of prior covariance P with only the fresh rows of (C, V): n x rows, zero
/// columns on the stale rows (all zero when none is fresh).
Eigen::MatrixXd fresh_rows_gain(const Eigen::MatrixXd& P, const Eigen::MatrixXd& C,
                                const Eigen::MatrixXd& V, const std::vector<bool>& fresh);

}  // namespace twip
