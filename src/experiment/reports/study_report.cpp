// The study report: outcomes, model mismatch, recovery maps, bisections, with the numbers.
#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include "report.hpp"
#include "design_point_report.hpp"
#include "margins_report.hpp"
#include "twip/experiment/run_plan.hpp"

namespace twip::report {
namespace {


/// The records grouped by a key (text values of some fields), in one pass: a section looks
/// each table cell's records up instead of scanning all records per cell (R runs: O(R log R),
/// not O(R^2) for a map with one cell per sweep point).
template <class Record>
class Groups {
 public:
  using Key = std::vector<std::string>;
  Groups(const std::vector<Record>& records, const std::function<Key(const Record&)>& key) {
    for (const Record& r : records) groups_[key(r)].push_back(&r);
  }
  /// Records (in table order) whose key is `values`; empty when none has it.
  const std::vector<const Record*>& operator()(const Key& values) const {
    static const std::vector<const Record*> none;
    const auto it = groups_.find(values);
    return it == groups_.end() ? none : it->second;
  }

 private:
  std::map<Key, std::vector<const Record*>> groups_;
};

/// A sweep value as runs.csv spells it ("" for an axis the table does not have).
std::string sweep_text(const RunRecord& r, size_t axis) {
  return axis < r.sweep_values.size() ? format_number(r.sweep_values[axis]) : std::string();
}

/// The header cells of the sweep axes ("| payload.mass (kg) ") and their separators.
std::pair<std::string, std::string> sweep_header(const RecordLayout& layout) {
  std::string head, rule;
  for (const std::string& param : layout.sweep_params) {
    head += "| " + parameter_label(param) + " ";
    rule += "|---";
  }
  return {head, rule};
}

/// The sweep values of a record as table cells, matching sweep_header.
std::string sweep_cells(const std::vector<double>& values) {
  std::string cells;
  for (double v : values) cells += "| " + format_number(v) + " ";
  return cells;
}

std::string scenario_metrics_section(const Inputs& in, const std::vector<std::string>& scenarios) {
  std::ostringstream o;
  o << "## Metrics per scenario\n\n";
  if (!in.layout.sweep_params.empty()) o << "One row per run: every sweep point.\n\n";
  const Groups<RunRecord> by_scenario(in.runs, [](const RunRecord& r) {
    return Groups<RunRecord>::Key{r.scenario};
  });
  const auto [sweep_head, sweep_rule] = sweep_header(in.layout);
  for (const auto& s : scenarios) {
    o << "### " << s << "\n\n" << sweep_head << "| controller | design | model | status | max abs pitch (rad) | "
         "overshoot (rad) | settle ±0.01 rad (s) | final s error (m) | final heading error "
         "(rad) | rms heading-rate error (rad/s) | mean pitch last 1 s (rad) | mean v last 1 s "
         "(m/s) | peak abs V | rms V |\n" << sweep_rule << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const RunRecord* r : by_scenario({s})) {
      const RunMetrics m = shown_metrics(*r);
      o << sweep_cells(r->sweep_values) << "| " << r->controller << " | " << r->design_model << " | " << r->model << " | "
        << to_string(r->status) << " | " << num(m.max_abs_pitch_rad) << " | "
        << num(m.pitch_overshoot_rad) << " | " << opt(m.pitch_settling_001rad_s) << " | "
        << num(m.final_s_error_m) << " | " << num(m.final_heading_error_rad) << " | "
        << num(m.rms_heading_rate_error_radps) << " | " << num(m.mean_pitch_last_s_rad) << " | "
        << num(m.mean_v_last_s_mps) << " | " << num(m.peak_abs_voltage_V, 4) << " | "
        << num(m.rms_voltage_V) << " |\n";
    }
    o << "\n";
  }
  return o.str();
}

/// The worst differences against full of one (scenario, controller, model) over the sweep
/// points, in the table's column order: RMS pitch, max pitch, RMS s, max s, max heading, max
/// heading_rate; `both` counts the points where the run and its full partner finished ok.
struct MismatchRow {
  std::array<double, 6> worst{};
  bool any = false;
  long both = 0, points = 0;
};

MismatchRow mismatch_row(const std::vector<const RunRecord*>& runs, const std::map<long, bool>& full_ok) {
  MismatchRow row;
  for (const RunRecord* r : runs) {
    ++row.points;
    const auto partner = full_ok.find(r->group);
    row.both += r->status == RecordStatus::ok && partner != full_ok.end() && partner->second;
    if (!r->rms_diff_vs_full || !r->max_diff_vs_full) continue;
    const auto& rms = *r->rms_diff_vs_full;
    const auto& max = *r->max_diff_vs_full;
    const double v[6] = {rms[kPitch], max[kPitch], rms[kS], max[kS], max[kHeading], max[kHeadingRate]};
    for (int i = 0; i < 6; ++i) row.worst[i] = std::max(row.worst[i], v[i]);
    row.any = true;
  }
  return row;
}

std::string mismatch_section(const Inputs& in, const std::vector<std::string>& scenarios,
                             const std::vector<std::string>& controllers) {
  if (!in.layout.diffs_vs_full) return "";
  std::ostringstream o;
  o << "## Mismatch against `full`\n\nRMS and max |difference| of each state against the "
       "`full` run of the same controller, scenario and sweep point, over the samples both "
       "have; the worst over the sweep points. Units: pitch rad, s m, heading rad, "
       "heading_rate rad/s. *Both ok* counts the points where the run and its `full` partner "
       "finished ok; elsewhere the difference also measures a failure, not only the model."
       "\n\n| scenario | controller | model | both ok | RMS pitch | max pitch | RMS s | "
       "max s | max heading | max heading_rate |\n|---|---|---|---|---|---|---|---|---|---|\n";
  std::map<long, bool> full_ok;  // by group
  for (const RunRecord& r : in.runs)
    if (r.model == "full") full_ok[r.group] = r.status == RecordStatus::ok;
  double worst = -1;
  std::string where;
  const Groups<RunRecord> by_run(in.runs, [](const RunRecord& r) {
    return Groups<RunRecord>::Key{r.scenario, r.controller, r.model};
  });
  for (const auto& s : scenarios)
    for (const auto& c : controllers)
      for (const auto& m : in.record.models) {
        if (m == "full") continue;
        const MismatchRow row = mismatch_row(by_run({s, c, m}), full_ok);
        if (!row.any) continue;
        o << "| " << s << " | " << c << " | " << m << " | " << row.both << "/" << row.points;
        for (double x : row.worst) o << " | " << num(x);
        o << " |\n";
        if (row.both == row.points && row.worst[1] > worst) worst = row.worst[1], where = m + " / " + c + " / " + s;
      }
  if (worst >= 0)
    o << "\nLargest tilt mismatch where every run finished ok: " << num(worst) << " rad (" << where << ").\n";
  return o.str() + "\n";
}

/// The values of the first two sweep axes in order of first appearance (the grid order); the
/// second is {""} without a second axis.
std::pair<std::vector<std::string>, std::vector<std::string>> axis_values(const std::vector<RunRecord>& runs,
                                                                          bool two_axes) {
  std::vector<std::string> v0, v1{""};
  std::set<std::string> seen0, seen1;  // only speed the search up
  for (const RunRecord& r : runs) {
    if (seen0.insert(sweep_text(r, 0)).second) v0.push_back(sweep_text(r, 0));
    if (two_axes && seen1.insert(sweep_text(r, 1)).second) {
      if (v1.size() == 1 && v1[0].empty()) v1.clear();
      v1.push_back(sweep_text(r, 1));
    }
  }
  return {v0, v1};
}

/// `ok overshoot / settling` for one recovered run, else its status; the fraction recovered
/// for a cell of several runs (more than two axes).
std::string map_cell(const std::vector<const RunRecord*>& runs) {
  if (runs.size() == 1) {
    const RunRecord& r = *runs[0];
    const RunMetrics m = shown_metrics(r);
    return r.recovered ? "ok " + num(m.pitch_overshoot_rad, 2) + " / " + opt(m.pitch_settling_001rad_s, 2)
                       : std::string(to_string(r.status));
  }
  long ok = 0;
  for (const RunRecord* r : runs) ok += r->recovered;
  return std::to_string(ok) + "/" + std::to_string(runs.size());
}

/// Grid of a controller x model over the first two axes (others aggregated), per scenario.
std::string recovery_maps_section(const Inputs& in, const std::vector<std::string>& scenarios,
                                  const std::vector<std::string>& controllers,
                                  const std::vector<std::string>& models) {
  const std::vector<std::string>& sweeps = in.record.sweep_params;
  if (sweeps.empty()) return "";
  if (in.record.random_sampling)
    return "## Random sampling\n\nEach sweep axis drawn uniformly in its span; outcomes above, "
           "scatter plots in the figures.\n\n";
  const std::string a0 = sweeps[0];
  const std::string a1 = sweeps.size() > 1 ? sweeps[1] : "";
  const auto [v0, v1] = axis_values(in.runs, !a1.empty());
  const Groups<RunRecord> by_cell(in.runs, [](const RunRecord& r) {
    return Groups<RunRecord>::Key{r.scenario, r.controller, r.model, sweep_text(r, 0), sweep_text(r, 1)};
  });
  std::ostringstream o;
  o << "## Recovery maps\n\nRows: `" << a0 << "`" << (a1.empty() ? "" : "; columns: `" + a1 + "`")
    << ". A cell is `ok overshoot rad / settling s` when the run recovered, else its status"
    << (sweeps.size() > 2 ? "; with more than two axes, the fraction recovered over the others"
                          : "")
    << ".\n\n";
  for (const auto& s : scenarios)
    for (const auto& c : controllers)
      for (const auto& m : models) {
        o << "### " << c << " on " << m << (scenarios.size() > 1 ? ", " + s : "") << "\n\n| "
          << a0 << " |";
        for (const auto& x : v1) o << " " << (a1.empty() ? "outcome" : x) << " |";
        o << "\n|---|";
        for (size_t i = 0; i < v1.size(); ++i) o << "---|";
        o << "\n";
        for (const auto& x0 : v0) {
          o << "| " << x0 << " |";
          for (const auto& x1 : v1) o << " " << map_cell(by_cell({s, c, m, x0, x1})) << " |";
          o << "\n";
        }
        o << "\n";
      }
  return o.str();
}

/// "87 %": r's limit as a share of the reference controller's in the same scenario, model and
/// sweep point; "–" when either is not bracketed or the reference limit is 0.
std::string share_of_reference(const BisectionRecord& r, const Groups<BisectionRecord>& by_cell,
                               const std::string& reference) {
  const auto& ref = by_cell({r.scenario, reference, r.model, sweep_cells(r.sweep_values)});
  if (ref.empty() || !ref.front()->largest_recovered || !r.largest_recovered ||
      *ref.front()->largest_recovered == 0.0)
    return "–";
  return num(100.0 * *r.largest_recovered / *ref.front()->largest_recovered, 3) + " %";
}

/// One section per search: its records (the scenarios it bisects) and, with several
/// controllers, each limit as a share of the first controller's (the file's reference).
std::string bisection_section(const Inputs& in) {
  if (!in.bisection) return "";
  const auto controllers = in.record.controller_names();
  const bool compare = controllers.size() > 1;
  const Groups<BisectionRecord> by_cell(*in.bisection, [](const BisectionRecord& r) {
    return Groups<BisectionRecord>::Key{r.scenario, r.controller, r.model, sweep_cells(r.sweep_values)};
  });
  const auto [sweep_head, sweep_rule] = sweep_header(in.layout);
  std::ostringstream o;
  for (const BisectionEntry& b : in.record.bisections) {
    const std::string& param = b.param;
    const std::string unit = parameter_unit(param);
    o << "## Largest recoverable `" << param << "`\n\nBisection in [" << num(b.low)
      << ", " << num(b.high) << "] to a relative bracket of " << num(b.tolerance)
      << " (recovered = ok and settled within 0.01 rad). `recovers_at_high` means the true "
         "limit is above the searched range.";
    if (compare)
      o << " *Of " << controllers.front() << "'s* is the limit as a share of the first "
        << "controller's (" << controllers.front() << ") in the same scenario, model and sweep point.";
    o << "\n\n| scenario | controller | model " << sweep_head << "| largest recovered"
      << (unit.empty() ? "" : " (" + unit + ")") << (compare ? " | of " + controllers.front() + "'s" : "")
      << " | smallest failed | outcome | runs | failure at the smallest failed |\n|---|---|---"
      << sweep_rule << (compare ? "|---" : "") << "|---|---|---|---|---|\n";
    for (const BisectionRecord& r : *in.bisection) {
      if (!b.bisects(r.scenario)) continue;
      std::string why = r.failure_at_smallest_failed;
      if (why.size() > 90) why = why.substr(0, 87) + "...";
      o << "| " << r.scenario << " | " << r.controller << " | " << r.model << " "
        << sweep_cells(r.sweep_values) << "| " << (r.largest_recovered ? num(*r.largest_recovered, 4) : "–")
        << (compare ? " | " + share_of_reference(r, by_cell, controllers.front()) : "") << " | "
        << (r.smallest_failed ? num(*r.smallest_failed, 4) : "–") << " | " << to_string(r.outcome)
        << " | " << r.iterations << " | " << why << " |\n";
    }
    o << "\n";
  }
  return o.str();
}

/// "yes", "**no**" or "**no** (sampled)" from a design of linearizations.json; "–" when the
/// rate is not a number (JSON writes a non-finite one as null).
std::string stability_verdict(const DesignEntry& design) {
  if (!design.closed_loop_max_real_1ps) return "–";
  if (*design.closed_loop_max_real_1ps < 0) return "yes";
  return design.control_dt_s > 0 ? "**no** (sampled)" : "**no**";
}

std::string pairing_section(const Inputs& in) {
  std::ostringstream o;
  o << "## Closed-loop poles of each pairing (nominal robot)\n\nEach controller's gain, "
       "designed on its design model, closed around each run model's linearization: the "
       "slowest pole (largest real part) and the fastest of the continuous loop. *Linearly "
       "stable* is the outcome table's verdict: for a sampled controller the exact "
       "zero-order-hold loop at its control_dt, which the continuous poles can hide.\n\n"
       "| controller | design model | run model | largest real part (1/s) | smallest real part "
       "(1/s) | linearly stable |\n|---|---|---|---|---|---|\n";
  for (const DesignEntry& d : in.linearization_record.designs) {
    double hi = -std::numeric_limits<double>::infinity(), lo = std::numeric_limits<double>::infinity();
    for (const auto& p : d.closed_loop_poles) hi = std::max(hi, p[0]), lo = std::min(lo, p[0]);
    o << "| " << d.controller << " | " << d.design_model << " | " << d.model << " | "
      << num(hi, 4) << " | " << num(lo, 4) << " | " << stability_verdict(d) << " |\n";
  }
  return o.str() + "\n";
}

/// Per (controller, model): the bisections and how each ended (the study's own result).
std::string bisection_outcomes(const std::vector<BisectionRecord>& records,
                               const std::vector<std::string>& controllers,
                               const std::vector<std::string>& models) {
  std::ostringstream o;
  o << "The bisection searches (one per scenario and sweep point): *limit found* = converged "
       "bracket, *above range* = recovered at `high`, *fails at low* = not even `low` recovered, "
       "*not converged* = iterations ran out, *error* = could not be set up.\n\n| controller | model | "
       "searches | limit found | above range | fails at low | not converged | error |\n"
       "|---|---|---|---|---|---|---|---|\n";
  for (const auto& c : controllers)
    for (const auto& m : models) {
      std::map<BisectionOutcome, long> count;
      long searches = 0;
      for (const BisectionRecord& r : records)
        if (r.controller == c && r.model == m) ++count[r.outcome], ++searches;
      o << "| " << c << " | " << m << " | " << searches << " | " << count[BisectionOutcome::converged]
        << " | " << count[BisectionOutcome::recovers_at_high] << " | "
        << count[BisectionOutcome::fails_at_low] << " | " << count[BisectionOutcome::max_iterations]
        << " | " << count[BisectionOutcome::error] << " |\n";
    }
  return o.str() + "\n";
}

/// The outcome table's header (outcome_section).
constexpr const char* kOutcomeHeader =
    "| controller | model | runs | recovered | recovered over supply | ok | fell | diverged | "
    "saturated | lifted | slipped | invalid recoveries | error | linearly stable |\n"
    "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";

/// Lifted or slipped, yet settled within 0.01 rad: a recovery the rolling contact cannot give.
bool recovered_with_invalid_contact(const RunRecord& r) {
  return (r.status == RecordStatus::lifted || r.status == RecordStatus::slipped) && r.metrics &&
         r.metrics->pitch_settling_001rad_s.has_value();
}

}  // namespace

std::string outcome_section(const Inputs& in, const std::vector<std::string>& controllers,
                            const std::vector<std::string>& models) {
  std::ostringstream o;
  o << "## Outcomes\n\nStatus: ok (ran to the end), fell (|pitch| passed stop_pitch), diverged "
       "(integration failed or the state left the physical range; the reason says which), "
       "saturated (the command stayed at the supply limit for max_saturated s), lifted (ran "
       "to the end, but a wheel's normal force reached <= 0: it would have left the ground), "
       "slipped (ran to the end, but the friction demand exceeded the robot's wheel_friction), "
       "error (the run could not be set up). *Invalid recoveries* are lifted or slipped runs "
       "that settled within 0.01 rad: recoveries that relied on a wheel pulling the ground or "
       "on more friction than given (runs.csv min_normal_force_N, max_friction_required). A run *recovered* when it finished ok with |pitch| inside 0.01 rad for "
       "good by its end; *recovered over supply* counts the recoveries that needed more than "
       "the supply (the robot's motor_supply_voltage, else a default " << num(kDefaultSupply_V)
    << " V; section Supply voltage): runs.csv counts them as recovered. *Linearly stable* counts runs whose linear closed loop, on the run "
       "model linearized for the run's robot, decays: every real part of eig(A - B K) < 0 for "
       "continuous control, every |eig(Phi - Gamma K)| < 1 of the exact zero-order-hold "
       "discretization for a sampled controller (column closed_loop_max_real_1ps: the slowest "
       "rate, log|eig| / T when sampled). Saturation, noise and delay are not in it.\n\n";
  if (!in.bisection)
    o << kOutcomeHeader;
  const Groups<RunRecord> by_pairing(in.runs, [](const RunRecord& r) {
    return Groups<RunRecord>::Key{r.controller, r.model};
  });
  if (in.bisection) {
    std::string params;
    for (const BisectionEntry& b : in.record.bisections)
      params += (params.empty() ? "`" : ", `") + b.param + "`";
    o << bisection_outcomes(*in.bisection, controllers, models) << "Runs at the nominal value of "
      << params << " (the searches' own runs are in the table above):\n\n" << kOutcomeHeader;
  }
  for (const auto& c : controllers)
    for (const auto& m : models) {
      const auto& runs = by_pairing({c, m});
      std::map<RecordStatus, long> count;
      long stable = 0, recovered = 0, invalid_recoveries = 0, over = 0;
      for (const RunRecord* r : runs) {
        ++count[r->status];
        recovered += r->recovered;
        over += r->recovered && over_supply(*r);
        invalid_recoveries += recovered_with_invalid_contact(*r);
        const auto& re = r->closed_loop_max_real_1ps;
        stable += re && *re < 0;
      }
      o << "| " << c << " | " << m << " | " << runs.size() << " | " << recovered << " | "
        << over << " | " << count[RecordStatus::ok] << " | " << count[RecordStatus::fell] << " | "
        << count[RecordStatus::diverged] << " | " << count[RecordStatus::saturated] << " | "
        << count[RecordStatus::lifted] << " | " << count[RecordStatus::slipped] << " | "
        << invalid_recoveries << " | " << count[RecordStatus::error] << " | " << stable << " |\n";
    }
  return o.str() + "\n";
}

std::string failures_section(const Inputs& in) {
  std::ostringstream o;
  long shown = 0, total = 0;
  for (const RunRecord& r : in.runs) {
    if (r.status == RecordStatus::ok) continue;
    ++total;
    if (shown++ < 25)
      o << "- run " << r.run << " (" << r.model << " / " << r.controller << " / " << r.scenario
        << ", " << (in.layout.sweep_params.empty() ? "point " + std::to_string(r.point)
                                                    : sweep_label(in.layout, r.sweep_values))
        << "): " << to_string(r.status) << " — " << r.reason << "\n";
  }
  if (total == 0) return "";
  return "## Runs that did not finish ok (" + std::to_string(total) + ", first 25 listed)\n\n" +
         o.str() + "\n";
}

std::string study_report_markdown(const Inputs& in) {
  const ExperimentRecord& e = in.record;
  const auto scenarios = e.scenario_names();
  const auto controllers = e.controller_names();
  const auto& models = e.models;
  std::ostringstream o;
  o << "# " << e.name << "\n\n";
  if (!e.description.empty()) o << e.description << "\n\n";
  o << "Experiment file: `" << e.source << "`; " << in.runs.size() << " runs (" << e.points
    << " sweep points x " << scenarios.size() << " scenarios x " << controllers.size()
    << " controllers x " << models.size() << " models), seed " << e.seed
    << ". Every run is reproducible with `twip run FILE --run INDEX` (the `run` column).\n\n";
  if (!e.notes.empty()) o << "## Study notes\n\n" << e.notes << "\n\n";
  o << outcome_section(in, controllers, models) << contact_section(in, controllers, models)
    << bisection_section(in) << mismatch_section(in, scenarios, controllers)
    << design_point_section(in) << pairing_section(in)
    << recovery_maps_section(in, scenarios, controllers, models) << roa_section(in)
    << robustness_section(in)
    << scenario_metrics_section(in, scenarios) << margins_section(in) << failures_section(in)
    << supply_section(in)
    << figures_section(in)
    << gains_section(in) << linearizations_section(in);
  return o.str();
}

}  // namespace twip::report
