#pragma once
/// @file Trim: the equilibrium (steady motion) of any plant at an operating point, and the
/// plant's linearization there. Derivation and closed forms: docs/models.md, "Trim".
#include <string>

#include "twip/models/plant.hpp"
#include "twip/types.hpp"

namespace twip {

/// A steady motion: straight (or, on flat ground, circular) driving at constant speed.
struct OperatingPoint {
  double v_mps = 0.0;              ///< forward speed of O, m/s
  double heading_rate_radps = 0.0; ///< yaw rate, rad/s (> 0 turning left)
  double slope_rad = 0.0;          ///< ground slope; the motion is straight uphill along heading 0
  /// Constant loads (force at height, pitch torque); its ground_slope_rad is replaced by
  /// slope_rad.
  ExternalLoad load;
};

/// The equilibrium: y = [0, v, pitch, 0, 0, heading_rate] (s = heading = 0 at the instant the
/// motion is linearized about) and the voltages that hold it.
struct Trim {
  State y = State::Zero();
  Input u = Input::Zero();  ///< [V_R, V_L], V
  /// max(|v'| [m/s^2], |pitch''| [rad/s^2], |heading''| [rad/s^2]) at (y, u)
  double residual = 0.0;
  int iterations = 0;       ///< Newton steps taken
  ExternalLoad load;        ///< the load the trim holds against (slope included)
  double gravity_mps2 = 9.81;  ///< the plant's g (what an estimator about the trim reads)
};

/// Where a trim is asked for, so a refusal names it: "source: key: value: problem".
struct TrimRequest {
  OperatingPoint point;
  std::string source = "trim";
  std::string key = "operating point";
  std::string value;  ///< the point as the user wrote it ("" = printed from `point`)
};

/// Newton on (pitch, V_R, V_L) for v' = 0, pitch'' = 0, heading'' = 0 on plant.derivative_at,
/// its Jacobian from plant.linearize_about; converges to residual <= 1e-12.
/// @throws InputError naming the request when no equilibrium exists: a turn on a slope (the
///   slope's pull turns with the heading), the plant has no derivative_at (names the model),
///   no convergence, |pitch| >= pi/2, or a voltage beyond the robot's
///   motor_supply_voltage (when set).
Trim find_trim(const Plant& plant, const TrimRequest& request);

/// The trim's linearization x' = A x + B u, x = y - trim.y, u = V - trim.u (the plant's own,
/// analytic for the ODE models).
LinearModel linearize_at_trim(const Plant& plant, const Trim& trim);

/// "v=0.5,heading_rate=2,slope=0.035" of a point (every key, format_number).
std::string operating_point_text(const OperatingPoint& point);

}  // namespace twip
