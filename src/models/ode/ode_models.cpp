// Factories of the ODE plants.
#include "ode_plant.hpp"
#include "twip/models/actuator.hpp"
#include "twip/models/exact_model.hpp"
#include "twip/models/reduced_models.hpp"

#include "twip/errors.hpp"
#include "twip/format.hpp"

namespace twip {
namespace {

/// The ODE models have no current state: an inductance given to them would be ignored, and
/// a comparison with `full` (which models it) would silently compare different motors.
void require_no_inductance(const RobotParams& params, const std::string& model) {
  if (params.motor_inductance != 0.0)
    throw input_error(model + " model", "motor_inductance", format_number(params.motor_inductance),
                      "the " + model + " model has no armature inductance (only full models "
                      "it); use 0 with this model");
}

/// The paper's equations (2.1)-(2.3) carry the plain motor only; the actuator law is in
/// reduced, exact and full (docs/actuator.md).
void require_plain_motor(const RobotParams& params) {
  if (const char* key = first_actuator_key_set(params))
    throw input_error("paper model", key, format_number(params.*find_robot_param(key)->member),
                      "the paper model has the plain motor of its equations only; use the "
                      "default with it, or a model with the actuator law (docs/actuator.md)");
}

}  // namespace

std::unique_ptr<Plant> make_paper_model(const RobotParams& params, const ModelOptions& options) {
  validate_model_options(options);
  require_no_inductance(params, "paper");
  require_plain_motor(params);
  return std::make_unique<ode::OdePlant<PaperDynamics>>("paper", PaperDynamics{params}, options);
}

std::unique_ptr<Plant> make_reduced_model(const RobotParams& params, const ModelOptions& options) {
  validate_model_options(options);
  require_no_inductance(params, "reduced");
  check_backlash_keys(params, "reduced");
  return std::make_unique<ode::OdePlant<ReducedDynamics>>("reduced", ReducedDynamics{params},
                                                          options);
}

std::unique_ptr<Plant> make_exact_model(const RobotParams& params, const ModelOptions& options) {
  validate_model_options(options);
  require_no_inductance(params, "exact");
  check_backlash_keys(params, "exact");
  return std::make_unique<ode::OdePlant<ExactDynamics>>("exact", ExactDynamics{params}, options);
}

}  // namespace twip
