/// @file lqr(): continuous algebraic Riccati equation through SLICOT SB02OD.
#include <algorithm>
#include <complex>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "design_detail.hpp"
#include "slicot.hpp"
#include "twip/design/control_design.hpp"

namespace twip {
namespace {

std::string sb02od_meaning(int info) {
  switch (info) {
    case 1: return "the extended matrix pencil is singular (possibly due to rounding errors)";
    case 2: return "the QZ algorithm failed";
    case 3: return "reordering of the generalized eigenvalues failed";
    case 4:
      return "after reordering, rounding moved some complex eigenvalues out of the stable set "
             "(or scaling did)";
    case 5:
      return "the stable deflating subspace does not have dimension n: the Hamiltonian pencil "
             "has eigenvalues on the imaginary axis, i.e. (A, B) is not stabilizable or (Q, A) "
             "has an undetectable mode on the imaginary axis";
    case 6:
      return "a singular matrix was met while forming X = Y2 Y1^-1 ((A, B) is probably not "
             "stabilizable)";
    default: return design_detail::illegal_argument_meaning(info);
  }
}

/// Eigenvalues of a symmetric matrix, ascending, and the rounding level n * eps * max |eig|
/// below which an eigenvalue is indistinguishable from zero.
struct SymmetricSpectrum {
  Eigen::VectorXd eigenvalues;
  double rounding_level = 0.0;
};

SymmetricSpectrum spectrum_of(const Eigen::MatrixXd& symmetric) {
  SymmetricSpectrum spectrum;
  if (symmetric.rows() == 0) return spectrum;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(symmetric, Eigen::EigenvaluesOnly);
  spectrum.eigenvalues = solver.eigenvalues();
  spectrum.rounding_level = static_cast<double>(symmetric.rows()) *
                            std::numeric_limits<double>::epsilon() *
                            spectrum.eigenvalues.cwiseAbs().maxCoeff();
  return spectrum;
}

/// SB02OD's stabilizing solution X of A^T X + X A - X B R^-1 B^T X + Q = 0 and the
/// generalized eigenvalues (alfar + i alfai) / beta of its pencil, stable ones first.
struct RiccatiSolution {
  Eigen::MatrixXd X;
  std::vector<double> alfar, alfai, beta;
};

/// A: n x n, B: n x m, Q: n x n (symmetric, scaled and restored by SB02OD), R: m x m; n >= 1.
/// dico "C": the continuous equation above; "D": the discrete one,
/// X = A^T X A - A^T X B (R + B^T X B)^-1 B^T X A + Q.
RiccatiSolution solve_riccati(const char* dico, const Eigen::MatrixXd& A,
                              const Eigen::MatrixXd& B, Eigen::MatrixXd& Q_work,
                              Eigen::MatrixXd& R_work) {
  using namespace design_detail;
  const int n = static_cast<int>(A.rows()), m = static_cast<int>(B.cols());
  // DICO='C', JOBB='B' (B and R given, R^-1 never formed), FACT='N' (Q, R not factored),
  // UPLO='U', JOBL='Z' (no cross term L), SORT='S' (stable eigenvalues first: the stabilizing
  // solution).
  const int p = 0;       // number of outputs: unused with FACT = 'N'
  const int nn = 2 * n;  // order of the reduced Hamiltonian pencil
  const int nnm = nn + m;  // order of the extended pencil before compression
  const int ldl = 1;
  double cross_weight_unused = 0.0;
  double rcond = 0.0;
  Eigen::MatrixXd X(n, n);
  std::vector<double> alfar(static_cast<std::size_t>(nn)), alfai(static_cast<std::size_t>(nn)),
      beta(static_cast<std::size_t>(nn));
  Eigen::MatrixXd S(nnm, nnm);  // LDS >= 2n+m, 2n+m columns when JOBB = 'B'
  Eigen::MatrixXd T(nnm, nn);   // LDT >= 2n+m
  Eigen::MatrixXd U(nn, nn);
  const double tol = 0.0;  // default: eps, the reciprocal-condition bound of the compression
  std::vector<int> iwork(static_cast<std::size_t>(std::max({1, m, nn})));
  // Documented minimum for SLICOT 5.0, JOBB = 'B': max(14n + 23, 16n, 2n + m, 3m); extra room
  // lets DGGES use blocked code.
  // (discrete: max(7 (2n + 1) + 16, 16n, 2n + m, 3m), below the continuous bound for n >= 1).
  const int ldwork = std::max({14 * n + 23, 16 * n, nn + m, 3 * m}) + 64 * nnm;
  std::vector<double> dwork(static_cast<std::size_t>(ldwork));
  std::vector<int> bwork(static_cast<std::size_t>(nn));  // Fortran LOGICAL
  int info = 0;
  sb02od_(dico, "B", "N", "U", "Z", "S", &n, &m, &p, A.data(), &n, B.data(), &n, Q_work.data(), &n,
          R_work.data(), &m, &cross_weight_unused, &ldl, &rcond, X.data(), &n, alfar.data(),
          alfai.data(), beta.data(), S.data(), &nnm, T.data(), &nnm, U.data(), &nn, &tol,
          iwork.data(), dwork.data(), &ldwork, bwork.data(), &info, 1, 1, 1, 1, 1, 1);
  if (info != 0) throw slicot_failure("SB02OD", info, sb02od_meaning(info));
  return {X, alfar, alfai, beta};
}

/// Checks and symmetrizes the weights of a Riccati equation (state weight Q: n x n, positive
/// semi-definite; input weight R: m x m, positive definite); throws std::invalid_argument.
std::pair<Eigen::MatrixXd, Eigen::MatrixXd> checked_weights(const std::string& function,
                                                            const Eigen::MatrixXd& Q,
                                                            const Eigen::MatrixXd& R, int n,
                                                            int m) {
  using namespace design_detail;
  require_square(function, "Q", Q, n);
  require_square(function, "R", R, m);
  require_symmetric(function, "Q", Q);
  require_symmetric(function, "R", R);
  Eigen::MatrixXd Q_work = 0.5 * Q + 0.5 * Q.transpose();  // SB02OD scales it and restores it
  Eigen::MatrixXd R_work = 0.5 * R + 0.5 * R.transpose();
  const SymmetricSpectrum q_spectrum = spectrum_of(Q_work);
  require(n == 0 || q_spectrum.eigenvalues.minCoeff() >= -q_spectrum.rounding_level, function,
          "Q must be positive semi-definite, smallest eigenvalue " +
              number(n == 0 ? 0.0 : q_spectrum.eigenvalues.minCoeff()));
  const SymmetricSpectrum r_spectrum = spectrum_of(R_work);
  require(r_spectrum.eigenvalues.minCoeff() > r_spectrum.rounding_level, function,
          "R must be positive definite, smallest eigenvalue " +
              number(r_spectrum.eigenvalues.minCoeff()));
  return {Q_work, R_work};
}

/// Weights near the overflow limit (Q = 1e308) make SB02OD fail with an INFO code under the
/// reference LAPACK, but return an overflowed X under others (ATLAS, which libceres pulls in):
/// refused here either way, before a gain or eigenvalue is computed from it.
void require_finite_solution(const std::string& function, const Eigen::MatrixXd& X) {
  if (!X.allFinite())
    throw std::runtime_error(function + ": SB02OD returned a non-finite Riccati solution (the "
                             "weights overflow in double precision; scale them down)");
}

}  // namespace

LqrResult lqr(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
              const Eigen::MatrixXd& R) {
  using namespace design_detail;
  const std::string function = "lqr";
  const auto [n, m] = require_state_input_pair(function, A, B);
  auto [Q_work, R_work] = checked_weights(function, Q, R, n, m);

  LqrResult result;
  result.K = Eigen::MatrixXd::Zero(m, n);
  result.P = Eigen::MatrixXd::Zero(n, n);
  result.closed_loop_poles = Eigen::VectorXcd(n);
  if (n == 0) return result;

  const RiccatiSolution solution = solve_riccati("C", A, B, Q_work, R_work);
  require_finite_solution(function, solution.X);
  const Eigen::MatrixXd& X = solution.X;
  result.P = 0.5 * (X + X.transpose());
  // K = R^-1 B^T P by a Cholesky solve (R is symmetric positive definite, checked above).
  result.K = R_work.llt().solve(B.transpose() * result.P);
  for (int k = 0; k < n; ++k) {
    const auto i = static_cast<std::size_t>(k);
    result.closed_loop_poles[k] =
        std::complex<double>(solution.alfar[i], solution.alfai[i]) / solution.beta[i];
  }
  // SORT = 'S' only orders the pencil; confirm the feedback actually stabilizes.
  const Eigen::VectorXcd achieved = eigenvalues_of(A - B * result.K);
  if (achieved.real().maxCoeff() >= 0) {
    throw std::runtime_error(
        function + ": the Riccati solution returned by SB02OD does not stabilize A - B K "
        "(largest real part " + number(achieved.real().maxCoeff()) +
        "); (A, B) must be stabilizable and (Q, A) detectable");
  }
  return result;
}

KalmanResult discrete_kalman(const Eigen::MatrixXd& Phi, const Eigen::MatrixXd& C,
                             const Eigen::MatrixXd& W, const Eigen::MatrixXd& V) {
  using namespace design_detail;
  const std::string function = "discrete_kalman";
  // The filter's Riccati equation is the discrete LQR equation of the dual pair (Phi^T, C^T).
  const Eigen::MatrixXd A = Phi.transpose(), B = C.transpose();
  const auto [n, p] = require_state_input_pair(function, A, B);
  auto [W_work, V_work] = checked_weights(function, W, V, n, p);
  const RiccatiSolution solution = solve_riccati("D", A, B, W_work, V_work);
  require_finite_solution(function, solution.X);
  KalmanResult result;
  result.P = 0.5 * (solution.X + solution.X.transpose());
  const Eigen::MatrixXd innovation = C * result.P * C.transpose() + V_work;
  // M = P C^T S^-1 by a Cholesky solve of the (positive definite) innovation covariance S.
  result.M = innovation.llt().solve(C * result.P).transpose();
  result.L = Phi * result.M;
  result.estimator_poles = eigenvalues_of(Phi - result.L * C);
  const double radius = result.estimator_poles.cwiseAbs().maxCoeff();
  if (!(radius < 1.0))
    throw std::runtime_error(function + ": the Riccati solution returned by SB02OD does not "
                             "stabilize Phi - L C (spectral radius " + number(radius) +
                             "); (C, Phi) must be detectable and (Phi, W) stabilizable");
  return result;
}

}  // namespace twip
