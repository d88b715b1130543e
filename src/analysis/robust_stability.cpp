// Parametric robust stability (twip/analysis/robust_stability.hpp): the upper bound from a
// found destabilising point, the lower bound by interval branch and bound.
#include "twip/analysis/robust_stability.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <stdexcept>

#include <Eigen/Dense>

#include "robust_polynomial.hpp"
#include "twip/analysis/loop_analysis.hpp"
#include "twip/analysis/margins_output.hpp"
#include "twip/design/control_design.hpp"
#include "twip/errors.hpp"
#include "twip/experiment/bisect.hpp"
#include "twip/format.hpp"
#include "twip/models/models.hpp"

namespace twip {
namespace {

using interval::Interval;

double nominal_of(const RobotParams& p, const std::string& key) {
  return p.*(find_robot_param(key)->member);
}

/// The deviation of box coordinate w (|w| <= 1) at scale k.
double deviation(const ParameterRange& r, double w, double k) {
  return k * (w >= 0 ? r.plus : r.minus) * w;
}

/// Why the range of a parameter whose nominal is p0 cannot be a box, if it cannot.
std::optional<std::string> range_problem(const ParameterRange& r, double p0) {
  if (!(r.minus > 0 || r.plus > 0))
    return std::string(p0 == 0.0 ? "an empty range (a percentage of a nominal 0 is 0: give 0..HI)"
                                 : "an empty range");
  if (p0 == 0.0 && r.minus > 0)  // a friction off by default: no scale keeps it >= 0 below
    return std::string("the nominal is 0: the range would make it negative; give 0..HI");
  if (r.key == "gear_efficiency" && p0 + r.plus > 1.0)
    return "reaches " + format_number(p0 + r.plus) + ": an efficiency is at most 1";
  return std::nullopt;
}

}  // namespace

RobotParams robot_at(const RobustRequest& request, const std::vector<double>& w, double k) {
  RobotParams p = request.nominal;
  for (size_t i = 0; i < request.ranges.size(); ++i)
    p.*(find_robot_param(request.ranges[i].key)->member) += deviation(request.ranges[i], w[i], k);
  return p;
}

double loop_rate_of(const RobustRequest& request, const LinearModel& lin, const RobotParams& p) {
  if (!request.controller) return closed_loop_rate(lin.A, lin.B, request.K, request.sample_period_s);
  const std::optional<Loop> loop =
      controller_loop(*request.controller, lin, p, request.sample_period_s, 0.0);
  if (!loop)
    throw std::invalid_argument("robust_margin: controller " + request.controller->name() +
                                " has no linear part for period " +
                                format_number(request.sample_period_s) + " s");
  return closed_loop_rate(*loop);
}

double loop_rate_at(const RobustRequest& request, const RobotParams& p) {
  return loop_rate_of(request, make_plant("exact", p, {}, "robustness")->linearize(), p);
}

RateMap rate_map(const RobustRequest& request, double scale, int n) {
  const size_t dims = request.ranges.size();
  if (dims < 1 || dims > 2 || n < 2)
    throw std::invalid_argument("rate_map: 1 or 2 parameters, n >= 2");
  auto w_at = [n](int i) { return -1.0 + 2.0 * i / (n - 1); };
  RateMap map;
  for (size_t d = 0; d < dims; ++d) {
    map.axes.emplace_back();
    double RobotParams::*member = find_robot_param(request.ranges[d].key)->member;
    for (int i = 0; i < n; ++i) {
      std::vector<double> w(dims, 0.0);
      w[d] = w_at(i);
      map.axes.back().push_back(robot_at(request, w, scale).*member);
    }
  }
  for (int j = 0; j < (dims == 2 ? n : 1); ++j)
    for (int i = 0; i < n; ++i) {
      std::vector<double> w{w_at(i)};
      if (dims == 2) w.push_back(w_at(j));
      map.rate.push_back(loop_rate_at(request, robot_at(request, w, scale)));
    }
  return map;
}

bool has_loop(const RobustRequest& request) {
  return !request.controller || request.controller->linear_part(request.sample_period_s);
}

void set_controller(RobustRequest& request, std::shared_ptr<const Controller> controller,
                    const std::string& source, const std::string& flag) {
  const double T = controller->options().sample_period_s;
  const std::optional<LinearPart> part = controller->linear_part(0.0);
  if (!part && !(T > 0.0 && controller->linear_part(T)))
    throw input_error(source, flag, controller->name(),
                      "has no linear part (Controller::linear_part): no linearized loop to "
                      "bound");
  if (part && !part->sensors && part->compensator.A.rows() == 0 &&
      part->compensator.D.rows() == 2 && part->compensator.D.cols() == 6) {
    request.K = part->compensator.D;  // static state feedback: the polynomial proof
    request.controller.reset();
    return;
  }
  request.controller = std::move(controller);
}

LinearModel exact_upright_linearization(const RobotParams& p) {
  const auto ss = robust::upright_state_space(
      robust::upright_equations(robust::upright_params<double>(p)));
  LinearModel out;
  out.A = ss.A;
  out.B = ss.B;
  return out;
}

std::vector<ParameterRange> parse_parameter_ranges(const std::string& text,
                                                   const RobotParams& nominal,
                                                   const std::string& source,
                                                   const std::string& flag) {
  std::vector<ParameterRange> out;
  size_t start = 0;
  while (start <= text.size()) {
    const size_t end = std::min(text.find(',', start), text.size());
    const std::string item = text.substr(start, end - start);
    start = end + 1;
    const size_t eq = item.find('=');
    const std::string key = item.substr(0, eq);
    auto refuse = [&](const std::string& problem) {
      return input_error(source, flag, item.empty() ? text : item, problem);
    };
    if (eq == std::string::npos) throw refuse("expected KEY=±X%, KEY=±X or KEY=LO..HI");
    if (!find_robot_param(key)) throw refuse(unknown_robot_param_problem(key));
    robust::UprightParams<double> probe{};
    if (!robust::upright_slot(probe, key))
      throw refuse(
          "does not enter exact's upright linearization: varying it cannot change the margin");
    for (const ParameterRange& r : out)
      if (r.key == key) throw refuse("given twice");
    std::string value = item.substr(eq + 1);
    for (const std::string pm : {"±", "+-"})
      if (value.rfind(pm, 0) == 0) value = "pm" + value.substr(pm.size());
    const double p0 = nominal_of(nominal, key);
    ParameterRange r{key, 0.0, 0.0};
    char* rest = nullptr;
    if (value.rfind("pm", 0) == 0) {
      const bool percent = !value.empty() && value.back() == '%';
      const std::string number = value.substr(2, value.size() - 2 - (percent ? 1 : 0));
      const double x = std::strtod(number.c_str(), &rest);
      if (number.empty() || *rest || !std::isfinite(x) || x <= 0)
        throw refuse("the deviation must be a number > 0");
      r.minus = r.plus = percent ? std::abs(p0) * x / 100.0 : x;
    } else {
      const size_t dots = value.find("..");
      if (dots == std::string::npos) throw refuse("expected KEY=±X%, KEY=±X or KEY=LO..HI");
      const std::string lo_text = value.substr(0, dots), hi_text = value.substr(dots + 2);
      char* rest_hi = nullptr;
      const double lo = std::strtod(lo_text.c_str(), &rest),
                   hi = std::strtod(hi_text.c_str(), &rest_hi);
      if (lo_text.empty() || hi_text.empty() || *rest || *rest_hi || !std::isfinite(lo) ||
          !std::isfinite(hi))
        throw refuse("LO..HI must be two numbers");
      if (!(lo <= p0 && p0 <= hi && lo < hi))
        throw refuse("the interval must hold the nominal " + format_number(p0));
      r.minus = p0 - lo, r.plus = hi - p0;
    }
    if (const std::optional<std::string> problem = range_problem(r, p0)) throw refuse(*problem);
    out.push_back(r);
  }
  return out;
}

}  // namespace twip
