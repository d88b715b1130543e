/// @file place(): pole placement through SLICOT SB01BD.
#include <algorithm>
#include <cmath>
#include <complex>
#include <stdexcept>
#include <string>
#include <vector>

#include "design_detail.hpp"
#include "slicot.hpp"
#include "twip/design/control_design.hpp"

namespace twip {
namespace {

/// SB01BD leaves eigenvalues of A with real part < ALPHA unmodified (DICO = 'C'). An ALPHA
/// strictly below every eigenvalue makes the routine assign all n poles (NFP = 0), which is
/// what "eig(A - B K) = poles" means. The margin max(1, |min Re|) keeps ALPHA clearly below
/// the smallest real part whatever its scale.
double alpha_below_spectrum(const Eigen::MatrixXd& A) {
  const Eigen::VectorXcd eigenvalues = design_detail::eigenvalues_of(A);
  const double smallest_real_part = eigenvalues.real().minCoeff();
  return smallest_real_part - std::max(1.0, std::abs(smallest_real_part));
}

std::string sb01bd_meaning(int info) {
  switch (info) {
    case 1: return "the reduction of A to real Schur form failed (QR algorithm, DGEES)";
    case 2:
      return "reordering of the real Schur form failed (eigenvalues too close to be swapped)";
    case 3: return "fewer poles were given than eigenvalues can be assigned";
    case 4:
      return "a complex-conjugate pair would have to be placed on a single real eigenvalue";
    default: return design_detail::illegal_argument_meaning(info);
  }
}

std::string describe(const Eigen::VectorXcd& values) {
  std::string text;
  for (Eigen::Index i = 0; i < values.size(); ++i) {
    if (i > 0) text += ", ";
    text += design_detail::complex_number(values[i]);
  }
  return text;
}

}  // namespace

Eigen::MatrixXd place(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                      const Eigen::VectorXcd& poles) {
  using namespace design_detail;
  const std::string function = "place";
  const auto [n, m] = require_state_input_pair(function, A, B);
  require(poles.size() == n, function,
          "need " + std::to_string(n) + " poles (one per state), got " +
              std::to_string(poles.size()));
  const std::vector<std::complex<double>> ordered = conjugate_ordered(function, poles);
  if (n == 0) return Eigen::MatrixXd(m, 0);

  std::vector<double> wr(static_cast<std::size_t>(n));
  std::vector<double> wi(static_cast<std::size_t>(n));
  for (std::size_t i = 0; i < ordered.size(); ++i) {
    wr[i] = ordered[i].real();
    wi[i] = ordered[i].imag();
  }
  const double alpha = alpha_below_spectrum(A);
  Eigen::MatrixXd schur_form = A;  // SB01BD overwrites A with Z^T (A + B F) Z
  Eigen::MatrixXd F = Eigen::MatrixXd::Zero(m, n);
  Eigen::MatrixXd Z(n, n);
  // TOL <= 0: SB01BD's default n * eps * max(||A||_1, ||B||_1) for its controllability tests.
  const double tol = 0.0;
  // Documented minimum max(1, 5m, 5n, 2n + 4m); extra room lets DGEES use blocked code.
  const int ldwork = std::max({1, 5 * m, 5 * n, 2 * n + 4 * m}) + 64 * n;
  std::vector<double> dwork(static_cast<std::size_t>(ldwork));
  int nfp = 0, nap = 0, nup = 0, iwarn = 0, info = 0;
  sb01bd_("C", &n, &m, &n, &alpha, schur_form.data(), &n, B.data(), &n, wr.data(), wi.data(),
          &nfp, &nap, &nup, F.data(), &m, Z.data(), &n, &tol, dwork.data(), &ldwork, &iwarn, &info,
          1);
  if (info != 0) throw slicot_failure("SB01BD", info, sb01bd_meaning(info));
  if (nup > 0) {
    // The trailing NUP x NUP block of the returned Schur form holds the eigenvalues of A that
    // SB01BD found uncontrollable: name them, they are what no gain can move.
    const Eigen::VectorXcd stuck = eigenvalues_of(schur_form.bottomRightCorner(nup, nup));
    throw std::invalid_argument(function + ": (A, B) is not controllable: SB01BD found " +
                                std::to_string(nup) + " uncontrollable eigenvalue(s) of A (" +
                                describe(stuck) + ") that no state feedback can move");
  }
  if (nfp != 0 || nap != n) {
    throw slicot_failure("SB01BD", info,
                         "assigned " + std::to_string(nap) + " of " + std::to_string(n) +
                             " poles (" + std::to_string(nfp) +
                             " eigenvalues left fixed below ALPHA)");
  }
  // SB01BD's IWARN counts steps where ||F_i|| > 100 ||A|| / ||B|| (a large-gain warning, not an
  // error): such gains are legitimate for fast poles, so it is not reported.
  return -F;  // A + B F = A - B K  =>  K = -F
}

}  // namespace twip
