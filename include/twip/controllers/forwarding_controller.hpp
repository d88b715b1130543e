#pragma once
/// @file The base of every controller wrapper: forwards each virtual of Controller to the
/// wrapped controller, so a wrapper overrides only what it changes and cannot drop a call
/// (TrimOffset once dropped the four sensor calls, so an LQG with a design point ran as LQR;
/// DemandRecorder dropped start_from_readings). A virtual added to Controller is forwarded
/// here and probed in tests/test_forwarding_controller.cpp.
#include <memory>
#include <string>

#include "twip/controllers/controller.hpp"

namespace twip {

class ForwardingController : public Controller {
 public:
  /// Wraps `inner`, owned.
  explicit ForwardingController(std::unique_ptr<Controller> inner)
      : Controller(inner->options()), owned_(std::move(inner)), inner_(*owned_) {}
  /// Wraps `inner`, which must outlive the wrapper.
  explicit ForwardingController(const Controller& inner)
      : Controller(inner.options()), inner_(inner) {}

  std::string name() const override { return inner_.name(); }
  int state_dim() const override { return inner_.state_dim(); }
  Input law(double t_s, const State& error, const Eigen::VectorXd& z) const override {
    return inner_.law(t_s, error, z);
  }
  Eigen::VectorXd state_rate(double t_s, const State& error,
                             const Eigen::VectorXd& z) const override {
    return inner_.state_rate(t_s, error, z);
  }
  Eigen::VectorXd update(double t_s, const State& error, const Eigen::VectorXd& z,
                         double period_s) const override {
    return inner_.update(t_s, error, z, period_s);
  }
  const SensorSet* sensors() const override { return inner_.sensors(); }
  Input law_from_readings(double t_s, const Eigen::VectorXd& readings,
                          const Eigen::VectorXd& z) const override {
    return inner_.law_from_readings(t_s, readings, z);
  }
  Eigen::VectorXd update_from_readings(double t_s, const Eigen::VectorXd& readings,
                                       const Eigen::VectorXd& z, const Input& applied_V,
                                       double period_s) const override {
    return inner_.update_from_readings(t_s, readings, z, applied_V, period_s);
  }
  Eigen::VectorXd start_from_readings(const Eigen::VectorXd& readings,
                                      const Eigen::VectorXd& z) const override {
    return inner_.start_from_readings(readings, z);
  }
  /// A trim offset or a recorder is constant or passive: the linear part is the inner's.
  std::optional<LinearPart> linear_part(double period_s) const override {
    return inner_.linear_part(period_s);
  }

  const Controller& inner() const { return inner_; }

 private:
  std::unique_ptr<Controller> owned_;  ///< empty when the wrapper does not own inner
  const Controller& inner_;
};

}  // namespace twip
