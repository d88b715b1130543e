#pragma once
// The integral-action names and design shared by the lqi, lqg and complementary kinds: the
// anti_windup choices and the LQI design on an LQR weight set.
#include <string>
#include <vector>

#include "kind.hpp"
#include "twip/controllers/lqi.hpp"
#include "twip/format.hpp"

namespace twip {

/// "conditional", "none": the anti_windup names of lqi and lqg.
const std::vector<std::string>& anti_windup_names();

/// The LQI gain of diagonal LQR weights w and integral weight q_i on the design model.
LqiGain lqi_gain_of(const LqrWeights& w, double integral_weight, const LinearModel& model);

/// {"integral_gain": k_i} of an Lqi state law (V per m s, one per motor), {} of another.
nlohmann::json integral_design_json(const Controller& state_law);

}  // namespace twip
