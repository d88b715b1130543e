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
#include "twip/analysis/region_of_attraction.hpp"
#include "twip/analysis/roa_certificate.hpp"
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

nlohmann::json state_json(const State& x) {
  nlohmann::json j = nlohmann::json::object();
  for (int i = 0; i < 6; ++i)
    if (x[i] != 0.0) j[state_names()[i]] = x[i];
  return j;
}

/// The rays of --ray (repeatable), else the four of docs/robustness.md.
std::vector<State> rays_from(const Args& a) {
  std::vector<std::string> texts = a.all("--ray");
  if (texts.empty()) texts = {"pitch=1", "pitch=1,pitch_rate=-3", "v=1", "pitch=1,v=-2"};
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
  if (a.has("--settle")) {
    const auto s = parse_assignments(a.get("--settle"), "--settle",
                                     {"pitch", "pitch_rate", "v", "heading_rate"});
    if (s.count("pitch")) c.pitch_rad = s.at("pitch");
    if (s.count("pitch_rate")) c.pitch_rate_radps = s.at("pitch_rate");
    if (s.count("v")) c.v_mps = s.at("v");
    if (s.count("heading_rate")) c.heading_rate_radps = s.at("heading_rate");
  }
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

nlohmann::json ray_json(const RayLimit& r) {
  nlohmann::json j{
      {"direction", state_json(r.direction)},
      {"largest_recovered", r.largest_recovered},
      {"smallest_failed",
       std::isfinite(r.smallest_failed) ? nlohmann::json(r.smallest_failed) : nlohmann::json()},
      {"limit_state", state_json(r.largest_recovered * r.direction)},
      {"simulations", r.simulations},
      {"failure", r.failure}};
  return j;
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
  if (a.has("--slice-box")) {
    const auto b = number_list(
        a, "--slice-box", 4, [](double v) { return std::isfinite(v); }, "finite numbers");
    if (!(b[1] > b[0] && b[3] > b[2]))
      throw input_error("command line", "--slice-box", a.get("--slice-box"),
                        "expected x_min,x_max,y_min,y_max with max > min");
    r.x_min = b[0], r.x_max = b[1], r.y_min = b[2], r.y_max = b[3];
  } else {  // a picture around the defaults of each axis
    const double half[6] = {0.5, 2.0, 0.3, 3.0, 0.5, 5.0};
    r.x_min = -half[r.axis_x], r.x_max = half[r.axis_x], r.y_min = -half[r.axis_y],
    r.y_max = half[r.axis_y];
  }
  r.nx = r.ny = static_cast<int>(whole_number(a, "--slice-grid", 21, 2, 400));
  r.boundary_rays = static_cast<int>(whole_number(a, "--slice-rays", 16, 0, 360));
  return r;
}

nlohmann::json slice_json(const Slice& s) {
  nlohmann::json rows = nlohmann::json::array();
  for (int j = 0; j < s.request.ny; ++j)
    rows.push_back(std::vector<int>(s.recovered.begin() + j * s.request.nx,
                                    s.recovered.begin() + (j + 1) * s.request.nx));
  nlohmann::json boundary = nlohmann::json::array();
  for (const RayLimit& r : s.boundary) boundary.push_back(ray_json(r));
  return {{"x", state_names()[s.request.axis_x]},
          {"y", state_names()[s.request.axis_y]},
          {"xs", s.xs},
          {"ys", s.ys},
          {"recovered", rows},
          {"boundary", boundary}};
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

nlohmann::json volume_json(const VolumeEstimate& e, const VolumeRequest& r) {
  return {{"box_low", state_json(r.low)},
          {"box_high", state_json(r.high)},
          {"samples", e.samples},
          {"recovered", e.recovered},
          {"fraction", e.fraction},
          {"fraction_interval", {e.fraction_low, e.fraction_high}},
          {"confidence", r.confidence},
          {"box_volume", e.box_volume},
          {"volume", e.volume},
          {"volume_interval", {e.volume_low, e.volume_high}},
          {"seed", r.seed}};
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

CertifyRequest certify_request_from(const Args& a, const std::vector<State>& rays) {
  CertifyRequest r;
  for (const State& d : rays)
    if (const auto ray = straight_motion_ray(d)) r.rays.push_back(*ray);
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

nlohmann::json scale_json(const std::array<double, 4>& s) {
  return {{"s", s[0]}, {"v", s[1]}, {"pitch", s[2]}, {"pitch_rate", s[3]}};
}

nlohmann::json candidate_json(const CertifiedLevel& c) {
  nlohmann::json P = nlohmann::json::array();
  for (int i = 0; i < 4; ++i)
    P.push_back({c.lyapunov.P(i, 0), c.lyapunov.P(i, 1), c.lyapunov.P(i, 2), c.lyapunov.P(i, 3)});
  const Eigen::Vector4d& x = c.rejected.counterexample;
  return {{"scale", scale_json(c.lyapunov.scale)},
          {"P", P},
          {"level", c.level},
          {"proven", c.level > 0.0},
          {"boxes_at_level", c.boxes_at_level},
          {"boxes", c.boxes},
          {"level_tests", c.level_tests},
          {"rejected_level", c.rejected_level > 0.0 ? nlohmann::json(c.rejected_level) : nlohmann::json()},
          {"rejected_verdict", c.rejected_level > 0.0 ? to_string(c.rejected.verdict) : ""},
          {"counterexample", c.rejected.verdict == LevelVerdict::refuted
                                 ? state_json((State() << x[0], x[1], x[2], x[3], 0.0, 0.0).finished())
                                 : nlohmann::json()}};
}

/// The certificate against the outer estimate along each ray (docs/robustness.md).
nlohmann::json certificate_json(const RoaCertificate& cert, const std::vector<RayLimit>& outer) {
  const CertifiedLevel& best = cert.candidates[cert.best];
  nlohmann::json out = candidate_json(best);
  out["rays"] = nlohmann::json::array();
  size_t k = 0;
  for (const RayLimit& r : outer) {
    nlohmann::json j{{"direction", state_json(r.direction)}, {"outer_limit", r.largest_recovered}};
    if (straight_motion_ray(r.direction)) {
      const double extent = best.extents[k++];
      j["certified_extent"] = extent;
      j["conservatism"] = r.largest_recovered > 0.0 ? nlohmann::json(extent / r.largest_recovered)
                                                    : nlohmann::json();
    } else {
      j["certified_extent"] = nlohmann::json();  // a heading component: outside the subspace
    }
    out["rays"].push_back(j);
  }
  out["candidates"] = nlohmann::json::array();
  for (const CertifiedLevel& c : cert.candidates) out["candidates"].push_back(candidate_json(c));
  return out;
}

}  // namespace

int roa_command(int argc, char** argv, std::ostream& info) {
  const Args a = parse_command(argc, argv, "roa");
  require_no_positional(a);
  if (a.has("--plot") && !a.has("--slice"))  // refused before any run
    throw input_error("command line", "--plot", a.get("--plot"),
                      "the figure is the --slice recovery map: give --slice X,Y");
  const RecoverySimulator sim(run_from(a), criterion_from(a));
  const RaySearch search = search_from(a);
  const int jobs = static_cast<int>(whole_number(a, "--jobs", usable_cpus(), 1, kMaxJobs));
  const std::vector<State> rays = rays_from(a);
  nlohmann::json out{{"model", sim.spec().model},
                     {"controller", sim.spec().controller.label},
                     {"saturation_V", sim.spec().controller.options.saturation_V},
                     {"control_dt", sim.spec().controller.options.sample_period_s}};
  const RecoveryCriterion& c = sim.criterion();
  out["criterion"] = {{"pitch", c.pitch_rad},
                      {"pitch_rate", c.pitch_rate_radps},
                      {"v", c.v_mps},
                      {"heading_rate", c.heading_rate_radps},
                      {"duration", c.duration_s},
                      {"fall_pitch", c.fall_pitch_rad}};
  const bool certify = a.has("--certify") || a.has("--certify-level");
  // Refused before any simulation when the loop is not covered.
  const std::optional<CertificateLoop> loop =
      certify ? std::optional<CertificateLoop>(certificate_loop(sim.spec(), sim.designed()))
              : std::nullopt;
  const CertifyRequest request = certify ? certify_request_from(a, rays) : CertifyRequest{};
  const std::vector<RayLimit> outer = ray_limits(sim, rays, search, jobs);
  out["rays"] = nlohmann::json::array();
  for (const RayLimit& r : outer) out["rays"].push_back(ray_json(r));
  if (loop) out["certificate"] = certificate_json(certify_roa(*loop, request), outer);
  if (a.has("--slice")) out["slice"] = slice_json(recovery_slice(sim, slice_from(a), search, jobs));
  if (a.has("--box")) {
    const VolumeRequest request = volume_from(a);
    out["volume"] = volume_json(roa_volume(sim, request, jobs), request);
  }
  if (a.has("--plot")) plot_figure(a.get("--plot"), out, info);
  info << "twip roa: " << sim.spec().model << " / " << sim.spec().controller.label << ": "
       << rays.size() << " rays\n";
  std::cout << out.dump(a.has("--json") ? -1 : 2) << "\n";
  return 0;
}

}  // namespace twip::cli
