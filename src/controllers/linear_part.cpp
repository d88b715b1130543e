// Linear parts of the controllers (twip/controllers/linear_part.hpp).
#include "twip/controllers/linear_part.hpp"

#include <Eigen/Dense>

#include "twip/controllers/lqi.hpp"
#include "twip/controllers/pismc.hpp"
#include "twip/controllers/state_feedback.hpp"

namespace twip {

LinearCompensator state_feedback_compensator(const Eigen::MatrixXd& K) {
  return {Eigen::MatrixXd::Zero(0, 0), Eigen::MatrixXd::Zero(0, K.cols()),
          Eigen::MatrixXd::Zero(K.rows(), 0), K};
}

LinearCompensator pismc_compensator(const PismcDesign& d, double period_s) {
  if (!(d.boundary_layer > 0.0)) return state_feedback_compensator(d.K);
  const Eigen::Matrix2d reaching =
      Eigen::Matrix2d(d.C * d.B).inverse() * (d.eta * d.eta / d.boundary_layer);
  const Eigen::Matrix<double, 2, 6> integral_gain = d.C * (d.A - d.B * d.K);
  LinearCompensator c;
  c.D = d.K + reaching * d.C;  // u = -K e - R (C e - z) = -(K + R C) e + R z
  c.C = -reaching;
  c.A = Eigen::MatrixXd::Identity(2, 2) * (period_s > 0.0 ? 1.0 : 0.0);
  c.B = period_s > 0.0 ? Eigen::MatrixXd(period_s * integral_gain) : Eigen::MatrixXd(integral_gain);
  return c;
}

std::optional<LinearPart> StateFeedback::linear_part(double) const {
  return LinearPart{state_feedback_compensator(Eigen::MatrixXd(K_)), std::nullopt, 0.0};
}

std::optional<LinearPart> ZeroVoltage::linear_part(double) const {
  return LinearPart{state_feedback_compensator(Eigen::MatrixXd::Zero(2, 6)), std::nullopt, 0.0};
}

std::optional<LinearPart> Pismc::linear_part(double period_s) const {
  return LinearPart{pismc_compensator(design_, period_s), std::nullopt, 0.0};
}

/// u = -K e - k_i xi: continuous xi' = e_s, sampled the runner's Euler step
/// xi[k+1] = xi[k] + T e_s[k] (conditional integration is inactive off saturation).
std::optional<LinearPart> Lqi::linear_part(double period_s) const {
  LinearCompensator c;
  c.D = gain_.K;
  c.C = gain_.integral_gain;
  c.A = Eigen::MatrixXd::Constant(1, 1, period_s > 0.0 ? 1.0 : 0.0);
  c.B = Eigen::MatrixXd::Zero(1, 6);
  c.B(0, kS) = period_s > 0.0 ? period_s : 1.0;
  return LinearPart{c, std::nullopt, 0.0};
}

}  // namespace twip
