#pragma once
/// @file The one simulation loop: any plant, any controller, one scenario => a Trajectory.
///
/// Pipeline per interval (data flow):
///   (plant state) => observe => (t, y)                       measurement
///   (t, y, z)     => controller.voltages + offset, saturate  => u   (ZOH or inside the RHS)
///   (u, load)     => plant.advance_to(next event)            => plant state
#include <string>
#include <vector>

#include "twip/controllers/controller.hpp"
#include "twip/models/plant.hpp"

namespace twip {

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
  /// Added to the controller's command from voltage_offset_from_s on, volts [V_R, V_L].
  Input voltage_offset_V = Input::Zero();
  double voltage_offset_from_s = 0.0;
};

enum class RunStatus { ok, fell, diverged };
const char* to_string(RunStatus status);

struct Trajectory {
  std::string model;
  std::string controller;
  std::vector<Observation> samples;  ///< at t = k * output_period_s, plus the final instant
  RunStatus status = RunStatus::ok;
  std::string reason;                ///< why the run stopped early; empty when ok
  IntegratorStats stats;
};

/// Validates the scenario (throws InputError naming `source` and the field), then simulates.
/// Controller sampling (options().sample_period_s > 0) holds u between instants k*T and
/// integrates the controller state with z += T z'; otherwise the plant evaluates the law
/// inside its right-hand side and integrates z with its own state.
/// Never throws for a failing run: status and reason say what happened.
Trajectory simulate(Plant& plant, const Controller& controller, const Scenario& scenario,
                    const std::string& source = "scenario");

/// Throws InputError(source, key_prefix + field, value, problem). With key_prefix "--" the
/// fields are named as flags (--sample-dt), else as file keys (scenario.sample_dt).
void validate_scenario(const Scenario& scenario, const std::string& source,
                       const std::string& key_prefix = "");

}  // namespace twip
