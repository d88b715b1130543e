#include "twip/sim/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <functional>

namespace twip {
namespace {

/// Time after which `inside` holds for every later sample; empty if it fails at the end.
std::optional<double> settling_time(const std::vector<Observation>& samples,
                                    const std::function<bool(const Observation&)>& inside) {
  if (samples.empty() || !inside(samples.back())) return std::nullopt;
  for (size_t i = samples.size(); i-- > 0;)
    if (!inside(samples[i])) return i + 1 < samples.size() ? samples[i + 1].t_s : samples[i].t_s;
  return samples.front().t_s;
}

}  // namespace

RunMetrics compute_metrics(const Trajectory& trajectory) {
  RunMetrics m;
  const auto& samples = trajectory.samples;
  m.fell = trajectory.status == RunStatus::fell;
  m.diverged = trajectory.status == RunStatus::diverged;
  if (samples.empty()) return m;
  m.final_time_s = samples.back().t_s;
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
  m.pitch_settling_001rad_s =
      settling_time(samples, [](const Observation& o) { return std::abs(o.y[kPitch]) <= 0.01; });
  const double band = 0.02 * std::abs(pitch0);
  m.pitch_settling_2pct_s = settling_time(
      samples, [band](const Observation& o) { return std::abs(o.y[kPitch]) <= band; });
  m.s_settling_1cm_s =
      settling_time(samples, [](const Observation& o) { return std::abs(o.y[kS]) <= 0.01; });
  m.s_settling_1mm_s =
      settling_time(samples, [](const Observation& o) { return std::abs(o.y[kS]) <= 0.001; });

  for (const Observation& o : samples) {
    m.peak_abs_s_m = std::max(m.peak_abs_s_m, std::abs(o.y[kS]));
    m.peak_abs_voltage_V = std::max(m.peak_abs_voltage_V, o.voltages.cwiseAbs().maxCoeff());
    m.max_slip_mps = std::max(m.max_slip_mps, o.slip_speed_mps);
    m.max_constraint_error = std::max(m.max_constraint_error, o.constraint_error);
  }
  // Chattering: oscillation of the command about its mean over the last second.
  const double window_start = m.final_time_s - 1.0;
  Input mean = Input::Zero();
  int count = 0;
  for (const Observation& o : samples)
    if (o.t_s >= window_start) mean += o.voltages, ++count;
  if (count > 0) {
    mean /= count;
    for (const Observation& o : samples)
      if (o.t_s >= window_start)
        m.chattering_amplitude_V =
            std::max(m.chattering_amplitude_V, (o.voltages - mean).cwiseAbs().maxCoeff());
  }
  return m;
}

}  // namespace twip
