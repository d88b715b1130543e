#pragma once
/// @file One controller x model pairing's loops (continuous, and sampled when the controller
/// is), their margins as JSON and their frequency responses as CSV: what `twip margins` prints
/// and what the study report tabulates and plots.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "twip/analysis/loop_analysis.hpp"
#include "twip/controllers/controller.hpp"
#include "twip/estimation/sensor_rows_at_trim.hpp"
#include "twip/models/robot_params.hpp"

namespace twip {

/// A pairing's loops: continuous control when the controller has a continuous linear part
/// (kinds that read sensors run only sampled: none), the sampled loop (period T, measurement
/// delay d) when T > 0.
struct PairingLoops {
  std::optional<Loop> continuous;
  std::optional<Loop> sampled;
};

/// A controller's linear part for period T with, for sensors at different rates, the N
/// phases of periodic_linear_part (phases[0] is part.compensator; empty: time invariant).
struct ControllerLinearPart {
  LinearPart part;
  std::vector<LinearCompensator> phases;
};
/// Unset when the controller has no linear part for T (controller_loop's choice).
std::optional<ControllerLinearPart> controller_linear_part(const Controller& controller,
                                                           double period_s);

/// The loop of `controller` on the run model `run` (its linearization, dims 6 x 6 and 6 x 2)
/// for period T (0 = continuous), broken at the motor inputs: the controller's linear part
/// (Controller::linear_part), the plant's measured outputs (the state, or the rows of the
/// controller's sensors on `run` with the run robot's wheel radius, track and gravity:
/// linearize_sensors_at `at`), measurement delay `delay_s` plus the sensors' own; with sensors
/// at different rates the N phases of periodic_linear_part (Loop::phases). Unset when the
/// controller has no linear part for T. Throws std::invalid_argument (its reason) for a loop
/// that cannot be analysed (a sensor delay that is not a whole number of hyperperiods).
/// `at`: where the run model was linearized (its trim), for the sensor rows.
std::optional<Loop> controller_loop(const Controller& controller, const LinearModel& run,
                                    const RobotParams& run_robot, double period_s, double delay_s,
                                    const SensorOperatingPoint& at = {});

/// Both loops of a pairing: continuous, and at the controller's own sample period
/// (options().sample_period_s > 0) with `delay_s` of extra measurement delay.
PairingLoops pairing_loops(const Controller& controller, const LinearModel& run,
                           const RobotParams& run_robot, double delay_s,
                           const SensorOperatingPoint& at = {});

/// Loops as JSON (plant, measured outputs, compensator, period, delay) and back: how a study
/// folder keeps each pairing's loops for its report (linearizations.json), bit for bit
/// (doubles round-trip through nlohmann::json).
nlohmann::json loops_json(const PairingLoops& loops);
PairingLoops loops_from_json(const nlohmann::json& j);

/// {"stable", "verdict": "stable" | "unstable", "closed_loop_rate_1ps", "per_input": {"V_R":
/// {...}, "V_L": {...}}, "mimo": {..., "skewed_disks": [{sigma, alpha, gain_lower,
/// gain_upper, phase_deg}, ...]}}: gain margins as factors, phase margins in degrees, delays
/// in s, frequencies in rad/s; an infinite margin (no crossing) or an absent crossover is
/// null. An unstable loop has no margins: per_input and mimo are null.
nlohmann::json margins_json(const LoopMargins& margins);

/// {"continuous": margins_json or null (no continuous linear part), "sampled": margins_json +
/// "period_s", "delay_s", "critical_measurement_delay_s"} ("sampled" only for a sampled
/// pairing; the critical delay null for an unstable loop). The critical delay is searched up to the loop's
/// delay + 2 x its common delay margin + 2 T, at most 40 periods beyond the loop's delay
/// (null beyond; "critical_delay_searched_to_s" says how far); it costs one
/// eigen-decomposition per T/4 of delay, so `with_critical_delay = false` skips it. A periodic
/// sampled loop (Loop::phases) gets periodic_margins' figures under the same names (nulls where
/// it has none), a "periodic" note saying what is computed, and a critical delay searched up to
/// 40 periods.
nlohmann::json pairing_margins_json(const PairingLoops& loops, bool with_critical_delay = true);

/// Throws std::invalid_argument naming the reason for a periodic loop (no transfer function).
/// CSV header `loop,omega_radps,re_V_R,im_V_R,re_V_L,im_V_L,sigma_max_S,sigma_max_T`, one row
/// per frequency of each loop's default grid (loop = continuous or sampled): the loop broken
/// at each input (the other closed) and the MIMO sensitivity peaks' integrands.
std::string frequency_response_csv(const PairingLoops& loops, int points_per_decade = 50);

}  // namespace twip
