#pragma once
// One sampled step of a plant under a linear compensator, written once over the matrix type:
// Eigen::MatrixXd for loop analysis (loop_transfer.cpp), interval matrices for the sampled
// loop's certified robust bound (robust_sampled.cpp).
#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Core>

#include "twip/controllers/linear_part.hpp"

namespace twip::analysis_detail {

/// The delay d = (whole_steps + 1) T - (T - fraction): the measurement y_k is
/// Phi(T - tau) x[k - l - 1] + Gamma(T - tau) u[k - l - 1], d = l T + tau, 0 <= tau < T.
struct DelaySplit {
  int whole_steps = 0;      ///< l
  double fraction_s = 0.0;  ///< tau
};

inline DelaySplit split_delay(double delay_s, double period_s) {
  double steps = delay_s / period_s;
  // A delay within round-off of a whole number of periods is that number (as the runner snaps).
  if (std::abs(steps - std::round(steps)) < 1e-9) steps = std::round(steps);
  const int l = static_cast<int>(std::floor(steps));
  return {l, std::max(0.0, delay_s - l * period_s)};
}

/// x[k+1] = A x[k] + B w[k] with the command u[k] = U x[k] (the loop closes as w = u).
template <class Matrix>
struct StepMatrices {
  Matrix A, B, U;
};

/// State [x_k, q_k, q_{k-1}, ..., q_{k-l}, z_k] with q_j = C_m (Phi_a x_{j-1} + Gamma_a u_{j-1})
/// + D_m u_{j-1} the reading that control instant j + l uses; u_k = -(D q_{k-l} + C z_k).
/// Phi, Gamma: the hold over the period; Phi_a, Gamma_a: over the period less the delay's
/// fraction; l the delay's whole periods. Open at the inputs: the plant's rows take the
/// applied input w, the command is U state.
template <class Matrix>
StepMatrices<Matrix> sampled_step(const Matrix& Phi, const Matrix& Gamma, const Matrix& Phi_a,
                                  const Matrix& Gamma_a, const Matrix& Cm, const Matrix& Dm,
                                  const LinearCompensator& c, Eigen::Index l) {
  using Scalar = typename Matrix::Scalar;
  const Eigen::Index n = Phi.rows(), q = Cm.rows(), nz = c.A.rows();
  const Eigen::Index measured = n + q * l, controller = n + q * (1 + l), size = controller + nz;
  StepMatrices<Matrix> step{Matrix::Zero(size, size), Matrix::Zero(size, Gamma.cols()),
                            Matrix::Zero(c.D.rows(), size)};
  step.U.middleCols(measured, q) = -c.D.template cast<Scalar>();
  step.U.middleCols(controller, nz) = -c.C.template cast<Scalar>();
  step.B.topRows(n) = Gamma;
  step.B.middleRows(n, q) = Cm * Gamma_a + Dm;
  step.A.topLeftCorner(n, n) = Phi;
  step.A.block(n, 0, q, n) = Cm * Phi_a;
  for (Eigen::Index i = 1; i <= l; ++i) step.A.block(n + q * i, n + q * (i - 1), q, q).setIdentity();
  step.A.block(controller, controller, nz, nz) = c.A.template cast<Scalar>();
  step.A.block(controller, measured, nz, q) = c.B.template cast<Scalar>();
  return step;
}

/// The closed loop over one hyperperiod: prod_{p = N-1..0} (A_p + B_p U_p). Step: any type
/// with matrices A, B, U (StepMatrices, loop analysis' LoopStep).
template <class Step>
auto closed_monodromy(const std::vector<Step>& steps) {
  using Matrix = decltype(Step::A);
  Matrix product;
  for (const Step& s : steps) {
    const Matrix step = s.A + s.B * s.U;
    product = product.size() == 0 ? step : Matrix(step * product);
  }
  return product;
}

}  // namespace twip::analysis_detail
