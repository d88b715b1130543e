#pragma once
// What `twip design` prints of a built controller beyond K (design_command.cpp): each kind's
// own design (LQI gain, Kalman filter, complementary filter constants) and the eigenvalues of
// the whole loop (plant + sensors + the controller's linear part).
#include <nlohmann/json.hpp>

#include "twip/controllers/controller.hpp"
#include "twip/models/robot_params.hpp"
#include "twip/types.hpp"

namespace twip::cli {

/// [[re, im], ...] by ascending real part (then imaginary), so the output is reproducible.
nlohmann::json eigenvalues_json(Eigen::VectorXcd values);

/// {"integral_gain"} (lqi, LQG-I, complementary on LQI), {"kalman": {M, L, P,
/// estimator_eigenvalues, hyperperiod, phase_gains, initial_gain}} (lqg),
/// {"complementary": {...}} (complementary): the kind's design besides K; {} for the others.
/// A TrimOffset is looked through (its inner controller's design).
nlohmann::json kind_design_json(const Controller& controller);

/// {"continuous_eigenvalues": [..] | null, "sampled_eigenvalues": [..] | null, "sampled_spectral_radius",
///  "sampled_stable"} of the closed loop of `controller`'s linear part on `lin` (measured
/// outputs of its sensors with `robot`'s geometry), the sampled one with `delay_s` extra.
nlohmann::json whole_loop_json(const Controller& controller, const LinearModel& lin,
                               const RobotParams& robot, double delay_s);

}  // namespace twip::cli
