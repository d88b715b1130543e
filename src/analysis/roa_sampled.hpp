#pragma once
// The sampled loop's certificate (twip/analysis/roa_certificate.hpp; the method:
// docs/robustness.md, "The sampled loop"): x_{k+1} = F(x_k) = phi_T(x_k, sat(-K x_k)), the
// flow phi_T of exact's straight-motion equations over one period T with the voltage held.
// The one-period flow is enclosed by a validated a-priori tube and the variational equation
// (one_period); V(F(x)) < V(x) is proven on a level set by the same branch and bound as the
// continuous loop's V' < 0.
#include <optional>

#include <Eigen/Core>

#include "exact_planar.hpp"
#include "interval_matrix.hpp"
#include "roa_boxes.hpp"

namespace twip::roa_sampled {

using interval::Interval;
using M5 = Eigen::Matrix<Interval, 5, 5>;  ///< on z = (s, v, pitch, pitch_rate, u)

/// What one period's enclosures share: the open loop's Jacobian at the origin and its
/// exponentials, all enclosed.
struct Flow {
  planar::Coefficients<Interval> coefficients;
  double period_s;
  M5 A;      ///< [A B; 0 0]: exact's straight-motion Jacobian at upright rest, u the voltage
  M5 hold;   ///< exp(A T) = [Phi Gamma; 0 1]
  M5 sweep;  ///< holds exp(A theta) for every theta in [0, T]
  Flow(const RobotParams& robot, double period_s);
};

/// The sensitivity of one period, enclosed: for every x0 in the box X and every held voltage
/// in u, d z(T) / d z0 = exp(A T) + E with E in the returned matrix (z = (x, u), u' = 0).
/// nullopt when no a-priori tube of the flow was found (the box is too large).
std::optional<M5> one_period(const Flow& flow, const roa_boxes::Vec& X, Interval u);

/// x(T) from x0 with u volts held, in doubles (RK4, 40 steps: for counterexamples only).
Eigen::Vector4d flow_point(const planar::Coefficients<double>& c, const Eigen::Vector4d& x0,
                           double u, double period_s);

}  // namespace twip::roa_sampled

namespace twip {
/// test_level for loop.sample_period_s > 0: V(F(x)) < V(x) on {0 < x^T P x <= c}.
LevelTest test_sampled_level(const CertificateLoop& loop, const Eigen::Matrix4d& P, double c,
                             const BranchAndBound& bb);
}  // namespace twip
