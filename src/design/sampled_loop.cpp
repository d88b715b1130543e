#include "twip/design/sampled_loop.hpp"

#include <cmath>
#include <stdexcept>

#include <Eigen/Eigenvalues>

#include "twip/design/control_design.hpp"

namespace twip {

Eigen::VectorXcd sampled_closed_loop_eigenvalues(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                                 const Eigen::MatrixXd& K, double T, double delay) {
  const long nx = A.rows(), m = B.cols();
  if (K.rows() != m || K.cols() != nx)
    throw std::invalid_argument("sampled_closed_loop_eigenvalues: K must be m x n");
  if (!(T > 0) || !std::isfinite(T)) throw std::invalid_argument("sampled loop: T must be > 0");
  if (!(delay >= 0) || !(delay <= 1000 * T))
    throw std::invalid_argument("sampled loop: delay must be in [0, 1000 T]");
  const Discretization full = discretize_zoh(A, B, T);
  if (delay == 0.0) return (full.Phi - full.Gamma * K).eigenvalues();
  // Snap onto the grid within round-off, as the runner's event schedule does.
  long steps = static_cast<long>(std::floor(delay / T + 1e-9));
  const double tau = std::max(0.0, delay - steps * T);
  const Discretization late = discretize_zoh(A, B, T - tau);
  Eigen::MatrixXd older = Eigen::MatrixXd::Zero(nx, m);  // what u_{k-steps-1} adds over tau
  if (tau > 0) older = late.Phi * discretize_zoh(A, B, tau).Gamma;
  // z = [xi_k, u_{k-1}, ..., u_{k-steps-1}]
  const long past = steps + 1, dim = nx + m * past;
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(dim, dim);
  M.topLeftCorner(nx, nx) = full.Phi;
  M.block(0, nx + m * steps, nx, m) += older;              // u_{k-steps-1}
  if (steps == 0) M.topLeftCorner(nx, nx) -= late.Gamma * K;  // u_k = -K xi_k
  else M.block(0, nx + m * (steps - 1), nx, m) += late.Gamma;  // u_{k-steps}
  M.block(nx, 0, m, nx) = -K;                              // new u_{k-1} := u_k
  for (long j = 1; j < past; ++j) M.block(nx + m * j, nx + m * (j - 1), m, m).setIdentity();
  return M.eigenvalues();
}

}  // namespace twip
