#pragma once
// What the integral-action tests share (test_lqi*.cpp, test_lqg*.cpp, test_kalman.cpp): the
// lqr kind's Bryson weights and the two constant disturbances integral action must hold.
#include <array>

#include <Eigen/Core>

#include "twip/sim/simulate.hpp"

namespace twip::testing {

/// Bryson's rule (docs/control.md): s 5 cm, v 0.5 m/s, pitch 0.1 rad, ... and 12 V per motor.
inline Eigen::Matrix<double, 6, 6> bryson_Q() {
  return Eigen::Matrix<double, 6, 1>(400, 4, 100, 1, 100, 1).asDiagonal();
}
inline Eigen::Matrix2d bryson_R() { return Eigen::Vector2d(1.0 / 144, 1.0 / 144).asDiagonal(); }

/// 20 s from rest on a 0.05 rad slope, and on flat ground under a 0.05 N m chassis torque
/// from t = 0 (0.1 s output).
inline std::array<Scenario, 2> constant_disturbances() {
  Scenario slope;
  slope.duration_s = 20.0;
  slope.output_period_s = 0.1;
  slope.ground_slope_rad = 0.05;
  Scenario torque = slope;
  torque.ground_slope_rad = 0.0;
  Disturbance step;
  step.kind = Disturbance::Kind::torque_step;
  step.torque_Nm = 0.05;
  torque.disturbances.push_back(step);
  return {slope, torque};
}

}  // namespace twip::testing
