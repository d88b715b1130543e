#pragma once
/// @file The sampled state-feedback loop with a measurement delay, exactly discretized: the
/// loop the runner closes (twip/sim/simulate.hpp): at t_k = k T the controller applies
/// u_k = -K x(t_k - delay) and holds it for T.
#include <Eigen/Core>

namespace twip {

/// Eigenvalues of the exact discretization of x' = A x + B u under u_k = -K x(t_k - delay),
/// zero-order hold of period T. With delay = n T + tau (0 <= tau < T) and xi_k = x(t_k - delay):
///   xi_{k+1} = e^{AT} xi_k + e^{A(T - tau)} Gamma(tau) u_{k-n-1} + Gamma(T - tau) u_{k-n},
/// Gamma(h) = int_0^h e^{As} ds B (discretize_zoh), augmented with the n + 1 past inputs:
/// dimension n_x + m (n + 1) (n_x when delay = 0: eig(Phi - Gamma K)). Stable iff all |z| < 1.
/// @param A (n x n), B (n x m), K (m x n); T > 0 (s); delay >= 0 (s), at most 1000 T.
/// @throws std::invalid_argument on bad sizes, T <= 0, or a delay out of range.
Eigen::VectorXcd sampled_closed_loop_eigenvalues(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                                 const Eigen::MatrixXd& K, double T, double delay);

}  // namespace twip
