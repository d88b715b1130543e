#pragma once
/// @file Private helpers shared by the control-design sources: argument checks, conjugate-pair
/// handling of pole lists, and SLICOT error reporting. Not part of the public API.
#include <complex>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

namespace twip::design_detail {

/// Relative tolerance for "this pole is real" and "these two poles are conjugates":
/// |Im p| <= kConjugateTolerance * max(1, |p|). Far above rounding noise of pole lists built
/// from polar forms or polynomial roots, far below any intended imaginary part.
inline constexpr double kConjugateTolerance = 1e-10;

/// Relative tolerance for the symmetry of weight matrices: |X_ij - X_ji| <= tol * max |X|.
inline constexpr double kSymmetryTolerance = 1e-10;

/// Throws std::invalid_argument("<function>: <problem>") unless `condition` holds.
void require(bool condition, const std::string& function, const std::string& problem);

/// A double for messages, 6 significant digits ("2.46e-07", not to_string's "0.000000").
std::string number(double value);

/// A complex number for messages: "-1 + 2i", or "-1" when real.
std::string complex_number(std::complex<double> value);

/// "r x c", for messages.
std::string shape(const Eigen::MatrixXd& matrix);

/// Throws unless `matrix` is square with `rows` rows (rows < 0: any size).
void require_square(const std::string& function, const std::string& name,
                    const Eigen::MatrixXd& matrix, Eigen::Index rows = -1);

/// Throws unless A is a finite n x n and B a finite n x m matrix with m >= 1; returns (n, m).
std::pair<int, int> require_state_input_pair(const std::string& function, const Eigen::MatrixXd& A,
                                             const Eigen::MatrixXd& B);

/// Throws unless `matrix` is symmetric to kSymmetryTolerance.
void require_symmetric(const std::string& function, const std::string& name,
                       const Eigen::MatrixXd& matrix);

/// True if every non-real pole of `poles` has its own conjugate partner (tolerance as above).
bool conjugate_closed(const Eigen::VectorXcd& poles);

/// The poles reordered as SLICOT wants them: real poles first, then each non-real pair as
/// (re + i|im|, re - i|im|) with the pair made exactly conjugate (averaged). Imaginary parts
/// below kConjugateTolerance are set to zero. Throws std::invalid_argument naming
/// `function` if a non-real pole has no unused conjugate partner.
std::vector<std::complex<double>> conjugate_ordered(const std::string& function,
                                                    const Eigen::VectorXcd& poles);

/// Eigenvalues of a real square matrix (Eigen's EigenSolver, values only).
Eigen::VectorXcd eigenvalues_of(const Eigen::MatrixXd& matrix);

/// std::runtime_error("<ROUTINE> failed (INFO = <info>): <meaning>").
std::runtime_error slicot_failure(const std::string& routine, int info,
                                  const std::string& meaning);

/// Meaning of a negative INFO (illegal argument): an internal bug of this layer, since all
/// arguments are checked before the call.
std::string illegal_argument_meaning(int info);

}  // namespace twip::design_detail
