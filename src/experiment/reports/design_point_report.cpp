// The study report's design-point comparison (design_point_report.hpp).
#include "design_point_report.hpp"

#include <sstream>

#include "twip/experiment/run_plan.hpp"
#include "twip/format.hpp"

namespace twip::report {
namespace {


/// "v 0.5 m/s, w 2 rad/s, slope 0.052 rad" of the design entry, or "upright rest".
std::string design_point_text(const std::vector<DesignEntry>& designs, const std::string& controller,
                              const std::string& model, const std::string& scenario) {
  for (const DesignEntry& d : designs) {
    if (d.controller != controller || d.model != model) continue;
    if (!d.design_point) return "upright rest";
    const DesignPointEntry& p = *d.design_point;
    if (p.scenario != scenario) continue;
    return "v " + num(p.v) + " m/s, ω " + num(p.heading_rate) + " rad/s, slope " + num(p.slope) +
           " rad (trim pitch " + num(p.trim_pitch, 4) + " rad)";
  }
  return "–";
}

/// The first sweep axis' largest value at which the run finished ok (the robot stayed up).
std::string largest_ok(const std::vector<const RunRecord*>& runs) {
  bool any = false;
  double best = 0.0;
  for (const RunRecord* r : runs)
    if (r->status == RecordStatus::ok && !r->sweep_values.empty() &&
        (!any || r->sweep_values[0] > best))
      best = r->sweep_values[0], any = true;
  return any ? format_number(best) : "none";
}

std::string row(const Inputs& in, const std::string& scenario, const std::string& model,
                const std::string& controller) {
  std::vector<const RunRecord*> runs;
  for (const RunRecord& r : in.runs)
    if (r.scenario == scenario && r.model == model && r.controller == controller) runs.push_back(&r);
  std::ostringstream o;
  o << "| " << scenario << " | " << model << " | " << controller << " | "
    << design_point_text(in.linearization_record.designs, controller, model, scenario) << " | ";
  if (runs.empty()) return o.str() + "– | – | – | – | – | – |\n";
  const RunRecord& first = *runs.front();
  const RunMetrics m = shown_metrics(first);
  o << (first.closed_loop_max_real_1ps ? num(*first.closed_loop_max_real_1ps, 4) : "–") << " | "
    << to_string(first.status) << " | " << num(m.final_s_error_m) << " | "
    << num(m.final_heading_error_rad) << " | " << num(m.peak_abs_voltage_V) << " | ";
  return o.str() + (in.layout.sweep_params.empty() ? "–" : largest_ok(runs)) + " |\n";
}

}  // namespace

std::string design_point_section(const Inputs& in) {
  bool any = false;
  for (const ControllerEntry& c : in.record.controllers) any = any || c.design_point;
  if (!any) return "";
  const std::string axis = in.layout.sweep_params.empty() ? std::string("(no sweep)")
                                                          : parameter_label(in.layout.sweep_params[0]);
  std::ostringstream o;
  o << "## Designing at the operating point\n\nEach controller with its design point (a "
       "`design_point` controller is designed on the design model's linearization at the "
       "trim of that steady motion, feeds the trim voltages forward and tracks s = v t, "
       "heading = ω t, pitch = the trim's; docs/control.md). *Slowest pole*: largest real "
       "part of the linear closed loop at the design point (at rest for a rest design), "
       "per run model. Errors and peak voltage at the first sweep point; the last column is "
       "the largest `" << axis << "` at which the run finished ok.\n\n"
    << "| scenario | model | controller | designed at | slowest pole (1/s) | status | final s "
       "error (m) | final heading error (rad) | peak abs V (V) | largest ok " << axis << " |\n"
    << "|---|---|---|---|---|---|---|---|---|---|\n";
  for (const ScenarioEntry& s : in.record.scenarios)
    for (const std::string& m : in.record.models)
      for (const ControllerEntry& c : in.record.controllers) o << row(in, s.name, m, c.name);
  return o.str() + "\n";
}

}  // namespace twip::report
