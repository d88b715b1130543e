#include "twip/models/models.hpp"

#include <algorithm>
#include <cmath>

#include "twip/errors.hpp"
#include "twip/format.hpp"
#include "twip/models/exact_model.hpp"
#include "twip/models/full_model.hpp"
#include "twip/models/mujoco_model.hpp"
#include "twip/models/reduced_models.hpp"

namespace twip {

const std::vector<ModelKind>& model_kinds() {
  static const std::vector<ModelKind> kinds{
      {"paper", "the paper's Newtonian equations (2.1), (2.2), (2.5) as printed (s, pitch, heading)",
       make_paper_model},
      {"reduced", "the 3-DOF model (s, pitch, heading) derived anew by Newton-Euler / Lagrange",
       make_reduced_model},
      {"exact", "the 3D robot's equations of motion in closed form (exact rolling)",
       make_exact_model},
      {"full", "Simbody multibody: chassis, two wheels, rolling constraints, DC motors",
       make_full_model},
      {"mujoco", "MuJoCo 2.2.2 soft-contact plant of the same robot", make_mujoco_model},
  };
  return kinds;
}

const std::vector<std::string>& model_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const ModelKind& kind : model_kinds()) out.push_back(kind.name);
    return out;
  }();
  return names;
}

void validate_model_options(const ModelOptions& o, const std::string& source,
                            const std::string& model, const KeyNamer& key_of) {
  if (!(o.accuracy > 0.0 && o.accuracy < 1.0))
    throw input_error(source, key_name(key_of, "accuracy"), format_number(o.accuracy), "must be in (0, 1)");
  if (!(o.max_step_s >= 0.0 && std::isfinite(o.max_step_s)))
    throw input_error(source, key_name(key_of, "max_step"), format_number(o.max_step_s),
                      "must be >= 0 s (0 = unlimited)");
  if (!(o.constraint_tolerance > 0.0 && o.constraint_tolerance < 1.0))
    throw input_error(source, key_name(key_of, "constraint_tolerance"), format_number(o.constraint_tolerance),
                      "must be in (0, 1)");
  if (!(o.max_steps_per_run >= 1))
    throw input_error(source, key_name(key_of, "max_steps_per_run"), std::to_string(o.max_steps_per_run),
                      "must be >= 1");
  if (model == "mujoco") validate_mujoco_options(o.mujoco, source, key_of);
  if (model != "full") return;
  // The full model's limits, here only (FullModel's constructor calls this). Simbody asserts
  // (aborts) on some out-of-range values, and below ~1e-14 its tolerances ask for less than
  // the rounding of the state itself: it then shrinks steps or re-projects without end
  // (1e-16 hangs).
  constexpr double kFinestTolerance = 1e-14;
  const std::string range =
      "must be in [" + format_number(kFinestTolerance) + ", 1) for the full model";
  if (!(o.accuracy >= kFinestTolerance))
    throw input_error(source, key_name(key_of, "accuracy"), format_number(o.accuracy), range);
  if (!(o.constraint_tolerance >= kFinestTolerance))
    throw input_error(source, key_name(key_of, "constraint_tolerance"), format_number(o.constraint_tolerance),
                      range);
  const std::vector<std::string>& names = full_model_integrators();
  if (!o.integrator.empty() && std::find(names.begin(), names.end(), o.integrator) == names.end()) {
    std::string list;
    for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
    throw input_error(source, key_name(key_of, "integrator"), o.integrator, "unknown; expected one of " + list);
  }
}

std::unique_ptr<Plant> make_plant(const std::string& name, const RobotParams& params,
                                  const ModelOptions& options, const std::string& source) {
  // `params` were validated where they entered (header). The options are checked by each
  // model's factory (validate_model_options), once.
  for (const ModelKind& kind : model_kinds())
    if (kind.name == name) return kind.make(params, options);
  throw input_error(source, "model", name, "unknown model; expected " + one_of(model_names()));
}

}  // namespace twip
