/// @file Rank tests and the shared helpers of the control-design layer.
#include "twip/design/control_design.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <unsupported/Eigen/MatrixFunctions>
#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

#include "design_detail.hpp"

namespace twip {
namespace design_detail {

void require(bool condition, const std::string& function, const std::string& problem) {
  if (!condition) throw std::invalid_argument(function + ": " + problem);
}

std::string number(double value) {
  std::ostringstream text;
  text << std::setprecision(6) << value;
  return text.str();
}

std::string complex_number(std::complex<double> value) {
  if (value.imag() == 0.0) return number(value.real());
  return number(value.real()) + (value.imag() > 0 ? " + " : " - ") +
         number(std::abs(value.imag())) + "i";
}

std::string shape(const Eigen::MatrixXd& matrix) {
  return std::to_string(matrix.rows()) + " x " + std::to_string(matrix.cols());
}

void require_square(const std::string& function, const std::string& name,
                    const Eigen::MatrixXd& matrix, Eigen::Index rows) {
  require(matrix.rows() == matrix.cols(), function,
          name + " must be square, got " + shape(matrix));
  if (rows >= 0) {
    require(matrix.rows() == rows, function,
            name + " must be " + std::to_string(rows) + " x " + std::to_string(rows) + ", got " +
                shape(matrix));
  }
  require(matrix.allFinite(), function, name + " has non-finite entries");
}

std::pair<int, int> require_state_input_pair(const std::string& function, const Eigen::MatrixXd& A,
                                             const Eigen::MatrixXd& B) {
  require_square(function, "A", A);
  const int n = static_cast<int>(A.rows());
  const int m = static_cast<int>(B.cols());
  require(B.rows() == n, function, "B must have " + std::to_string(n) + " rows, got " + shape(B));
  require(m >= 1, function, "B must have at least one column");
  require(B.allFinite(), function, "B has non-finite entries");
  return {n, m};
}

void require_symmetric(const std::string& function, const std::string& name,
                       const Eigen::MatrixXd& matrix) {
  if (matrix.size() == 0) return;  // 0 x 0: symmetric (maxCoeff of nothing is undefined)
  // Halved first: X + X^T of entries near DBL_MAX would overflow to inf (then nan eigenvalues).
  require((0.5 * matrix).allFinite() && (0.5 * matrix + 0.5 * matrix.transpose()).allFinite(), function,
          name + " has entries too large (their symmetric part overflows)");
  const double scale = matrix.cwiseAbs().maxCoeff();
  const double asymmetry = (matrix - matrix.transpose()).cwiseAbs().maxCoeff();
  require(asymmetry <= kSymmetryTolerance * scale, function,
          name + " must be symmetric: max |X_ij - X_ji| = " + number(asymmetry) +
              " exceeds 1e-10 * max |X_ij| = " + number(kSymmetryTolerance * scale));
}

namespace {

/// Pairs every non-real pole with an unused conjugate partner. Returns the index of the first
/// pole without a partner (or of the first non-finite pole), or -1 on success; on success
/// `ordered` holds the real poles, then the averaged pairs (+|im| first).
Eigen::Index order_conjugate_pairs(const Eigen::VectorXcd& poles,
                                   std::vector<std::complex<double>>& ordered) {
  const auto tolerance_for = [](std::complex<double> p) {
    return kConjugateTolerance * std::max(1.0, std::abs(p));
  };
  std::vector<std::complex<double>> pairs;
  std::vector<bool> used(static_cast<std::size_t>(poles.size()), false);
  ordered.clear();
  for (Eigen::Index i = 0; i < poles.size(); ++i) {
    const std::complex<double> p = poles[i];
    if (!std::isfinite(p.real()) || !std::isfinite(p.imag())) return i;
    if (std::abs(p.imag()) <= tolerance_for(p)) {
      ordered.emplace_back(p.real(), 0.0);
      used[static_cast<std::size_t>(i)] = true;
    }
  }
  for (Eigen::Index i = 0; i < poles.size(); ++i) {
    if (used[static_cast<std::size_t>(i)]) continue;
    used[static_cast<std::size_t>(i)] = true;
    const std::complex<double> p = poles[i];
    Eigen::Index partner = -1;
    for (Eigen::Index j = i + 1; j < poles.size() && partner < 0; ++j) {
      if (!used[static_cast<std::size_t>(j)] &&
          std::abs(poles[j] - std::conj(p)) <= tolerance_for(p)) {
        partner = j;
      }
    }
    if (partner < 0) return i;
    used[static_cast<std::size_t>(partner)] = true;
    // Average the pair so SLICOT receives exact conjugates, positive imaginary part first.
    const double re = 0.5 * (p.real() + poles[partner].real());
    const double im = 0.5 * (std::abs(p.imag()) + std::abs(poles[partner].imag()));
    pairs.emplace_back(re, im);
    pairs.emplace_back(re, -im);
  }
  ordered.insert(ordered.end(), pairs.begin(), pairs.end());
  return -1;
}

}  // namespace

bool conjugate_closed(const Eigen::VectorXcd& poles) {
  std::vector<std::complex<double>> ordered;
  return order_conjugate_pairs(poles, ordered) < 0;
}

std::vector<std::complex<double>> conjugate_ordered(const std::string& function,
                                                    const Eigen::VectorXcd& poles) {
  std::vector<std::complex<double>> ordered;
  const Eigen::Index bad = order_conjugate_pairs(poles, ordered);
  if (bad >= 0) {
    const std::complex<double> p = poles[bad];
    require(false, function,
            "pole " + std::to_string(bad) + " = " + complex_number(p) +
                " is not finite or has no complex-conjugate partner (a real gain can only "
                "place conjugate-closed pole sets; tolerance 1e-10 * max(1, |p|))");
  }
  return ordered;
}

Eigen::VectorXcd eigenvalues_of(const Eigen::MatrixXd& matrix) {
  if (matrix.rows() == 0) return Eigen::VectorXcd(0);
  Eigen::EigenSolver<Eigen::MatrixXd> solver(matrix, /*computeEigenvectors=*/false);
  if (solver.info() != Eigen::Success) {
    throw std::runtime_error("EigenSolver failed to converge on a " + shape(matrix) + " matrix");
  }
  return solver.eigenvalues();
}

std::runtime_error slicot_failure(const std::string& routine, int info,
                                  const std::string& meaning) {
  return std::runtime_error(routine + " failed (INFO = " + std::to_string(info) + "): " +
                            meaning);
}

std::string illegal_argument_meaning(int info) {
  return "argument " + std::to_string(-info) +
         " had an illegal value (a bug in twip's SLICOT call: arguments are checked beforehand)";
}

}  // namespace design_detail

namespace {

/// Number of singular values of `matrix` above tol (default n * eps * sigma_max).
int numerical_rank(const Eigen::MatrixXd& matrix, Eigen::Index n, double tol) {
  if (matrix.size() == 0) return 0;
  // Only the singular values are needed; JacobiSVD is accurate and these matrices are small.
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(matrix);
  const Eigen::VectorXd& sigma = svd.singularValues();
  const double threshold =
      tol >= 0 ? tol
               : static_cast<double>(n) * std::numeric_limits<double>::epsilon() * sigma[0];
  return static_cast<int>((sigma.array() > threshold).count());
}

}  // namespace

int controllability_rank(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double tol) {
  using namespace design_detail;
  const std::string function = "controllability_rank";
  require_square(function, "A", A);
  const Eigen::Index n = A.rows();
  require(B.rows() == n, function, "B must have " + std::to_string(n) + " rows, got " + shape(B));
  require(B.allFinite(), function, "B has non-finite entries");
  const Eigen::Index m = B.cols();
  Eigen::MatrixXd krylov(n, n * m);
  Eigen::MatrixXd block = B;
  for (Eigen::Index k = 0; k < n; ++k) {
    krylov.middleCols(k * m, m) = block;
    block = A * block;
  }
  return numerical_rank(krylov, n, tol);
}

int observability_rank(const Eigen::MatrixXd& A, const Eigen::MatrixXd& C, double tol) {
  using namespace design_detail;
  const std::string function = "observability_rank";
  require_square(function, "A", A);
  require(C.cols() == A.rows(), function,
          "C must have " + std::to_string(A.rows()) + " columns, got " + shape(C));
  // Duality: (C, A) observable <=> (A^T, C^T) controllable, and the matrices are transposes.
  return controllability_rank(A.transpose(), C.transpose(), tol);
}

Discretization discretize_zoh(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double T) {
  const Eigen::Index n = A.rows(), m = B.cols();
  if (A.cols() != n || B.rows() != n) throw std::invalid_argument("discretize_zoh: A must be n x n, B n x m");
  if (!(T > 0) || !std::isfinite(T)) throw std::invalid_argument("discretize_zoh: T must be > 0");
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n + m, n + m);
  M.topLeftCorner(n, n) = A * T;
  M.topRightCorner(n, m) = B * T;
  const Eigen::MatrixXd E = M.exp();
  if (!E.allFinite())
    throw std::invalid_argument("discretize_zoh: exp([A B; 0 0] T) overflows for T = " + design_detail::number(T) +
                                " (the hold period is too long for these dynamics)");
  return {E.topLeftCorner(n, n), E.topRightCorner(n, m)};
}

double closed_loop_rate(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                        const Eigen::MatrixXd& K, double T) {
  if (T <= 0) return Eigen::MatrixXd(A - B * K).eigenvalues().real().maxCoeff();
  const Discretization d = discretize_zoh(A, B, T);
  return std::log(Eigen::MatrixXd(d.Phi - d.Gamma * K).eigenvalues().cwiseAbs().maxCoeff()) / T;
}

}  // namespace twip
