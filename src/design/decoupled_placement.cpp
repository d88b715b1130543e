/// @file place_decoupled() and pole_splits(): balance / heading decoupled pole placement for the
/// canonical 6-state, 2-input robot model.
#include <algorithm>
#include <cmath>
#include <complex>
#include <stdexcept>
#include <string>

#include "design_detail.hpp"
#include "twip/design/control_design.hpp"
#include "twip/types.hpp"

namespace twip {
namespace {

constexpr Eigen::Index kStates = 6;
constexpr Eigen::Index kInputs = 2;
constexpr Eigen::Index kBalanceStates = 4;  // s, v, pitch, pitch_rate
constexpr Eigen::Index kHeadingStates = 2;  // heading, heading_rate
/// Entries that break the block structure must be below this fraction of the largest entry:
/// far above the rounding of an analytic linearization (~1e-16 relative), far below any
/// physical coupling worth keeping.
constexpr double kStructureTolerance = 1e-9;

bool is_balance_state(Eigen::Index i) { return i < kBalanceStates; }

std::string entry(const char* matrix, Eigen::Index row, Eigen::Index col, double value) {
  return std::string(matrix) + "(" + std::to_string(row) + "," + std::to_string(col) +
         ") = " + design_detail::number(value);
}

/// Throws std::invalid_argument naming the first entry of A or B that breaks the
/// balance/heading structure described in control_design.hpp.
void require_decoupled_structure(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) {
  const std::string function = "place_decoupled";
  const auto& names = state_names();
  const double a_tolerance = kStructureTolerance * A.cwiseAbs().maxCoeff();
  for (Eigen::Index i = 0; i < kStates; ++i) {
    for (Eigen::Index j = 0; j < kStates; ++j) {
      if (is_balance_state(i) == is_balance_state(j) || std::abs(A(i, j)) <= a_tolerance) {
        continue;
      }
      throw std::invalid_argument(
          function + ": A is not block diagonal: " + entry("A", i, j, A(i, j)) + " couples " +
          names[static_cast<std::size_t>(j)] + " into d" + names[static_cast<std::size_t>(i)] +
          "/dt across the balance (0-3) / heading (4-5) blocks; it must be <= 1e-9 * max|A| = " +
          design_detail::number(a_tolerance));
    }
  }
  const double b_tolerance = kStructureTolerance * B.cwiseAbs().maxCoeff();
  for (Eigen::Index i = 0; i < kStates; ++i) {
    const bool balance = is_balance_state(i);
    // Balance rows feel only V_R + V_L (equal columns), heading rows only V_R - V_L (opposite).
    const double mismatch = balance ? B(i, kVR) - B(i, kVL) : B(i, kVR) + B(i, kVL);
    if (std::abs(mismatch) <= b_tolerance) continue;
    throw std::invalid_argument(
        function + ": " + entry("B", i, kVR, B(i, kVR)) + " and " +
        entry("B", i, kVL, B(i, kVL)) + ": " + (balance ? "balance" : "heading") + " row " +
        names[static_cast<std::size_t>(i)] + " must have " +
        (balance ? "equal" : "opposite") + " V_R and V_L columns (mismatch " +
        design_detail::number(std::abs(mismatch)) + " > 1e-9 * max|B| = " +
        design_detail::number(b_tolerance) + ")");
  }
}

/// place() on one block, with the block named in any error message.
Eigen::MatrixXd place_block(const std::string& block, const Eigen::MatrixXd& A,
                            const Eigen::VectorXd& b, const Eigen::VectorXcd& poles) {
  try {
    return place(A, b, poles);
  } catch (const std::invalid_argument& error) {
    throw std::invalid_argument("place_decoupled (" + block + " block): " + error.what());
  }
}

/// Sorted copy (by real part, then imaginary part): a canonical form for multiset comparison.
Eigen::VectorXcd sorted(Eigen::VectorXcd values) {
  std::sort(values.data(), values.data() + values.size(),
            [](const std::complex<double>& x, const std::complex<double>& y) {
              return x.real() != y.real() ? x.real() < y.real() : x.imag() < y.imag();
            });
  return values;
}

}  // namespace

Eigen::MatrixXd place_decoupled(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                const Eigen::VectorXcd& balance_poles,
                                const Eigen::VectorXcd& heading_poles) {
  using namespace design_detail;
  const std::string function = "place_decoupled";
  require_square(function, "A", A, kStates);
  require(B.rows() == kStates && B.cols() == kInputs, function,
          "B must be 6 x 2 (inputs V_R, V_L), got " + shape(B));
  require(B.allFinite(), function, "B has non-finite entries");
  require(balance_poles.size() == kBalanceStates, function,
          "need 4 balance poles, got " + std::to_string(balance_poles.size()));
  require(heading_poles.size() == kHeadingStates, function,
          "need 2 heading poles, got " + std::to_string(heading_poles.size()));
  require_decoupled_structure(A, B);

  // Input matrix of w = [V_sum, V_diff] is B T with T = [1/2 1/2; 1/2 -1/2]: its V_sum column
  // vanishes on the heading rows and its V_diff column on the balance rows (structure above).
  const Eigen::VectorXd b_sum = 0.5 * (B.col(kVR) + B.col(kVL)).head(kBalanceStates);
  const Eigen::VectorXd b_diff = 0.5 * (B.col(kVR) - B.col(kVL)).tail(kHeadingStates);
  const Eigen::MatrixXd K_balance = place_block(
      "balance", A.topLeftCorner(kBalanceStates, kBalanceStates), b_sum, balance_poles);
  const Eigen::MatrixXd K_heading = place_block(
      "heading", A.bottomRightCorner(kHeadingStates, kHeadingStates), b_diff, heading_poles);

  // w = -[K_bal 0; 0 K_head] x and u = T w  =>  K = T [K_bal 0; 0 K_head].
  Eigen::MatrixXd K(kInputs, kStates);
  K.row(kVR) << 0.5 * K_balance, 0.5 * K_heading;
  K.row(kVL) << 0.5 * K_balance, -0.5 * K_heading;
  return K;
}

std::vector<std::pair<Eigen::VectorXcd, Eigen::VectorXcd>> pole_splits(
    const Eigen::VectorXcd& six_poles) {
  using namespace design_detail;
  const std::string function = "pole_splits";
  require(six_poles.size() == kStates, function,
          "need 6 poles, got " + std::to_string(six_poles.size()));
  conjugate_ordered(function, six_poles);  // validation only: throws on a lone complex pole

  std::vector<std::pair<Eigen::VectorXcd, Eigen::VectorXcd>> splits;
  std::vector<std::pair<Eigen::VectorXcd, Eigen::VectorXcd>> seen;  // canonical (sorted) forms
  // Each 6-bit mask with four bits set picks the balance poles: C(6, 4) = 15 candidates,
  // visited in increasing mask order so the result is deterministic.
  for (unsigned mask = 0; mask < (1u << kStates); ++mask) {
    Eigen::VectorXcd balance(kBalanceStates);
    Eigen::VectorXcd heading(kHeadingStates);
    Eigen::Index nb = 0, nh = 0;
    for (Eigen::Index i = 0; i < kStates; ++i) {
      if (mask & (1u << i)) {
        if (nb < kBalanceStates) balance[nb] = six_poles[i];
        ++nb;
      } else {
        if (nh < kHeadingStates) heading[nh] = six_poles[i];
        ++nh;
      }
    }
    if (nb != kBalanceStates) continue;
    // A real 4- or 2-state loop can only have a conjugate-closed spectrum.
    if (!conjugate_closed(balance) || !conjugate_closed(heading)) continue;
    const std::pair<Eigen::VectorXcd, Eigen::VectorXcd> key{sorted(balance), sorted(heading)};
    const bool duplicate = std::any_of(seen.begin(), seen.end(), [&key](const auto& other) {
      return other.first == key.first && other.second == key.second;
    });
    if (duplicate) continue;
    seen.push_back(key);
    splits.emplace_back(balance, heading);
  }
  return splits;
}

}  // namespace twip
