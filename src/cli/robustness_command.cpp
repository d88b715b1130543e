// `twip robustness`: the robust stability margin of the linearized closed loop over a box of
// robot parameters (--vary), with a destabilising point and a certified lower bound.
#include <iostream>

#include <nlohmann/json.hpp>

#include "command_flags.hpp"
#include "commands.hpp"
#include "model_flags.hpp"
#include "operating_flags.hpp"
#include "twip/analysis/robust_stability.hpp"
#include "twip/errors.hpp"
#include "twip/experiment/controller_kinds.hpp"
#include "twip/experiment/run_pipeline.hpp"
#include "twip/format.hpp"

namespace twip::cli {
namespace {

nlohmann::json margin_json(const RobustRequest& r, const RobustMargin& m) {
  nlohmann::json point = nlohmann::json::object(), ranges = nlohmann::json::object();
  for (size_t i = 0; i < r.ranges.size(); ++i) {
    if (!m.point.empty()) point[r.ranges[i].key] = m.point[i];
    ranges[r.ranges[i].key] = {{"minus", r.ranges[i].minus}, {"plus", r.ranges[i].plus}};
  }
  nlohmann::json j{{"upper", m.upper},
                   {"lower", m.lower_certified ? nlohmann::json(m.lower) : nlohmann::json()},
                   {"lower_certified", m.lower_certified},
                   {"boxes", m.boxes},
                   {"scale_limit", m.scale_limit},
                   {"no_destabilising_point_below_limit", m.max_scale_reached},
                   {"ranges", ranges}};
  if (!m.max_scale_reached)
    j["destabilising_point"] = point, j["rate_at_point_1ps"] = m.rate_at_point;
  if (m.lower_certified && !m.max_scale_reached) j["relative_gap"] = (m.upper - m.lower) / m.upper;
  if (r.sample_period_s > 0)
    j["lower_note"] =
        "no lower bound for the sampled loop (the interval enclosure covers the continuous loop)";
  return j;
}

}  // namespace

int robustness_command(int argc, char** argv, std::ostream& info) {
  const Args a = parse_command(argc, argv, "robustness");
  require_no_positional(a);
  const std::string model = require_model(a);
  if (model != "exact")
    throw input_error("command line", "--model", model,
                      "the margin is of exact's linearization (its closed form is what the lower "
                      "bound encloses); use --model exact and --design-model for the gain's model");
  if (!a.has("--vary"))
    throw input_error("command line", "--vary", "", "required: KEY=±X%,... (robot parameter keys)");
  RobustRequest request;
  request.nominal = robot_from(a);
  const ModelOptions options = model_options_from(a, {model, a.get("--design-model", model)});
  const ControllerSpec spec = required_controller_from(a, model);
  request.ranges =
      parse_parameter_ranges(a.get("--vary"), request.nominal, "command line", "--vary");
  request.max_boxes = whole_number(a, "--max-boxes", request.max_boxes, 1, 100000000);
  const DesignedController d = design_controller(spec, model, request.nominal, options, 0.0,
                                                 std::nullopt, {"command line", "--about"});
  ControllerSpec as_run;
  if (build_run_controller(spec, d, as_run, "command line")->state_dim() != 0)
    throw input_error("command line", "--controller", spec.type,
                      "has a state of its own (integrator, observer, filter): only static state "
                      "feedback u = -K x is covered (pp, lqr, gains)");
  request.K = d.K;
  nlohmann::json out{{"model", model}, {"controller", spec.label}};
  out["continuous"] = margin_json(request, robust_margin(request));
  if (spec.options.sample_period_s > 0) {
    RobustRequest sampled = request;
    sampled.sample_period_s = spec.options.sample_period_s;
    out["sampled"] = margin_json(sampled, robust_margin(sampled));
    out["control_dt"] = sampled.sample_period_s;
  }
  info << "twip robustness: " << model << " / " << spec.label << "\n";
  std::cout << out.dump(a.has("--json") ? -1 : 2) << "\n";
  return 0;
}

}  // namespace twip::cli
