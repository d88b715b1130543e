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

/// Partial derivatives of generalized_load() with respect to pitch and heading (per rad): the
/// only coordinates a load depends on.
struct GeneralizedLoadJacobian {
  GeneralizedLoad d_pitch, d_heading;
};
GeneralizedLoadJacobian generalized_load_jacobian(const RobotParams& p, const State& y,
                                                  const ExternalLoad& load);

/// A planar model mass(pitch) * (a_s, a_pitch) = F(y, u) at any (y, u), for its Jacobian:
/// columns of dF and of the heading acceleration are [s, v, pitch, pitch_rate, heading,
/// heading_rate, V_R, V_L]. `accel` is the solved (a_s, a_pitch); pitch'' = pitch_sign a_pitch
/// (the paper's a_pitch is its tilt theta_p'' = -pitch'').
struct PlanarJacobianAbout {
  Eigen::Matrix2d mass, dmass_dpitch;
  Eigen::Vector2d accel;
  Eigen::Matrix<double, 2, 8> dF;
  Eigen::Matrix<double, 1, 8> dheading_accel;
  double pitch_sign = 1.0;
};

/// d accel = mass^-1 (dF - dmass/dpitch accel e_pitch^T), with the kinematic rows
/// s' = v, pitch' = pitch_rate, heading' = heading_rate: the exact Jacobian A, B.
LinearModel assemble_linearization_about(const PlanarJacobianAbout& planar);

}  // namespace twip::ode
