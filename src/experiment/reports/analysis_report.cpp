// The report's `roa:` and `robustness:` sections (report.hpp), from roa.json and
// robustness.json through their typed records.
#include <sstream>

#include "report.hpp"

namespace twip::report {
namespace {

std::string point_text(const std::vector<std::pair<std::string, double>>& point) {
  std::string text;
  for (const auto& [key, value] : point) text += (text.empty() ? "" : ", ") + key + " = " + num(value, 4);
  return text;
}

}  // namespace

std::string roa_section(const Inputs& in) {
  if (!in.roa || in.roa->empty()) return "";
  std::ostringstream o;
  o << "## Regions of attraction\n\n"
    << "Per controller and model, the limit along each ray of initial states x0 = a d: the "
       "largest a from which the saturated closed loop recovered (bisection; roa.criterion "
       "says what recovered means, docs/robustness.md). Where the loop is certified, the "
       "certified extent is the largest a inside the proven Lyapunov level set {x : x^T P x "
       "<= c}, and inner/outer their ratio (1 = the certificate reaches the sampled "
       "boundary). Every entry is what `twip roa` prints for the pair (roa.json).\n\n"
    << "| controller | model | ray d | limit a | failed beyond | certified extent | inner/outer |\n"
    << "|---|---|---|---|---|---|---|\n";
  for (const RoaEntry& e : *in.roa)
    for (const RoaRayEntry& r : e.rays)
      o << "| " << e.controller << " | " << e.model << " | " << r.direction << " | "
        << num(r.limit, 4) << " | " << table_cell(r.bounded ? r.failure : "none up to the search's end")
        << " | " << (r.certified_extent ? num(*r.certified_extent, 4) : "–") << " | "
        << (r.conservatism ? num(*r.conservatism, 3) : "–") << " |\n";
  o << "\n";
  std::ostringstream notes, volumes;
  for (const RoaEntry& e : *in.roa) {
    if (e.certified_level)
      notes << "- " << e.controller << " / " << e.model << ": certified level c = "
            << num(*e.certified_level, 4) << (*e.certified_level > 0 ? "" : " (none proven)") << "\n";
    else if (!e.certificate_note.empty())
      notes << "- " << e.controller << " / " << e.model << ": not certified: "
            << e.certificate_note << "\n";
    if (e.volume)
      volumes << "| " << e.controller << " | " << e.model << " | " << e.volume->samples << " | "
              << num(e.volume->fraction, 3) << " [" << num(e.volume->fraction_low, 3) << ", "
              << num(e.volume->fraction_high, 3) << "] | " << num(e.volume->volume, 4) << " of "
              << num(e.volume->box_volume, 4) << " |\n";
  }
  if (!notes.str().empty()) o << "Certificates:\n\n" << notes.str() << "\n";
  if (!volumes.str().empty())
    o << "Monte-Carlo volume of the region inside roa.volume's box (Wilson interval at the "
         "stated confidence; volume in the sampled states' SI units):\n\n"
      << "| controller | model | samples | recovered fraction [interval] | volume |\n"
      << "|---|---|---|---|---|\n"
      << volumes.str() << "\n";
  return o.str();
}

std::string robustness_section(const Inputs& in) {
  if (!in.robustness || in.robustness->empty()) return "";
  std::ostringstream o;
  o << "## Parametric robust stability\n\n"
    << "The box of robot parameters p = p0 + k (the `robustness.vary` deviations), scaled by "
       "k: the margin k* is the largest k with the linearized closed loop stable on the whole "
       "box (docs/robustness.md). Lower: proven by interval branch and bound (a continuous "
       "loop reading the state by the Routh test, a sampled loop by Stein's test); upper: a "
       "destabilising parameter point found. Every entry is what `twip robustness --model exact` prints (robustness.json).\n\n";
  if (!in.robustness->front().box.empty())
    o << "Box at k = 1 (nominal −minus +plus): " << in.robustness->front().box << "\n\n";
  o << "| controller | loop | lower k (certified) | upper k | gap | destabilising point |\n"
    << "|---|---|---|---|---|---|\n";
  for (const RobustnessEntry& e : *in.robustness) {
    if (!e.note.empty()) o << "| " << e.controller << " | – | – | – | – | " << e.note << " |\n";
    for (const RobustLoopEntry& l : e.loops)
      o << "| " << e.controller << " | " << l.loop << " | " << (l.lower ? num(*l.lower, 4) : "–")
        << " | " << (l.no_point ? "> " + num(l.upper, 4) : num(l.upper, 4)) << " | "
        << (l.gap ? num(100.0 * *l.gap, 2) + " %" : "–") << " | "
        << (l.no_point ? "none found up to the scale limit" : point_text(l.point)) << " |\n";
  }
  return o.str() + "\n";
}

}  // namespace twip::report
