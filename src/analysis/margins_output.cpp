// A pairing's loops, margins as JSON and frequency responses as CSV (margins_output.hpp).
#include "twip/analysis/margins_output.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include <Eigen/Dense>

#include "periodic_output.hpp"
#include "twip/estimation/periodic_linear_part.hpp"
#include "twip/estimation/sensors.hpp"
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

/// Why --bode refuses a periodic loop.
std::string periodic_bode_reason(const Loop& loop) {
  return "its compensator is " + std::to_string(loop.phases.size()) +
         "-periodic (sensors at different rates), so it has no transfer function in z; its "
         "margins come from the monodromy and the lifted loop (docs/control.md, \"Periodic "
         "loops\")";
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

std::optional<ControllerLinearPart> controller_linear_part(const Controller& controller,
                                                           double period_s) {
  std::vector<LinearCompensator> phases = periodic_linear_part(controller, period_s);
  if (!phases.empty())  // N-periodic: its sensors and their delay as linear_part's would be
    return ControllerLinearPart{
        LinearPart{phases.front(), *controller.sensors(), controller.sensors()->delay_s},
        std::move(phases)};
  std::optional<LinearPart> part = controller.linear_part(period_s);
  if (!part) return std::nullopt;
  return ControllerLinearPart{std::move(*part), {}};
}

std::optional<Loop> controller_loop(const Controller& controller, const LinearModel& run,
                                    const RobotParams& run_robot, double period_s, double delay_s,
                                    const SensorOperatingPoint& at) {
  std::optional<ControllerLinearPart> linear = controller_linear_part(controller, period_s);
  if (!linear) return std::nullopt;
  LinearPart& part = linear->part;
  Loop loop;
  loop.A = run.A;
  loop.B = run.B;
  loop.controller = std::move(part.compensator);
  loop.period_s = period_s;
  loop.delay_s = period_s > 0.0 ? delay_s + part.delay_s : 0.0;
  loop.phases = std::move(linear->phases);
  if (part.sensors) {  // the plant's own readings of those sensors (run model, run robot, trim)
    const SensorLinearization rows =
        linearize_sensors_at(run, *part.sensors, run_robot.wheel_radius, run_robot.wheel_track,
                             run_robot.gravity, at);
    loop.C_m = rows.C;
    loop.D_m = rows.D;
  }
  return loop;
}

PairingLoops pairing_loops(const Controller& controller, const LinearModel& run,
                           const RobotParams& run_robot, double delay_s,
                           const SensorOperatingPoint& at) {
  const double T = controller.options().sample_period_s;
  PairingLoops loops{controller_loop(controller, run, run_robot, 0.0, 0.0, at), std::nullopt};
  if (T > 0.0) {
    loops.sampled = controller_loop(controller, run, run_robot, T, delay_s, at);
    if (!loops.sampled)
      throw std::invalid_argument("loop analysis: no linear part known for controller " +
                                  controller.name());
  }
  if (!loops.continuous && !loops.sampled)
    throw std::invalid_argument("loop analysis: no linear part known for controller " +
                                controller.name());
  return loops;
}

namespace {

nlohmann::json matrix_json(const Eigen::MatrixXd& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index j = 0; j < m.cols(); ++j) row.push_back(m(i, j));
    rows.push_back(row);
  }
  return {{"rows", m.rows()}, {"cols", m.cols()}, {"values", rows}};
}

Eigen::MatrixXd matrix_from(const nlohmann::json& j) {
  Eigen::MatrixXd m(j.at("rows").get<Eigen::Index>(), j.at("cols").get<Eigen::Index>());
  for (Eigen::Index i = 0; i < m.rows(); ++i)
    for (Eigen::Index k = 0; k < m.cols(); ++k) m(i, k) = j.at("values").at(i).at(k).get<double>();
  return m;
}

nlohmann::json compensator_json(const LinearCompensator& c) {
  return {{"A", matrix_json(c.A)}, {"B", matrix_json(c.B)}, {"C", matrix_json(c.C)},
          {"D", matrix_json(c.D)}};
}

LinearCompensator compensator_from(const nlohmann::json& c) {
  return {matrix_from(c.at("A")), matrix_from(c.at("B")), matrix_from(c.at("C")),
          matrix_from(c.at("D"))};
}

nlohmann::json loop_json(const std::optional<Loop>& l) {
  if (!l) return nullptr;
  nlohmann::json j = {{"A", matrix_json(l->A)}, {"B", matrix_json(l->B)},
                      {"C_m", matrix_json(l->C_m)}, {"D_m", matrix_json(l->D_m)},
                      {"period_s", l->period_s}, {"delay_s", l->delay_s},
                      {"compensator", compensator_json(l->controller)}};
  if (!is_periodic(*l)) return j;
  j["phases"] = nlohmann::json::array();  // one compensator per phase of the hyperperiod
  for (const LinearCompensator& c : l->phases) j["phases"].push_back(compensator_json(c));
  return j;
}

std::optional<Loop> loop_from(const nlohmann::json& j) {
  if (j.is_null()) return std::nullopt;
  Loop loop{matrix_from(j.at("A")), matrix_from(j.at("B")), compensator_from(j.at("compensator")),
            j.at("period_s").get<double>(), j.at("delay_s").get<double>(),
            matrix_from(j.at("C_m")), matrix_from(j.at("D_m")), {}};
  if (j.contains("phases"))
    for (const nlohmann::json& c : j.at("phases")) loop.phases.push_back(compensator_from(c));
  return loop;
}

}  // namespace

nlohmann::json loops_json(const PairingLoops& loops) {
  return {{"continuous", loop_json(loops.continuous)}, {"sampled", loop_json(loops.sampled)}};
}

PairingLoops loops_from_json(const nlohmann::json& j) {
  return {loop_from(j.at("continuous")), loop_from(j.at("sampled"))};
}

namespace {

nlohmann::json disk_json(double alpha, double sigma) {
  const DiskGuarantee g = disk_guarantee(alpha, sigma);
  return {{"sigma", sigma}, {"alpha", number_or_null(alpha)}, {"gain_lower", g.gain_lower},
          {"gain_upper", number_or_null(g.gain_upper)}, {"phase_deg", g.phase_rad * kDegreesPerRadian}};
}

nlohmann::json mimo_json(const LoopMargins& m) {
  nlohmann::json skewed = nlohmann::json::array();
  for (int k = 0; k < 3; ++k) skewed.push_back(disk_json(m.skewed_disk_margin[k], k - 1.0));
  return {{"disk_margin", number_or_null(m.disk_margin)},
          {"disk_gain_margin", number_or_null(disk_gain_margin(m.disk_margin))},
          {"disk_phase_margin_deg", disk_phase_margin_rad(m.disk_margin) * kDegreesPerRadian},
          {"skewed_disks", skewed},
          {"unstructured_disk_margin", number_or_null(m.unstructured_disk_margin)},
          {"sensitivity_peak", number_or_null(m.sensitivity_peak)},
          {"complementary_peak", number_or_null(m.complementary_peak)},
          {"common_delay_margin_s", number_or_null(m.common_delay_margin_s)}};
}

}  // namespace

nlohmann::json margins_json(const LoopMargins& m) {
  nlohmann::json j = {{"stable", m.stable}, {"verdict", m.stable ? "stable" : "unstable"},
                      {"closed_loop_rate_1ps", number_or_null(m.closed_loop_rate)},
                      {"per_input", nullptr}, {"mimo", nullptr}};
  if (!m.stable) return j;  // margins of an unstable loop mean nothing
  nlohmann::json per_input = nlohmann::json::object();
  for (size_t i = 0; i < m.per_input.size(); ++i)
    per_input[i < 2 ? input_names()[i] : "u" + std::to_string(i)] = scalar_json(m.per_input[i]);
  j["per_input"] = per_input;
  j["mimo"] = mimo_json(m);
  return j;
}

nlohmann::json pairing_margins_json(const PairingLoops& loops, bool with_critical_delay) {
  nlohmann::json j = {{"continuous", loops.continuous
                                          ? margins_json(loop_margins(*loops.continuous))
                                          : nlohmann::json(nullptr)}};
  if (!loops.sampled) return j;
  const Loop& s = *loops.sampled;
  const bool periodic = is_periodic(s);
  const LoopMargins m = periodic ? LoopMargins{} : loop_margins(s);
  j["sampled"] = periodic ? analysis_detail::periodic_margins_json(s) : margins_json(m);
  j["sampled"]["period_s"] = s.period_s;
  j["sampled"]["delay_s"] = s.delay_s;
  if (!with_critical_delay) return j;
  const bool stable = j["sampled"]["stable"].get<bool>();
  // A periodic loop has no common delay margin to guess from: the whole work bound.
  const double guess = !periodic && std::isfinite(m.common_delay_margin_s)
                           ? 2.0 * m.common_delay_margin_s : periodic ? 40.0 * s.period_s : 0.0;
  // Work bound: each step of the scan is one eigen-decomposition of the closed loop, whose
  // size grows by one reading per period of delay; 40 periods beyond the loop's delay keep
  // it under a second for every shipped kind (and every period: the cost is in periods).
  const double limit = s.delay_s + std::min(guess + 2.0 * s.period_s, 40.0 * s.period_s);
  j["sampled"]["critical_delay_searched_to_s"] = limit;
  j["sampled"]["critical_measurement_delay_s"] =
      stable ? number_or_null(critical_measurement_delay_s(s, limit)) : nlohmann::json(nullptr);
  return j;
}

std::string frequency_response_csv(const PairingLoops& loops, int points_per_decade) {
  std::ostringstream o;
  o << csv_line({"loop", "omega_radps", "re_V_R", "im_V_R", "re_V_L", "im_V_L", "sigma_max_S",
                 "sigma_max_T"})
    << "\n";
  const auto write = [&](const Loop& loop, const char* name) {
    if (is_periodic(loop))
      throw std::invalid_argument(std::string("loop analysis: no frequency response for the ") +
                                  name + " loop: " + periodic_bode_reason(loop));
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
  if (loops.continuous) write(*loops.continuous, "continuous");
  if (loops.sampled) write(*loops.sampled, "sampled");
  return o.str();
}

}  // namespace twip
