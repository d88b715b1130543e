/// @file Measured vs model (twip/identification/compare.hpp).
#include "twip/identification/compare.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "kalman.hpp"
#include "twip/errors.hpp"
#include "twip/format.hpp"
#include "twip/identification/identify.hpp"
#include "twip/models/models.hpp"

namespace twip {
namespace {

double median_interval(const IdentificationLog& log) {
  std::vector<double> dt;
  for (size_t k = 0; k + 1 < log.t_s.size(); ++k) dt.push_back(log.t_s[k + 1] - log.t_s[k]);
  std::nth_element(dt.begin(), dt.begin() + static_cast<long>(dt.size() / 2), dt.end());
  return dt[dt.size() / 2];
}

/// values[i] (the compared channels at samples[i]) at time t from the run's start, by linear
/// interpolation between samples.
Eigen::VectorXd value_at(const std::vector<Observation>& samples, const std::vector<Eigen::VectorXd>& values,
                         double t) {
  const auto after = std::lower_bound(samples.begin(), samples.end(), t,
                                      [](const Observation& o, double time) { return o.t_s < time; });
  const auto i = static_cast<size_t>(after - samples.begin());
  if (i == 0) return values.front();
  if (after == samples.end()) return values.back();
  const double w = (t - samples[i - 1].t_s) / (samples[i].t_s - samples[i - 1].t_s);
  return (1.0 - w) * values[i - 1] + w * values[i];
}

/// The compared channels (kalman.hpp numbering: states, then readings) of each sample: the
/// states, and twip's noise-free sensor model of the run (the accelerometer under the previous
/// sample's voltages, as a log's is under its previous row's: needs the plant's derivative).
std::vector<Eigen::VectorXd> channel_values(const std::vector<Observation>& samples, const std::vector<int>& channels,
                                            const RunSpecification& spec, double imu_height_m) {
  const bool accel = std::any_of(channels.begin(), channels.end(),
                                 [](int c) { return c >= 6 + kAccelX && c <= 6 + kAccelZ; });
  const std::unique_ptr<Plant> plant = accel ? make_plant(spec.model, spec.robot, spec.options, "--model") : nullptr;
  SensorSet sensors;
  sensors.imu_height_m = accel ? imu_height_m : 0.0;
  std::vector<Eigen::VectorXd> out;
  for (size_t i = 0; i < samples.size(); ++i) {
    const Observation& o = samples[i];
    const Observation& before = samples[i == 0 ? 0 : i - 1];
    const State y_dot = accel ? plant->derivative_at(o.y, before.voltages,
                                                     load_at(spec.scenario.scenario.disturbances, before.t_s))
                              : State::Zero();
    const Readings m = ideal_readings(o.y, y_dot, o.wheel_angle_R_rad, o.wheel_angle_L_rad, sensors,
                                      spec.robot.gravity, 0.0);
    Eigen::VectorXd v(static_cast<Eigen::Index>(channels.size()));
    for (size_t j = 0; j < channels.size(); ++j)
      v[static_cast<Eigen::Index>(j)] = channels[j] < 6 ? o.y[channels[j]] : m[channels[j] - 6];
    out.push_back(v);
  }
  return out;
}

double nrmse_of(const Eigen::VectorXd& measured, const Eigen::VectorXd& simulated) {
  const double spread = (measured.array() - measured.mean()).matrix().norm();
  return spread > 0 ? (measured - simulated).norm() / spread : std::numeric_limits<double>::quiet_NaN();
}

/// One channel pair of the reference (position s or heading, its rate v or heading_rate):
/// whether the log has them, and the continuation of the position since the last point.
struct ReferenceChannel {
  int position, rate;
  bool position_logged, rate_logged;
  double at_point = 0.0, rate_held = 0.0, t_point = 0.0;

  double continued(double t) const { return at_point + rate_held * (t - t_point); }
};

}  // namespace

std::vector<Disturbance> disturbances_from_log(const IdentificationLog& log) {
  std::vector<Disturbance> out;
  const auto same = [](const ExternalLoad& a, const ExternalLoad& b) {
    return a.force_N == b.force_N && a.force_height_m == b.force_height_m && a.pitch_torque_Nm == b.pitch_torque_Nm;
  };
  for (size_t k = 0; !log.loads.empty() && k + 1 < log.t_s.size();) {
    size_t end = k + 1;  // the rows holding the same load
    while (end + 1 < log.t_s.size() && same(log.loads[end], log.loads[k])) ++end;
    const ExternalLoad& load = log.loads[k];
    const double t = log.t_s[k] - log.t_s.front(), duration = log.t_s[end] - log.t_s[k];
    if (load.force_N != 0.0) {
      Disturbance d;
      d.kind = Disturbance::Kind::force_pulse;
      d.t_s = t, d.duration_s = duration, d.force_N = load.force_N, d.height_m = load.force_height_m;
      out.push_back(d);
    }
    if (load.pitch_torque_Nm != 0.0) {
      Disturbance d;
      d.kind = Disturbance::Kind::torque_pulse;
      d.t_s = t, d.duration_s = duration, d.torque_Nm = load.pitch_torque_Nm;
      out.push_back(d);
    }
    k = end;
  }
  if (out.size() > kMaxDisturbances)
    throw input_error(log.source, "load columns", std::to_string(out.size()) + " pulses",
                      "a run holds at most " + std::to_string(kMaxDisturbances) +
                          " disturbances (one per stretch of rows with the same nonzero load); shorten the log");
  return out;
}

std::optional<Reference> reference_from_log(const IdentificationLog& log) {
  const auto& logged = log.reference_logged;
  if (std::find(logged.begin(), logged.end(), true) == logged.end()) return std::nullopt;
  ReferenceChannel channels[] = {{kS, kV, logged[kS], logged[kV]},
                                 {kHeading, kHeadingRate, logged[kHeading], logged[kHeadingRate]}};
  Reference reference;
  double shortest = INFINITY;  // the lead stays below every interval: the points keep their order
  for (size_t k = 0; k + 1 < log.t_s.size(); ++k) shortest = std::min(shortest, log.t_s[k + 1] - log.t_s[k]);
  const double early = kReferenceLead * shortest;
  for (size_t k = 0; k < log.t_s.size(); ++k) {
    const double t = k == 0 ? 0.0 : log.t_s[k] - log.t_s.front() - early;
    const State& r = log.reference[k];
    ReferencePoint p;
    p.t_s = t;
    bool changed = k == 0;
    for (ReferenceChannel& c : channels) {
      const double rate = c.rate_logged ? r[c.rate] : 0.0;
      double position = c.continued(t);
      if (k == 0) position = c.position_logged ? r[c.position] : log.y.front()[c.position];
      else if (c.position_logged && std::abs(r[c.position] - position) > kReferenceStepTolerance)
        position = r[c.position];
      const bool steps = k == 0 || position != c.continued(t);
      if (steps) (c.position == kS ? p.s_m : p.heading_rad) = position;
      changed = changed || steps || rate != c.rate_held;
      (c.rate == kV ? p.v_mps : p.heading_rate_radps) = rate;
      if (k == 0 || steps || rate != c.rate_held) {
        c.at_point = position;
        c.rate_held = rate;
        c.t_point = t;
      }
    }
    if (changed) reference.points.push_back(p);
  }
  if (reference.points.size() > kMaxReferencePoints)
    throw input_error(log.source, "reference columns", std::to_string(reference.points.size()) + " changes",
                      "a reference of at most " + std::to_string(kMaxReferencePoints) +
                          " points (one per row where v_ref or heading_rate_ref changes or s_ref / "
                          "heading_ref steps); shorten the log");
  return reference;
}

Comparison compare_with_log(const IdentificationLog& log, RunSpecification spec, double imu_height_m) {
  require_imu_height(log, imu_height_m);
  const double t0 = log.t_s.front();
  Scenario& scenario = spec.scenario.scenario;
  scenario.initial_state = log.y.front();
  if (!has_prediction_channels(log)) {  // the Kalman predictor's estimate of the first state
    IdentificationProblem problem;
    problem.model = spec.model;
    problem.nominal = spec.robot;
    problem.options = spec.options;
    problem.imu_height_m = imu_height_m;
    problem.source = log.source;
    scenario.initial_state = initial_state_estimate(problem, log);
  }
  if (!log.loads.empty()) scenario.disturbances = disturbances_from_log(log);
  scenario.duration_s = log.t_s.back() - t0;
  scenario.output_period_s = std::min(0.01, median_interval(log));
  Comparison c;
  if (std::optional<Reference> reference = reference_from_log(log)) {
    spec.scenario.reference = std::move(reference);  // replaces the controller's
    for (const LogReferenceColumn& column : log_reference_columns())
      if (log.reference_logged[static_cast<size_t>(column.state_index)]) c.reference_columns.push_back(column.name);
  }
  c.run = run_pipeline(spec);
  const std::vector<Observation>& samples = c.run.run.trajectory.samples;
  std::vector<int> columns;
  for (int i = 0; i < identification::kChannelCount; ++i)
    if (i < 6 ? log.measured[static_cast<size_t>(i)] : log.reading_logged[static_cast<size_t>(i - 6)]) {
      columns.push_back(i);
      c.channels.push_back(identification::channel_name(i));
    }
  const std::vector<Eigen::VectorXd> values = channel_values(samples, columns, spec, imu_height_m);
  size_t rows = 0;  // the log's instants within the run (all, unless it stopped early)
  while (rows < log.t_s.size() && log.t_s[rows] - t0 <= samples.back().t_s + 1e-12) ++rows;
  const auto n = static_cast<Eigen::Index>(rows), m = static_cast<Eigen::Index>(columns.size());
  c.t_s.resize(n);
  c.measured.resize(n, m);
  c.simulated.resize(n, m);
  for (Eigen::Index r = 0; r < n; ++r) {
    c.t_s[r] = log.t_s[static_cast<size_t>(r)];
    c.simulated.row(r) = value_at(samples, values, c.t_s[r] - t0).transpose();
    for (Eigen::Index j = 0; j < m; ++j)
      c.measured(r, j) = identification::logged_value(log, static_cast<size_t>(r), columns[static_cast<size_t>(j)]);
  }
  // An encoder's zero is arbitrary: the simulated one starts where the logged one does.
  for (Eigen::Index j = 0; j < m && n > 0; ++j)
    if (columns[static_cast<size_t>(j)] >= 6 + kEncoderR)
      c.simulated.col(j).array() += c.measured(0, j) - c.simulated(0, j);
  for (Eigen::Index j = 0; j < m; ++j) c.nrmse.push_back(nrmse_of(c.measured.col(j), c.simulated.col(j)));
  return c;
}

}  // namespace twip
