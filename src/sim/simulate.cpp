#include "twip/sim/simulate.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <sstream>

#include "twip/errors.hpp"
#include "twip/format.hpp"
#include "twip/sim/noise.hpp"

namespace twip {

const char* to_string(RunStatus status) {
  switch (status) {
    case RunStatus::ok: return "ok";
    case RunStatus::fell: return "fell";
    case RunStatus::diverged: return "diverged";
    case RunStatus::saturated: return "saturated";
  }
  return "unknown";
}

const char* to_string(Disturbance::Kind kind) {
  switch (kind) {
    case Disturbance::Kind::force_pulse: return "force_pulse";
    case Disturbance::Kind::impulse: return "impulse";
    case Disturbance::Kind::torque_step: return "torque_step";
    case Disturbance::Kind::torque_pulse: return "torque_pulse";
  }
  return "unknown";
}

bool Measurement::active() const {
  return (noise_std.array() != 0.0).any() || delay_s != 0.0;
}

double end_time(const Disturbance& d) {
  return d.kind == Disturbance::Kind::torque_step ? INFINITY : d.t_s + d.duration_s;
}

namespace {

bool carries_force(const Disturbance& d) {
  return d.kind == Disturbance::Kind::force_pulse || d.kind == Disturbance::Kind::impulse;
}

double force_of(const Disturbance& d) {
  return d.kind == Disturbance::Kind::impulse ? d.impulse_Ns / d.duration_s : d.force_N;
}

}  // namespace

ExternalLoad load_at(const std::vector<Disturbance>& disturbances, double t,
                     double ground_slope_rad) {
  ExternalLoad load;
  load.ground_slope_rad = ground_slope_rad;
  for (const Disturbance& d : disturbances) {
    if (!(d.t_s <= t && t < end_time(d))) continue;
    if (carries_force(d)) {
      load.force_N += force_of(d);
      load.force_height_m = d.height_m;  // validation: overlapping forces share one height
    } else {
      load.pitch_torque_Nm += d.torque_Nm;
    }
  }
  return load;
}

void validate_scenario(const Scenario& s, const std::string& source,
                       const std::string& key_prefix) {
  auto input_error = [&](const std::string& field, const std::string& value,
                         const std::string& problem) {
    std::string key = field;
    if (key_prefix == "--") std::replace(key.begin(), key.end(), '_', '-');
    return twip::input_error(source, key_prefix + key, value, problem);
  };
  if (!s.initial_state.allFinite())
    throw input_error("x0", "non-finite", "every initial state must be finite");
  if (!(s.duration_s > 0.0 && std::isfinite(s.duration_s)))
    throw input_error("duration", format_number(s.duration_s), "must be > 0 s and finite");
  if (!(s.output_period_s > 0.0 && std::isfinite(s.output_period_s)))
    throw input_error("sample_dt", format_number(s.output_period_s), "must be > 0 s");
  // A run keeps its samples in memory (~150 B each; a group keeps one run per model for the
  // comparison with full): 1e6 samples per run bound that to ~150 MB.
  if (s.duration_s / s.output_period_s > 1e6)
    throw input_error("sample_dt", format_number(s.output_period_s),
                      "more than 1e6 output samples per run (the limit: ~150 MB in memory); "
                      "choose a larger sample_dt or a shorter duration");
  if (!(s.stop_pitch_rad > 0.0 && s.stop_pitch_rad < M_PI))
    throw input_error("stop_pitch", format_number(s.stop_pitch_rad), "must be in (0, pi) rad");
  if (!(s.max_saturated_s >= 0.0 && std::isfinite(s.max_saturated_s)))
    throw input_error("max_saturated", format_number(s.max_saturated_s), "must be >= 0 s (0 = never stop)");
  if (!(s.divergence_rate_limit > 0.0))
    throw input_error("divergence_rate_limit", format_number(s.divergence_rate_limit), "must be > 0");
  if (!s.voltage_offset_V.allFinite() || !std::isfinite(s.voltage_offset_from_s))
    throw input_error("voltage_offset", "non-finite", "must be finite");
  if (!(std::abs(s.ground_slope_rad) < M_PI / 2))
    throw input_error("slope", format_number(s.ground_slope_rad), "must be finite with |slope| < pi/2 rad");
  using Kind = Disturbance::Kind;
  for (size_t i = 0; i < s.disturbances.size(); ++i) {
    const Disturbance& d = s.disturbances[i];
    const std::string name = "disturbances[" + std::to_string(i) + "].";
    if (d.kind != Kind::force_pulse && d.kind != Kind::impulse && d.kind != Kind::torque_step &&
        d.kind != Kind::torque_pulse)
      throw input_error(name + "type", std::to_string(static_cast<int>(d.kind)),
                        "unknown disturbance kind");
    const std::string width = d.kind == Kind::impulse ? "width" : "duration";
    const std::pair<const char*, double> fields[] = {
        {"t", d.t_s},           {width.c_str(), d.duration_s}, {"force", d.force_N},
        {"impulse", d.impulse_Ns}, {"height", d.height_m},     {"torque", d.torque_Nm}};
    for (const auto& [field, value] : fields)
      if (!std::isfinite(value)) throw input_error(name + field, format_number(value), "must be finite");
    if (!(d.t_s >= 0.0)) throw input_error(name + "t", format_number(d.t_s), "must be >= 0 s");
    if (d.kind != Kind::torque_step && !(d.duration_s > 0.0))
      throw input_error(name + width, format_number(d.duration_s), "must be > 0 s");
    if (!carries_force(d)) continue;
    for (size_t j = 0; j < i; ++j) {
      const Disturbance& e = s.disturbances[j];
      if (carries_force(e) && e.height_m != d.height_m && d.t_s < end_time(e) &&
          e.t_s < end_time(d))
        throw input_error(name + "height", format_number(d.height_m),
                          "overlaps in time with the force of disturbances[" + std::to_string(j) +
                              "] at another height (" + format_number(e.height_m) +
                              " m); overlapping forces must share one height");
    }
  }
  const Measurement& m = s.measurement;
  for (int i = 0; i < m.noise_std.size(); ++i)
    if (!(m.noise_std[i] >= 0.0 && std::isfinite(m.noise_std[i])))
      throw input_error("measurement.noise." + state_names()[i], format_number(m.noise_std[i]),
                        "must be >= 0 and finite (a standard deviation in the state's unit)");
  if (!(m.delay_s >= 0.0 && std::isfinite(m.delay_s)))
    throw input_error("measurement.delay", format_number(m.delay_s), "must be >= 0 s and finite");
}

namespace {

/// Round-off tolerance of event instants near t: events this close count as simultaneous.
double tolerance(double t) { return 1e-12 * (1 + std::abs(t)); }

/// Event grid on integer multiples, so sample instants never drift by round-off.
struct Clock {
  double period;
  long next = 1;
  double time() const { return period > 0 ? next * period : INFINITY; }
  bool due(double t) const { return period > 0 && std::abs(t - time()) <= tolerance(t); }
};

/// Measurement instants k T - delay serving control instants k T (k >= 1) inside the run:
/// exact, but snapped onto the control grid when within round-off of it (delay a multiple of
/// T), so the two coincide bit for bit instead of being 1e-17 s apart.
struct MeasurementClock {
  double period = 0.0, delay = 0.0, end = 0.0;
  long next = 0;  ///< control index k of the next measurement; 0 = none (time() = INFINITY)
  double at(long k) const {
    if (k < 1 || k * period > end + tolerance(end)) return INFINITY;  // none, or past the end
    const double m = k * period - delay;
    const double grid = std::round(m / period) * period;  // == Clock::time() of that index
    return std::abs(m - grid) <= tolerance(m) ? grid : m;
  }
  double time() const { return at(next); }
  /// First k with a measurement instant in (0, end]; none (time() = INFINITY) when delay >= end.
  void start() {
    if (!(delay < end)) return;  // next = 0: none
    next = std::max(1L, static_cast<long>(std::floor(delay / period)));
    while (!(at(next) > 0.0)) ++next;
    while (next > 1 && at(next - 1) > 0.0) --next;
  }
};

/// "delay 0.0025 s, noise.pitch 0.001, ..." : the nonzero fields, for messages.
std::string describe(const Measurement& m) {
  std::string text;
  const auto add = [&text](const std::string& field) { text += (text.empty() ? "" : ", ") + field; };
  if (m.delay_s != 0.0) add("delay " + format_number(m.delay_s) + " s");
  for (int i = 0; i < m.noise_std.size(); ++i)
    if (m.noise_std[i] != 0.0) add("noise." + state_names()[i] + " " + format_number(m.noise_std[i]));
  return text;
}

}  // namespace

Trajectory simulate(Plant& plant, const Controller& controller, const Scenario& scenario,
                    const std::string& source, const std::atomic<bool>* cancel) {
  validate_scenario(scenario, source);
  const double T = scenario.duration_s;
  const double control_period = controller.options().sample_period_s;
  const bool sampled = control_period > 0.0;
  const Measurement& sensor = scenario.measurement;
  const bool measuring = sensor.active();
  if (measuring && !sampled)
    throw twip::input_error(source, "measurement", describe(sensor),
                            "noise and delay need a sampled controller (control_dt > 0)");
  const int nz = controller.state_dim();
  auto offset = [&](double t) -> Input {
    return t >= scenario.voltage_offset_from_s ? scenario.voltage_offset_V : Input::Zero();
  };

  Trajectory traj;
  traj.model = plant.name();
  traj.controller = controller.name();
  traj.samples.reserve(static_cast<size_t>(T / scenario.output_period_s) + 2);

  Eigen::VectorXd z = Eigen::VectorXd::Zero(nz);  // controller state, sampled mode
  Clock output{scenario.output_period_s}, control{control_period};
  bool offset_pending = scenario.voltage_offset_from_s > 0.0 && scenario.voltage_offset_from_s < T;
  // Disturbance breakpoints in (0, T), ascending: integration stops exactly at each one.
  std::vector<double> breakpoints;
  for (const Disturbance& d : scenario.disturbances)
    for (const double b : {d.t_s, end_time(d)})
      if (b > 0.0 && b < T) breakpoints.push_back(b);
  std::sort(breakpoints.begin(), breakpoints.end());
  breakpoints.erase(std::unique(breakpoints.begin(), breakpoints.end()), breakpoints.end());
  size_t next_breakpoint = 0;
  auto apply_load = [&](double t) {
    plant.set_external_load(load_at(scenario.disturbances, t, scenario.ground_slope_rad));
  };

  // Measurement model (measuring only): measurements taken, oldest first; the front is the one
  // the controller holds. Measurement j (time order, j = 0 at t = 0) of state i gets noise
  // noise_std_i * standard_normal(seed, j, i).
  struct Measured {
    double t;
    State y;
  };
  std::deque<Measured> measurements;
  std::uint64_t measurement_count = 0;
  MeasurementClock measurement_clock{control_period, sensor.delay_s, T};
  if (measuring) measurement_clock.start();
  auto measure = [&](double t, const State& y_true) {
    State y = y_true;
    for (int i = 0; i < y.size(); ++i)
      if (sensor.noise_std[i] != 0.0)
        y[i] += sensor.noise_std[i] * standard_normal(sensor.seed, measurement_count, i);
    ++measurement_count;
    measurements.push_back({t, y});
  };
  // What the controller deciding at t sees: the latest measurement taken at or before
  // t - delay (the one of t = 0 while t < delay). Older ones are dropped.
  auto measured = [&](double t) -> State {
    const double seen = t - sensor.delay_s;
    while (measurements.size() > 1 && measurements[1].t <= seen + tolerance(t))
      measurements.pop_front();
    return measurements.front().y;
  };

  double held_t = 0.0;
  State held_y = scenario.initial_state;  // the measurement of the last control instant
  Eigen::VectorXd held_z = z;              // the controller state that command used
  Input commanded = Input::Zero();         // sampled mode: the command the plant holds
  auto command = [&](const Input& u) {
    // Checked here for every plant alike (the full model would refuse it as bad input).
    if (!u.allFinite()) throw SimulationError("the controller returned non-finite voltages");
    commanded = u;
    plant.set_voltages(u);
  };
  auto control_update = [&](double t, const State& y) {
    held_t = t;
    held_y = y;
    held_z = z;
    const Input u = controller.voltages(t, y, z, offset(t));
    if (nz > 0) z += control_period * controller.rate(t, y, z);  // digital integrator
    command(u);
  };
  // Every stored sample has finite voltages: a non-finite command ends the run as diverged
  // before it can reach the trajectory or the metrics.
  auto record = [&]() {
    Observation obs = plant.observe();
    if (!obs.voltages.allFinite()) throw SimulationError("the voltages became non-finite");
    if (sampled) obs.z = z;
    traj.samples.push_back(obs);
  };

  try {
    if (sampled) {
      plant.reset(scenario.initial_state, 0.0, Eigen::VectorXd());
      if (measuring) {
        measure(0.0, scenario.initial_state);
        control_update(0.0, measured(0.0));
      } else {
        control_update(0.0, scenario.initial_state);
      }
    } else {
      plant.reset(scenario.initial_state, 0.0, Eigen::VectorXd::Zero(nz));
      FeedbackLaw law;
      law.state_dim = nz;
      law.voltages = [&](double t, const State& y, const Eigen::VectorXd& zc) {
        return controller.voltages(t, y, zc, offset(t));
      };
      if (nz > 0)
        law.state_rate = [&](double t, const State& y, const Eigen::VectorXd& zc) {
          return controller.rate(t, y, zc);
        };
      plant.set_feedback(std::move(law));
    }
    apply_load(0.0);  // reset() cleared the loads
    record();
    double t = 0.0;
    const double saturation = controller.options().saturation_V;
    // Per motor: the limit it sits at (+1, -1, 0 = none) and since when.
    int pinned_side[2] = {0, 0};
    double pinned_since[2] = {-1.0, -1.0};
    while (t < T) {
      if (cancel && cancel->load(std::memory_order_relaxed))
        throw Interrupted("interrupted at t = " + std::to_string(t) + " s");
      double t_next = std::min({output.time(), control.time(), T});
      if (offset_pending) t_next = std::min(t_next, scenario.voltage_offset_from_s);
      if (next_breakpoint < breakpoints.size())
        t_next = std::min(t_next, breakpoints[next_breakpoint]);
      if (measuring) t_next = std::min(t_next, measurement_clock.time());
      plant.advance_to(t_next);
      t = t_next;
      // A breakpoint within the clocks' round-off tolerance of t counts as reached (no
      // 1e-17 s steps); the load is evaluated at the breakpoint itself, so exactly the
      // disturbances that start there are on and those that end there are off.
      if (next_breakpoint < breakpoints.size() &&
          breakpoints[next_breakpoint] <= t + tolerance(t)) {
        double reached = t;
        while (next_breakpoint < breakpoints.size() &&
               breakpoints[next_breakpoint] <= t + tolerance(t))
          reached = std::max(reached, breakpoints[next_breakpoint++]);
        apply_load(reached);  // before any state check or control update at t
      }
      const Observation now = plant.observe();
      if (!now.y.allFinite()) throw SimulationError("the state became non-finite");
      const double fastest = std::max({std::abs(now.y[kV]), std::abs(now.y[kPitchRate]),
                                       std::abs(now.y[kHeadingRate])});
      if (fastest > scenario.divergence_rate_limit) {
        std::ostringstream m;
        m << "the state left the physical range at t = " << t << " s (|v| or a rate = " << fastest
          << " > " << scenario.divergence_rate_limit << ")";
        throw SimulationError(m.str());
      }
      // A measurement due now is taken (and queued) before any control decision at t: with
      // zero delay the control instant at t uses it at once.
      if (measuring && measurement_clock.time() <= t + tolerance(t)) {
        measure(measurement_clock.time(), now.y);
        ++measurement_clock.next;
      }
      const bool control_due = control.due(t);
      if (offset_pending && t >= scenario.voltage_offset_from_s) {
        offset_pending = false;
        // The offset is added to the held command at once (between control instants the
        // controller's output and state are held: no extra integrator step). At a control
        // instant the update below applies it.
        if (sampled && !control_due)
          command(controller.voltages(held_t, held_y, held_z, offset(t)));
      }
      if (control_due) {
        ++control.next;
        control_update(t, measuring ? measured(t) : now.y);
      }
      const bool output_due = output.due(t) || t >= T;
      if (output.due(t)) ++output.next;
      if (std::abs(now.y[kPitch]) > scenario.stop_pitch_rad) {
        record();
        std::ostringstream m;
        m << "|pitch| = " << std::abs(now.y[kPitch]) << " rad exceeded the fall limit "
          << scenario.stop_pitch_rad << " rad at t = " << t << " s";
        traj.status = RunStatus::fell;
        traj.reason = m.str();
        break;
      }
      // Permanent saturation: a motor's command pinned at the same supply limit (same sign)
      // at every event for max_saturated_s. Switching between +limit and -limit (sliding-
      // mode chattering at the rails) still controls, so it resets the stretch.
      // The command in force now: sampled, the one held (set above or at an earlier event);
      // continuous, the law's output in `now` (nothing has changed the plant since).
      if (saturation > 0.0 && scenario.max_saturated_s > 0.0) {
        const Input& u = sampled ? commanded : now.voltages;
        const double rail = saturation * (1.0 - 1e-12);
        int stuck = -1;  // the first motor pinned for max_saturated_s, if any
        for (int i = 0; i < 2; ++i) {
          int side = 0;
          if (u[i] >= rail) side = 1;
          else if (u[i] <= -rail) side = -1;
          if (side != pinned_side[i]) pinned_side[i] = side, pinned_since[i] = t;
          if (stuck < 0 && side != 0 && t - pinned_since[i] >= scenario.max_saturated_s) stuck = i;
        }
        if (stuck >= 0) {
          record();
          std::ostringstream m;
          m << "the " << input_names()[stuck] << " command stayed at the "
            << (pinned_side[stuck] > 0 ? "+" : "-") << saturation << " V supply limit from t = "
            << pinned_since[stuck] << " s to t = " << t << " s (max_saturated "
            << scenario.max_saturated_s << " s)";
          traj.status = RunStatus::saturated;
          traj.reason = m.str();
          break;
        }
      }
      if (output_due) record();
    }
  } catch (const SimulationError& e) {
    traj.status = RunStatus::diverged;
    traj.reason = e.what();
  }
  traj.stats = plant.stats();
  return traj;
}

}  // namespace twip
