#include "twip/controllers/pismc.hpp"

#include <cmath>
#include <stdexcept>

#include <Eigen/Dense>

namespace twip {

Eigen::Matrix<double, 2, 6> paper_sliding_surface() {
  Eigen::Matrix<double, 2, 6> C;
  C << 7899, 5400, 20, 200, 77, 500,  //
      81, 1, 600, 91, 150, 13;
  return C;
}

Pismc::Pismc(const PismcDesign& design, ControllerOptions options)
    : Controller(std::move(options)), design_(design) {
  if (!(design.eta > 0.0 && std::isfinite(design.eta)))
    throw std::invalid_argument("pismc: eta must be positive and finite");
  const Eigen::Matrix2d CB = design.C * design.B;
  const Eigen::JacobiSVD<Eigen::Matrix2d> svd(CB);
  const double cond = svd.singularValues()[0] / svd.singularValues()[1];
  if (!(cond < 1e12))
    throw std::invalid_argument("pismc: C B is singular (condition number " +
                                std::to_string(cond) + ")");
  CB_ = CB;
  CB_inverse_ = CB.inverse();
  integral_gain_ = design.C * (design.A - design.B * design.K);
}

Eigen::Vector2d Pismc::sliding_variable(const State& error, const Eigen::VectorXd& z) const {
  return design_.C * error - z.head<2>();
}

Input Pismc::law(double, const State& error, const Eigen::VectorXd& z) const {
  const Eigen::Vector2d sigma = sliding_variable(error, z);
  const double phi = design_.boundary_layer;
  Eigen::Vector2d switching;
  for (int i = 0; i < 2; ++i)
    switching[i] = phi > 0.0 ? std::clamp(sigma[i] / phi, -1.0, 1.0)
                             : static_cast<double>((sigma[i] > 0.0) - (sigma[i] < 0.0));
  return -design_.K * error - CB_inverse_ * (design_.eta * design_.eta) * switching;
}

Eigen::VectorXd Pismc::state_rate(double t_s, const State& error,
                                  const Eigen::VectorXd& z) const {
  Eigen::VectorXd rate = integral_gain_ * error;
  const double limit = options().saturation_V;
  if (!design_.back_calculation || !(limit > 0.0)) return rate;
  const Input u = law(t_s, error, z);
  const Input applied = u.cwiseMax(-limit).cwiseMin(limit);
  return rate + CB_ * (applied - u);  // keeps sigma' = C B (u + K e) with the applied u
}

}  // namespace twip
