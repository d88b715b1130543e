// Scalar metrics of a trajectory (compute_metrics): known signals, one pass against separate passes.
#include <cmath>
#include <optional>

#include <gtest/gtest.h>

#include "twip/sim/metrics.hpp"

namespace twip {
namespace {

Trajectory synthetic(const std::vector<std::pair<double, double>>& t_pitch) {
  Trajectory t;
  for (const auto& [time, pitch] : t_pitch) {
    Observation o;
    o.t_s = time;
    o.y[kPitch] = pitch;
    t.samples.push_back(o);
  }
  return t;
}

TEST(Metrics, ZeroCrossingOvershootAndSettlingOnAKnownSignal) {
  const Trajectory t = synthetic({{0, 0.5}, {1, 0.1}, {2, -0.1}, {3, -0.2}, {4, 0.005}, {5, 0.0}});
  const RunMetrics m = compute_metrics(t);
  ASSERT_TRUE(m.pitch_first_zero_crossing_s);
  EXPECT_DOUBLE_EQ(*m.pitch_first_zero_crossing_s, 1.5);  // linear interpolation 0.1 -> -0.1
  EXPECT_DOUBLE_EQ(m.pitch_overshoot_rad, 0.2);
  EXPECT_DOUBLE_EQ(*m.pitch_settling_001rad_s, 4.0);
  EXPECT_DOUBLE_EQ(*m.pitch_settling_2pct_s, 4.0);  // 2% of 0.5 = 0.01
}

TEST(Metrics, OnePassGivesTheValuesOfSeparatePasses) {
  // A moving reference and varied samples: every metric equals a plain re-computation, pass
  // by pass as the definitions read (sums in sample order, so bit for bit).
  Reference reference;
  reference.points = {{0.0, 0.0, 0.1, 0.0, 0.2}, {0.3, 0.03, 0.1, 0.06, 0.2}, {0.6, 0.05, 0.0, 0.1, 0.0}};
  Trajectory traj;
  for (int k = 0; k <= 150; ++k) {
    Observation o;
    o.t_s = 0.01 * k;
    o.y << 0.04 * std::sin(3.0 * o.t_s) + 0.001 * k, 0.1 * std::cos(o.t_s), 0.3 * std::exp(-o.t_s),
        std::sin(7.0 * o.t_s), 0.1 * o.t_s, 0.2 + 0.05 * std::cos(5.0 * o.t_s);
    o.voltages << 3.0 * std::sin(11.0 * o.t_s), -2.0 * std::cos(13.0 * o.t_s);
    o.slip_speed_mps = 1e-4 * std::abs(std::sin(o.t_s));
    o.constraint_error = 1e-9 * k;
    traj.samples.push_back(o);
  }
  const RunMetrics m = compute_metrics(traj, reference);
  double max_pitch = 0.0, rate_sq = 0.0, voltage_sq = 0.0, peak_s = 0.0, peak_v = 0.0;
  for (const Observation& o : traj.samples) {
    max_pitch = std::max(max_pitch, std::abs(o.y[kPitch]));
    const double e = o.y[kHeadingRate] - reference.at(o.t_s)[kHeadingRate];
    rate_sq += e * e;
    voltage_sq += o.voltages.squaredNorm() / 2.0;
    peak_s = std::max(peak_s, std::abs(o.y[kS]));
    peak_v = std::max(peak_v, o.voltages.cwiseAbs().maxCoeff());
  }
  EXPECT_EQ(m.max_abs_pitch_rad, max_pitch);
  EXPECT_EQ(m.rms_heading_rate_error_radps, std::sqrt(rate_sq / traj.samples.size()));
  EXPECT_EQ(m.rms_voltage_V, std::sqrt(voltage_sq / traj.samples.size()));
  EXPECT_EQ(m.peak_abs_s_m, peak_s);
  EXPECT_EQ(m.peak_abs_voltage_V, peak_v);
  EXPECT_EQ(m.max_slip_mps, 1e-4 * std::abs(std::sin(1.5)));
  EXPECT_EQ(m.max_constraint_error, 1e-9 * 150);
  const Observation& last = traj.samples.back();
  EXPECT_EQ(m.final_s_error_m, last.y[kS] - reference.at(last.t_s)[kS]);
  EXPECT_EQ(m.final_heading_error_rad, last.y[kHeading] - reference.at(last.t_s)[kHeading]);
  double pitch_sum = 0.0, v_sum = 0.0;
  int count = 0;
  for (const Observation& o : traj.samples)
    if (o.t_s >= last.t_s - 1.0) pitch_sum += o.y[kPitch], v_sum += o.y[kV], ++count;
  EXPECT_EQ(count, 101);
  EXPECT_EQ(m.mean_pitch_last_s_rad, pitch_sum / count);
  EXPECT_EQ(m.mean_v_last_s_mps, v_sum / count);
  // s settling: the last sample from which |s - s_ref| stays within the band.
  for (const double band : {0.01, 0.001}) {
    std::optional<double> expected;
    for (size_t i = traj.samples.size(); i-- > 0;) {
      const Observation& o = traj.samples[i];
      if (!(std::abs(o.y[kS] - reference.at(o.t_s)[kS]) <= band)) break;
      expected = o.t_s;
    }
    EXPECT_EQ(band == 0.01 ? m.s_settling_1cm_s : m.s_settling_1mm_s, expected) << band;
  }
}

}  // namespace
}  // namespace twip
