#pragma once
// Generalized forces of an ExternalLoad on the reduced coordinates (s, pitch, heading),
// shared by the ODE models so that a disturbance acts on each in the same physical way.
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

}  // namespace twip::ode
