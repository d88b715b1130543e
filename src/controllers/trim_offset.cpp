#include "twip/controllers/trim_offset.hpp"

namespace twip {

TrimOffset::TrimOffset(std::unique_ptr<Controller> inner, double pitch_rad, const Input& voltages_V,
                       Eigen::VectorXd readings_offset)
    : ForwardingController(std::move(inner)), pitch_rad_(pitch_rad), voltages_V_(voltages_V),
      readings_offset_(std::move(readings_offset)) {}

State TrimOffset::deviation(State error) const {
  error[kPitch] -= pitch_rad_;  // references have pitch 0; the trim leans
  return error;
}

Eigen::VectorXd TrimOffset::deviation_readings(const Eigen::VectorXd& readings) const {
  // Returned as given when there is no offset, so a design point at rest is the bare
  // controller bit for bit.
  if (readings_offset_.size() == 0) return readings;
  return readings - readings_offset_;
}

Input TrimOffset::law(double t_s, const State& error, const Eigen::VectorXd& z) const {
  return voltages_V_ + inner().law(t_s, deviation(error), z);
}

Eigen::VectorXd TrimOffset::state_rate(double t_s, const State& error,
                                       const Eigen::VectorXd& z) const {
  return inner().state_rate(t_s, deviation(error), z);
}

Eigen::VectorXd TrimOffset::update(double t_s, const State& error, const Eigen::VectorXd& z,
                                   double period_s) const {
  return inner().update(t_s, deviation(error), z, period_s);
}

Input TrimOffset::law_from_readings(double t_s, const Eigen::VectorXd& readings,
                                    const Eigen::VectorXd& z) const {
  return voltages_V_ + inner().law_from_readings(t_s, deviation_readings(readings), z);
}

Eigen::VectorXd TrimOffset::update_from_readings(double t_s, const Eigen::VectorXd& readings,
                                                 const Eigen::VectorXd& z, const Input& applied_V,
                                                 double period_s) const {
  return inner().update_from_readings(t_s, deviation_readings(readings), z,
                                      applied_V - voltages_V_, period_s);
}

Eigen::VectorXd TrimOffset::start_from_readings(const Eigen::VectorXd& readings,
                                                const Eigen::VectorXd& z) const {
  return inner().start_from_readings(deviation_readings(readings), z);
}

}  // namespace twip
