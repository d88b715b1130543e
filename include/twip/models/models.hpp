#pragma once
/// @file Model registry: builds any plant by name.
#include <memory>
#include <string>
#include <vector>

#include "twip/models/plant.hpp"

namespace twip {

/// Integration options shared by all models; each model documents how it uses them.
struct ModelOptions {
  /// Relative (and absolute) local error tolerance of the adaptive integrator.
  double accuracy = 1e-8;
  /// Full model only: constraint-violation tolerance for projection (m, rad).
  double constraint_tolerance = 1e-10;
  /// Upper bound on the step size, s; 0 = none.
  double max_step_s = 0.0;
  /// Full model only: "rk-merson" (default; "" means it), "rk3", "rk-feldberg", "rk2",
  /// "verlet" (full_model_integrators()).
  std::string integrator;
};

/// Throws InputError naming `source` and the field when an option is out of range; with
/// model "full" also the full model's limits (tolerances >= 1e-14, a known integrator).
void validate_model_options(const ModelOptions& options, const std::string& source = "model options",
                            const std::string& model = "");

/// "paper", "reduced", "full".
const std::vector<std::string>& model_names();

/// Builds the named plant. Throws InputError naming `source` and the name when unknown,
/// or when an option is out of range.
std::unique_ptr<Plant> make_plant(const std::string& name, const RobotParams& params,
                                  const ModelOptions& options = {},
                                  const std::string& source = "--model");

}  // namespace twip
