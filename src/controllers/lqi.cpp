#include "twip/controllers/lqi.hpp"

#include <cmath>
#include <utility>

#include "twip/design/control_design.hpp"

namespace twip {

LqiGain lqi_gain(const LinearModel& model, const Eigen::Matrix<double, 6, 6>& Q,
                 double integral_weight, const Eigen::Matrix2d& R) {
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(7, 7), B = Eigen::MatrixXd::Zero(7, 2);
  A.topLeftCorner<6, 6>() = model.A;
  A(6, kS) = 1.0;  // xi' = s - s_ref
  B.topRows<6>() = model.B;
  Eigen::MatrixXd W = Eigen::MatrixXd::Zero(7, 7);
  W.topLeftCorner<6, 6>() = Q;
  W(6, 6) = integral_weight;
  const Eigen::MatrixXd K = lqr(A, B, W, R).K;
  return {GainMatrix(K.leftCols<6>()), Eigen::Vector2d(K.col(6))};
}

Lqi::Lqi(std::string label, LqiGain gain, bool anti_windup, ControllerOptions options)
    : Controller(std::move(options)), label_(std::move(label)), gain_(std::move(gain)),
      anti_windup_(anti_windup) {}

Input Lqi::law(double, const State& error, const Eigen::VectorXd& z) const {
  return -gain_.K * error - gain_.integral_gain * z[0];
}

double conditional_integration_rate(double error_s, const Input& unsaturated_V,
                                    const Eigen::Vector2d& integral_gain, double limit_V) {
  if (!(limit_V > 0.0)) return error_s;
  for (int j = 0; j < 2; ++j) {
    const double push = -integral_gain[j] * error_s;  // du_j/dt from integrating
    if (std::abs(unsaturated_V[j]) >= limit_V && push * unsaturated_V[j] > 0.0) return 0.0;
  }
  return error_s;
}

Eigen::VectorXd Lqi::state_rate(double t_s, const State& error,
                                const Eigen::VectorXd& z) const {
  Eigen::VectorXd rate(1);
  rate[0] = anti_windup_ ? conditional_integration_rate(error[kS], law(t_s, error, z),
                                                        gain_.integral_gain,
                                                        options().saturation_V)
                         : error[kS];
  return rate;
}

}  // namespace twip
