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
  /// Work budget: a run fails (SimulationError, status diverged) once it has attempted more
  /// integration steps than this since reset() (plant.hpp kMaxIntegrationStepsPerRun); >= 1.
  long max_steps_per_run = kMaxIntegrationStepsPerRun;
};

/// Throws InputError(source, key_prefix + field, value, problem) when an option is out of
/// range; with model "full" also the full model's limits (tolerances >= 1e-14, a known
/// integrator), which live only here. Fields: accuracy, constraint_tolerance, max_step,
/// integrator; with key_prefix "--" they are named as flags (--accuracy,
/// --constraint-tolerance, --max-step, --integrator). Every model's factory calls this.
void validate_model_options(const ModelOptions& options, const std::string& source = "model options",
                            const std::string& model = "", const std::string& key_prefix = "");

/// "paper", "reduced", "full".
const std::vector<std::string>& model_names();

/// Builds the named plant. Throws InputError naming `source` and the name when unknown, or
/// (from the model's factory, source "model options" / "full model") when an option is out
/// of range.
std::unique_ptr<Plant> make_plant(const std::string& name, const RobotParams& params,
                                  const ModelOptions& options = {},
                                  const std::string& source = "--model");

}  // namespace twip
