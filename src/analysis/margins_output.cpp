// A pairing's loops, margins as JSON and frequency responses as CSV (margins_output.hpp).
#include "twip/analysis/margins_output.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include <Eigen/Dense>

#include "twip/controllers/pismc.hpp"
#include "twip/controllers/state_feedback.hpp"
#include "twip/format.hpp"
#include "twip/io/table.hpp"
#include "twip/types.hpp"

namespace twip {
namespace {

constexpr double kDegreesPerRadian = 57.29577951308232;

/// A finite number, or null (an infinite margin, an absent crossover).
nlohmann::json number_or_null(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

nlohmann::json scalar_json(const ScalarMargins& m) {
  return {{"gain_margin_upper", number_or_null(m.gain_margin_upper)},
          {"gain_margin_lower", m.gain_margin_lower},
          {"phase_margin_deg", number_or_null(m.phase_margin_rad * kDegreesPerRadian)},
          {"crossover_radps", number_or_null(m.crossover_radps)},
          {"delay_margin_s", number_or_null(m.delay_margin_s)},
          {"disk_margin", number_or_null(m.disk_margin)},
          {"sensitivity_peak", number_or_null(m.sensitivity_peak)},
          {"complementary_peak", number_or_null(m.complementary_peak)}};
}

}  // namespace

LinearCompensator linear_compensator(const Controller& controller, double period_s) {
  if (const auto* pismc = dynamic_cast<const Pismc*>(&controller))
    return pismc_compensator(pismc->design(), period_s);
  if (const auto* feedback = dynamic_cast<const StateFeedback*>(&controller))
    return state_feedback_compensator(Eigen::MatrixXd(feedback->gain()));
  if (dynamic_cast<const ZeroVoltage*>(&controller))
    return state_feedback_compensator(Eigen::MatrixXd::Zero(2, 6));
  throw std::invalid_argument("loop analysis: no linear part known for controller " +
                              controller.name());
}

PairingLoops pairing_loops(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                           const std::function<LinearCompensator(double)>& compensator,
                           double period_s, double delay_s) {
  PairingLoops loops{{A, B, compensator(0.0), 0.0, 0.0}, std::nullopt};
  if (period_s > 0.0) loops.sampled = Loop{A, B, compensator(period_s), period_s, delay_s};
  return loops;
}

nlohmann::json margins_json(const LoopMargins& m) {
  nlohmann::json per_input = nlohmann::json::object();
  for (size_t i = 0; i < m.per_input.size(); ++i)
    per_input[i < 2 ? input_names()[i] : "u" + std::to_string(i)] = scalar_json(m.per_input[i]);
  return {{"stable", m.stable},
          {"closed_loop_rate_1ps", number_or_null(m.closed_loop_rate)},
          {"per_input", per_input},
          {"mimo",
           {{"disk_margin", number_or_null(m.disk_margin)},
            {"disk_gain_margin", number_or_null(disk_gain_margin(m.disk_margin))},
            {"disk_phase_margin_deg", disk_phase_margin_rad(m.disk_margin) * kDegreesPerRadian},
            {"unstructured_disk_margin", number_or_null(m.unstructured_disk_margin)},
            {"sensitivity_peak", number_or_null(m.sensitivity_peak)},
            {"complementary_peak", number_or_null(m.complementary_peak)},
            {"common_delay_margin_s", number_or_null(m.common_delay_margin_s)}}}};
}

nlohmann::json pairing_margins_json(const PairingLoops& loops, bool with_critical_delay) {
  nlohmann::json j = {{"continuous", margins_json(loop_margins(loops.continuous))}};
  if (!loops.sampled) return j;
  const Loop& s = *loops.sampled;
  const LoopMargins m = loop_margins(s);
  j["sampled"] = margins_json(m);
  j["sampled"]["period_s"] = s.period_s;
  j["sampled"]["delay_s"] = s.delay_s;
  if (!with_critical_delay) return j;
  const double guess = std::isfinite(m.common_delay_margin_s) ? 2.0 * m.common_delay_margin_s : 0.0;
  const double limit = s.delay_s + std::min(guess + 2.0 * s.period_s, 200.0 * s.period_s);
  j["sampled"]["critical_measurement_delay_s"] =
      number_or_null(m.stable ? critical_measurement_delay_s(s, limit) : s.delay_s);
  return j;
}

std::string frequency_response_csv(const PairingLoops& loops, int points_per_decade) {
  std::ostringstream o;
  o << csv_line({"loop", "omega_radps", "re_V_R", "im_V_R", "re_V_L", "im_V_L", "sigma_max_S",
                 "sigma_max_T"})
    << "\n";
  const auto write = [&](const Loop& loop, const char* name) {
    FrequencyGrid grid = default_grid(loop);
    grid.points_per_decade = points_per_decade;
    const FrequencyResponse r = frequency_response(loop, grid);
    for (size_t k = 0; k < r.omega_radps.size(); ++k) {
      const Eigen::MatrixXcd& L = r.L[k];
      if (!L.allFinite()) continue;
      const Eigen::MatrixXcd S = (Eigen::MatrixXcd::Identity(L.rows(), L.cols()) + L).inverse();
      std::vector<std::string> cells{name, format_number(r.omega_radps[k])};
      for (Eigen::Index i = 0; i < L.rows(); ++i) {
        const std::complex<double> l = loop_at_input(L, i);
        cells.push_back(format_number(l.real()));
        cells.push_back(format_number(l.imag()));
      }
      cells.push_back(format_number(Eigen::JacobiSVD<Eigen::MatrixXcd>(S).singularValues()(0)));
      cells.push_back(
          format_number(Eigen::JacobiSVD<Eigen::MatrixXcd>(Eigen::MatrixXcd(L * S)).singularValues()(0)));
      o << csv_line(cells) << "\n";
    }
  };
  write(loops.continuous, "continuous");
  if (loops.sampled) write(*loops.sampled, "sampled");
  return o.str();
}

}  // namespace twip
