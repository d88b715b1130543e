#pragma once
// Pieces shared by the ODE models: generalized forces of an ExternalLoad on (s, pitch,
// heading), so a disturbance acts on each in the same physical way, and the assembly of an
// upright linearization from its planar Jacobian.
#include <Eigen/Core>

#include "twip/models/plant.hpp"

namespace twip::ode {

/// Generalized forces (virtual work) of `load` beyond nominal gravity g(-z):
/// (Q_s [N], Q_pitch [N m], Q_heading [N m]) at canonical state y.
struct GeneralizedLoad {
  double forward_N = 0.0;
  double pitch_Nm = 0.0;
  double heading_Nm = 0.0;
};

GeneralizedLoad generalized_load(const RobotParams& p, const State& y, const ExternalLoad& load);

/// Jacobian columns of the planar right-hand sides F = (F_s, F_pitch) of
/// mass * (s'', pitch'') = F, at upright rest.
struct PlanarJacobian {
  Eigen::Matrix2d mass;
  Eigen::Vector2d dF_dv, dF_dpitch, dF_dpitch_rate, dF_dV;  ///< dF_dV: per motor volt
};

/// Linearization with the planar part from `planar` and the heading pair
/// heading'' = yaw_damping heading' + yaw_gain (V_R - V_L).
LinearModel assemble_linearization(const PlanarJacobian& planar, double yaw_damping,
                                   double yaw_gain);

}  // namespace twip::ode
