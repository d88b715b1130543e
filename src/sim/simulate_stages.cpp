#include "twip/sim/simulate_stages.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "twip/sim/noise.hpp"

namespace twip {

Input offset_at(const Scenario& scenario, double t_s) {
  const Input offset = t_s >= scenario.voltage_offset_from_s ? scenario.voltage_offset_V : Input::Zero();
  // Without an excitation the offset is returned as it stands (no + 0: the same bits).
  return scenario.excitation.active() ? Input(offset + excitation_at(scenario.excitation, t_s)) : offset;
}

// ---------------------------------------------------------------- sensor

void Sensor::take(double t_s, const State& true_state) {
  State y = true_state;
  for (int i = 0; i < y.size(); ++i)
    if (measurement_.noise_std[i] != 0.0)
      y[i] += measurement_.noise_std[i] * standard_normal(measurement_.seed, count_, i);
  ++count_;
  queue_.push_back({t_s, y});
}

State Sensor::seen_at(double t_s) {
  const double seen = t_s - measurement_.delay_s;
  while (queue_.size() > 1 && queue_[1].t_s <= seen + event_tolerance(t_s)) queue_.pop_front();
  return queue_.front().y;
}

// ---------------------------------------------------------------- checks

std::string SaturationWatch::check(double t_s, const Input& command_V) {
  if (!(saturation_V_ > 0.0 && max_saturated_s_ > 0.0)) return "";
  const double rail = saturation_V_ * (1.0 - 1e-12);
  int stuck = -1;  // the first motor pinned for max_saturated_s, if any
  for (int i = 0; i < 2; ++i) {
    int side = 0;
    if (command_V[i] >= rail) side = 1;
    else if (command_V[i] <= -rail) side = -1;
    if (side != pinned_side_[i]) pinned_side_[i] = side, pinned_since_s_[i] = t_s;
    if (stuck < 0 && side != 0 && t_s - pinned_since_s_[i] >= max_saturated_s_) stuck = i;
  }
  if (stuck < 0) return "";
  std::ostringstream m;
  m << "the " << input_names()[stuck] << " command stayed at the "
    << (pinned_side_[stuck] > 0 ? "+" : "-") << saturation_V_ << " V supply limit from t = "
    << pinned_since_s_[stuck] << " s to t = " << t_s << " s (max_saturated "
    << max_saturated_s_ << " s)";
  return m.str();
}

void check_state(double t_s, const State& y, double divergence_rate_limit) {
  if (!y.allFinite()) throw SimulationError("the state became non-finite");
  const double fastest =
      std::max({std::abs(y[kV]), std::abs(y[kPitchRate]), std::abs(y[kHeadingRate])});
  if (fastest > divergence_rate_limit) {
    std::ostringstream m;
    m << "the state left the physical range at t = " << t_s << " s (|v| or a rate = " << fastest
      << " > " << divergence_rate_limit << ")";
    throw SimulationError(m.str());
  }
}

std::string fall_reason(double t_s, const State& y, double stop_pitch_rad) {
  if (!(std::abs(y[kPitch]) > stop_pitch_rad)) return "";
  std::ostringstream m;
  m << "|pitch| = " << std::abs(y[kPitch]) << " rad exceeded the fall limit " << stop_pitch_rad
    << " rad at t = " << t_s << " s";
  return m.str();
}

// ---------------------------------------------------------------- recording

void store_sample(Observation observation, const Eigen::VectorXd* sampled_state,
                  std::vector<Observation>& samples) {
  if (!observation.voltages.allFinite()) throw SimulationError("the voltages became non-finite");
  if (sampled_state) observation.z = *sampled_state;
  samples.push_back(std::move(observation));
}

// ---------------------------------------------------------------- control

SampledControl::SampledControl(const Controller& controller, const Scenario& scenario,
                               Plant& plant)
    : controller_(controller),
      scenario_(scenario),
      plant_(plant),
      z_(Eigen::VectorXd::Zero(controller.state_dim())),
      held_y_(scenario.initial_state),
      held_z_(z_) {
  if (controller.sensors())
    sensors_.emplace(*controller.sensors(), controller.options().sample_period_s);
}

void SampledControl::update(double t_s, const State& y) {
  held_t_s_ = t_s;
  held_y_ = y;
  held_z_ = z_;
  const Input u = controller_.voltages(t_s, y, z_, offset_at(scenario_, t_s));
  if (z_.size() > 0)
    z_ = controller_.next_state(t_s, y, z_, controller_.options().sample_period_s);
  command(u);
}

void SampledControl::update_from_sensors(double t_s, const Observation& now) {
  const double slope = scenario_.ground_slope_rad;
  const State y_dot =
      plant_.derivative_at(now.y, commanded_, load_at(scenario_.disturbances, t_s, slope));
  const Readings ideal =
      ideal_readings(now.y, y_dot, now.wheel_angle_R_rad, now.wheel_angle_L_rad,
                     *controller_.sensors(), plant_.params().gravity, slope);
  held_t_s_ = t_s;
  held_y_ = now.y;
  const long step = std::lround(t_s / controller_.options().sample_period_s);
  held_readings_ = sensors_->read(step, t_s, ideal);
  if (!started_) z_ = controller_.start_from_readings(held_readings_, z_);
  started_ = true;
  held_z_ = z_;
  const Input u =
      controller_.voltages_from_readings(t_s, held_readings_, z_, offset_at(scenario_, t_s));
  z_ = controller_.update_from_readings(t_s, held_readings_, z_, u,
                                        controller_.options().sample_period_s);
  command(u);
}

void SampledControl::offset_steps_in(double t_s) {
  const Input offset = offset_at(scenario_, t_s);
  command(sensors_
              ? controller_.voltages_from_readings(held_t_s_, held_readings_, held_z_, offset)
              : controller_.voltages(held_t_s_, held_y_, held_z_, offset));
}

void SampledControl::command(const Input& u) {
  // Checked here for every plant alike (the full model would refuse it as bad input).
  if (!u.allFinite()) throw SimulationError("the controller returned non-finite voltages");
  commanded_ = u;
  plant_.set_voltages(u);
}

FeedbackLaw continuous_law(const Controller& controller, const Scenario& scenario) {
  FeedbackLaw law;
  law.state_dim = controller.state_dim();
  law.voltages = [&controller, &scenario](double t, const State& y, const Eigen::VectorXd& z) {
    return controller.voltages(t, y, z, offset_at(scenario, t));
  };
  if (law.state_dim > 0)
    law.state_rate = [&controller](double t, const State& y, const Eigen::VectorXd& z) {
      return controller.rate(t, y, z);
    };
  return law;
}

}  // namespace twip
