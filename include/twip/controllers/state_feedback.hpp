#pragma once
/// @file Static state feedback u = -K (y - y_ref): pole placement, LQR, or a gain file.
#include "twip/controllers/controller.hpp"

namespace twip {

class StateFeedback final : public Controller {
 public:
  /// K: 2x6 gain (rows V_R, V_L; columns canonical states). `label` names it in results
  /// ("pp", "lqr", "gains:FILE").
  StateFeedback(std::string label, const GainMatrix& K, ControllerOptions options = {});
  std::string name() const override { return label_; }
  Input law(double t_s, const State& error, const Eigen::VectorXd& z) const override;
  const GainMatrix& gain() const { return K_; }
  /// u = -K e (any period).
  std::optional<LinearPart> linear_part(double period_s) const override;

 private:
  std::string label_;
  GainMatrix K_;
};

/// Zero volts (shorted motors) plus whatever offset the loop adds: `--controller none`.
class ZeroVoltage final : public Controller {
 public:
  explicit ZeroVoltage(ControllerOptions options = {}) : Controller(std::move(options)) {}
  std::string name() const override { return "none"; }
  Input law(double, const State&, const Eigen::VectorXd&) const override { return Input::Zero(); }
  std::optional<LinearPart> linear_part(double period_s) const override;
};

}  // namespace twip
