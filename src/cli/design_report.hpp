#pragma once
// What `twip design` prints of a built controller beyond K (design_command.cpp): each kind's
// own design (LQI gain, Kalman filter, complementary filter constants) and the eigenvalues of
// the whole loop (plant + sensors + the controller's linear part).
#include <nlohmann/json.hpp>

#include "twip/controllers/controller.hpp"
#include "twip/estimation/sensor_rows_at_trim.hpp"
#include "twip/experiment/controller_spec.hpp"
#include "twip/models/robot_params.hpp"
#include "twip/types.hpp"

namespace twip::cli {

/// What the spec's kind designs besides K (ControllerKind::design_json: {"integral_gain"} of
/// lqi, LQG-I and complementary on LQI; {"kalman": {...}} of lqg; {"complementary": {...}});
/// {} for the others. A wrapper (TrimOffset) is looked through.
nlohmann::json kind_design_json(const ControllerSpec& spec, const Controller& controller);

/// {"continuous_eigenvalues": [..] | null, "sampled_eigenvalues": [..] | null, "sampled_spectral_radius",
///  "sampled_stable"} of the closed loop of `controller`'s linear part on `lin` (measured
/// outputs of its sensors with `robot`'s geometry), the sampled one with `delay_s` extra.
nlohmann::json whole_loop_json(const Controller& controller, const LinearModel& lin,
                               const RobotParams& robot, double delay_s,
                               const SensorOperatingPoint& at = {});

}  // namespace twip::cli
