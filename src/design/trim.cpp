// Trim by Newton on (pitch, V_R, V_L): three unknowns, three steady-motion equations.
#include "twip/design/trim.hpp"

#include <cmath>

#include <Eigen/Dense>

#include "twip/errors.hpp"
#include "twip/format.hpp"

namespace twip {
namespace {

using Unknowns = Eigen::Vector3d;  ///< (pitch, V_R, V_L)

State trim_state(const OperatingPoint& point, double pitch) {
  State y = State::Zero();
  y[kV] = point.v_mps;
  y[kPitch] = pitch;
  y[kHeadingRate] = point.heading_rate_radps;
  return y;
}

/// (v', pitch'', heading'') at the unknowns: zero at the trim.
Eigen::Vector3d steady_residual(const Plant& plant, const OperatingPoint& point,
                                const ExternalLoad& load, const Unknowns& x) {
  const State dy = plant.derivative_at(trim_state(point, x[0]), Input(x[1], x[2]), load);
  return {dy[kV], dy[kPitchRate], dy[kHeadingRate]};
}

/// d(v', pitch'', heading'')/d(pitch, V_R, V_L): rows of the plant's own linearization at the
/// unknowns (analytic for the ODE models, central differences otherwise).
Eigen::Matrix3d steady_jacobian(const Plant& plant, const OperatingPoint& point,
                                const ExternalLoad& load, const Unknowns& x) {
  const LinearModel lin = plant.linearize_about(trim_state(point, x[0]), Input(x[1], x[2]), load);
  Eigen::Matrix3d J;
  const int rows[3] = {kV, kPitchRate, kHeadingRate};
  for (int i = 0; i < 3; ++i)
    J.row(i) << lin.A(rows[i], kPitch), lin.B(rows[i], kVR), lin.B(rows[i], kVL);
  return J;
}

[[noreturn]] void refuse(const TrimRequest& request, const std::string& model,
                         const std::string& problem) {
  const std::string value =
      request.value.empty() ? operating_point_text(request.point) : request.value;
  throw input_error(request.source, request.key, value,
                    "no equilibrium of the " + model + " model: " + problem);
}

/// Newton with step halving on the residual norm. Throws (refuse) on no convergence.
Unknowns solve_steady(const Plant& plant, const TrimRequest& request, const ExternalLoad& load,
                      int& iterations) {
  constexpr int kMaxIterations = 60;
  constexpr double kTolerance = 1e-12;  // the residual the issue asks for
  Unknowns x = Unknowns::Zero();
  Eigen::Vector3d f = steady_residual(plant, request.point, load, x);
  for (iterations = 0; iterations < kMaxIterations; ++iterations) {
    if (!f.allFinite()) break;
    if (f.cwiseAbs().maxCoeff() <= kTolerance) return x;
    const Eigen::Matrix3d J = steady_jacobian(plant, request.point, load, x);
    const Unknowns step = J.fullPivLu().solve(-f);
    if (!step.allFinite()) break;
    // Halve until the residual decreases; a full step that overshoots pitch past the
    // horizontal is halved too (the equations are periodic in pitch).
    double scale = 1.0;
    Unknowns next = x + step;
    Eigen::Vector3d f_next = steady_residual(plant, request.point, load, next);
    while ((!f_next.allFinite() || f_next.norm() >= f.norm()) && scale > 1e-4) {
      scale /= 2;
      next = x + scale * step;
      f_next = steady_residual(plant, request.point, load, next);
    }
    if (scale <= 1e-4 && f.cwiseAbs().maxCoeff() <= 1e3 * kTolerance) return x;  // at round-off
    x = next;
    f = f_next;
  }
  refuse(request, plant.name(),
         "Newton did not converge (residual " + format_number(f.cwiseAbs().maxCoeff()) +
             " after " + std::to_string(iterations) + " steps)");
}

void require_steady(const TrimRequest& request, const std::string& model) {
  const OperatingPoint& p = request.point;
  if (!std::isfinite(p.v_mps) || !std::isfinite(p.heading_rate_radps) ||
      !(std::abs(p.slope_rad) < M_PI / 2))
    refuse(request, model, "v and heading_rate must be finite and |slope| < pi/2 rad");
  if (p.slope_rad != 0.0 && p.heading_rate_radps != 0.0)
    refuse(request, model,
           "a turn on a slope is not steady (the slope's pull turns with the heading); use "
           "slope = 0 or heading_rate = 0");
}

}  // namespace

std::string operating_point_text(const OperatingPoint& point) {
  return "v=" + format_number(point.v_mps) + ",heading_rate=" +
         format_number(point.heading_rate_radps) + ",slope=" + format_number(point.slope_rad);
}

Trim find_trim(const Plant& plant, const TrimRequest& request) {
  require_steady(request, plant.name());
  Trim trim;
  trim.load = request.point.load;
  trim.load.ground_slope_rad = request.point.slope_rad;
  trim.gravity_mps2 = plant.params().gravity;
  Unknowns x;
  try {
    x = solve_steady(plant, request, trim.load, trim.iterations);
  } catch (const SimulationError& e) {
    refuse(request, plant.name(), std::string("its state derivative is not available (") +
                                      e.what() + "), so it has no trim");
  }
  if (!(std::abs(x[0]) < M_PI / 2))
    refuse(request, plant.name(),
           "the only balance found has the chassis below the axle (pitch " +
               format_number(x[0]) + " rad)");
  trim.y = trim_state(request.point, x[0]);
  trim.u = Input(x[1], x[2]);
  trim.residual = steady_residual(plant, request.point, trim.load, x).cwiseAbs().maxCoeff();
  const double peak = trim.u.cwiseAbs().maxCoeff();
  const double supply_V = plant.params().motor_supply_voltage;  // 0 = unlimited
  if (supply_V > 0 && peak > supply_V)
    refuse(request, plant.name(),
           "it needs " + format_number(peak) + " V, beyond the supply of " +
               format_number(supply_V) + " V (motor_supply_voltage)");
  return trim;
}

LinearModel linearize_at_trim(const Plant& plant, const Trim& trim) {
  return plant.linearize_about(trim.y, trim.u, trim.load);
}

}  // namespace twip
