#include "run_worker.hpp"

#include <algorithm>
#include <cmath>
#include <functional>

#include "twip/design/control_design.hpp"
#include "twip/errors.hpp"
#include "twip/experiment/bisect.hpp"
#include "twip/io/results.hpp"
#include "twip/sim/metrics.hpp"

namespace twip {
namespace {

bool same_robot(const RobotParams& a, const RobotParams& b) {
  for (const ParamField& f : robot_param_fields())
    if (a.*f.member != b.*f.member) return false;
  return true;
}

/// The identity and sweep values of (group, model), shared by run and bisection records.
template <class Record>
Record identity_of(const RunContext& c, const RunGroup& g, int model) {
  const Experiment& e = *c.experiment;
  Record r;
  r.group = g.index;
  r.point = g.point;
  r.seed = g.seed;
  r.model = e.models[model];
  r.controller = e.controllers[g.controller].label;
  r.design_model = c.designed[g.controller][model].design_model;
  r.scenario = e.scenarios[g.scenario].name;
  r.sweep_values = c.plan->point_values(g.point);
  return r;
}

/// A single-line reason (CSV cells may hold newlines, but reports read better without).
std::string one_line(std::string s) {
  for (char& ch : s)
    if (ch == '\n' || ch == '\r') ch = ' ';
  return s;
}

RunOutcome error_outcome(const std::string& reason) {
  RunOutcome out;
  out.status = RecordStatus::error;
  out.reason = one_line(reason);
  return out;
}

}  // namespace

bool recovered(RecordStatus status, const RunMetrics& m) {
  return status == RecordStatus::ok && m.pitch_settling_001rad_s.has_value();
}

RecordLayout record_layout(const RunContext& c) {
  RecordLayout layout;
  for (const SweepAxis& a : c.experiment->sweeps) layout.sweep_params.push_back(a.param);
  layout.diffs_vs_full = c.compare_with_full;
  return layout;
}

std::string trajectory_path(const RunContext& c, const RunGroup& g, int model) {
  const Experiment& e = *c.experiment;
  std::string name = "trajectories/";
  if (e.scenarios.size() > 1) name += e.scenarios[g.scenario].name + "_";
  name += e.models[model] + "_" + e.controllers[g.controller].label;
  if (c.plan->point_count() > 1) name += "_p" + std::to_string(g.point);
  return name + ".csv";
}

std::optional<std::pair<std::array<double, 6>, std::array<double, 6>>> diffs_against(
    const Trajectory& a, const Trajectory& b) {
  const size_t count = std::min(a.samples.size(), b.samples.size());
  if (count == 0) return std::nullopt;
  State sum_sq = State::Zero(), peak = State::Zero();
  for (size_t k = 0; k < count; ++k) {
    const State d = (a.samples[k].y - b.samples[k].y).cwiseAbs();
    sum_sq += d.cwiseProduct(d);
    peak = peak.cwiseMax(d);
  }
  std::pair<std::array<double, 6>, std::array<double, 6>> rms_max;
  for (int i = 0; i < 6; ++i) {
    rms_max.first[i] = std::sqrt(sum_sq[i] / count);
    rms_max.second[i] = peak[i];
  }
  return rms_max;
}

RunRecord run_record(const RunContext& c, const RunGroup& g, int m, const RunOutcome& o,
                     const RunOutcome* full) {
  RunRecord r = identity_of<RunRecord>(c, g, m);
  r.run = c.plan->run_index(g, m);
  r.status = o.status;
  r.reason = o.reason;
  r.recovered = recovered(o.status, o.metrics);
  if (o.status != RecordStatus::error) {
    r.closed_loop_max_real_1ps = o.closed_loop_max_real;
    r.metrics = o.metrics;
  }
  if (full)
    if (const auto d = diffs_against(o.trajectory, full->trajectory)) {
      r.rms_diff_vs_full = d->first;
      r.max_diff_vs_full = d->second;
    }
  const IntegratorStats& s = o.trajectory.stats;
  r.steps = s.steps;
  r.failed_steps = s.failed_steps;
  r.rhs_evaluations = s.rhs_evaluations;
  if (c.save_trajectories && o.status != RecordStatus::error && !o.trajectory.samples.empty()) {
    r.trajectory = trajectory_path(c, g, m);
    write_trajectory_csv(o.trajectory, c.out_dir + "/" + r.trajectory);
    write_trajectory_sidecar(o.description, o.trajectory, c.out_dir + "/" + r.trajectory);
  }
  return r;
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

/// The run's design point, resolved against its scenario and reference; none without one.
std::optional<OperatingPoint> run_design_point(const RunSetup& setup) {
  if (!setup.controller.design_point) return std::nullopt;
  return resolve_design_point(setup.controller, setup.scenario.ground_slope_rad, "run controller");
}

/// The nominal design (of the run's scenario, with a design point), or, when the point
/// changed what the controller is made of (Q, R, poles, eta: same_design_options), the
/// controller re-designed on the same design model; when it moved the design point, or with
/// `redesign: per_point` changed the robot, re-trimmed and re-linearized there first.
DesignedController designed_for(const RunContext& c, const RunGroup& g, int model,
                                const RunSetup& setup) {
  const Experiment& e = *c.experiment;
  // designed_in_scenario may be shorter (a context built without design points).
  const bool per_scenario = g.controller < static_cast<int>(c.designed_in_scenario.size()) &&
                            !c.designed_in_scenario[g.controller].empty();
  DesignedController d = per_scenario ? c.designed_in_scenario[g.controller][g.scenario][model]
                                      : c.designed[g.controller][model];
  const std::optional<OperatingPoint> point = run_design_point(setup);
  const bool moved = point && !same_operating_point(*point, d.point);
  const bool own_robot = setup.controller.redesign_per_point && !same_robot(setup.robot, e.robot);
  if (!moved && !own_robot &&
      same_design_options(e.controllers[g.controller], setup.controller))
    return d;
  // Re-linearizing costs well under a millisecond beside the design; one path designs.
  const std::lock_guard<std::mutex> lock(*c.design_lock);
  return design_controller(setup.controller, e.models[model], own_robot ? setup.robot : e.robot,
                           e.model_options, setup.scenario.ground_slope_rad, std::nullopt,
                           DesignSite{"run controller", "design_point"});
}

/// (setup, plant, designed controller) => outcome (status, trajectory, metrics); exceptions
/// become status error. The linear closed-loop rate is run_group's: bisection attempts do not
/// need it.
RunOutcome simulate_one(const RunContext& c, Plant& plant, const RunSetup& setup,
                        const DesignedController& designed) {
  RunOutcome out;
  try {
    ControllerSpec spec;
    // Building runs control design for some kinds (lqg's Kalman filter, lqi's augmented LQR):
    // SLICOT one call at a time, under the same lock as design_gain.
    std::unique_lock<std::mutex> building(*c.design_lock);
    const auto controller = build_run_controller(setup.controller, designed, spec, "run controller");
    building.unlock();
    MeasuredRun run = run_measured(plant, *controller, setup.scenario, spec.options.reference,
                                   setup.robot.motor_supply_voltage, "run scenario", c.stop);
    out.trajectory = std::move(run.trajectory);
    out.metrics = run.metrics;
    out.status = record_status(out.trajectory.status);
    out.reason = one_line(out.trajectory.reason);
  } catch (const Interrupted&) {
    throw;
  } catch (const std::exception& error) {
    out = error_outcome(error.what());
  }
  return out;
}

/// Bisection on [low, high] for the largest recovered value; `attempt(value, why)` runs one
/// simulation (counting it in record.iterations) and says whether it recovered, else why not.
/// The bracket is recorded only once the search ends (an exception leaves it empty).
void bisection_search(const Bisection& b, const std::function<bool(double, std::string&)>& attempt,
                      BisectionRecord& record) {
  double lo = b.low, hi = b.high;
  std::string why;
  if (!attempt(lo, why)) {
    record.outcome = BisectionOutcome::fails_at_low;
    record.smallest_failed = lo;
    record.failure_at_smallest_failed = why;
    return;
  }
  if (attempt(hi, why)) {
    record.outcome = BisectionOutcome::recovers_at_high;
    record.largest_recovered = hi;
    return;
  }
  record.failure_at_smallest_failed = why;
  const BisectionBracket bracket =
      bisect_bracket(lo, hi, b.relative_tolerance, b.max_iterations, [&](double mid) {
        std::string mid_why;
        const bool ok = attempt(mid, mid_why);
        if (!ok) record.failure_at_smallest_failed = mid_why;
        return ok;
      });
  record.outcome = bracket.converged ? BisectionOutcome::converged : BisectionOutcome::max_iterations;
  record.largest_recovered = bracket.largest_ok;
  record.smallest_failed = bracket.smallest_failed;
}

}  // namespace

RunOutcome Worker::simulate_model(const RunGroup& g, const RunSetup& setup, bool nominal, int m) {
  const RunContext& c = context_;
  const Experiment& e = *c.experiment;
  try {
    std::unique_ptr<Plant> scratch;
    Plant& p = plant(e.models[m], setup.robot, scratch);
    const DesignedController designed = designed_for(c, g, m, setup);
    // Before the simulation: the run model linearized for the run's robot (with a design
    // point: at the run model's own trim there, so the rate is that of the designed loop).
    const LinearModel run_lin =
        designed.trim ? linearized_design(e.models[m], setup.robot, e.model_options, designed.point,
                                          "run model", "design_point").design
        : nominal     ? c.nominal_linearizations.at(e.models[m])
                      : p.linearize();
    const double rate = closed_loop_rate(run_lin.A, run_lin.B, designed.K,
                                         setup.controller.options.sample_period_s);
    RunOutcome out = simulate_one(c, p, setup, designed);
    out.closed_loop_max_real = rate;
    if (c.save_trajectories) {
      NamedScenario scenario = e.scenarios[g.scenario];
      scenario.scenario = setup.scenario;  // with the point's scenario values
      out.description = describe_trajectory(e.models[m], setup.robot, setup.controller, designed.K, scenario);
    }
    return out;
  } catch (const Interrupted&) {
    throw;
  } catch (const std::exception& error) {
    return error_outcome(error.what());
  }
}

std::vector<RunOutcome> Worker::simulate_group(const RunGroup& g) {
  const int n = context_.plan->models();
  RunSetup setup;
  try {
    setup = context_.plan->setup(g);
  } catch (const std::exception& error) {
    return std::vector<RunOutcome>(n, error_outcome(error.what()));
  }
  const bool nominal = same_robot(setup.robot, context_.experiment->robot);
  std::vector<RunOutcome> outcomes;
  for (int m = 0; m < n; ++m) outcomes.push_back(simulate_model(g, setup, nominal, m));
  return outcomes;
}

std::vector<RunRecord> Worker::run_group(const RunGroup& g) {
  const std::vector<RunOutcome> outcomes = simulate_group(g);
  const std::vector<std::string>& models = context_.experiment->models;
  const long full = std::find(models.begin(), models.end(), "full") - models.begin();
  std::vector<RunRecord> records;
  for (int m = 0; m < static_cast<int>(outcomes.size()); ++m) {
    const bool compare = context_.compare_with_full && m != full;
    records.push_back(run_record(context_, g, m, outcomes[m], compare ? &outcomes[full] : nullptr));
  }
  return records;
}

BisectionRecord Worker::bisect(const RunGroup& g, int m) {
  const RunContext& c = context_;
  const Experiment& e = *c.experiment;
  const Bisection& b = *bisection_of(e, e.scenarios[g.scenario].name);  // bisection_phase's choice
  BisectionRecord record = identity_of<BisectionRecord>(c, g, m);
  record.param = b.param;
  try {
    const RunSetup base = c.plan->setup(g);
    std::unique_ptr<Plant> scratch;
    Plant& p = plant(e.models[m], base.robot, scratch);
    auto attempt = [&](double value, std::string& why) {
      RunSetup s = base;
      Payload unused;
      c.plan->bisection_parameter(b).apply(value, {s.robot, unused, s.scenario, s.controller});
      ++record.iterations;
      const RunOutcome o = simulate_one(c, p, s, designed_for(c, g, m, s));
      why = o.status == RecordStatus::ok ? "ok but not settled within 0.01 rad"
                                         : std::string(to_string(o.status)) + ": " + o.reason;
      return recovered(o.status, o.metrics);
    };
    bisection_search(b, attempt, record);
  } catch (const Interrupted&) {
    throw;
  } catch (const std::exception& error) {
    record.outcome = BisectionOutcome::error;
    record.failure_at_smallest_failed = error.what();
  }
  record.failure_at_smallest_failed = one_line(record.failure_at_smallest_failed);
  return record;
}

}  // namespace twip
