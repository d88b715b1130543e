/// @file Covariance and identifiability of a fit (verdict.hpp).
#include "verdict.hpp"

#include <cmath>
#include <limits>

#include <Eigen/LU>
#include <Eigen/SVD>

#include "twip/format.hpp"

namespace twip::identification {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
/// A key takes part in a direction when its weight in the unit vector is at least this.
constexpr double kMemberWeight = 0.1;

/// "a/b", "a*b" or "a^1 * b^x" for the combination of two keys that the data do fix when
/// they cannot separate them along `d` (relative changes): p_a^(d_b) p_b^(-d_a) is constant
/// to first order along d.
std::string pair_combination(const std::string& a, const std::string& b, double da, double db) {
  const double exponent = -da / db;
  if (std::abs(exponent + 1.0) < 0.05) return a + "/" + b;
  if (std::abs(exponent - 1.0) < 0.05) return a + "*" + b;
  return a + " * " + b + "^" + format_number(std::round(exponent * 100.0) / 100.0);
}

Unidentifiable describe(const std::vector<const ParamField*>& fields, const Eigen::VectorXd& d,
                        double ratio) {
  Unidentifiable u;
  u.direction = d;
  u.singular_value_ratio = ratio;
  std::vector<Eigen::Index> members;
  for (Eigen::Index i = 0; i < d.size(); ++i)
    if (std::abs(d[i]) >= kMemberWeight) {
      members.push_back(i);
      u.keys.push_back(fields[static_cast<size_t>(i)]->key);
    }
  if (members.size() == 1) {
    u.combination = u.keys[0] + " does not affect the prediction of these logs";
  } else if (members.size() == 2) {
    u.combination = "only " + pair_combination(u.keys[0], u.keys[1], d[members[0]], d[members[1]]) +
                    " is determined, not each";
  } else {
    u.combination = "these keys move together along";
    for (Eigen::Index i : members)
      u.combination += " " + format_number(std::round(d[i] * 1000.0) / 1000.0) + " d" +
                       fields[static_cast<size_t>(i)]->key + "/" + fields[static_cast<size_t>(i)]->key;
    u.combination += " without changing the prediction";
  }
  return u;
}

/// sum_k g_k g_k^T, g_k = J_k^T (I - H_kk)^-1 r_k over interval k's entries, H_kk = J_k
/// (J^T J)^+ J_k^T its leverage: the jackknife-like correction (CR3) that keeps the sandwich
/// from underestimating when a few intervals (a transient) carry most of the information.
Eigen::MatrixXd score_outer_sum(const Eigen::MatrixXd& J, const Eigen::VectorXd& r,
                                const std::vector<long>& starts, const Eigen::MatrixXd& pinv) {
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(J.cols(), J.cols());
  for (size_t k = 0; k + 1 < starts.size(); ++k) {
    const Eigen::Index a = starts[k], n = starts[k + 1] - starts[k];
    const Eigen::MatrixXd Jk = J.middleRows(a, n);
    const Eigen::MatrixXd I_minus_H = Eigen::MatrixXd::Identity(n, n) - Jk * pinv * Jk.transpose();
    const Eigen::VectorXd g = Jk.transpose() * I_minus_H.partialPivLu().solve(r.segment(a, n));
    B += g * g.transpose();
  }
  return B;
}

}  // namespace

IdentificationResult assess(const std::vector<const ParamField*>& fields,
                            const RobotParams& nominal, const std::vector<double>& theta,
                            const Eigen::MatrixXd& jacobian, const Eigen::VectorXd& residual,
                            const std::vector<long>& interval_starts) {
  const auto p = static_cast<Eigen::Index>(fields.size());
  IdentificationResult r;
  r.residuals = residual.size();
  r.nominal.resize(p);
  r.estimate.resize(p);
  for (Eigen::Index i = 0; i < p; ++i) {
    r.keys.push_back(fields[static_cast<size_t>(i)]->key);
    r.units.push_back(fields[static_cast<size_t>(i)]->unit);
    r.nominal[i] = nominal.*fields[static_cast<size_t>(i)]->member;
    r.estimate[i] = theta[static_cast<size_t>(i)] * r.nominal[i];
  }
  r.noise_variance = residual.squaredNorm() / static_cast<double>(std::max<Eigen::Index>(1, r.residuals - p));
  const Eigen::BDCSVD<Eigen::MatrixXd> svd(jacobian, Eigen::ComputeThinV);
  r.singular_values = svd.singularValues();
  const Eigen::MatrixXd& V = svd.matrixV();
  const double sigma = std::sqrt(r.noise_variance), s_max = r.singular_values[0];
  Eigen::VectorXd inverse_sq = Eigen::VectorXd::Zero(p);
  std::vector<bool> undetermined_key(static_cast<size_t>(p), false);
  for (Eigen::Index i = 0; i < p; ++i) {
    const double s = r.singular_values[i];
    if (s > kNullRatio * s_max && sigma / s <= 1.0) {
      inverse_sq[i] = 1.0 / (s * s);
      continue;
    }
    r.unidentifiable.push_back(describe(fields, V.col(i), s_max > 0 ? s / s_max : 0.0));
    for (Eigen::Index j = 0; j < p; ++j)
      if (std::abs(V(j, i)) >= kMemberWeight) undetermined_key[static_cast<size_t>(j)] = true;
  }
  r.identifiable = r.unidentifiable.empty();
  const Eigen::MatrixXd pinv = V * inverse_sq.asDiagonal() * V.transpose();  // (J^T J)^+
  const Eigen::MatrixXd scaled = pinv * score_outer_sum(jacobian, residual, interval_starts, pinv) * pinv;
  r.covariance = r.nominal.asDiagonal() * scaled * r.nominal.asDiagonal();
  r.standard_error.resize(p);
  r.correlation.resize(p, p);
  for (Eigen::Index i = 0; i < p; ++i) {
    const bool known = !undetermined_key[static_cast<size_t>(i)];
    r.standard_error[i] = known ? std::sqrt(r.covariance(i, i)) : kNaN;
    for (Eigen::Index j = 0; j < p; ++j)
      r.correlation(i, j) = known && !undetermined_key[static_cast<size_t>(j)]
                                ? r.covariance(i, j) / std::sqrt(r.covariance(i, i) * r.covariance(j, j))
                                : kNaN;
  }
  return r;
}

}  // namespace twip::identification
