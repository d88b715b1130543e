#include "run_worker.hpp"

#include <cmath>


#include "twip/design/control_design.hpp"
#include "twip/errors.hpp"
#include "twip/io/results.hpp"
#include "twip/io/table.hpp"
#include "twip/sim/metrics.hpp"

namespace twip {
namespace {

bool same_robot(const RobotParams& a, const RobotParams& b) {
  for (const ParamField& f : robot_param_fields())
    if (a.*f.member != b.*f.member) return false;
  return true;
}

/// The columns every row starts with: identity of the run and its sweep values.
std::vector<std::string> identity_header(const RunContext& c) {
  std::vector<std::string> h{"run", "group", "point", "seed", "model", "controller",
                             "design_model", "scenario"};
  for (const SweepAxis& a : c.experiment->sweeps) h.push_back(a.param);
  return h;
}

std::vector<std::string> identity_cells(const RunContext& c, const RunGroup& g, int model) {
  const Experiment& e = *c.experiment;
  std::vector<std::string> cells{std::to_string(c.plan->run_index(g, model)),
                                 std::to_string(g.index),
                                 std::to_string(g.point),
                                 std::to_string(g.seed),
                                 e.models[model],
                                 e.controllers[g.controller].label,
                                 c.designed[g.controller][model].design_model,
                                 e.scenarios[g.scenario].name};
  for (double v : c.plan->point_values(g.point)) cells.push_back(format_number(v));
  return cells;
}

std::vector<std::string> metric_cells(const RunMetrics& m) {
  std::vector<std::string> cells;
  for (const MetricColumn& c : metric_columns())
    cells.push_back(c.value ? format_number(m.*c.value) : format_number(m.*c.maybe));
  return cells;
}

/// A single-line reason (CSV cells may hold newlines, but reports read better without).
std::string one_line(std::string s) {
  for (char& ch : s)
    if (ch == '\n' || ch == '\r') ch = ' ';
  return s;
}

struct RunOutcome {
  std::string status, reason;
  Trajectory trajectory;
  RunMetrics metrics;
  double closed_loop_max_real = NAN;
};

}  // namespace

bool recovered(const std::string& status, const RunMetrics& m) {
  return status == "ok" && m.pitch_settling_001rad_s.has_value();
}

std::vector<std::string> runs_header(const RunContext& c) {
  std::vector<std::string> h = identity_header(c);
  h.insert(h.end(), {"status", "reason", "recovered", "closed_loop_max_real_1ps"});
  for (const MetricColumn& m : metric_columns()) h.emplace_back(m.name);
  if (c.compare_with_full) {
    for (const std::string& s : state_names()) h.push_back("rms_diff_vs_full_" + s);
    for (const std::string& s : state_names()) h.push_back("max_diff_vs_full_" + s);
  }
  h.insert(h.end(), {"steps", "failed_steps", "rhs_evaluations", "trajectory"});
  return h;
}

std::vector<std::string> bisection_header(const RunContext& c) {
  std::vector<std::string> h = identity_header(c);
  h.erase(h.begin());  // bisections are not runs of the grid
  h.insert(h.end(), {"param", "largest_recovered", "smallest_failed", "iterations", "outcome",
                     "failure_at_smallest_failed"});
  return h;
}

std::string trajectory_path(const RunContext& c, const RunGroup& g, int model) {
  const Experiment& e = *c.experiment;
  std::string name = "trajectories/";
  if (e.scenarios.size() > 1) name += e.scenarios[g.scenario].name + "_";
  name += e.models[model] + "_" + e.controllers[g.controller].label;
  if (c.plan->point_count() > 1) name += "_p" + std::to_string(g.point);
  return name + ".csv";
}

Plant& Worker::plant(const std::string& model, const RobotParams& robot,
                     std::unique_ptr<Plant>& scratch) {
  const Experiment& e = *context_.experiment;
  if (same_robot(robot, e.robot)) {
    auto& cached = nominal_plants_[model];
    if (!cached) cached = make_plant(model, robot, e.model_options, e.source);
    return *cached;
  }
  scratch = make_plant(model, robot, e.model_options, "run robot");
  return *scratch;
}

namespace {

/// (setup, plant, designed controller) => outcome (status, trajectory, metrics); exceptions
/// become status error. The linear closed-loop rate is run_group's: bisection attempts do not
/// need it.
RunOutcome simulate_one(const RunContext& c, Plant& plant, const RunSetup& setup,
                        const DesignedController& designed) {
  RunOutcome out;
  try {
    const auto controller = build_controller_with_gain(setup.controller, designed.K,
                                                       designed.design, "run controller");
    out.trajectory = simulate(plant, *controller, setup.scenario, "run scenario", c.stop);
    out.status = to_string(out.trajectory.status);
    out.reason = one_line(out.trajectory.reason);
    out.metrics = compute_metrics(out.trajectory, setup.controller.options.reference);
  } catch (const Interrupted&) {
    throw;
  } catch (const std::exception& error) {
    out.status = "error";
    out.reason = one_line(error.what());
  }
  return out;
}

}  // namespace

std::vector<std::vector<std::string>> Worker::run_group(const RunGroup& g) {
  const RunContext& c = context_;
  const Experiment& e = *c.experiment;
  const int n = c.plan->models();
  std::vector<RunOutcome> outcomes(n);
  RunSetup setup;
  std::string setup_error;
  try {
    setup = c.plan->setup(g);
  } catch (const std::exception& error) {
    setup_error = one_line(error.what());
  }
  const bool nominal = setup_error.empty() && same_robot(setup.robot, e.robot);
  for (int m = 0; m < n; ++m) {
    if (!setup_error.empty()) {
      outcomes[m].status = "error";
      outcomes[m].reason = setup_error;
      continue;
    }
    try {
      std::unique_ptr<Plant> scratch;
      Plant& p = plant(e.models[m], setup.robot, scratch);
      const DesignedController& designed = c.designed[g.controller][m];
      // Before the simulation: the run model linearized for the run's robot.
      const LinearModel run_lin = nominal ? c.nominal_linearizations.at(e.models[m]) : p.linearize();
      const double rate = closed_loop_rate(run_lin.A, run_lin.B, designed.K,
                                           setup.controller.options.sample_period_s);
      outcomes[m] = simulate_one(c, p, setup, designed);
      outcomes[m].closed_loop_max_real = rate;
    } catch (const Interrupted&) {
      throw;
    } catch (const std::exception& error) {
      outcomes[m].status = "error";
      outcomes[m].reason = one_line(error.what());
    }
  }

  const auto full_it = std::find(e.models.begin(), e.models.end(), "full");
  const int full = c.compare_with_full ? static_cast<int>(full_it - e.models.begin()) : -1;
  std::vector<std::vector<std::string>> rows;
  for (int m = 0; m < n; ++m) {
    const RunOutcome& o = outcomes[m];
    std::vector<std::string> row = identity_cells(c, g, m);
    row.insert(row.end(), {o.status, o.reason, recovered(o.status, o.metrics) ? "1" : "0",
                           format_number(o.closed_loop_max_real)});
    if (o.status == "error") row.back().clear();
    const std::vector<std::string> metrics = metric_cells(o.metrics);
    for (const std::string& cell : metrics) row.push_back(o.status == "error" ? "" : cell);
    if (c.compare_with_full) {
      // Differences against full over the samples both runs have (same output grid).
      std::vector<std::string> rms(6), max(6);
      const auto& a = o.trajectory.samples;
      const auto& b = outcomes[full].trajectory.samples;
      const size_t count = std::min(a.size(), b.size());
      if (m != full && count > 0) {
        State sum_sq = State::Zero(), peak = State::Zero();
        for (size_t k = 0; k < count; ++k) {
          const State d = (a[k].y - b[k].y).cwiseAbs();
          sum_sq += d.cwiseProduct(d);
          peak = peak.cwiseMax(d);
        }
        for (int i = 0; i < 6; ++i) {
          rms[i] = format_number(std::sqrt(sum_sq[i] / count));
          max[i] = format_number(peak[i]);
        }
      }
      row.insert(row.end(), rms.begin(), rms.end());
      row.insert(row.end(), max.begin(), max.end());
    }
    const IntegratorStats& s = o.trajectory.stats;
    row.insert(row.end(), {std::to_string(s.steps), std::to_string(s.failed_steps),
                           std::to_string(s.rhs_evaluations)});
    std::string file;
    if (c.save_trajectories && o.status != "error" && !o.trajectory.samples.empty()) {
      file = trajectory_path(c, g, m);
      write_trajectory_csv(o.trajectory, c.out_dir + "/" + file);
    }
    row.push_back(file);
    rows.push_back(std::move(row));
  }
  return rows;
}

std::vector<std::string> Worker::bisect(const RunGroup& g, int m) {
  const RunContext& c = context_;
  const Experiment& e = *c.experiment;
  const Bisection& b = *e.bisection;
  std::vector<std::string> row = identity_cells(c, g, m);
  row.erase(row.begin());
  row.push_back(b.param);
  std::string largest, smallest, outcome, failure;
  int iterations = 0;
  try {
    const RunSetup base = c.plan->setup(g);
    std::unique_ptr<Plant> scratch;
    Plant& p = plant(e.models[m], base.robot, scratch);
    // (value) => recovered?, with the reason of a failure
    auto attempt = [&](double value, std::string& why) {
      RunSetup s = base;
      Payload unused;
      apply_parameter(b.param, value, s.robot, unused, s.scenario, s.controller,
                      e.source, "bisection.param");
      ++iterations;
      const RunOutcome o = simulate_one(c, p, s, c.designed[g.controller][m]);
      why = o.status == "ok" ? "ok but not settled within 0.01 rad" : o.status + ": " + o.reason;
      return recovered(o.status, o.metrics);
    };
    double lo = b.low, hi = b.high;
    std::string why;
    if (!attempt(lo, why)) {
      outcome = "fails_at_low";
      smallest = format_number(lo);
      failure = why;
    } else if (attempt(hi, why)) {
      outcome = "recovers_at_high";
      largest = format_number(hi);
    } else {
      failure = why;
      outcome = "max_iterations";
      while (iterations < b.max_iterations + 2) {
        if (hi - lo <= b.relative_tolerance * std::abs(hi)) {
          outcome = "converged";
          break;
        }
        const double mid = 0.5 * (lo + hi);
        std::string mid_why;
        if (attempt(mid, mid_why)) lo = mid;
        else hi = mid, failure = mid_why;
      }
      largest = format_number(lo);
      smallest = format_number(hi);
    }
  } catch (const Interrupted&) {
    throw;
  } catch (const std::exception& error) {
    outcome = "error";
    failure = error.what();
  }
  row.insert(row.end(), {largest, smallest, std::to_string(iterations), outcome, one_line(failure)});
  return row;
}

}  // namespace twip
