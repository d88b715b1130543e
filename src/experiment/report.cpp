// Markdown reports. Every number printed comes from the run records; verdicts state the rule.
#include "report.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

namespace twip::report {
namespace {

std::string num(double v, int digits = 3) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*g", digits, v);
  return b;
}
std::string opt(const std::optional<double>& v, int digits = 3) {
  return v ? num(*v, digits) : "never";
}

std::string matrix_table(const Eigen::MatrixXd& m, const std::vector<std::string>& cols) {
  std::ostringstream o;
  o << "| |";
  for (const auto& c : cols) o << " " << c << " |";
  o << "\n|---|";
  for (size_t i = 0; i < cols.size(); ++i) o << "---|";
  o << "\n";
  for (int i = 0; i < m.rows(); ++i) {
    o << "| " << state_names()[i] << " |";
    for (int j = 0; j < m.cols(); ++j) o << " " << num(m(i, j), 5) << " |";
    o << "\n";
  }
  return o.str();
}

std::vector<std::string> names(const std::array<std::string, 6>& a) { return {a.begin(), a.end()}; }
std::vector<std::string> names(const std::array<std::string, 2>& a) { return {a.begin(), a.end()}; }

std::string linearizations_section(const Results& r) {
  std::ostringstream o;
  o << "## Linearizations at upright rest\n\nx' = A x + B u, x = [s, v, pitch, pitch_rate, "
       "heading, heading_rate], u = [V_R, V_L] (CONVENTIONS).\n\n";
  for (const auto& [model, lin] : r.linearizations) {
    o << "### " << model << "\n\nA:\n\n" << matrix_table(lin.A, names(state_names()))
      << "\nB:\n\n" << matrix_table(lin.B, names(input_names())) << "\n";
  }
  return o.str();
}

std::string gains_section(const Results& r) {
  std::ostringstream o;
  o << "## Gains and closed-loop poles\n\nK (u = -K y; rows V_R, V_L) of each controller as run "
       "on each model; poles are eig(A - B K) of the run model's linearization.\n\n";
  for (const auto& d : r.designs) {
    if (d.K.isZero()) continue;
    o << "**" << d.controller << " on " << d.model << "** (designed on " << d.design_model
      << "):\n\n```\n";
    for (int i = 0; i < 2; ++i) {
      o << (i ? "V_L:" : "V_R:");
      for (int j = 0; j < 6; ++j) o << " " << num(d.K(i, j), 6);
      o << "\n";
    }
    o << "poles:";
    for (int i = 0; i < d.closed_loop_poles.size(); ++i) {
      const auto p = d.closed_loop_poles[i];
      o << " " << num(p.real(), 4);
      if (std::abs(p.imag()) > 1e-9) o << (p.imag() > 0 ? "+" : "") << num(p.imag(), 4) << "i";
    }
    o << "\n```\n\n";
  }
  return o.str();
}

std::string metrics_table(const Results& r) {
  std::ostringstream o;
  o << "## Metrics\n\n| model | controller | status | tilt zero crossing (s) | tilt overshoot "
       "(rad) | settle ±0.01 rad (s) | settle 2% (s) | peak abs s (m) | s within 1 cm (s) | s "
       "within 1 mm (s) | peak abs V (V) | chattering (V) | steps |\n"
       "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& run : r.runs) {
    const RunMetrics& m = run.metrics;
    o << "| " << run.model << " | " << run.controller << " | " << run.status << " | "
      << opt(m.pitch_first_zero_crossing_s) << " | " << num(m.pitch_overshoot_rad) << " | "
      << opt(m.pitch_settling_001rad_s) << " | " << opt(m.pitch_settling_2pct_s) << " | "
      << num(m.peak_abs_s_m) << " | " << opt(m.s_settling_1cm_s) << " | "
      << opt(m.s_settling_1mm_s) << " | " << num(m.peak_abs_voltage_V, 4) << " | "
      << num(m.chattering_amplitude_V) << " | " << run.stats.steps << " |\n";
  }
  bool any_reason = false;
  for (const auto& run : r.runs)
    if (!run.reason.empty()) {
      if (!any_reason) o << "\nRuns that stopped early:\n\n";
      any_reason = true;
      o << "- " << run.model << " / " << run.controller << ": " << run.reason << "\n";
    }
  return o.str() + "\n";
}

std::string figures_section(const Results& r) {
  std::ostringstream o;
  o << "## Figures\n\n";
  if (r.figures.empty()) o << "No figures (plotting failed; see figures.log).\n\n";
  for (const auto& f : r.figures) o << "![" << f << "](" << f << ")\n\n";
  return o.str();
}

const RunRecord* find_run(const Results& r, const std::string& model, const std::string& ctrl) {
  for (const auto& run : r.runs)
    if (run.model == model && run.controller == ctrl) return &run;
  return nullptr;
}

struct Claim {
  std::string text;
  std::string controller;
  // (run) => (measured text, reproduced?, reason)
  std::function<std::tuple<std::string, bool, std::string>(const RunRecord&)> check;
};

std::vector<Claim> paper_claims() {
  std::vector<Claim> c;
  c.push_back({"tilt crosses zero within 5 s (pole placement)", "pp", [](const RunRecord& r) {
                 const auto& t = r.metrics.pitch_first_zero_crossing_s;
                 const bool ok = t && *t <= 5.0;
                 return std::make_tuple(opt(t) + " s", ok,
                                        ok ? std::string("crossing at or before 5 s")
                                           : std::string("no crossing within 5 s"));
               }});
  c.push_back({"tilt crosses zero in about 2 s (PISMC)", "pismc", [](const RunRecord& r) {
                 const auto& t = r.metrics.pitch_first_zero_crossing_s;
                 const bool ok = t && *t >= 1.0 && *t <= 3.0;
                 return std::make_tuple(opt(t) + " s", ok,
                                        std::string("rule: 'about 2 s' read as 1-3 s; ") +
                                            (t && *t < 1.0 ? "the paper's poles (to -150 1/s) "
                                                             "right the robot far faster"
                                                           : ""));
               }});
  c.push_back({"PISMC tilt overshoot under 0.12 rad", "pismc", [](const RunRecord& r) {
                 const double v = r.metrics.pitch_overshoot_rad;
                 const bool ok = v < 0.12 && r.status == "ok";
                 return std::make_tuple(num(v) + " rad", ok, std::string("rule: overshoot < 0.12 rad"));
               }});
  c.push_back({"pole-placement tilt overshoot about 0.3 rad", "pp", [](const RunRecord& r) {
                 const double v = r.metrics.pitch_overshoot_rad;
                 const bool ok = std::abs(v - 0.3) <= 0.05 && r.status == "ok";
                 return std::make_tuple(num(v) + " rad", ok, std::string("rule: 0.25-0.35 rad"));
               }});
  for (const char* ctrl : {"pp", "pismc"})
    c.push_back({std::string("position needs more than 8 s to return (") + ctrl + ")", ctrl,
                 [](const RunRecord& r) {
                   const auto& t = r.metrics.s_settling_1cm_s;
                   const bool ok = r.status == "ok" && (!t || *t > 8.0);
                   return std::make_tuple("within 1 cm at " + opt(t) + " s, 1 mm at " +
                                              opt(r.metrics.s_settling_1mm_s) + " s",
                                          ok, r.status != "ok"
                                                  ? "the run " + r.status + ": nothing returns"
                                                  : std::string("rule: ok, and s not within 1 cm "
                                                                "before 8 s"));
                 }});
  for (const char* ctrl : {"pp", "pismc"})
    c.push_back({std::string("upright balancing succeeds (") + ctrl + ")", ctrl,
                 [](const RunRecord& r) {
                   const bool ok = r.status == "ok" && r.metrics.pitch_settling_001rad_s;
                   return std::make_tuple(r.status + ", |pitch| <= 0.01 rad from " +
                                              opt(r.metrics.pitch_settling_001rad_s) + " s",
                                          ok, r.reason.empty() ? std::string("rule: ok and settled")
                                                               : r.reason);
                 }});
  return c;
}

}  // namespace

std::string generic_report_markdown(const Results& r) {
  std::ostringstream o;
  o << "# " << r.experiment->name << "\n\nExperiment file: `" << r.experiment->source << "`\n\n"
    << metrics_table(r) << gains_section(r) << linearizations_section(r) << figures_section(r);
  return o.str();
}

std::string model_agreement_section(const Results& r) {
  std::ostringstream o;
  o << "## Model agreement\n\nMax |difference| of each model's trajectory against `full`, "
       "same controller, over the samples both have (runs that stopped early compare up to "
       "their stop).\n\n| controller | model | max abs pitch diff (rad) | max abs s diff (m) |\n"
       "|---|---|---|---|\n";
  bool any = false;
  for (const auto& run : r.runs) {
    if (run.model == "full") continue;
    const RunRecord* full = find_run(r, "full", run.controller);
    if (!full) continue;
    double dp = 0.0, ds = 0.0;
    const size_t n = std::min(run.pitch_rad.size(), full->pitch_rad.size());
    for (size_t i = 0; i < n; ++i) {
      dp = std::max(dp, std::abs(run.pitch_rad[i] - full->pitch_rad[i]));
      ds = std::max(ds, std::abs(run.s_m[i] - full->s_m[i]));
    }
    o << "| " << run.controller << " | " << run.model << " (" << run.status << ") | " << num(dp)
      << " | " << num(ds) << " |\n";
    any = true;
  }
  if (!any) return "";
  o << "\nWithout turning, `reduced` and `full` are the same physics (the pitch-yaw coupling "
       "that `full` adds needs a heading rate), so under smooth feedback they agree to "
       "integrator accuracy, an end-to-end check of two independent formulations. Under sgn "
       "switching (PISMC) integrator-level differences change which sample the switch happens "
       "at, so the agreement is only as good as the chattering amplitude. `paper` differs by "
       "its motor reaction sign (docs/models.md).\n\n";
  return o.str();
}

std::string paper_report_markdown(const Results& r) {
  const Experiment& e = *r.experiment;
  std::ostringstream o;
  o << "# Paper reproduction: Nawawi et al., PISMC for a two-wheeled inverted pendulum\n\n"
    << "Experiment file: `" << e.source << "`. Initial tilt " << num(e.scenario.initial_state[kPitch], 6)
    << " rad, all else zero, " << num(e.scenario.duration_s) << " s. Models: ";
  for (const auto& m : e.models) o << "`" << m << "` ";
  o << "(docs/models.md). Controllers: ";
  for (const auto& c : e.controllers)
    o << "`" << c.label << "` (" << c.type
      << (c.options.sample_period_s > 0 ? ", sampled every " + num(c.options.sample_period_s) + " s"
                                        : ", continuous")
      << ") ";
  o << "\n\n## The paper's claims beside the measured figures\n\n"
       "| claim | model | measured | verdict | rule / reason |\n|---|---|---|---|---|\n";
  for (const Claim& claim : paper_claims())
    for (const std::string& model : e.models) {
      const RunRecord* run = find_run(r, model, claim.controller);
      if (!run) continue;
      const auto [measured, ok, why] = claim.check(*run);
      o << "| " << claim.text << " | " << model << " | " << measured << " | "
        << (ok ? "reproduced" : "**not reproduced**") << " | " << why << " |\n";
    }
  o << "\n### Peak voltage against a 12 V supply\n\n";
  for (const auto& run : r.runs)
    o << "- " << run.model << " / " << run.controller << ": peak |V| = "
      << num(run.metrics.peak_abs_voltage_V, 4) << " V"
      << (run.metrics.peak_abs_voltage_V <= 12.0
              ? " — within a 12 V supply"
              : " — " + num(run.metrics.peak_abs_voltage_V / 12.0, 3) + "x a 12 V supply: " +
                    (run.status == "ok" ? "not realizable; the recovery relies on unbounded voltage"
                                        : "and even so the run " + run.status))
      << "\n";
  o << "\n";
  if (!r.splits.empty()) {
    o << "## Which pole splits recover from the initial tilt\n\nPole placement with the "
         "paper's six poles, decoupled on sum/difference voltages: two poles to the heading "
         "pair, four to the balance quartet (s, v, pitch, pitch_rate). Same scenario.\n\n"
         "| model | heading poles | balance poles | status | peak abs V (V) | tilt overshoot (rad) |\n"
         "|---|---|---|---|---|---|\n";
    for (const auto& s : r.splits) {
      std::ostringstream h, b;
      for (double p : s.heading_poles) h << p << " ";
      for (double p : s.balance_poles) b << p << " ";
      o << "| " << s.model << " | " << h.str() << "| " << b.str() << "| " << s.status << " | "
        << num(s.metrics.peak_abs_voltage_V, 4) << " | " << num(s.metrics.pitch_overshoot_rad)
        << " |\n";
    }
    o << "\n";
  }
  o << model_agreement_section(r) << metrics_table(r) << gains_section(r)
    << linearizations_section(r) << figures_section(r);
  return o.str();
}

}  // namespace twip::report
