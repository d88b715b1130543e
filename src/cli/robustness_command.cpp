// `twip robustness`: the robust stability margin of the linearized closed loop over a box of
// robot parameters (--vary), with a destabilising point and a certified lower bound.
#include <iostream>

#include <nlohmann/json.hpp>

#include "command_flags.hpp"
#include "plot_figure.hpp"
#include "commands.hpp"
#include "model_flags.hpp"
#include "operating_flags.hpp"
#include "twip/analysis/robust_stability.hpp"
#include "twip/errors.hpp"
#include "twip/experiment/controller_kinds.hpp"
#include "twip/experiment/run_pipeline.hpp"
#include "twip/format.hpp"
#include "twip/models/robot_params.hpp"

namespace twip::cli {
namespace {

nlohmann::json margin_json(const RobustRequest& r, const RobustMargin& m) {
  nlohmann::json point = nlohmann::json::object(), ranges = nlohmann::json::object();
  for (size_t i = 0; i < r.ranges.size(); ++i) {
    if (!m.point.empty()) point[r.ranges[i].key] = m.point[i];
    ranges[r.ranges[i].key] = {{"minus", r.ranges[i].minus}, {"plus", r.ranges[i].plus}};
  }
  nlohmann::json nominal = nlohmann::json::object();
  for (const ParameterRange& range : r.ranges)
    nominal[range.key] = r.nominal.*(find_robot_param(range.key)->member);
  nlohmann::json j{{"upper", m.upper},
                   {"nominal", nominal},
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
        "no lower bound for the sampled loop (the interval enclosures cover the continuous loop)";
  else if (!m.lower_certified && r.controller)
    j["lower_note"] = "no lower bound: the enclosure covers controllers that read the state";
  return j;
}

/// The rate map of each loop over the box scaled to 1.5 times its upper bound (within the
/// parameters' positive range), then the figure: plot_figure (FILE, FILE.json beside it).
void plot(const std::string& file, const RobustRequest& request, nlohmann::json& out,
          std::ostream& info) {
  for (const char* name : {"continuous", "sampled"}) {
    if (!out.contains(name)) continue;
    RobustRequest r = request;
    if (std::string(name) == "sampled") r.sample_period_s = out["control_dt"].get<double>();
    const double scale =
        std::min(1.5 * out[name]["upper"].get<double>(), out[name]["scale_limit"].get<double>());
    const int n = request.ranges.size() == 2 ? 41 : 201;  // a readable map, ~2000 loops
    const RateMap map = rate_map(r, scale, n);
    nlohmann::json rate = nlohmann::json::array();
    if (map.axes.size() == 1) rate = map.rate;
    for (size_t j = 0; map.axes.size() == 2 && j < map.axes[1].size(); ++j)
      rate.push_back(std::vector<double>(map.rate.begin() + j * n, map.rate.begin() + (j + 1) * n));
    std::vector<std::string> keys;  // the axes' order (JSON objects sort their keys)
    for (const ParameterRange& range : r.ranges) keys.push_back(range.key);
    out[name]["rate_map"] = {{"scale", scale}, {"keys", keys}, {"axes", map.axes}, {"rate", rate}};
  }
  plot_figure(file, out, info);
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
  if (a.has("--plot") && request.ranges.size() > 2)  // refused before the search
    throw input_error("command line", "--plot", a.get("--plot"),
                      "the figure shows one or two parameters (--vary has " +
                          std::to_string(request.ranges.size()) + ")");
  request.max_boxes = whole_number(a, "--max-boxes", request.max_boxes, 1, 100000000);
  const DesignedController d = design_controller(spec, model, request.nominal, options, 0.0,
                                                 std::nullopt, {"command line", "--about"});
  ControllerSpec as_run;
  set_controller(request, build_run_controller(spec, d, as_run, "command line"), "command line",
                 "--controller");
  nlohmann::json out{{"model", model}, {"controller", spec.label}};
  if (has_loop(request)) out["continuous"] = margin_json(request, robust_margin(request));
  else  // an estimating controller runs only sampled: it has no continuous loop
    out["continuous_note"] = "no continuous loop: " + spec.type + " runs only sampled";
  if (spec.options.sample_period_s > 0) {
    RobustRequest sampled = request;
    sampled.sample_period_s = spec.options.sample_period_s;
    out["sampled"] = margin_json(sampled, robust_margin(sampled));
    out["control_dt"] = sampled.sample_period_s;
  }
  if (a.has("--plot")) plot(a.get("--plot"), request, out, info);
  info << "twip robustness: " << model << " / " << spec.label << "\n";
  std::cout << out.dump(a.has("--json") ? -1 : 2) << "\n";
  return 0;
}

}  // namespace twip::cli
