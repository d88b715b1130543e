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

/// keys, nominal, estimate (theta times nominal), covariance sigma^2 (J^T J)^+ over the
/// determined directions in SI units, standard errors (NaN for a key in an undetermined
/// direction), correlation, singular values and the unidentifiable combinations. A direction
/// is also undetermined when its relative standard deviation sigma / s_i exceeds 1 (the data
/// cannot pin it within 100%).
IdentificationResult assess(const std::vector<const ParamField*>& fields,
                            const RobotParams& nominal, const std::vector<double>& theta,
                            const Eigen::MatrixXd& jacobian, const Eigen::VectorXd& residual);

}  // namespace twip::identification
