#pragma once
/// @file The statistics of a fit (internal to src/identification/): covariance, standard
/// errors, correlation and the identifiability verdict from the scaled Jacobian's SVD.
#include <vector>

#include <Eigen/Core>

#include "twip/identification/identify.hpp"

namespace twip::identification {

/// A direction whose singular value is below this fraction of the largest is not
/// determined by the data: the central-difference Jacobian is accurate to ~1e-9 relative
/// (step 1e-6 of each scaled key: rounding ~1e-16/1e-6, truncation ~1e-12), so a structural
/// null direction (k_m and R moving together) sits near 1e-9, far below this, while any
/// combination the data do determine to better than 100% lies above it for realistic logs.
inline constexpr double kNullRatio = 1e-6;

/// keys, nominal, estimate (theta times nominal), the covariance over the determined
/// directions in SI units: the sandwich (J^T J)^+ (sum_k g_k g_k^T) (J^T J)^+ C / (C - p) with
/// g_k = J_k^T r_k over the entries of interval k (`interval_starts`, then N; C intervals): robust to
/// channels of one interval sharing a disturbance; with independent channels of equal weighted
/// variance it is sigma^2 (J^T J)^+; standard errors (NaN for a key in an undetermined
/// direction), correlation, singular values and the unidentifiable combinations. A direction
/// is also undetermined when its relative standard deviation sigma / s_i exceeds 1 (the data
/// cannot pin it within 100%).
IdentificationResult assess(const std::vector<const ParamField*>& fields,
                            const RobotParams& nominal, const std::vector<double>& theta,
                            const Eigen::MatrixXd& jacobian, const Eigen::VectorXd& residual,
                            const std::vector<long>& interval_starts);

}  // namespace twip::identification
