#include "twip/controllers/controller.hpp"

#include <algorithm>

namespace twip {

State Reference::at(double t_s) const {
  State ref = State::Zero();
  // The last point at or before t_s is active.
  const auto after = std::upper_bound(points.begin(), points.end(), t_s,
                                      [](double t, const ReferencePoint& p) { return t < p.t_s; });
  if (after == points.begin()) return ref;
  const ReferencePoint& p = *(after - 1);
  const double dt = t_s - p.t_s;
  ref[kS] = p.s_m + p.v_mps * dt;
  ref[kV] = p.v_mps;
  ref[kHeading] = p.heading_rad + p.heading_rate_radps * dt;
  ref[kHeadingRate] = p.heading_rate_radps;
  return ref;
}

Eigen::VectorXd Controller::state_rate(double, const State&, const Eigen::VectorXd&) const {
  return Eigen::VectorXd();
}

Eigen::VectorXd Controller::update(double t_s, const State& error, const Eigen::VectorXd& z,
                                   double period_s) const {
  return z + period_s * state_rate(t_s, error, z);
}

Input Controller::voltages(double t_s, const State& y, const Eigen::VectorXd& z,
                           const Input& offset_V) const {
  Input u = law(t_s, y - options_.reference.at(t_s), z) + offset_V;
  if (options_.saturation_V > 0.0)
    u = u.cwiseMax(-options_.saturation_V).cwiseMin(options_.saturation_V);
  return u;
}

Eigen::VectorXd Controller::rate(double t_s, const State& y, const Eigen::VectorXd& z) const {
  return state_rate(t_s, y - options_.reference.at(t_s), z);
}

Eigen::VectorXd Controller::next_state(double t_s, const State& y, const Eigen::VectorXd& z,
                                       double period_s) const {
  return update(t_s, y - options_.reference.at(t_s), z, period_s);
}

}  // namespace twip
