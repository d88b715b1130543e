#pragma once
/// @file A controller designed about a trim (steady motion): the trim voltages fed forward,
/// the inner law on the deviation from the trim state (docs/control.md, "Design point").
#include <memory>

#include "twip/controllers/forwarding_controller.hpp"

namespace twip {

/// u = u_trim + inner.law(t, e - [0, 0, pitch_trim, 0, 0, 0], z): the reference (inner's
/// options, moving along the steady motion: s = v t, heading = w t) has pitch 0, the trim
/// state pitch_trim. The inner state (PISMC's integral z) integrates the same deviation, so
/// at the trim it stays 0. Saturation and sampling are inner's options.
/// A controller that reads sensors gets the readings less `readings_offset` (what the trim's
/// lean and turn add to the readings of the reference, about_trim) and, in its update, the
/// applied voltages less u_trim: its filter then runs on the deviation it was designed for.
class TrimOffset final : public ForwardingController {
 public:
  /// pitch_rad: the trim's pitch (rad); voltages_V: the trim's [V_R, V_L] (V);
  /// readings_offset: per Readings channel (dim kReadingCount), or empty for a controller
  /// that sees the state.
  TrimOffset(std::unique_ptr<Controller> inner, double pitch_rad, const Input& voltages_V,
             Eigen::VectorXd readings_offset = {});
  Input law(double t_s, const State& error, const Eigen::VectorXd& z) const override;
  Eigen::VectorXd state_rate(double t_s, const State& error,
                             const Eigen::VectorXd& z) const override;
  Eigen::VectorXd update(double t_s, const State& error, const Eigen::VectorXd& z,
                         double period_s) const override;
  Input law_from_readings(double t_s, const Eigen::VectorXd& readings,
                          const Eigen::VectorXd& z) const override;
  Eigen::VectorXd update_from_readings(double t_s, const Eigen::VectorXd& readings,
                                       const Eigen::VectorXd& z, const Input& applied_V,
                                       double period_s) const override;
  Eigen::VectorXd start_from_readings(const Eigen::VectorXd& readings,
                                      const Eigen::VectorXd& z) const override;

 private:
  State deviation(State error) const;
  /// readings - readings_offset (readings unchanged when the offset is empty).
  Eigen::VectorXd deviation_readings(const Eigen::VectorXd& readings) const;
  double pitch_rad_;
  Input voltages_V_;
  Eigen::VectorXd readings_offset_;
};

}  // namespace twip
