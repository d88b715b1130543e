#include "twip/sim/simulate.hpp"

#include <optional>
#include <stdexcept>

#include "twip/errors.hpp"
#include "twip/format.hpp"
#include "twip/sim/simulate_stages.hpp"

namespace twip {

const char* to_string(RunStatus status) {
  switch (status) {
    case RunStatus::ok: return "ok";
    case RunStatus::fell: return "fell";
    case RunStatus::diverged: return "diverged";
    case RunStatus::saturated: return "saturated";
    case RunStatus::lifted: return "lifted";
    case RunStatus::slipped: return "slipped";
  }
  return "unknown";
}

namespace {

/// "delay 0.0025 s, noise.pitch 0.001, ..." : the nonzero fields, for messages.
std::string describe(const Measurement& m) {
  std::string text;
  const auto add = [&text](const std::string& field) { text += (text.empty() ? "" : ", ") + field; };
  if (m.delay_s != 0.0) add("delay " + format_number(m.delay_s) + " s");
  for (int i = 0; i < m.noise_std.size(); ++i)
    if (m.noise_std[i] != 0.0) add("noise." + state_names()[i] + " " + format_number(m.noise_std[i]));
  return text;
}

/// Where a continuous law's reference jumps (its points' times): input changes, so a plant
/// with dense output stops there instead of stepping across the jump. None when sampled.
std::vector<double> reference_breakpoints(const Controller& controller) {
  std::vector<double> times;
  if (controller.options().sample_period_s > 0.0) return times;
  for (const ReferencePoint& point : controller.options().reference.points)
    times.push_back(point.t_s);
  return times;
}

/// One run: the stages of simulate_stages.hpp over one plant, controller and scenario.
class Run {
 public:
  Run(Plant& plant, const Controller& controller, const Scenario& scenario, Trajectory& traj)
      : plant_(plant), controller_(controller), scenario_(scenario), traj_(traj),
        measuring_(scenario.measurement.active()),
        schedule_(scenario, controller.options().sample_period_s, measuring_,
                  reference_breakpoints(controller)),
        sensor_(scenario.measurement),
        watch_(controller.options().saturation_V, scenario.max_saturated_s),
        contact_(plant.params().wheel_friction) {
    if (controller.options().sample_period_s > 0.0) sampled_.emplace(controller, scenario, plant);
  }
  /// t = 0: reset, the first command or the feedback law, the loads, the first sample.
  void start();
  /// One event: advance to the next stop and handle what is due there. False once the run
  /// has stopped (the end, fell, saturated); throws SimulationError when it diverged.
  bool step();
  double time() const { return t_; }

 private:
  void record() {
    store_sample(plant_.observe(), sampled_ ? &sampled_->state() : nullptr, traj_.samples);
    contact_.check(traj_.samples.back());
    traj_.contact = contact_.summary();
  }
  void apply_load(double t) {
    plant_.set_external_load(load_at(scenario_.disturbances, t, scenario_.ground_slope_rad));
  }
  bool stop(RunStatus status, const std::string& reason) {
    record();
    traj_.status = status;
    traj_.reason = reason;
    return false;
  }
  Plant& plant_;
  const Controller& controller_;
  const Scenario& scenario_;
  Trajectory& traj_;
  const bool measuring_;
  EventSchedule schedule_;
  Sensor sensor_;
  SaturationWatch watch_;
  ContactWatch contact_;
  std::optional<SampledControl> sampled_;
  double t_ = 0.0;
};

void Run::start() {
  const State& y0 = scenario_.initial_state;
  if (sampled_) {
    plant_.reset(y0, 0.0, Eigen::VectorXd());
    if (measuring_) sensor_.take(0.0, y0);
    if (controller_.sensors()) sampled_->update_from_sensors(0.0, plant_.observe());
    else sampled_->update(0.0, measuring_ ? sensor_.seen_at(0.0) : y0);
  } else {
    plant_.reset(y0, 0.0, Eigen::VectorXd::Zero(controller_.state_dim()));
    plant_.set_feedback(continuous_law(controller_, scenario_));
  }
  apply_load(0.0);  // reset() cleared the loads
  record();
  // A start already beyond the physical range diverges at once, not after grinding through
  // its first interval (heading_rate = 1e6 took a minute on the full model).
  check_state(0.0, y0, scenario_.divergence_rate_limit);
}

bool Run::step() {
  const double t = schedule_.next_stop();
  // Only an output is due at t: the inputs hold until the next input change, so the plant
  // may step past t and interpolate (dense output); at every input change it stops exactly.
  const double held_until = schedule_.next_input_change();
  if (held_until > t + event_tolerance(t)) plant_.advance_to_output(t, held_until);
  else plant_.advance_to(t);
  t_ = t;
  const DueEvents due = schedule_.reach(t);
  if (due.load_changes) apply_load(due.load_time_s);  // before any check or control at t
  const Observation now = plant_.observe();
  check_state(t, now.y, scenario_.divergence_rate_limit);
  contact_.check(now);
  traj_.contact = contact_.summary();
  // Taken (and queued) before any control decision at t: with zero delay it is used at once.
  if (due.measurement) sensor_.take(due.measurement_time_s, now.y);
  // Between control instants the offset is added to the held command at once; at a control
  // instant the update applies it.
  if (due.offset_starts && sampled_ && !due.control) sampled_->offset_steps_in(t);
  if (due.control && controller_.sensors()) sampled_->update_from_sensors(t, now);
  else if (due.control) sampled_->update(t, measuring_ ? sensor_.seen_at(t) : now.y);
  const std::string fell = fall_reason(t, now.y, scenario_.stop_pitch_rad);
  if (!fell.empty()) return stop(RunStatus::fell, fell);
  // The command in force now: sampled, the one held; continuous, the law's output in `now`
  // (nothing has changed the plant since).
  const std::string saturated = watch_.check(t, sampled_ ? sampled_->commanded() : now.voltages);
  if (!saturated.empty()) return stop(RunStatus::saturated, saturated);
  if (due.output) record();
  return t < scenario_.duration_s;
}

}  // namespace

Trajectory simulate(Plant& plant, const Controller& controller, const Scenario& scenario,
                    const std::string& source, const std::atomic<bool>* cancel) {
  validate_scenario(scenario, source);
  if (scenario.measurement.active() && !(controller.options().sample_period_s > 0.0))
    throw input_error(source, "measurement", describe(scenario.measurement),
                      "noise and delay need a sampled controller (control_dt > 0)");
  if (scenario.excitation.active() && !(controller.options().sample_period_s > 0.0))
    throw input_error(source, "excitation", scenario.excitation.type,
                      "an excitation is added at the control instants: needs a sampled controller "
                      "(control_dt > 0)");
  const double period_s = controller.options().sample_period_s;
  if (controller.sensors() && !(period_s > 0.0))
    throw input_error(source, "control_dt", format_number(period_s),
                      "a controller that reads sensors is sampled: needs control_dt > 0");
  if (controller.sensors() && scenario.measurement.active())
    throw input_error(source, "measurement", describe(scenario.measurement),
                      "a controller that reads sensors has their noise and delay (its sensors: "
                      "sensor_delay); the state measurement's noise and delay do not apply to it");
  if (controller.sensors()) try {
      sensor_schedule(*controller.sensors(), period_s);
    } catch (const std::invalid_argument& e) {
      throw input_error(source, "control_dt", format_number(period_s), e.what());
    }
  // Each control instant restarts the integrator: at least one step each, against the plant's
  // work budget. A run that must exhaust it is refused before it starts (1e-9 s for 10 s hung).
  const long budget = plant.max_steps_per_run();
  if (period_s > 0.0 && scenario.duration_s / period_s > static_cast<double>(budget))
    throw input_error(source, "control_dt", format_number(period_s),
                      "more than " + std::to_string(budget) +
                          " control steps in " + format_number(scenario.duration_s) +
                          " s (each needs an integration step; the work budget of a run); "
                          "choose a larger control_dt or a shorter duration");
  // The plant polls the flag inside long intervals too; the guard clears it on every exit.
  struct StopFlag {
    Plant& plant;
    ~StopFlag() { plant.set_stop_flag(nullptr); }
  } stop_flag{plant};
  plant.set_stop_flag(cancel);
  Trajectory traj;
  traj.model = plant.name();
  traj.controller = controller.name();
  traj.samples.reserve(static_cast<size_t>(scenario.duration_s / scenario.output_period_s) + 2);
  try {
    Run run(plant, controller, scenario, traj);
    run.start();
    do {
      if (cancel && cancel->load(std::memory_order_relaxed))
        throw Interrupted("interrupted at t = " + std::to_string(run.time()) + " s");
    } while (run.step());
    judge_contact(traj.contact, traj.status, traj.reason);
  } catch (const SimulationError& e) {
    traj.status = RunStatus::diverged;
    traj.reason = e.what();
  }
  traj.stats = plant.stats();
  return traj;
}

}  // namespace twip
