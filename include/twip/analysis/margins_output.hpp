#pragma once
/// @file One controller x model pairing's loops (continuous, and sampled when the controller
/// is), their margins as JSON and their frequency responses as CSV: what `twip margins` prints
/// and what the study report tabulates and plots.
#include <functional>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "twip/analysis/loop_analysis.hpp"
#include "twip/controllers/controller.hpp"

namespace twip {

/// The linear part of a built controller for a period T (0 = continuous): StateFeedback's K,
/// Pismc's pismc_compensator(design, T), zero for ZeroVoltage.
/// @throws std::invalid_argument for another kind of controller.
LinearCompensator linear_compensator(const Controller& controller, double period_s);

/// A pairing's loops: continuous control always; the sampled loop (period T, measurement
/// delay d) when T > 0.
struct PairingLoops {
  Loop continuous;
  std::optional<Loop> sampled;
};

/// `compensator(T)` gives the controller's linear part for period T (0 = continuous).
PairingLoops pairing_loops(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                           const std::function<LinearCompensator(double)>& compensator,
                           double period_s, double delay_s);

/// {"stable", "closed_loop_rate_1ps", "per_input": {"V_R": {...}, "V_L": {...}}, "mimo":
/// {...}}: gain margins as factors, phase margins in degrees, delays in s, frequencies in
/// rad/s; an infinite margin (no crossing) or an absent crossover is null.
nlohmann::json margins_json(const LoopMargins& margins);

/// {"continuous": margins_json, "sampled": margins_json + "critical_measurement_delay_s"}
/// ("sampled" only for a sampled pairing). The critical delay is searched up to the loop's
/// delay + 2 x its common delay margin + 2 T, at most 200 periods (null beyond); it costs one
/// eigen-decomposition per T/4 of delay, so `with_critical_delay = false` skips it.
nlohmann::json pairing_margins_json(const PairingLoops& loops, bool with_critical_delay = true);

/// CSV header `loop,omega_radps,re_V_R,im_V_R,re_V_L,im_V_L,sigma_max_S,sigma_max_T`, one row
/// per frequency of each loop's default grid (loop = continuous or sampled): the loop broken
/// at each input (the other closed) and the MIMO sensitivity peaks' integrands.
std::string frequency_response_csv(const PairingLoops& loops, int points_per_decade = 50);

}  // namespace twip
