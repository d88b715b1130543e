/// @file lyap() and dlyap(): the continuous Lyapunov equation M^T P + P M = -Q and the discrete
/// one (Stein) M^T P M - P = -Q through SLICOT SB03MD.
#include <algorithm>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>

#include "design_detail.hpp"
#include "slicot.hpp"
#include "twip/design/control_design.hpp"

namespace twip {
namespace {

std::string sb03md_meaning(int info, int n) {
  if (info < 0) return design_detail::illegal_argument_meaning(info);
  if (info == n + 1) {
    return "M and -M^T have common or very close eigenvalues (lambda_i(M) + lambda_j(M) ~ 0), "
           "so M^T P + P M = -Q has no unique solution; a Hurwitz M never does this";
  }
  return "the QR algorithm failed to compute all eigenvalues of M (DGEES)";
}

std::string sb03md_discrete_meaning(int info, int n) {
  if (info == n + 1)
    return "M has reciprocal or nearly reciprocal eigenvalues (lambda_i(M) lambda_j(M) ~ 1), "
           "so M^T P M - P = -Q has no unique solution; a Schur-stable M never does this";
  return sb03md_meaning(info, n);
}

/// The residual of P for the continuous ('C') or the discrete ('D') equation.
Eigen::MatrixXd residual(char dico, const Eigen::MatrixXd& M, const Eigen::MatrixXd& P,
                         const Eigen::MatrixXd& Q) {
  if (dico == 'C') return M.transpose() * P + P * M + Q;
  return M.transpose() * P * M - P + Q;
}

/// SB03MD with TRANA = 'N' solves A^T X + X A = scale C ('C') or A^T X A - X = scale C ('D');
/// A = M and C = -Q give the equations of lyap and dlyap.
LyapunovResult solve_lyapunov(char dico, const Eigen::MatrixXd& M, const Eigen::MatrixXd& Q) {
  using namespace design_detail;
  const std::string function = dico == 'C' ? "lyap" : "dlyap";
  require_square(function, "M", M);
  const int n = static_cast<int>(M.rows());
  require_square(function, "Q", Q, n);
  require_symmetric(function, "Q", Q);
  const Eigen::MatrixXd Q_symmetric = 0.5 * Q + 0.5 * Q.transpose();

  LyapunovResult result;
  result.P = Eigen::MatrixXd::Zero(n, n);
  result.eigenvalues = Eigen::VectorXd::Zero(n);
  if (n == 0) {
    result.positive_definite = true;  // vacuous: the empty quadratic form
    return result;
  }

  Eigen::MatrixXd schur_form = M;  // overwritten by the Schur form of M
  Eigen::MatrixXd schur_vectors(n, n);
  Eigen::MatrixXd solution = -Q_symmetric;  // C on entry, X on exit
  double scale = 1.0, separation = 0.0, forward_error = 0.0;
  std::vector<double> wr(static_cast<std::size_t>(n)), wi(static_cast<std::size_t>(n));
  // IWORK (n^2) is not referenced for JOB = 'X'; allocated anyway to honour the interface.
  std::vector<int> iwork(static_cast<std::size_t>(n) * static_cast<std::size_t>(n));
  // Documented minimum for JOB = 'X', FACT = 'N': max(n^2, 3n); extra room for blocked DGEES.
  // The discrete equation's documented minimum is larger (2 n^2); 'C' keeps its workspace.
  const int ldwork = std::max({1, (dico == 'C' ? 1 : 2) * n * n, 3 * n}) + 64 * n;
  std::vector<double> dwork(static_cast<std::size_t>(ldwork));
  int info = 0;
  const char dico_text[2] = {dico, '\0'};
  sb03md_(dico_text, "X", "N", "N", &n, schur_form.data(), &n, schur_vectors.data(), &n,
          solution.data(), &n, &scale, &separation, &forward_error, wr.data(), wi.data(),
          iwork.data(), dwork.data(), &ldwork, &info, 1, 1, 1, 1);
  if (info != 0)
    throw slicot_failure("SB03MD", info,
                         dico == 'C' ? sb03md_meaning(info, n) : sb03md_discrete_meaning(info, n));

  // scale <= 1 only guards against overflow; undo it, and remove rounding asymmetry.
  const Eigen::MatrixXd P = solution / scale;
  result.P = 0.5 * (P + P.transpose());
  const double q_norm = Q_symmetric.norm();
  const double residual_norm = residual(dico, M, result.P, Q_symmetric).norm();
  result.relative_residual = q_norm > 0 ? residual_norm / q_norm : residual_norm;

  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen_solver(result.P, Eigen::EigenvaluesOnly);
  result.eigenvalues = eigen_solver.eigenvalues();  // ascending
  // Positive definite beyond rounding: eigenvalues of a symmetric matrix are computed to about
  // n * eps * ||P||_2, so anything smaller than that is indistinguishable from zero.
  const double largest = result.eigenvalues.cwiseAbs().maxCoeff();
  result.positive_definite =
      largest > 0 &&
      result.eigenvalues.minCoeff() > n * std::numeric_limits<double>::epsilon() * largest;
  return result;
}

}  // namespace

LyapunovResult lyap(const Eigen::MatrixXd& M, const Eigen::MatrixXd& Q) {
  return solve_lyapunov('C', M, Q);
}

LyapunovResult dlyap(const Eigen::MatrixXd& M, const Eigen::MatrixXd& Q) {
  return solve_lyapunov('D', M, Q);
}

}  // namespace twip
