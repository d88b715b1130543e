#include "twip/models/models.hpp"

#include <cmath>
#include <sstream>

#include "twip/errors.hpp"
#include "twip/models/full_model.hpp"
#include "twip/models/reduced_models.hpp"

namespace twip {

const std::vector<std::string>& model_names() {
  static const std::vector<std::string> names{"paper", "reduced", "full"};
  return names;
}

void validate_model_options(const ModelOptions& o, const std::string& source,
                            const std::string& model) {
  auto text = [](double v) {
    std::ostringstream out;
    out << v;
    return out.str();
  };
  if (!(o.accuracy > 0.0 && o.accuracy < 1.0))
    throw input_error(source, "accuracy", text(o.accuracy), "must be in (0, 1)");
  if (!(o.max_step_s >= 0.0 && std::isfinite(o.max_step_s)))
    throw input_error(source, "max_step", text(o.max_step_s), "must be >= 0 s (0 = unlimited)");
  if (!(o.constraint_tolerance > 0.0 && o.constraint_tolerance < 1.0))
    throw input_error(source, "constraint_tolerance", text(o.constraint_tolerance),
                      "must be in (0, 1)");
  if (model != "full") return;
  // Simbody asserts (aborts) on some out-of-range values, and below ~1e-14 its tolerances ask
  // for less than the rounding of the state itself (1e-16 hangs): refused for the full model.
  if (!(o.accuracy >= 1e-14))
    throw input_error(source, "accuracy", text(o.accuracy), "must be in [1e-14, 1) for the full model");
  if (!(o.constraint_tolerance >= 1e-14))
    throw input_error(source, "constraint_tolerance", text(o.constraint_tolerance),
                      "must be in [1e-14, 1) for the full model");
  const auto& names = full_model_integrators();
  if (!o.integrator.empty() && std::find(names.begin(), names.end(), o.integrator) == names.end()) {
    std::string list;
    for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
    throw input_error(source, "integrator", o.integrator, "unknown; expected one of " + list);
  }
}

std::unique_ptr<Plant> make_plant(const std::string& name, const RobotParams& params,
                                  const ModelOptions& options, const std::string& source) {
  validate_robot_params(params, "robot parameters");
  validate_model_options(options, source, name);
  if (name == "paper") return make_paper_model(params, options);
  if (name == "reduced") return make_reduced_model(params, options);
  if (name == "full") return make_full_model(params, options);
  throw input_error(source, "model", name, "unknown model; expected paper, reduced or full");
}

}  // namespace twip
