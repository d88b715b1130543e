// The study report: outcomes, model mismatch, recovery maps, bisections, with the numbers.
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include "report.hpp"

namespace twip::report {
namespace {

using nlohmann::json;

std::vector<std::string> names_of(const json& list, const char* key = nullptr) {
  std::vector<std::string> out;
  for (const auto& item : list) out.push_back(key ? item[key].get<std::string>() : item.get<std::string>());
  return out;
}

/// The rows of a table grouped by the values of some columns, in one pass: a section looks
/// each table cell's rows up instead of scanning the whole table per cell (R runs: O(R log R),
/// not O(R^2) for a map with one cell per sweep point).
class RowGroups {
 public:
  RowGroups(const Table& t, const std::vector<std::string>& columns) {
    std::vector<int> index;
    index.reserve(columns.size());
    for (const std::string& c : columns) index.push_back(t.column(c));
    for (size_t r = 0; r < t.rows.size(); ++r) {
      std::vector<std::string> key;
      key.reserve(index.size());
      for (const int i : index) key.push_back(i < 0 ? std::string() : t.rows[r][static_cast<size_t>(i)]);
      groups_[key].push_back(r);
    }
  }
  /// Rows (in table order) whose columns hold `values`; empty when none does.
  const std::vector<size_t>& operator()(const std::vector<std::string>& values) const {
    static const std::vector<size_t> none;
    const auto it = groups_.find(values);
    return it == groups_.end() ? none : it->second;
  }

 private:
  std::map<std::vector<std::string>, std::vector<size_t>> groups_;
};

std::string outcome_section(const Inputs& in, const std::vector<std::string>& controllers,
                            const std::vector<std::string>& models) {
  const Table& t = in.runs;
  std::ostringstream o;
  o << "## Outcomes\n\nStatus: ok (ran to the end), fell (|pitch| passed stop_pitch), diverged "
       "(integration failed or the state left the physical range; the reason says which), "
       "saturated (the command stayed at the supply limit for max_saturated s), error (the "
       "run could not be set up). A run *recovered* when it finished ok with |pitch| inside 0.01 rad for "
       "good by its end. *Linearly stable* counts runs whose linear closed loop, on the run "
       "model linearized for the run's robot, decays: every real part of eig(A - B K) < 0 for "
       "continuous control, every |eig(Phi - Gamma K)| < 1 of the exact zero-order-hold "
       "discretization for a sampled controller (column closed_loop_max_real_1ps: the slowest "
       "rate, log|eig| / T when sampled). Saturation, noise and delay are not in it.\n\n"
       "| controller | model | runs | recovered | ok | fell | diverged | saturated | error | "
       "linearly stable |\n|---|---|---|---|---|---|---|---|---|---|\n";
  const RowGroups by_pairing(t, {"controller", "model"});
  for (const auto& c : controllers)
    for (const auto& m : models) {
      const auto& rows = by_pairing({c, m});
      std::map<std::string, long> count;
      long stable = 0;
      for (size_t r : rows) {
        ++count[t.cell(r, "status")];
        count["recovered"] += t.cell(r, "recovered") == "1";
        const auto re = t.number(r, "closed_loop_max_real_1ps");
        stable += re && *re < 0;
      }
      o << "| " << c << " | " << m << " | " << rows.size() << " | " << count["recovered"] << " | "
        << count["ok"] << " | " << count["fell"] << " | " << count["diverged"] << " | "
        << count["saturated"] << " | " << count["error"] << " | " << stable << " |\n";
    }
  return o.str() + "\n";
}

std::string scenario_metrics_section(const Inputs& in, const std::vector<std::string>& scenarios) {
  const Table& t = in.runs;
  std::ostringstream o;
  o << "## Metrics per scenario (first sweep point)\n\n";
  const RowGroups by_scenario_point(t, {"scenario", "point"});
  for (const auto& s : scenarios) {
    o << "### " << s << "\n\n| controller | design | model | status | max abs pitch (rad) | "
         "overshoot (rad) | settle ±0.01 rad (s) | final s error (m) | final heading error "
         "(rad) | rms heading-rate error (rad/s) | mean pitch last 1 s (rad) | mean v last 1 s "
         "(m/s) | peak abs V | rms V |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (size_t r : by_scenario_point({s, "0"})) {
      const RunMetrics m = metrics_of(t, r);
      o << "| " << t.cell(r, "controller") << " | " << t.cell(r, "design_model") << " | "
        << t.cell(r, "model") << " | " << t.cell(r, "status") << " | " << num(m.max_abs_pitch_rad)
        << " | " << num(m.pitch_overshoot_rad) << " | " << opt(m.pitch_settling_001rad_s) << " | "
        << num(m.final_s_error_m) << " | " << num(m.final_heading_error_rad) << " | "
        << num(m.rms_heading_rate_error_radps) << " | " << num(m.mean_pitch_last_s_rad) << " | "
        << num(m.mean_v_last_s_mps) << " | " << num(m.peak_abs_voltage_V, 4) << " | "
        << num(m.rms_voltage_V) << " |\n";
    }
    o << "\n";
  }
  return o.str();
}

std::string mismatch_section(const Inputs& in, const std::vector<std::string>& scenarios,
                             const std::vector<std::string>& controllers) {
  const Table& t = in.runs;
  if (t.column("max_diff_vs_full_pitch") < 0) return "";
  std::ostringstream o;
  o << "## Mismatch against `full`\n\nRMS and max |difference| of each state against the "
       "`full` run of the same controller, scenario and sweep point, over the samples both "
       "have; the worst over the sweep points. Units: pitch rad, s m, heading rad, "
       "heading_rate rad/s. *Both ok* counts the points where the run and its `full` partner "
       "finished ok; elsewhere the difference also measures a failure, not only the model."
       "\n\n| scenario | controller | model | both ok | RMS pitch | max pitch | RMS s | "
       "max s | max heading | max heading_rate |\n|---|---|---|---|---|---|---|---|---|---|\n";
  std::map<std::string, bool> full_ok;  // by group
  for (size_t r = 0; r < t.rows.size(); ++r)
    if (t.cell(r, "model") == "full") full_ok[t.cell(r, "group")] = t.cell(r, "status") == "ok";
  struct Worst {
    double value = -1;
    std::string where;
  } worst;
  const RowGroups by_run(t, {"scenario", "controller", "model"});
  for (const auto& s : scenarios)
    for (const auto& c : controllers)
      for (const auto& m : names_of(in.experiment["models"])) {
        if (m == "full") continue;
        double v[6] = {0, 0, 0, 0, 0, 0};
        const char* cols[6] = {"rms_diff_vs_full_pitch", "max_diff_vs_full_pitch",
                               "rms_diff_vs_full_s", "max_diff_vs_full_s",
                               "max_diff_vs_full_heading", "max_diff_vs_full_heading_rate"};
        bool any = false;
        long both = 0, points = 0;
        for (size_t r : by_run({s, c, m})) {
          ++points;
          both += t.cell(r, "status") == "ok" && full_ok[t.cell(r, "group")];
          for (int i = 0; i < 6; ++i)
            if (const auto x = t.number(r, cols[i])) v[i] = std::max(v[i], *x), any = true;
        }
        if (!any) continue;
        o << "| " << s << " | " << c << " | " << m << " | " << both << "/" << points;
        for (double x : v) o << " | " << num(x);
        o << " |\n";
        if (both == points && v[1] > worst.value) {
          worst.value = v[1];
          worst.where = m;
          worst.where += " / ";
          worst.where += c;
          worst.where += " / ";
          worst.where += s;
        }
      }
  if (worst.value >= 0)
    o << "\nLargest tilt mismatch where every run finished ok: " << num(worst.value) << " rad (" << worst.where << ").\n";
  return o.str() + "\n";
}

/// Grid of a controller x model over the first two axes (others aggregated), per scenario.
std::string recovery_maps_section(const Inputs& in, const std::vector<std::string>& scenarios,
                                  const std::vector<std::string>& controllers,
                                  const std::vector<std::string>& models) {
  const json& sweeps = in.experiment["sweeps"];
  if (sweeps.empty()) return "";
  const Table& t = in.runs;
  std::ostringstream o;
  if (in.experiment["sampling"]["mode"] == "random") {
    o << "## Random sampling\n\nEach sweep axis drawn uniformly in its span; outcomes above, "
         "scatter plots in the figures.\n\n";
    return o.str();
  }
  const std::string a0 = sweeps[0]["param"];
  const std::string a1 = sweeps.size() > 1 ? sweeps[1]["param"].get<std::string>() : "";
  // Axis values in order of first appearance (the grid order); the sets only speed that up.
  std::vector<std::string> v0, v1{""};
  std::set<std::string> seen0, seen1;
  for (size_t r = 0; r < t.rows.size(); ++r) {
    if (seen0.insert(t.cell(r, a0)).second) v0.push_back(t.cell(r, a0));
    if (!a1.empty() && seen1.insert(t.cell(r, a1)).second) {
      if (v1.size() == 1 && v1[0].empty()) v1.clear();
      v1.push_back(t.cell(r, a1));
    }
  }
  const RowGroups by_cell(t, {"scenario", "controller", "model", a0, a1});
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
          for (const auto& x1 : v1) {
            const auto& rows = by_cell({s, c, m, x0, x1});
            if (rows.size() == 1) {
              const size_t r = rows[0];
              const RunMetrics mt = metrics_of(t, r);
              o << " " << (t.cell(r, "recovered") == "1"
                               ? "ok " + num(mt.pitch_overshoot_rad, 2) + " / " +
                                     opt(mt.pitch_settling_001rad_s, 2)
                               : t.cell(r, "status"))
                << " |";
            } else {
              long ok = 0;
              for (size_t r : rows) ok += t.cell(r, "recovered") == "1";
              o << " " << ok << "/" << rows.size() << " |";
            }
          }
          o << "\n";
        }
        o << "\n";
      }
  return o.str();
}

std::string bisection_section(const Inputs& in) {
  if (!in.bisection) return "";
  const Table& t = *in.bisection;
  const json& b = in.experiment["bisection"];
  std::ostringstream o;
  o << "## Largest recoverable `" << b["param"].get<std::string>() << "`\n\nBisection in ["
    << num(b["low"].get<double>()) << ", " << num(b["high"].get<double>())
    << "] to a relative bracket of " << num(b["tolerance"].get<double>())
    << " (recovered = ok and settled within 0.01 rad). `recovers_at_high` means the true "
       "limit is above the searched range.\n\n| scenario | controller | model | point | largest "
       "recovered | smallest failed | outcome | runs | failure at the smallest failed |\n"
       "|---|---|---|---|---|---|---|---|---|\n";
  for (size_t r = 0; r < t.rows.size(); ++r) {
    const auto lo = t.number(r, "largest_recovered"), hi = t.number(r, "smallest_failed");
    std::string why = t.cell(r, "failure_at_smallest_failed");
    if (why.size() > 90) why = why.substr(0, 87) + "...";
    o << "| " << t.cell(r, "scenario") << " | " << t.cell(r, "controller") << " | "
      << t.cell(r, "model") << " | " << t.cell(r, "point") << " | " << (lo ? num(*lo, 4) : "–")
      << " | " << (hi ? num(*hi, 4) : "–") << " | " << t.cell(r, "outcome") << " | "
      << t.cell(r, "iterations") << " | " << why << " |\n";
  }
  return o.str() + "\n";
}

/// "yes", "**no**" or "**no** (sampled)" from a design of linearizations.json; "–" when the
/// rate is not a number (JSON writes a non-finite one as null).
std::string stability_verdict(const json& design) {
  const json& rate = design["closed_loop_max_real_1ps"];
  if (!rate.is_number()) return "–";
  if (rate.get<double>() < 0) return "yes";
  return design["control_dt_s"].get<double>() > 0 ? "**no** (sampled)" : "**no**";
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
  for (const auto& d : in.linearizations["designs"]) {
    double hi = -std::numeric_limits<double>::infinity(), lo = std::numeric_limits<double>::infinity();
    for (const auto& p : d["closed_loop_poles"]) hi = std::max(hi, p[0].get<double>()), lo = std::min(lo, p[0].get<double>());
    o << "| " << d["controller"].get<std::string>() << " | " << d["design_model"].get<std::string>()
      << " | " << d["model"].get<std::string>() << " | " << num(hi, 4) << " | " << num(lo, 4)
      << " | "
      << stability_verdict(d) << " |\n";
  }
  return o.str() + "\n";
}

std::string failures_section(const Inputs& in) {
  const Table& t = in.runs;
  std::ostringstream o;
  long shown = 0, total = 0;
  for (size_t r = 0; r < t.rows.size(); ++r) {
    if (t.cell(r, "status") == "ok") continue;
    ++total;
    if (shown++ < 25)
      o << "- run " << t.cell(r, "run") << " (" << t.cell(r, "model") << " / "
        << t.cell(r, "controller") << " / " << t.cell(r, "scenario") << ", point "
        << t.cell(r, "point") << "): " << t.cell(r, "status") << " — " << t.cell(r, "reason") << "\n";
  }
  if (total == 0) return "";
  return "## Runs that did not finish ok (" + std::to_string(total) + ", first 25 listed)\n\n" +
         o.str() + "\n";
}

}  // namespace

std::string study_report_markdown(const Inputs& in) {
  const json& e = in.experiment;
  const auto scenarios = names_of(e["scenarios"], "name");
  const auto controllers = names_of(e["controllers"], "name");
  const auto models = names_of(e["models"]);
  std::ostringstream o;
  o << "# " << e["name"].get<std::string>() << "\n\n";
  if (!e["description"].get<std::string>().empty()) o << e["description"].get<std::string>() << "\n\n";
  o << "Experiment file: `" << e["source"].get<std::string>() << "`; " << in.runs.rows.size()
    << " runs (" << e["counts"]["points"] << " sweep points x " << scenarios.size()
    << " scenarios x " << controllers.size() << " controllers x " << models.size()
    << " models), seed " << e["seed"] << ". Every run is reproducible with `twip run FILE --run "
       "INDEX` (the `run` column).\n\n";
  if (!e["notes"].get<std::string>().empty())
    o << "## Study notes\n\n" << e["notes"].get<std::string>() << "\n\n";
  o << outcome_section(in, controllers, models) << bisection_section(in)
    << mismatch_section(in, scenarios, controllers) << pairing_section(in)
    << recovery_maps_section(in, scenarios, controllers, models)
    << scenario_metrics_section(in, scenarios) << failures_section(in) << figures_section(in)
    << gains_section(in) << linearizations_section(in);
  return o.str();
}

}  // namespace twip::report
