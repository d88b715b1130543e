#include "twip/estimation/periodic_kalman.hpp"

#include <stdexcept>

#include <Eigen/Dense>

namespace twip {

Eigen::MatrixXd fresh_rows_gain(const Eigen::MatrixXd& P, const Eigen::MatrixXd& C,
                                const Eigen::MatrixXd& V, const std::vector<bool>& fresh) {
  std::vector<int> rows;
  for (int row = 0; row < C.rows(); ++row)
    if (fresh[row]) rows.push_back(row);
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(P.rows(), C.rows());
  if (rows.empty()) return M;
  const Eigen::MatrixXd Cf = C(rows, Eigen::all);
  const Eigen::MatrixXd S = Cf * P * Cf.transpose() + V(rows, rows);
  M(Eigen::all, rows) = S.ldlt().solve(Cf * P).transpose();  // S, P symmetric
  return M;
}

PeriodicKalman periodic_kalman(const Eigen::MatrixXd& Phi, const Eigen::MatrixXd& C,
                               const Eigen::MatrixXd& W, const Eigen::MatrixXd& V,
                               const Eigen::MatrixXd& P0,
                               const std::vector<std::vector<bool>>& fresh) {
  const std::size_t N = fresh.size();
  PeriodicKalman k;
  k.M.resize(N);
  k.P.resize(N);
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(P0.rows(), P0.cols());
  Eigen::MatrixXd P = P0;
  for (k.hyperperiods = 1; k.hyperperiods <= 100000; ++k.hyperperiods) {
    for (std::size_t p = 0; p < N; ++p) {
      k.P[p] = P;
      k.M[p] = fresh_rows_gain(P, C, V, fresh[p]);
      const Eigen::MatrixXd J = I - k.M[p] * C;
      const Eigen::MatrixXd posterior = J * P * J.transpose() + k.M[p] * V * k.M[p].transpose();
      P = Phi * posterior * Phi.transpose() + W;
      P = 0.5 * (P + P.transpose());
    }
    if ((P - k.P[0]).cwiseAbs().maxCoeff() <= 1e-13 * P.cwiseAbs().maxCoeff()) return k;
  }
  throw std::runtime_error("the periodic Kalman recursion did not converge");
}

}  // namespace twip
