#include "twip/controllers/controller.hpp"

#include <algorithm>
#include <stdexcept>

namespace twip {

namespace {

/// The reference's motion state: position, speed, heading and heading rate.
struct Motion {
  double s = 0.0, v = 0.0, heading = 0.0, heading_rate = 0.0;
};

/// `from` advanced by dt_s with v and heading_rate linear from `from`'s values to (v_end,
/// rate_end) over the segment's length length_s (length_s = 0: constant; exact integrals).
Motion advance(const Motion& from, double dt_s, double length_s, double v_end, double rate_end) {
  const double f = length_s > 0.0 ? dt_s / length_s : 0.0;
  const double dv = length_s > 0.0 ? v_end - from.v : 0.0;
  const double dw = length_s > 0.0 ? rate_end - from.heading_rate : 0.0;
  Motion m;
  m.v = from.v + dv * f;
  m.heading_rate = from.heading_rate + dw * f;
  m.s = from.s + (from.v + 0.5 * dv * f) * dt_s;
  m.heading = from.heading + (from.heading_rate + 0.5 * dw * f) * dt_s;
  return m;
}

/// The motion at point `next`'s time (dt = its time - t_prev) entering it from `m`.
Motion enter(const Motion& m, double t_prev, const ReferencePoint& next) {
  const double length = next.t_s - t_prev;
  Motion at = next.ramp ? advance(m, length, length, next.v_mps, next.heading_rate_radps)
                        : advance(m, length, 0.0, 0.0, 0.0);
  at.s = next.s_m.value_or(at.s);
  at.heading = next.heading_rad.value_or(at.heading);
  at.v = next.v_mps;
  at.heading_rate = next.heading_rate_radps;
  return at;
}

}  // namespace

State Reference::at(double t_s) const {
  Motion m;  // rest at the origin before the first point
  double t_prev = 0.0;
  for (const ReferencePoint& p : points) {
    if (t_s < p.t_s) {
      if (p.ramp || &p != &points.front())
        m = p.ramp ? advance(m, t_s - t_prev, p.t_s - t_prev, p.v_mps, p.heading_rate_radps)
                   : advance(m, t_s - t_prev, 0.0, 0.0, 0.0);
      t_prev = t_s;
      break;
    }
    m = enter(m, t_prev, p);
    t_prev = p.t_s;
  }
  if (t_prev < t_s) m = advance(m, t_s - t_prev, 0.0, 0.0, 0.0);
  State ref = State::Zero();
  ref[kS] = m.s;
  ref[kV] = m.v;
  ref[kHeading] = m.heading;
  ref[kHeadingRate] = m.heading_rate;
  return ref;
}

std::pair<double, double> Reference::position_at_point(size_t i) const {
  Motion m;
  double t_prev = 0.0;
  for (size_t k = 0; k <= i && k < points.size(); ++k) {
    m = enter(m, t_prev, points[k]);
    t_prev = points[k].t_s;
  }
  return {m.s, m.heading};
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
  return saturated(law(t_s, y - options_.reference.at(t_s), z) + offset_V);
}

Input Controller::saturated(const Input& u) const {
  if (!(options_.saturation_V > 0.0)) return u;
  return u.cwiseMax(-options_.saturation_V).cwiseMin(options_.saturation_V);
}

Input Controller::law_from_readings(double, const Eigen::VectorXd&, const Eigen::VectorXd&) const {
  throw std::logic_error(name() + ": this controller reads the state, not sensors");
}

Eigen::VectorXd Controller::update_from_readings(double, const Eigen::VectorXd&,
                                                 const Eigen::VectorXd&, const Input&,
                                                 double) const {
  throw std::logic_error(name() + ": this controller reads the state, not sensors");
}

Input Controller::voltages_from_readings(double t_s, const Eigen::VectorXd& readings,
                                         const Eigen::VectorXd& z, const Input& offset_V) const {
  return saturated(law_from_readings(t_s, readings, z) + offset_V);
}

Eigen::VectorXd Controller::rate(double t_s, const State& y, const Eigen::VectorXd& z) const {
  return state_rate(t_s, y - options_.reference.at(t_s), z);
}

Eigen::VectorXd Controller::next_state(double t_s, const State& y, const Eigen::VectorXd& z,
                                       double period_s) const {
  return update(t_s, y - options_.reference.at(t_s), z, period_s);
}

}  // namespace twip
