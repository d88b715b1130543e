#pragma once
/// @file A controller designed about a trim (steady motion): the trim voltages fed forward,
/// the inner law on the deviation from the trim state (docs/control.md, "Design point").
#include <memory>

#include "twip/controllers/controller.hpp"

namespace twip {

/// u = u_trim + inner.law(t, e - [0, 0, pitch_trim, 0, 0, 0], z): the reference (inner's
/// options, moving along the steady motion: s = v t, heading = w t) has pitch 0, the trim
/// state pitch_trim. The inner state (PISMC's integral z) integrates the same deviation, so
/// at the trim it stays 0. Saturation and sampling are inner's options.
class TrimOffset final : public Controller {
 public:
  /// pitch_rad: the trim's pitch (rad); voltages_V: the trim's [V_R, V_L] (V).
  TrimOffset(std::unique_ptr<Controller> inner, double pitch_rad, const Input& voltages_V);
  std::string name() const override { return inner_->name(); }
  int state_dim() const override { return inner_->state_dim(); }
  Input law(double t_s, const State& error, const Eigen::VectorXd& z) const override;
  Eigen::VectorXd state_rate(double t_s, const State& error,
                             const Eigen::VectorXd& z) const override;
  Eigen::VectorXd update(double t_s, const State& error, const Eigen::VectorXd& z,
                         double period_s) const override;
  const Controller& inner() const { return *inner_; }
  /// The inner controller's (the trim offsets are constants).
  std::optional<LinearPart> linear_part(double period_s) const override;

 private:
  State deviation(State error) const;
  std::unique_ptr<Controller> inner_;
  double pitch_rad_;
  Input voltages_V_;
};

}  // namespace twip
