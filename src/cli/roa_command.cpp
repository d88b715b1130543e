// `twip roa`: the region of attraction of one saturated closed loop, estimated from outside by
// simulation (rays, a 2-D recovery map, a Monte-Carlo volume) through the run pipeline, and
// from inside by a certified Lyapunov sublevel set (--certify).
#include <algorithm>
#include <array>
#include <cmath>
#include <iostream>
#include <optional>

#include <nlohmann/json.hpp>

#include "command_flags.hpp"
#include "plot_figure.hpp"
#include "commands.hpp"
#include "model_flags.hpp"
#include "operating_flags.hpp"
#include "twip/analysis/roa_analysis.hpp"
#include "twip/cpu_count.hpp"
#include "twip/errors.hpp"
#include "twip/experiment/controller_kinds.hpp"
#include "twip/experiment/run_checks.hpp"
#include "twip/format.hpp"

namespace twip::cli {
namespace {

const std::vector<std::string>& state_keys() {
  static const std::vector<std::string> keys(state_names().begin(), state_names().end());
  return keys;
}

long index_of_state(const std::string& name, const std::string& flag, const std::string& text) {
  const auto& keys = state_keys();
  const auto it = std::find(keys.begin(), keys.end(), name);
  if (it == keys.end())
    throw input_error("command line", flag, text,
                      "unknown state " + name + "; expected " + one_of(keys));
  return it - keys.begin();
}

State state_from(const std::string& text, const std::string& flag) {
  State x = State::Zero();
  for (const auto& [k, v] : parse_assignments(text, flag, state_keys()))
    x[index_of_state(k, flag, text)] = v;
  return x;
}

/// The rays of --ray (repeatable), else the four of docs/robustness.md.
std::vector<State> rays_from(const Args& a) {
  const std::vector<std::string> texts = a.all("--ray");
  if (texts.empty()) return default_roa_rays();
  std::vector<State> rays;
  for (const std::string& t : texts) {
    const State d = state_from(t, "--ray");
    if (d.norm() == 0.0)
      throw input_error("command line", "--ray", t, "a ray needs a nonzero direction");
    rays.push_back(d);
  }
  return rays;
}

RecoveryCriterion criterion_from(const Args& a) {
  RecoveryCriterion c;
  std::vector<std::string> tolerances;
  for (const CriterionField& f : recovery_criterion_fields())
    if (f.settle) tolerances.push_back(f.name);
  if (a.has("--settle"))
    for (const auto& [name, value] : parse_assignments(a.get("--settle"), "--settle", tolerances))
      for (const CriterionField& f : recovery_criterion_fields())
        if (name == f.name) c.*f.member = value;
  c.duration_s = a.number("--duration", c.duration_s);
  c.fall_pitch_rad = a.number("--stop-pitch", c.fall_pitch_rad);
  validate_recovery_criterion(c, "command line", "--settle ");
  return c;
}

RaySearch search_from(const Args& a) {
  RaySearch s;
  s.relative_tolerance = a.number("--tolerance", s.relative_tolerance);
  if (!(s.relative_tolerance > 0.0 && s.relative_tolerance < 1.0))
    throw input_error("command line", "--tolerance", a.get("--tolerance"), "must be in (0, 1)");
  return s;
}

SliceRequest slice_from(const Args& a) {
  SliceRequest r;
  const std::string text = a.get("--slice");
  const auto comma = text.find(',');
  if (comma == std::string::npos)
    throw input_error("command line", "--slice", text,
                      "expected two state names: pitch,pitch_rate");
  r.axis_x = static_cast<int>(index_of_state(text.substr(0, comma), "--slice", text));
  r.axis_y = static_cast<int>(index_of_state(text.substr(comma + 1), "--slice", text));
  if (r.axis_x == r.axis_y)
    throw input_error("command line", "--slice", text, "two different states");
  r = default_slice(r.axis_x, r.axis_y);
  if (a.has("--slice-box")) {
    const auto b = number_list(
        a, "--slice-box", 4, [](double v) { return std::isfinite(v); }, "finite numbers");
    if (!(b[1] > b[0] && b[3] > b[2]))
      throw input_error("command line", "--slice-box", a.get("--slice-box"),
                        "expected x_min,x_max,y_min,y_max with max > min");
    r.x_min = b[0], r.x_max = b[1], r.y_min = b[2], r.y_max = b[3];
  }
  r.nx = r.ny = static_cast<int>(whole_number(a, "--slice-grid", 21, 2, 400));
  r.boundary_rays = static_cast<int>(whole_number(a, "--slice-rays", 16, 0, 360));
  return r;
}

VolumeRequest volume_from(const Args& a) {
  VolumeRequest v;
  const State half = state_from(a.get("--box"), "--box");
  if ((half.array() < 0.0).any())
    throw input_error("command line", "--box", a.get("--box"), "half-widths must be >= 0");
  v.low = -half;
  v.high = half;
  v.samples = whole_number(a, "--samples", 200, 1, 10000000);
  v.seed = static_cast<std::uint64_t>(whole_number(a, "--seed", 1, 0, 1L << 62));
  return v;
}

RunSpecification run_from(const Args& a) {
  RunSpecification run;
  run.model = require_model(a);
  run.robot = robot_from(a);
  run.options = model_options_from(a, {run.model, a.get("--design-model", run.model)});
  run.controller = required_controller_from(a, run.model);
  run.scenario = NamedScenario{"command line", Scenario{}, std::nullopt};
  run.site = {"command line", "--about"};
  return run;
}

CertifyRequest certify_request_from(const Args& a) {
  CertifyRequest r;  // its rays: analyse_roa's
  if (a.has("--certify-scale")) {
    const auto s = parse_assignments(a.get("--certify-scale"), "--certify-scale",
                                     {"s", "v", "pitch", "pitch_rate"});
    std::array<double, 4> scale = default_scales()[0];
    const char* keys[4] = {"s", "v", "pitch", "pitch_rate"};
    for (int i = 0; i < 4; ++i)
      if (s.count(keys[i])) scale[i] = s.at(keys[i]);
    if (!std::all_of(scale.begin(), scale.end(), [](double v) { return std::isfinite(v) && v > 0.0; }))
      throw input_error("command line", "--certify-scale", a.get("--certify-scale"),
                        "each scale must be a finite number > 0");
    r.scales.push_back(scale);
  }
  if (a.has("--certify-level")) {
    r.level = a.number("--certify-level", 0.0);
    if (!(std::isfinite(*r.level) && *r.level > 0.0))
      throw input_error("command line", "--certify-level", a.get("--certify-level"),
                        "must be a finite number > 0");
  }
  r.bb.max_boxes = whole_number(a, "--certify-boxes", r.bb.max_boxes, 1, 1000000000);
  r.bb.shells = static_cast<int>(whole_number(a, "--certify-shells", r.bb.shells, 1, 1000));
  return r;
}

}  // namespace

int roa_command(int argc, char** argv, std::ostream& info) {
  const Args a = parse_command(argc, argv, "roa");
  require_no_positional(a);
  if (a.has("--plot") && !a.has("--slice"))  // refused before any run
    throw input_error("command line", "--plot", a.get("--plot"),
                      "the figure is the --slice recovery map: give --slice X,Y");
  const RecoverySimulator sim(run_from(a), criterion_from(a));
  RoaAnalysis analysis;
  analysis.search = search_from(a);
  analysis.rays = rays_from(a);
  if (a.has("--certify") || a.has("--certify-level")) {
    analysis.certify = Certify::required;
    analysis.certify_request = certify_request_from(a);
  }
  if (a.has("--slice")) analysis.slices.push_back(slice_from(a));
  if (a.has("--box")) analysis.volume = volume_from(a);
  const int jobs = static_cast<int>(whole_number(a, "--jobs", usable_cpus(), 1, kMaxJobs));
  const nlohmann::json out = analyse_roa(sim, analysis, jobs);
  if (a.has("--plot")) plot_figure(a.get("--plot"), out, info);
  info << "twip roa: " << sim.spec().model << " / " << sim.spec().controller.label << ": "
       << analysis.rays.size() << " rays\n";
  std::cout << out.dump(a.has("--json") ? -1 : 2) << "\n";
  return 0;
}

}  // namespace twip::cli
