#pragma once
/// @file Model registry: builds any plant by name.
#include <memory>
#include <string>
#include <vector>

#include "twip/errors.hpp"
#include "twip/models/plant.hpp"

namespace twip {

/// The mujoco model's options (twip/models/mujoco_model.hpp): MuJoCo's fixed step and
/// integrator, the wheels' contact shape and the soft-contact parameters of wheels and ground.
struct MujocoOptions {
  double timestep_s = 1e-3;         ///< MuJoCo's fixed step, s: (0, 0.01]
  std::string integrator = "euler"; ///< "euler" (semi-implicit) or "rk4" (mujoco_integrators())
  std::string contact = "sphere";   ///< wheel contact shape: "sphere" or "cylinder"
  double friction = 1.0;            ///< sliding friction coefficient wheel-ground, > 0
  /// MuJoCo solref: [time constant s, damping ratio]; time constant >= 2 timesteps.
  std::vector<double> solref{0.02, 1.0};
  /// MuJoCo solimp: [d_min, d_max, width m]; 0 < d_min <= d_max < 1, width > 0.
  std::vector<double> solimp{0.9, 0.95, 0.001};
};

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
  /// mujoco model only.
  MujocoOptions mujoco;
};

/// Throws InputError(source, key_of(key), value, problem) when an option is
/// out of range; with model "full" also the full model's limits (tolerances >= 1e-14, a known
/// integrator), which live only here; with model "mujoco" the MujocoOptions
/// (validate_mujoco_options). Every model's factory calls this.
void validate_model_options(const ModelOptions& options,
                            const std::string& source = "model options",
                            const std::string& model = "", const KeyNamer& key_of = {});

/// One row of the model table: a model's name, what it is (one line, for help and docs) and
/// its factory. Adding a model is its sources plus one row here (models.cpp).
struct ModelKind {
  std::string name;
  std::string doc;
  std::unique_ptr<Plant> (*make)(const RobotParams& params, const ModelOptions& options);
};

/// Every model, in the order messages list them: paper, reduced, exact, full, mujoco.
const std::vector<ModelKind>& model_kinds();

/// The names of model_kinds(), in its order.
const std::vector<std::string>& model_names();

/// Builds the named plant. Precondition: `params` passed validate_robot_params, as every value
/// does where it enters (robot file, --set, an experiment's payload and sweep values); they are
/// not checked again here. Invalid params still never crash: the ODE models throw
/// SimulationError once the state turns non-finite, and the full model checks them itself
/// (Simbody's asserts abort rather than throw). Throws InputError naming `source` and the name
/// when the name is unknown, or (from the model's factory, source "model options" / "full
/// model") when an option is out of range.
std::unique_ptr<Plant> make_plant(const std::string& name, const RobotParams& params,
                                  const ModelOptions& options = {},
                                  const std::string& source = "--model");

}  // namespace twip
