#pragma once
// The plants' checks of what a caller passes in (reset, set_voltages, set_external_load, ...):
// a non-finite value is an InputError naming the call and the value's canonical name.
#include <cmath>
#include <string>

#include "twip/errors.hpp"
#include "twip/format.hpp"
#include "twip/models/plant.hpp"

namespace twip::plant_inputs {

inline void require_finite(const std::string& source, const std::string& key, double value) {
  if (!std::isfinite(value)) throw input_error(source, key, format_number(value), "must be finite");
}

inline void require_finite_state(const std::string& source, const State& y) {
  for (int i = 0; i < 6; ++i) require_finite(source, "y." + state_names()[i], y[i]);
}

inline void require_finite_input(const std::string& source, const Input& u) {
  for (int i = 0; i < 2; ++i) require_finite(source, input_names()[i], u[i]);
}

inline void require_finite_load(const std::string& source, const ExternalLoad& load) {
  require_finite(source, "force_N", load.force_N);
  require_finite(source, "force_height_m", load.force_height_m);
  require_finite(source, "pitch_torque_Nm", load.pitch_torque_Nm);
  require_finite(source, "ground_slope_rad", load.ground_slope_rad);
}

}  // namespace twip::plant_inputs
