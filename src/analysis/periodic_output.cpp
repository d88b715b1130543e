// The JSON of a periodic loop's margins (periodic_output.hpp).
#include "periodic_output.hpp"

#include <cmath>
#include <string>

#include "twip/format.hpp"
#include "twip/types.hpp"

namespace twip::analysis_detail {
namespace {

constexpr double kDegreesPerRadian = 57.29577951308232;

nlohmann::json number_or_null(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

nlohmann::json input_json(const PeriodicInputMargins& m) {
  return {{"gain_margin_upper", number_or_null(m.gain_margin_upper)},
          {"gain_margin_lower", number_or_null(m.gain_margin_lower)},
          {"phase_margin_deg", number_or_null(m.phase_margin_rad * kDegreesPerRadian)},
          {"crossover_radps", nullptr},
          {"delay_margin_s", nullptr},
          {"disk_margin", number_or_null(m.disk_margin_lower_bound)},
          {"sensitivity_peak", number_or_null(m.sensitivity_peak)},
          {"complementary_peak", number_or_null(m.complementary_peak)}};
}

nlohmann::json disk_json(double alpha, double sigma) {
  const DiskGuarantee g = disk_guarantee(alpha, sigma);
  return {{"sigma", sigma},
          {"alpha", number_or_null(alpha)},
          {"gain_lower", g.gain_lower},
          {"gain_upper", number_or_null(g.gain_upper)},
          {"phase_deg", g.phase_rad * kDegreesPerRadian}};
}

nlohmann::json mimo_json(const PeriodicMargins& m) {
  nlohmann::json skewed = nlohmann::json::array();
  for (int k = 0; k < 3; ++k)
    skewed.push_back(disk_json(m.skewed_disk_margin_lower_bound[k], k - 1.0));
  const double disk = m.skewed_disk_margin_lower_bound[1];
  return {{"disk_margin", number_or_null(disk)},
          {"disk_gain_margin", number_or_null(disk_gain_margin(disk))},
          {"disk_phase_margin_deg", disk_phase_margin_rad(disk) * kDegreesPerRadian},
          {"skewed_disks", skewed},
          {"unstructured_disk_margin", number_or_null(m.unstructured_disk_margin)},
          {"sensitivity_peak", number_or_null(m.sensitivity_peak)},
          {"complementary_peak", number_or_null(m.complementary_peak)},
          {"common_delay_margin_s", nullptr}};
}

/// What is computed, in the JSON itself (docs/control.md, "Periodic loops").
nlohmann::json periodic_note(const PeriodicMargins& m, const Loop& loop, const PeriodicSearch& s) {
  return {
      {"hyperperiod_steps", m.hyperperiod},
      {"hyperperiod_s", m.hyperperiod * loop.period_s},
      {"monodromy_spectral_radius", m.spectral_radius},
      {"stability", "spectral radius of the monodromy (product of the N closed-loop steps) < 1"},
      {"gain_margins",
       "real factor on the broken input (the other closed), scanned in steps of x" +
           format_number(s.gain_ratio) + " within [1/" + format_number(s.gain_max) + ", " +
           format_number(s.gain_max) +
           "] on the monodromy's spectral radius, bisected; null: none found there"},
      {"gain_search_max", s.gain_max},
      {"phase_margins",
       "smallest |phi| of a factor e^{j phi} on the broken input at which the "
       "complex monodromy's spectral radius reaches 1 (scan step " +
           format_number(s.phase_step_rad * kDegreesPerRadian) + " deg, bisected)"},
      {"disk_margins",
       "lower bounds: the lifted loop at the hyperperiod (LTI in z^N, inputs u_0..u_{N-1}) with "
       "one independent complex factor per motor and per phase (unstructured over phases), "
       "1 / max over the unit circle of a D-scaled upper bound of mu; they guarantee the disk "
       "for factors constant over the phases too"},
      {"peaks", "sigma_max of the lifted S and T: the l2 gains of the periodic loop's maps"},
      {"null_fields",
       {{"crossover_radps", "a periodic loop has no frequency response of its own, no crossover"},
        {"delay_margin_s",
         "a lag on one input is not a frequency-domain phase here; see "
         "critical_measurement_delay_s (exact, both channels)"},
        {"common_delay_margin_s", "same; critical_measurement_delay_s is exact"}}}};
}

}  // namespace

nlohmann::json periodic_margins_json(const Loop& loop) {
  const PeriodicSearch search;
  const PeriodicMargins m = periodic_margins(loop, search);
  nlohmann::json j = {{"stable", m.stable},
                      {"verdict", m.stable ? "stable" : "unstable"},
                      {"closed_loop_rate_1ps", number_or_null(m.closed_loop_rate)},
                      {"per_input", nullptr},
                      {"mimo", nullptr},
                      {"periodic", periodic_note(m, loop, search)}};
  if (!m.stable) return j;
  nlohmann::json per_input = nlohmann::json::object();
  for (size_t i = 0; i < m.per_input.size(); ++i)
    per_input[i < 2 ? input_names()[i] : "u" + std::to_string(i)] = input_json(m.per_input[i]);
  j["per_input"] = per_input;
  j["mimo"] = mimo_json(m);
  return j;
}

}  // namespace twip::analysis_detail
