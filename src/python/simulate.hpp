#pragma once
// simulate()'s keyword arguments and the run specification of a built-in controller, shared
// by twip.simulate and twip.simulate_many (one reading of the same keywords).
#include <optional>
#include <string>

#include "bindings.hpp"
#include "scenario.hpp"
#include "twip/experiment/run_pipeline.hpp"

namespace twip::python {

/// simulate()'s keyword arguments: the scenario's, control_dt and options.
struct SimulateArguments {
  ScenarioArguments scenario;
  std::optional<double> control_dt;
  std::optional<ModelOptions> options;
};

/// The keywords of simulate() (x0, duration, ..., control_dt, options); an unknown one is an
/// InputError naming it and the known ones.
SimulateArguments arguments_from(const py::kwargs& given, const std::string& source);

/// What twip.simulate runs for a built-in controller (None = no control): model, robot,
/// options, the controller's spec and gain, the scenario, messages under `source`.
RunSpecification built_in_specification(const std::string& model, const RobotParams& params,
                                        const py::handle& controller, const SimulateArguments& arguments,
                                        const std::string& source);

}  // namespace twip::python
