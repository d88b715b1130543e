// One loop's region-of-attraction analysis and one controller's robust margins as JSON
// (roa_analysis.hpp): rays -> certificate -> slices -> volume; design -> loops -> margins.
#include "twip/analysis/roa_analysis.hpp"

#include <algorithm>
#include <cmath>

#include "twip/errors.hpp"
#include "twip/experiment/run_pipeline.hpp"

namespace twip {
namespace {

State ray(double pitch, double pitch_rate, double v) {
  State d = State::Zero();
  d[kPitch] = pitch, d[kPitchRate] = pitch_rate, d[kV] = v;
  return d;
}

nlohmann::json finite_or_null(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json();
}

nlohmann::json ray_json(const RayLimit& r) {
  return {{"direction", state_json(r.direction)},
          {"largest_recovered", r.largest_recovered},
          {"smallest_failed", finite_or_null(r.smallest_failed)},
          {"limit_state", state_json(r.largest_recovered * r.direction)},
          {"simulations", r.simulations},
          {"failure", r.failure}};
}

nlohmann::json criterion_json(const RecoveryCriterion& c) {
  nlohmann::json j = nlohmann::json::object();
  for (const CriterionField& f : recovery_criterion_fields()) j[f.name] = c.*f.member;
  return j;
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

nlohmann::json scale_json(const std::array<double, 4>& s) {
  return {{"s", s[0]}, {"v", s[1]}, {"pitch", s[2]}, {"pitch_rate", s[3]}};
}

nlohmann::json candidate_json(const CertifiedLevel& c) {
  nlohmann::json P = nlohmann::json::array();
  for (int i = 0; i < 4; ++i)
    P.push_back({c.lyapunov.P(i, 0), c.lyapunov.P(i, 1), c.lyapunov.P(i, 2), c.lyapunov.P(i, 3)});
  const Eigen::Vector4d& x = c.rejected.counterexample;
  const bool rejected = c.rejected_level > 0.0;
  return {{"scale", scale_json(c.lyapunov.scale)},
          {"P", P},
          {"level", c.level},
          {"proven", c.level > 0.0},
          {"boxes_at_level", c.boxes_at_level},
          {"boxes", c.boxes},
          {"level_tests", c.level_tests},
          {"rejected_level", rejected ? nlohmann::json(c.rejected_level) : nlohmann::json()},
          {"rejected_verdict", rejected ? to_string(c.rejected.verdict) : ""},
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

/// The loop the certificate covers, nullopt (with the reason in `note`) when it covers none.
std::optional<CertificateLoop> loop_to_certify(const RecoverySimulator& sim, Certify certify,
                                               std::string& note) {
  if (certify == Certify::no) return std::nullopt;
  if (certify == Certify::required) return certificate_loop(sim.spec(), sim.designed());
  try {
    return certificate_loop(sim.spec(), sim.designed());
  } catch (const InputError& e) {
    note = e.what();
    return std::nullopt;
  }
}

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
  if (m.lower_certified) return j;
  if (r.sample_period_s > 0)
    j["lower_note"] = "no lower bound proven within max_boxes (the sampled loop's Stein test)";
  else if (r.controller)
    j["lower_note"] = "no lower bound: the enclosure covers controllers that read the state";
  return j;
}

/// The loop's rate map over its box scaled to 1.5 times its upper bound (within the
/// parameters' positive range): the figure's data.
nlohmann::json rate_map_json(const RobustRequest& r, const nlohmann::json& margin) {
  const double scale =
      std::min(1.5 * margin["upper"].get<double>(), margin["scale_limit"].get<double>());
  const int n = r.ranges.size() == 2 ? 41 : 201;  // a readable map, ~2000 loops
  const RateMap map = rate_map(r, scale, n);
  nlohmann::json rate = nlohmann::json::array();
  if (map.axes.size() == 1) rate = map.rate;
  for (size_t j = 0; map.axes.size() == 2 && j < map.axes[1].size(); ++j)
    rate.push_back(std::vector<double>(map.rate.begin() + j * n, map.rate.begin() + (j + 1) * n));
  std::vector<std::string> keys;  // the axes' order (JSON objects sort their keys)
  for (const ParameterRange& range : r.ranges) keys.push_back(range.key);
  return {{"scale", scale}, {"keys", keys}, {"axes", map.axes}, {"rate", rate}};
}

}  // namespace

SliceRequest default_slice(int axis_x, int axis_y) {
  static constexpr double kHalfWidth[6] = {0.5, 2.0, 0.3, 3.0, 0.5, 5.0};
  SliceRequest r;
  r.axis_x = axis_x, r.axis_y = axis_y;
  r.x_min = -kHalfWidth[axis_x], r.x_max = kHalfWidth[axis_x];
  r.y_min = -kHalfWidth[axis_y], r.y_max = kHalfWidth[axis_y];
  return r;
}

const std::vector<State>& default_roa_rays() {
  static const std::vector<State> rays{ray(1, 0, 0), ray(1, -3, 0), ray(0, 0, 1), ray(1, 0, -2)};
  return rays;
}

nlohmann::json state_json(const State& x) {
  nlohmann::json j = nlohmann::json::object();
  for (int i = 0; i < 6; ++i)
    if (x[i] != 0.0) j[state_names()[i]] = x[i];
  return j;
}

nlohmann::json analyse_roa(const RecoverySimulator& sim, const RoaAnalysis& a, int jobs) {
  nlohmann::json out{{"model", sim.spec().model},
                     {"controller", sim.spec().controller.label},
                     {"saturation_V", sim.spec().controller.options.saturation_V},
                     {"control_dt", sim.spec().controller.options.sample_period_s},
                     {"criterion", criterion_json(sim.criterion())}};
  std::string note;  // refused before any simulation when the loop is not covered
  const std::optional<CertificateLoop> loop = loop_to_certify(sim, a.certify, note);
  const std::vector<RayLimit> outer = ray_limits(sim, a.rays, a.search, jobs);
  out["rays"] = nlohmann::json::array();
  for (const RayLimit& r : outer) out["rays"].push_back(ray_json(r));
  if (loop) {
    CertifyRequest request = a.certify_request;
    request.rays.clear();
    for (const State& d : a.rays)
      if (const auto straight = straight_motion_ray(d)) request.rays.push_back(*straight);
    out["certificate"] = certificate_json(certify_roa(*loop, request, jobs), outer);
  } else if (!note.empty()) {
    out["certificate_note"] = note;
  }
  if (!a.slices.empty()) {
    out["slices"] = nlohmann::json::array();
    for (const SliceRequest& s : a.slices)
      out["slices"].push_back(slice_json(recovery_slice(sim, s, a.search, jobs)));
  }
  if (a.volume) out["volume"] = volume_json(roa_volume(sim, *a.volume, jobs), *a.volume);
  return out;
}

nlohmann::json analyse_robustness(RobustRequest request, const ControllerSpec& spec,
                                  const ModelOptions& options, const DesignSite& site,
                                  const std::string& controller_key, bool rate_maps) {
  const DesignedController d =
      design_controller(spec, "exact", request.nominal, options, 0.0, std::nullopt, site);
  ControllerSpec as_run;
  set_controller(request, build_run_controller(spec, d, as_run, site.source), site.source,
                 controller_key);
  nlohmann::json out{{"model", "exact"}, {"controller", spec.label}};
  if (has_loop(request)) out["continuous"] = margin_json(request, robust_margin(request));
  else  // an estimating controller runs only sampled: it has no continuous loop
    out["continuous_note"] = "no continuous loop: " + spec.type + " runs only sampled";
  RobustRequest sampled = request;
  sampled.sample_period_s = spec.options.sample_period_s;
  if (sampled.sample_period_s > 0) {
    out["sampled"] = margin_json(sampled, robust_margin(sampled));
    out["control_dt"] = sampled.sample_period_s;
  }
  if (rate_maps) {
    if (out.contains("continuous")) out["continuous"]["rate_map"] = rate_map_json(request, out["continuous"]);
    if (out.contains("sampled")) out["sampled"]["rate_map"] = rate_map_json(sampled, out["sampled"]);
  }
  return out;
}

}  // namespace twip
