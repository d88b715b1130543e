#include "twip/sim/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <vector>

#include "twip/sim/simulate_stages.hpp"

namespace twip {

Input DemandRecorder::law(double t_s, const State& error, const Eigen::VectorXd& z) const {
  return recorded(t_s, inner().law(t_s, error, z));
}

Input DemandRecorder::law_from_readings(double t_s, const Eigen::VectorXd& readings,
                                        const Eigen::VectorXd& z) const {
  return recorded(t_s, inner().law_from_readings(t_s, readings, z));
}

Input DemandRecorder::recorded(double t_s, const Input& u) const {
  peak_demand_V_ = std::max(peak_demand_V_, (u + offset_at(scenario_, t_s)).cwiseAbs().maxCoeff());
  return u;
}

std::optional<double> supply_demand_ratio(double peak_demand_V, double supply_V) {
  if (!(supply_V > 0.0)) return std::nullopt;
  return peak_demand_V / supply_V;
}

namespace {

/// Time after which `inside(i)` holds for every later sample i; empty if it fails at the end.
std::optional<double> settling_time(const std::vector<Observation>& samples,
                                    const std::function<bool(size_t)>& inside) {
  if (samples.empty() || !inside(samples.size() - 1)) return std::nullopt;
  for (size_t i = samples.size(); i-- > 0;)
    if (!inside(i)) return i + 1 < samples.size() ? samples[i + 1].t_s : samples[i].t_s;
  return samples.front().t_s;
}

}  // namespace

const std::vector<MetricColumn>& metric_columns() {
  using M = RunMetrics;
  static const std::vector<MetricColumn> columns{
      {"pitch_first_zero_crossing_s", nullptr, &M::pitch_first_zero_crossing_s},
      {"pitch_overshoot_rad", &M::pitch_overshoot_rad, nullptr},
      {"pitch_settling_0.01rad_s", nullptr, &M::pitch_settling_001rad_s},
      {"pitch_settling_2pct_s", nullptr, &M::pitch_settling_2pct_s},
      {"max_abs_pitch_rad", &M::max_abs_pitch_rad, nullptr},
      {"peak_abs_s_m", &M::peak_abs_s_m, nullptr},
      {"s_within_1cm_s", nullptr, &M::s_settling_1cm_s},
      {"s_within_1mm_s", nullptr, &M::s_settling_1mm_s},
      {"final_s_error_m", &M::final_s_error_m, nullptr},
      {"final_heading_error_rad", &M::final_heading_error_rad, nullptr},
      {"rms_heading_rate_error_radps", &M::rms_heading_rate_error_radps, nullptr},
      {"mean_pitch_last_s_rad", &M::mean_pitch_last_s_rad, nullptr},
      {"mean_v_last_s_mps", &M::mean_v_last_s_mps, nullptr},
      {"peak_abs_voltage_V", &M::peak_abs_voltage_V, nullptr},
      {"supply_demand_ratio", nullptr, &M::supply_demand_ratio},
      {"rms_voltage_V", &M::rms_voltage_V, nullptr},
      {"chattering_amplitude_V", &M::chattering_amplitude_V, nullptr},
      {"max_slip_mps", &M::max_slip_mps, nullptr},
      {"max_penetration_m", &M::max_penetration_m, nullptr},
      {"max_constraint_error", &M::max_constraint_error, nullptr},
      {"min_normal_force_N", nullptr, &M::min_normal_force_N},
      {"max_friction_required", nullptr, &M::max_friction_required},
      {"final_time_s", &M::final_time_s, nullptr}};
  return columns;
}

namespace {

using Samples = std::vector<Observation>;

/// samples => first zero crossing of pitch, overshoot after it, pitch settling times.
void pitch_response(const Samples& samples, RunMetrics& m) {
  const double pitch0 = samples.front().y[kPitch];
  for (size_t i = 1; i < samples.size(); ++i) {
    const double a = samples[i - 1].y[kPitch], b = samples[i].y[kPitch];
    if ((a > 0.0 && b <= 0.0) || (a < 0.0 && b >= 0.0)) {
      // Linear interpolation between samples for the crossing instant.
      const double ta = samples[i - 1].t_s, tb = samples[i].t_s;
      m.pitch_first_zero_crossing_s = a == b ? ta : ta + (tb - ta) * a / (a - b);
      for (size_t j = i; j < samples.size(); ++j)
        if (samples[j].y[kPitch] * pitch0 < 0.0)
          m.pitch_overshoot_rad = std::max(m.pitch_overshoot_rad, std::abs(samples[j].y[kPitch]));
      break;
    }
  }
  m.pitch_settling_001rad_s = settling_time(
      samples, [&samples](size_t i) { return std::abs(samples[i].y[kPitch]) <= 0.01; });
  const double band = 0.02 * std::abs(pitch0);
  m.pitch_settling_2pct_s = settling_time(
      samples, [&samples, band](size_t i) { return std::abs(samples[i].y[kPitch]) <= band; });
}

/// (samples, reference) => whole-run peaks, RMS values, tracking errors and s settling.
/// One pass; the reference is evaluated once per sample (a binary search). Every sum keeps
/// its sample order, so the values are those of separate passes.
void whole_run(const Samples& samples, const Reference& reference, RunMetrics& m) {
  std::vector<double> s_error(samples.size());  // |s - s_ref(t)| per sample
  State ref = State::Zero();  // the reference at the sample in hand; after the loop, the last
  double rate_sq = 0.0, voltage_sq = 0.0;
  for (size_t i = 0; i < samples.size(); ++i) {
    const Observation& o = samples[i];
    ref = reference.at(o.t_s);
    s_error[i] = std::abs(o.y[kS] - ref[kS]);
    m.max_abs_pitch_rad = std::max(m.max_abs_pitch_rad, std::abs(o.y[kPitch]));
    const double e = o.y[kHeadingRate] - ref[kHeadingRate];
    rate_sq += e * e;
    voltage_sq += o.voltages.squaredNorm() / 2.0;
    m.peak_abs_s_m = std::max(m.peak_abs_s_m, std::abs(o.y[kS]));
    m.peak_abs_voltage_V = std::max(m.peak_abs_voltage_V, o.voltages.cwiseAbs().maxCoeff());
    m.max_slip_mps = std::max(m.max_slip_mps, o.slip_speed_mps);
    m.max_penetration_m = std::max(m.max_penetration_m, o.penetration_m);
    m.max_constraint_error = std::max(m.max_constraint_error, o.constraint_error);
  }
  m.rms_heading_rate_error_radps = std::sqrt(rate_sq / samples.size());
  m.rms_voltage_V = std::sqrt(voltage_sq / samples.size());
  m.s_settling_1cm_s = settling_time(samples, [&s_error](size_t i) { return s_error[i] <= 0.01; });
  m.s_settling_1mm_s = settling_time(samples, [&s_error](size_t i) { return s_error[i] <= 0.001; });
  const Observation& last = samples.back();
  m.final_s_error_m = last.y[kS] - ref[kS];
  m.final_heading_error_rad = last.y[kHeading] - ref[kHeading];
}

/// samples => means over the last second and the command's chattering about its mean there.
void last_second(const Samples& samples, RunMetrics& m) {
  const double window_start = m.final_time_s - 1.0;
  Input mean = Input::Zero();
  int count = 0;
  double pitch_sum = 0.0, v_sum = 0.0;
  for (const Observation& o : samples) {
    if (!(o.t_s >= window_start)) continue;  // as the separate loops tested it
    mean += o.voltages;
    pitch_sum += o.y[kPitch];
    v_sum += o.y[kV];
    ++count;
  }
  if (count == 0) return;
  m.mean_pitch_last_s_rad = pitch_sum / count;
  m.mean_v_last_s_mps = v_sum / count;
  mean /= count;
  for (const Observation& o : samples)
    if (o.t_s >= window_start)
      m.chattering_amplitude_V =
          std::max(m.chattering_amplitude_V, (o.voltages - mean).cwiseAbs().maxCoeff());
}

}  // namespace

// (trajectory) => pitch response; (trajectory, reference) => whole run; => last second.
RunMetrics compute_metrics(const Trajectory& trajectory, const Reference& reference) {
  RunMetrics m;
  m.fell = trajectory.status == RunStatus::fell;
  m.diverged = trajectory.status == RunStatus::diverged;
  m.min_normal_force_N = trajectory.contact.min_normal_force_N;
  m.max_friction_required = trajectory.contact.max_friction_required;
  if (trajectory.samples.empty()) return m;
  m.final_time_s = trajectory.samples.back().t_s;
  pitch_response(trajectory.samples, m);
  whole_run(trajectory.samples, reference, m);
  last_second(trajectory.samples, m);
  return m;
}

}  // namespace twip
