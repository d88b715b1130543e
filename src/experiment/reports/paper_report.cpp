// The paper-reproduction report: each claim of Nawawi et al. beside the measured figure.
#include <cmath>
#include <functional>
#include <sstream>
#include <tuple>

#include "report.hpp"
#include "twip/errors.hpp"
#include "twip/types.hpp"

namespace twip::report {
namespace {

/// One run of the table, as the claims read it.
struct Run {
  std::string model, controller, status, reason;
  RunMetrics metrics;
  std::string steps;
};

std::vector<Run> runs_of(const std::vector<RunRecord>& records) {
  std::vector<Run> runs;
  for (const RunRecord& r : records)
    runs.push_back({r.model, r.controller, to_string(r.status), r.reason, shown_metrics(r),
                    std::to_string(r.steps)});
  return runs;
}

const Run* find_run(const std::vector<Run>& runs, const std::string& model, const std::string& ctrl) {
  for (const auto& run : runs)
    if (run.model == model && run.controller == ctrl) return &run;
  return nullptr;
}

/// A verdict's reason: the run's own status first when it did not finish ok (a claim read
/// on a run that lifted a wheel or fell says so, whatever the rule gave), then the rule's.
/// The run's reason is a table cell (table_cell).
std::string verdict_reason(const Run& run, const std::string& rule) {
  if (run.status == "ok") return rule;
  const std::string reason = table_cell(run.reason);
  return "the run " + run.status + (reason.empty() ? "" : " (" + reason + ")") + "; " + rule;
}

struct Claim {
  std::string text;
  std::string controller;
  // (run) => (measured text, reproduced?, the rule and what it found)
  std::function<std::tuple<std::string, bool, std::string>(const Run&)> check;
};

std::vector<Claim> paper_claims() {
  std::vector<Claim> c;
  c.push_back({"tilt crosses zero within 5 s (pole placement)", "pp", [](const Run& r) {
                 const auto& t = r.metrics.pitch_first_zero_crossing_s;
                 const bool ok = t && *t <= 5.0;
                 return std::make_tuple(opt(t) + " s", ok,
                                        ok ? std::string("crossing at or before 5 s")
                                           : std::string("no crossing within 5 s"));
               }});
  c.push_back({"tilt crosses zero in about 2 s (PISMC)", "pismc", [](const Run& r) {
                 const auto& t = r.metrics.pitch_first_zero_crossing_s;
                 const bool ok = t && *t >= 1.0 && *t <= 3.0;
                 return std::make_tuple(opt(t) + " s", ok,
                                        std::string("rule: 'about 2 s' read as 1-3 s; ") +
                                            (t && *t < 1.0 ? "the paper's poles (to -150 1/s) "
                                                             "right the robot far faster"
                                                           : ""));
               }});
  c.push_back({"PISMC tilt overshoot under 0.12 rad", "pismc", [](const Run& r) {
                 const double v = r.metrics.pitch_overshoot_rad;
                 const bool ok = v < 0.12 && r.status == "ok";
                 return std::make_tuple(num(v) + " rad", ok, std::string("rule: overshoot < 0.12 rad"));
               }});
  c.push_back({"pole-placement tilt overshoot about 0.3 rad", "pp", [](const Run& r) {
                 const double v = r.metrics.pitch_overshoot_rad;
                 const bool ok = std::abs(v - 0.3) <= 0.05 && r.status == "ok";
                 return std::make_tuple(num(v) + " rad", ok, std::string("rule: 0.25-0.35 rad"));
               }});
  for (const char* ctrl : {"pp", "pismc"})
    c.push_back({std::string("position needs more than 8 s to return (") + ctrl + ")", ctrl,
                 [](const Run& r) {
                   const auto& t = r.metrics.s_settling_1cm_s;
                   const bool ok = r.status == "ok" && (!t || *t > 8.0);
                   return std::make_tuple("within 1 cm at " + opt(t) + " s, 1 mm at " +
                                              opt(r.metrics.s_settling_1mm_s) + " s",
                                          ok, std::string("rule: ok, and s not within 1 cm "
                                                          "before 8 s"));
                 }});
  for (const char* ctrl : {"pp", "pismc"})
    c.push_back({std::string("upright balancing succeeds (") + ctrl + ")", ctrl,
                 [](const Run& r) {
                   const bool ok = r.status == "ok" && r.metrics.pitch_settling_001rad_s;
                   return std::make_tuple(r.status + ", |pitch| <= 0.01 rad from " +
                                              opt(r.metrics.pitch_settling_001rad_s) + " s",
                                          ok, std::string("rule: ok and settled"));
                 }});
  return c;
}

std::string metrics_table(const std::vector<Run>& runs) {
  std::ostringstream o;
  o << "## Metrics\n\n| model | controller | status | tilt zero crossing (s) | tilt overshoot "
       "(rad) | settle ±0.01 rad (s) | settle 2% (s) | peak abs s (m) | s within 1 cm (s) | s "
       "within 1 mm (s) | peak abs V (V) | chattering (V) | steps |\n"
       "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& run : runs) {
    const RunMetrics& m = run.metrics;
    o << "| " << run.model << " | " << run.controller << " | " << run.status << " | "
      << opt(m.pitch_first_zero_crossing_s) << " | " << num(m.pitch_overshoot_rad) << " | "
      << opt(m.pitch_settling_001rad_s) << " | " << opt(m.pitch_settling_2pct_s) << " | "
      << num(m.peak_abs_s_m) << " | " << opt(m.s_settling_1cm_s) << " | "
      << opt(m.s_settling_1mm_s) << " | " << num(m.peak_abs_voltage_V, 4) << " | "
      << (m.chattering_amplitude_V ? num(*m.chattering_amplitude_V) : "–") << " | "
      << run.steps << " |\n";
  }
  o << "\nChattering: max |V - mean| over the last second, – for a run not longer than that "
       "second (its window would hold the transient).\n";
  bool any_reason = false;
  for (const auto& run : runs)
    if (!run.reason.empty()) {
      if (!any_reason) o << "\nRuns that stopped early:\n\n";
      any_reason = true;
      o << "- " << run.model << " / " << run.controller << ": " << run.reason << "\n";
    }
  return o.str() + "\n";
}

std::string model_agreement_section(const Inputs& in) {
  if (!in.layout.diffs_vs_full) return "";
  std::ostringstream o;
  o << "## Model agreement\n\nMax |difference| of each model's trajectory against `full`, "
       "same controller, over the samples both have (runs that stopped early compare up to "
       "their stop).\n\n| controller | model | max abs pitch diff (rad) | max abs s diff (m) |\n"
       "|---|---|---|---|\n";
  for (const RunRecord& r : in.runs) {
    if (r.model == "full" || !r.max_diff_vs_full) continue;
    o << "| " << r.controller << " | " << r.model << " (" << to_string(r.status) << ") | "
      << num((*r.max_diff_vs_full)[kPitch]) << " | " << num((*r.max_diff_vs_full)[kS]) << " |\n";
  }
  o << "\nWithout turning, `reduced` and `full` are the same physics (the pitch-yaw coupling "
       "that `full` adds needs a heading rate), so under smooth feedback they agree to "
       "integrator accuracy, an end-to-end check of two independent formulations. Under sgn "
       "switching (PISMC) integrator-level differences change which sample the switch happens "
       "at, so the agreement is only as good as the chattering amplitude. `paper` differs by "
       "its motor reaction sign (docs/models.md).\n\n";
  return o.str();
}

std::string splits_section(const std::vector<PoleSplitRecord>& splits) {
  std::ostringstream o;
  o << "## Which pole splits recover from the initial tilt\n\nPole placement with the "
       "paper's six poles, decoupled on sum/difference voltages: two poles to the heading "
       "pair, four to the balance quartet (s, v, pitch, pitch_rate). Same scenario.\n\n"
       "| model | heading poles | balance poles | status | peak abs V (V) | tilt overshoot (rad) |\n"
       "|---|---|---|---|---|---|\n";
  for (const PoleSplitRecord& r : splits)
    o << "| " << r.model << " | " << space_separated(r.heading_poles) << " | "
      << space_separated(r.balance_poles) << " | " << to_string(r.status) << " | "
      << num(r.metrics.peak_abs_voltage_V, 4) << " | " << num(r.metrics.pitch_overshoot_rad) << " |\n";
  return o.str() + "\n";
}

}  // namespace

std::string paper_report_markdown(const Inputs& in) {
  const ExperimentRecord& e = in.record;
  if (e.scenarios.empty()) throw InputError("experiment.json: scenarios: the paper report needs one");
  const ScenarioEntry& scenario = e.scenarios.front();
  const std::vector<Run> runs = runs_of(in.runs);
  std::ostringstream o;
  o << "# Paper reproduction: Nawawi et al., PISMC for a two-wheeled inverted pendulum\n\n"
    << "Experiment file: `" << e.source << "`. Initial tilt " << num(scenario.x0[kPitch], 6)
    << " rad, all else zero, " << num(scenario.duration_s) << " s. Models: ";
  for (const auto& m : e.models) o << "`" << m << "` ";
  o << "(docs/models.md). Controllers: ";
  for (const ControllerEntry& c : e.controllers) {
    const double dt = c.control_dt_s;
    o << "`" << c.name << "` (" << c.type
      << (dt > 0 ? ", sampled every " + num(dt) + " s" : std::string(", continuous")) << ") ";
  }
  o << "\n\n## The paper's claims beside the measured figures\n\n"
       "| claim | model | measured | verdict | rule / reason |\n|---|---|---|---|---|\n";
  for (const Claim& claim : paper_claims())
    for (const std::string& model : e.models) {
      const Run* run = find_run(runs, model, claim.controller);
      if (!run) continue;
      const auto [measured, ok, why] = claim.check(*run);
      o << "| " << claim.text << " | " << model << " | " << measured << " | "
        << (ok ? "reproduced" : "**not reproduced**") << " | " << verdict_reason(*run, why)
        << " |\n";
    }
  o << "\n### Peak voltage against a 12 V supply\n\n";
  for (const auto& run : runs)
    o << "- " << run.model << " / " << run.controller << ": peak |V| = "
      << num(run.metrics.peak_abs_voltage_V, 4) << " V"
      << (run.metrics.peak_abs_voltage_V <= 12.0
              ? " — within a 12 V supply"
              : " — " + num(run.metrics.peak_abs_voltage_V / 12.0, 3) + "x a 12 V supply: " +
                    (run.status == "ok" ? "not realizable; the recovery relies on unbounded voltage"
                                        : "and even so the run " + run.status))
      << "\n";
  o << "\n";
  if (in.splits) o << splits_section(*in.splits);
  o << roa_section(in) << robustness_section(in) << model_agreement_section(in) << metrics_table(runs) << gains_section(in)
    << supply_section(in) << linearizations_section(in) << figures_section(in);
  return o.str();
}

}  // namespace twip::report
