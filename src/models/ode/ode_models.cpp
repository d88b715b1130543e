// Factories of the two ODE plants.
#include "ode_plant.hpp"
#include "twip/models/reduced_models.hpp"

namespace twip {

std::unique_ptr<Plant> make_paper_model(const RobotParams& params, const ModelOptions& options) {
  validate_model_options(options);
  return std::make_unique<ode::OdePlant<PaperDynamics>>("paper", PaperDynamics{params}, options);
}

std::unique_ptr<Plant> make_reduced_model(const RobotParams& params, const ModelOptions& options) {
  validate_model_options(options);
  return std::make_unique<ode::OdePlant<ReducedDynamics>>("reduced", ReducedDynamics{params},
                                                          options);
}

}  // namespace twip
