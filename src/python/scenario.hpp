#pragma once
// A Scenario from simulate()'s keyword arguments, named as experiment-file scenario keys.
#include <optional>

#include "bindings.hpp"
#include "twip/sim/simulate.hpp"

namespace twip::python {

/// simulate()'s scenario arguments; None = the Scenario default.
struct ScenarioArguments {
  py::object x0 = py::none(), voltage_offset = py::none(), disturbances = py::none(),
             measurement = py::none(), excitation = py::none();
  double duration = 10.0, sample_dt = 0.01, stop_pitch = 1.2, max_saturated = 1.0, slope = 0.0;
  double divergence_rate_limit = 1e3;
};

/// The scenario, checked by validate_scenario; messages "twip.simulate: key: value: problem"
/// with the experiment file's keys (x0.pitch, disturbances[0].force, measurement.delay, ...).
Scenario scenario_from(const ScenarioArguments& arguments, const std::string& source);

}  // namespace twip::python
