#pragma once
/// @file The one simulation loop: any plant, any controller, one scenario => a Trajectory.
///
/// Pipeline per interval (data flow):
///   (plant state) => observe => (t, y)                       true state: trajectory, checks
///   (t, y)        => + noise(seed, j), queue                 => y_m   at measurement instants
///                    t_k - delay (sampled control with an active Scenario::measurement only)
///   (t, y or y_m(t - delay), z) => controller.voltages + offset, saturate => u
///                                                            (ZOH or inside the RHS)
///   (t, scenario) => sum of the active disturbances + slope    => load (changes at breakpoints)
///   (u, load)     => plant.advance_to(next event)            => plant state
/// Events, each an exact integration stop: output and control instants, measurement instants,
/// disturbance breakpoints, the voltage-offset start, the end.
#include <cstdint>
#include <atomic>
#include <functional>
#include <stdexcept>
#include <optional>
#include <string>
#include <vector>

#include "twip/controllers/controller.hpp"
#include "twip/errors.hpp"
#include "twip/models/plant.hpp"
#include "twip/sim/excitation.hpp"

namespace twip {

/// A scheduled external load on the chassis (plant.hpp ExternalLoad), active on [t_s, end):
///  - force_pulse:  constant horizontal force force_N along a1 at height_m (on the chassis
///                  axis, from the axle) during [t_s, t_s + duration_s).
///  - impulse:      horizontal impulse impulse_Ns at height_m, applied as the rectangular force
///                  pulse impulse_Ns / duration_s during [t_s, t_s + duration_s); duration_s is
///                  the pulse width (file key `width`, default 1 ms, > 0). The same physics on
///                  every model; it tends to the ideal impulse as the width shrinks (error O(w)).
///  - torque_step:  pitch torque torque_Nm on the chassis about +a2 from t_s on (duration unused).
///  - torque_pulse: pitch torque torque_Nm during [t_s, t_s + duration_s).
/// Overlapping disturbances add: torques sum; forces sum only at the same height (forces at
/// different heights may not overlap in time: validate_scenario refuses them, since one
/// ExternalLoad carries one force point). Fields unused by a kind are ignored but must be finite.
struct Disturbance {
  enum class Kind { force_pulse, impulse, torque_step, torque_pulse } kind = Kind::force_pulse;
  double t_s = 0.0;          ///< start, s (>= 0)
  double duration_s = 1e-3;  ///< pulse length / impulse width, s (> 0 for all but torque_step)
  double force_N = 0.0;      ///< force_pulse
  double impulse_Ns = 0.0;   ///< impulse
  double height_m = 0.0;     ///< force_pulse, impulse
  double torque_Nm = 0.0;    ///< torque_step, torque_pulse
};
const char* to_string(Disturbance::Kind kind);
/// End of the active interval: t_s + duration_s, or +infinity for torque_step.
double end_time(const Disturbance& d);
/// The load of the active disturbances at t (t_s <= t < end) on a ground slope, summed.
ExternalLoad load_at(const std::vector<Disturbance>& disturbances, double t,
                     double ground_slope_rad = 0.0);

/// What a sampled controller measures (realism studies). The trajectory keeps the true state.
/// With measurement active, control instant t_k = k T (T = the controller's sample period) uses
/// the measurement taken at t_k - delay_s (exactly, not rounded to the grid: the loop stops
/// there) or, while t_k < delay_s, the one taken at t = 0; only measurements a control instant
/// of the run (t_k <= duration) uses are taken. Measurement j (j = 0 at t = 0, then 1, 2, ...
/// in time order) of state i is y_i + noise_std_i * standard_normal(seed, j, i)
/// (twip/sim/noise.hpp). The controller's discrete update (Controller::update) sees the same
/// measurement, and so does the re-evaluation when a voltage offset steps in between control
/// instants.
struct Measurement {
  /// Standard deviation of zero-mean Gaussian noise added to each measured state, in the
  /// state's units [m, m/s, rad, rad/s, rad, rad/s]; >= 0, finite.
  State noise_std = State::Zero();
  /// The controller deciding at t sees the (noisy) state measured at t - delay_s (>= 0, finite);
  /// before t = delay_s it sees the measurement taken at t = 0.
  double delay_s = 0.0;
  /// Seed of the noise stream: the same seed gives the same noise on every platform.
  std::uint64_t seed = 0;
  /// Any noise or delay. Inactive, the loop is exactly the one without a measurement model.
  bool active() const;
};

struct Scenario {
  State initial_state = State::Zero();
  double duration_s = 10.0;
  /// Output sample period of the trajectory, s (> 0).
  double output_period_s = 0.01;
  /// The robot fell when |pitch| exceeds this, rad; the run stops there.
  double stop_pitch_rad = 1.2;
  /// The run diverged when |v| or any angular rate exceeds this (m/s, rad/s): far beyond any
  /// real robot, it stops runaway integrations that would otherwise grind on tiny steps.
  double divergence_rate_limit = 1e3;
  /// With a saturating controller: stop as `saturated` once the command has stayed at the
  /// limit this long, s (0 = never stop for saturation).
  double max_saturated_s = 1.0;
  /// Added to the controller's command from voltage_offset_from_s on, volts [V_R, V_L].
  Input voltage_offset_V = Input::Zero();
  double voltage_offset_from_s = 0.0;
  /// Constant ground slope, rad (|slope| < pi/2; ExternalLoad::ground_slope_rad), set at t = 0.
  double ground_slope_rad = 0.0;
  /// Scheduled loads; the loop stops integration exactly at every start and end instant.
  std::vector<Disturbance> disturbances;
  /// Sensor noise and delay seen by a sampled controller; inactive by default.
  Measurement measurement;
  /// An identification excitation added to the command at the control instants (sampled
  /// controllers only; docs/identification.md); none by default.
  Excitation excitation;
};

/// ok: ran to the end. fell: |pitch| passed stop_pitch_rad. diverged: the integration failed
/// (step-size underflow, step budget, constraint projection) or the state left the physical
/// range or became non-finite. saturated: a motor's command sat at the same supply limit
/// (same sign) for max_saturated_s without a break (the controller has lost authority).
/// lifted: ran to the end, but a wheel's normal force was <= 0 at some event (the rolling
/// model is not valid from then on; the reason names the wheel and the time). slipped: ran to
/// the end with both wheels down, but the friction demand exceeded the robot's
/// wheel_friction (only when given). Models without contact forces are never lifted/slipped.
enum class RunStatus { ok, fell, diverged, saturated, lifted, slipped };

const char* to_string(RunStatus status);

/// The contact checks of a run (ContactWatch): every event, i.e. every output and control
/// instant, not only the stored samples. All empty for a model without contact forces.
struct ContactSummary {
  std::optional<double> min_normal_force_N;     ///< smallest N_R or N_L, N
  std::optional<double> max_friction_required;  ///< largest mu_req while both wheels touched
  std::string lift_off;  ///< the first lift-off: wheel, time and force; empty = none
  std::string slip;      ///< the first mu_req > wheel_friction; empty = none or not judged
};

struct Trajectory {
  std::string model;
  std::string controller;
  std::vector<Observation> samples;  ///< at t = k * output_period_s, plus the final instant
  RunStatus status = RunStatus::ok;
  std::string reason;                ///< why the run stopped early or is invalid; empty when ok
  IntegratorStats stats;
  ContactSummary contact;
};

/// Validates the scenario (throws InputError naming `source` and the field, keys as
/// validate_scenario(scenario, source) spells them), then simulates. Callers that validated
/// at their boundary (files, flags) pay the check twice; it is cheap and keeps library callers
/// (and the tests that rely on it) safe.
/// Controller sampling (options().sample_period_s = T > 0) holds u between instants k*T and
/// advances the controller state with its discrete update z[k+1] = Controller::update(t_k,
/// e_k, z_k, T) (default: the Euler step z + T z'); otherwise the plant evaluates the law
/// inside its right-hand side and integrates z with its own state.
/// An active scenario.measurement with a continuous controller is refused: InputError
/// `source: measurement: <nonzero fields>: noise and delay need a sampled controller ...`.
/// Never throws for a failing run: status and reason say what happened.
/// `cancel`, when given, is polled at every event; once it is true simulate() throws Interrupted.
/// The stages it runs at each event: twip/sim/simulate_stages.hpp.
Trajectory simulate(Plant& plant, const Controller& controller, const Scenario& scenario,
                    const std::string& source = "scenario",
                    const std::atomic<bool>* cancel = nullptr);

/// Names a scenario field as the key the user wrote, for messages: (field) => key. Fields are
/// x0, duration, sample_dt, stop_pitch, max_saturated, divergence_rate_limit, voltage_offset,
/// slope, disturbances[i].type|t|duration|width|force|impulse|height|torque (`width` is the
/// duration of an impulse), measurement.delay and measurement.noise.<state name>
/// (measurement.noise.pitch_rate). A file reader prefixes its key path; the command line
/// spells its flags (KeyNamer: twip/errors.hpp).

/// Throws InputError(source, key_of(field), value, problem) for the first invalid field.
void validate_scenario(const Scenario& scenario, const std::string& source,
                       const KeyNamer& key_of);
/// The same with key = key_prefix + field (e.g. "scenarios[2]." + "sample_dt").
void validate_scenario(const Scenario& scenario, const std::string& source,
                       const std::string& key_prefix = "");

/// The most points a reference holds, from any front end (a file's 1 MB holds about this many).
inline constexpr size_t kMaxReferencePoints = 10000;
/// The most disturbances a scenario holds (every front end: the file's 1 MB holds about this
/// many; the overlap check and the load are per pair/step).
inline constexpr size_t kMaxDisturbances = 1000;
/// Throws InputError(source, key_prefix + "[i].t", ...) unless the reference's times are
/// finite, >= 0 and increasing and its values finite (what a sweep of
/// scenario.reference[i].* must keep).
void validate_reference(const Reference& reference, const std::string& source,
                        const std::string& key_prefix);

}  // namespace twip
