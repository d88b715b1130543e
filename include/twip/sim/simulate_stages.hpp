#pragma once
/// @file The stages simulate() runs at every event, each usable and testable alone.
///
/// One event of the loop (simulate.cpp), in this order:
///   EventSchedule::next_stop  (clocks, breakpoints, offset, measurements) => t
///   plant.advance_to(t) (or advance_to_output(t, next_input_change) when
///   only an output is due at t); EventSchedule::reach(t)                   => DueEvents
///   load_at(disturbances, load time) when a breakpoint was reached        => plant load
///   plant.observe(); check_state                                          => y or diverged
///   Sensor::take (measurement due) / Sensor::seen_at (control due)        => y_m(t - delay)
///   SampledControl::update (control due) or ::offset_steps_in             => held u, z[k+1]
///   fall_reason, SaturationWatch::check                                   => fell / saturated
///   store_sample (output due, or the run stops)                           => Trajectory
#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "twip/controllers/controller.hpp"
#include "twip/estimation/sensor_timing.hpp"
#include "twip/models/plant.hpp"
#include "twip/sim/simulate.hpp"

namespace twip {

/// Round-off tolerance of event instants near t, s: events this close count as simultaneous.
double event_tolerance(double t_s);

/// The voltage offset in force at t: scenario.voltage_offset_V from voltage_offset_from_s on.
Input offset_at(const Scenario& scenario, double t_s);

/// What is due at an event instant (EventSchedule::reach), in the order the loop handles it.
struct DueEvents {
  bool load_changes = false;        ///< a disturbance breakpoint was reached ...
  double load_time_s = 0.0;         ///< ... evaluate the load here (the latest one reached)
  bool measurement = false;         ///< a measurement is taken ...
  double measurement_time_s = 0.0;  ///< ... dated at this instant (k T - delay)
  bool offset_starts = false;       ///< the voltage offset steps in now
  bool control = false;             ///< a control instant k T
  bool output = false;              ///< an output instant k dt, or the end
};

/// Every exact integration stop of a run: output instants k dt and control instants k T
/// (integer multiples, k >= 1, so they never drift by round-off), disturbance breakpoints in
/// (0, end), the voltage-offset start in (0, end), measurement instants k T - delay serving
/// control instants k T <= end (snapped onto the control grid within round-off), and the end.
/// Instants within event_tolerance of each other are reached at one stop.
class EventSchedule {
 public:
  /// (scenario, control period T in s (0 = continuous), measuring) => schedule from t = 0.
  EventSchedule(const Scenario& scenario, double control_period_s, bool measuring);
  /// The same, plus the instants at which a continuous law jumps (reference breakpoints):
  /// input changes, stopped at exactly, with nothing else due there.
  EventSchedule(const Scenario& scenario, double control_period_s, bool measuring,
                std::vector<double> law_breakpoints);
  /// The next stop: the earliest pending instant, never past the end.
  double next_stop() const;
  /// The earliest pending instant at which an input may change (control, disturbance
  /// breakpoint, offset start, measurement, the end): output instants before it are not input
  /// changes, so a plant may interpolate them (Plant::advance_to_output).
  double next_input_change() const;
  /// (stop t just reached) => what is due at t; those events are consumed.
  DueEvents reach(double t_s);

  /// Event grid k * period, k = next, next + 1, ...; period 0 = never (time() = +infinity).
  struct Clock {
    double period = 0.0;
    long next = 1;
    double time() const;
    bool due(double t_s) const;
  };
  /// Measurement instants k T - delay for control instants k T (k >= 1) up to the end.
  struct MeasurementClock {
    double period = 0.0, delay = 0.0, end = 0.0;
    long next = 0;  ///< control index k of the next measurement; 0 = none (time() = +infinity)
    double at(long k) const;
    double time() const { return at(next); }
    /// First k with a measurement instant in (0, end]; none when delay >= end.
    void start();
  };

 private:
  double end_s_;
  Clock output_, control_;
  MeasurementClock measurement_;
  std::vector<double> breakpoints_;  ///< ascending, unique, in (0, end)
  size_t next_breakpoint_ = 0;
  std::vector<double> law_breakpoints_;  ///< ascending, in (0, end)
  size_t next_law_breakpoint_ = 0;
  double offset_from_s_;
  bool offset_pending_;
};

/// The sensor of a sampled controller: seeded noise and the delay queue (Measurement).
/// Measurement j (j = 0, 1, ... in the order taken) of state i is
/// y_i + noise_std_i * standard_normal(seed, j, i).
class Sensor {
 public:
  explicit Sensor(const Measurement& measurement) : measurement_(measurement) {}
  /// (instant t in s, true state) => measurement number j queued, dated t.
  void take(double t_s, const State& true_state);
  /// (control instant t in s) => the latest measurement dated at or before t - delay (within
  /// round-off), or the first one while t < delay; older ones are dropped.
  /// Precondition: take() was called at least once.
  State seen_at(double t_s);

 private:
  struct Taken {
    double t_s;
    State y;
  };
  Measurement measurement_;
  std::deque<Taken> queue_;  ///< oldest first; the front is the one the controller holds
  std::uint64_t count_ = 0;
};

/// Permanent saturation: a motor's command at the same supply rail (same sign, within 1e-12
/// relative) at every event for max_saturated_s. Switching rails (sliding-mode chattering)
/// still controls, so it restarts the stretch. Disabled when either limit is 0.
class SaturationWatch {
 public:
  SaturationWatch(double saturation_V, double max_saturated_s)
      : saturation_V_(saturation_V), max_saturated_s_(max_saturated_s) {}
  /// (event t in s, command in force [V_R, V_L]) => why the run stops, or "" to go on.
  std::string check(double t_s, const Input& command_V);

 private:
  double saturation_V_, max_saturated_s_;
  int pinned_side_[2] = {0, 0};          ///< per motor: +1, -1 at that rail, 0 = none
  double pinned_since_s_[2] = {-1.0, -1.0};
};

/// Lift-off and friction demand over a run's events (issue 15): the smallest normal force,
/// the largest friction demand and the first event at which a wheel lifted (normal <= 0) or
/// the demand exceeded wheel_friction (> 0; 0 = not judged). Ignores observations without
/// contact forces. Resolution: the events themselves (output and control instants); a
/// lift-off shorter than their spacing can pass unseen.
class ContactWatch {
 public:
  explicit ContactWatch(double wheel_friction) : wheel_friction_(wheel_friction) {}
  void check(const Observation& observation);
  const ContactSummary& summary() const { return summary_; }

 private:
  double wheel_friction_;
  ContactSummary summary_;
};
/// (status of a run that finished, contact summary) => lifted or slipped with its reason when
/// the contact was lost; ok runs only (a fall or divergence says more).
void judge_contact(const ContactSummary& contact, RunStatus& status, std::string& reason);

/// (t in s, true state, divergence limit) => throws SimulationError when y is non-finite or
/// |v| or an angular rate exceeds the limit (m/s, rad/s).
void check_state(double t_s, const State& y, double divergence_rate_limit);
/// (t in s, true state, fall limit in rad) => why the robot fell (|pitch| > limit), or "".
std::string fall_reason(double t_s, const State& y, double stop_pitch_rad);

/// (observation, the sampled controller's state or nullptr) => appended to samples, with z
/// replaced by *sampled_state when given. Throws SimulationError for non-finite voltages, so
/// no stored sample (nor the metrics) ever holds one.
void store_sample(Observation observation, const Eigen::VectorXd* sampled_state,
                  std::vector<Observation>& samples);

/// A digital controller driving a plant: at control instant t_k it computes
/// u_k = voltages(t_k, y_k, z_k, offset(t_k)), advances z_{k+1} = next_state(t_k, y_k, z_k, T)
/// and holds u_k (zero-order hold). Between instants, an offset stepping in re-evaluates the
/// command with the held (t_k, y_k, z_k): no extra update of z.
class SampledControl {
 public:
  /// z_0 = 0; holds 0 V until the first update.
  SampledControl(const Controller& controller, const Scenario& scenario, Plant& plant);
  /// (control instant t in s, measured state y) => u held by the plant, z advanced.
  /// Throws SimulationError when the controller returns non-finite voltages.
  void update(double t_s, const State& y);
  /// (control instant t in s, the plant's observation) for a controller with sensors: the
  /// readings of its SensorSet at t (the plant's accelerations under the held u_{k-1} and the
  /// load at t; Plant::derivative_at), noise added, each sensor sampled at its own rate and
  /// held, delayed (SampledSensors), then u_k held and z advanced from them.
  void update_from_sensors(double t_s, const Observation& now);
  /// (event t in s) => the held command re-evaluated with offset_at(t).
  void offset_steps_in(double t_s);
  const Input& commanded() const { return commanded_; }
  const Eigen::VectorXd& state() const { return z_; }

 private:
  void command(const Input& u);
  const Controller& controller_;
  const Scenario& scenario_;
  Plant& plant_;
  Eigen::VectorXd z_;        ///< the controller state after the last update
  double held_t_s_ = 0.0;    ///< the last control instant ...
  State held_y_;             ///< ... the measurement it used ...
  Eigen::VectorXd held_z_;   ///< ... and the controller state it used
  Input commanded_ = Input::Zero();
  // ---- controllers with sensors (Controller::sensors() non-null)
  std::optional<SampledSensors> sensors_;
  Readings held_readings_ = Readings::Zero();  ///< the readings the last update used
  bool started_ = false;  ///< Controller::start_from_readings has seen the first readings
};

/// The continuous closed loop: the plant evaluates voltages(t, y, z, offset(t)) and the rate
/// inside its right-hand side. `controller` and `scenario` must outlive the law.
FeedbackLaw continuous_law(const Controller& controller, const Scenario& scenario);

}  // namespace twip
