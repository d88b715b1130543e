#include <algorithm>
#include <cmath>

#include "twip/sim/simulate_stages.hpp"

namespace twip {

double event_tolerance(double t_s) { return 1e-12 * (1 + std::abs(t_s)); }

double EventSchedule::Clock::time() const { return period > 0 ? next * period : INFINITY; }

bool EventSchedule::Clock::due(double t_s) const {
  return period > 0 && std::abs(t_s - time()) <= event_tolerance(t_s);
}

// Exact k T - delay, but snapped onto the control grid when within round-off of it (delay a
// multiple of T), so the two coincide bit for bit instead of being 1e-17 s apart.
double EventSchedule::MeasurementClock::at(long k) const {
  if (k < 1 || k * period > end + event_tolerance(end)) return INFINITY;  // none, or past the end
  const double m = k * period - delay;
  const double grid = std::round(m / period) * period;  // == Clock::time() of that index
  return std::abs(m - grid) <= event_tolerance(m) ? grid : m;
}

void EventSchedule::MeasurementClock::start() {
  if (!(delay < end)) return;  // next = 0: none
  next = std::max(1L, static_cast<long>(std::floor(delay / period)));
  while (!(at(next) > 0.0)) ++next;
  while (next > 1 && at(next - 1) > 0.0) --next;
}

EventSchedule::EventSchedule(const Scenario& scenario, double control_period_s, bool measuring)
    : end_s_(scenario.duration_s),
      output_{scenario.output_period_s},
      control_{control_period_s},
      measurement_{control_period_s, scenario.measurement.delay_s, scenario.duration_s},
      offset_from_s_(scenario.voltage_offset_from_s),
      offset_pending_(offset_from_s_ > 0.0 && offset_from_s_ < end_s_) {
  if (measuring) measurement_.start();
  for (const Disturbance& d : scenario.disturbances)
    for (const double b : {d.t_s, end_time(d)})
      if (b > 0.0 && b < end_s_) breakpoints_.push_back(b);
  std::sort(breakpoints_.begin(), breakpoints_.end());
  breakpoints_.erase(std::unique(breakpoints_.begin(), breakpoints_.end()), breakpoints_.end());
}

double EventSchedule::next_stop() const {
  return std::min(output_.time(), next_input_change());  // +infinity parts when unused
}

EventSchedule::EventSchedule(const Scenario& scenario, double control_period_s, bool measuring,
                             std::vector<double> law_breakpoints)
    : EventSchedule(scenario, control_period_s, measuring) {
  for (const double b : law_breakpoints)
    if (b > 0.0 && b < end_s_) law_breakpoints_.push_back(b);
  std::sort(law_breakpoints_.begin(), law_breakpoints_.end());
}

double EventSchedule::next_input_change() const {
  double t_next = std::min(control_.time(), end_s_);
  if (next_law_breakpoint_ < law_breakpoints_.size())
    t_next = std::min(t_next, law_breakpoints_[next_law_breakpoint_]);
  if (offset_pending_) t_next = std::min(t_next, offset_from_s_);
  if (next_breakpoint_ < breakpoints_.size())
    t_next = std::min(t_next, breakpoints_[next_breakpoint_]);
  return std::min(t_next, measurement_.time());
}

DueEvents EventSchedule::reach(double t) {
  DueEvents due;
  // A breakpoint within round-off of t counts as reached (no 1e-17 s steps); the load is
  // evaluated at the breakpoint itself, so exactly the disturbances that start there are on
  // and those that end there are off.
  due.load_time_s = t;
  while (next_breakpoint_ < breakpoints_.size() &&
         breakpoints_[next_breakpoint_] <= t + event_tolerance(t)) {
    due.load_changes = true;
    due.load_time_s = std::max(due.load_time_s, breakpoints_[next_breakpoint_++]);
  }
  // At most one measurement per stop: each instant is a stop of its own.
  if (measurement_.time() <= t + event_tolerance(t)) {
    due.measurement = true;
    due.measurement_time_s = measurement_.time();
    ++measurement_.next;
  }
  while (next_law_breakpoint_ < law_breakpoints_.size() &&
         law_breakpoints_[next_law_breakpoint_] <= t + event_tolerance(t))
    ++next_law_breakpoint_;
  due.control = control_.due(t);
  if (offset_pending_ && t >= offset_from_s_) {
    offset_pending_ = false;
    due.offset_starts = true;
  }
  if (due.control) ++control_.next;
  due.output = output_.due(t) || t >= end_s_;
  if (output_.due(t)) ++output_.next;
  return due;
}

}  // namespace twip
