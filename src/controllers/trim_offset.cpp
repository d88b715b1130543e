#include "twip/controllers/trim_offset.hpp"

namespace twip {

TrimOffset::TrimOffset(std::unique_ptr<Controller> inner, double pitch_rad, const Input& voltages_V)
    : Controller(inner->options()), inner_(std::move(inner)), pitch_rad_(pitch_rad),
      voltages_V_(voltages_V) {}

State TrimOffset::deviation(State error) const {
  error[kPitch] -= pitch_rad_;  // references have pitch 0; the trim leans
  return error;
}

Input TrimOffset::law(double t_s, const State& error, const Eigen::VectorXd& z) const {
  return voltages_V_ + inner_->law(t_s, deviation(error), z);
}

Eigen::VectorXd TrimOffset::state_rate(double t_s, const State& error,
                                       const Eigen::VectorXd& z) const {
  return inner_->state_rate(t_s, deviation(error), z);
}

Eigen::VectorXd TrimOffset::update(double t_s, const State& error, const Eigen::VectorXd& z,
                                   double period_s) const {
  return inner_->update(t_s, deviation(error), z, period_s);
}

}  // namespace twip
