#pragma once
/// @file Canonical state, input and linear-model types (docs/conventions.md).
#include <Eigen/Core>

#include <array>
#include <string>

namespace twip {

/// Canonical controller state y = [s, v, pitch, pitch_rate, heading, heading_rate]
/// in (m, m/s, rad, rad/s, rad, rad/s). pitch > 0 leans forward; heading > 0 is a left turn.
using State = Eigen::Matrix<double, 6, 1>;
/// Motor voltages u = [V_R, V_L] in volts. V_i > 0 drives wheel i forward relative to the chassis.
using Input = Eigen::Matrix<double, 2, 1>;
using StateMatrix = Eigen::Matrix<double, 6, 6>;
using InputMatrix = Eigen::Matrix<double, 6, 2>;
/// State-feedback gain, u = -K y; rows V_R, V_L.
using GainMatrix = Eigen::Matrix<double, 2, 6>;

/// Index of each canonical state, so code reads `y[kPitch]` rather than `y[2]`.
enum StateIndex : int { kS = 0, kV = 1, kPitch = 2, kPitchRate = 3, kHeading = 4, kHeadingRate = 5 };
enum InputIndex : int { kVR = 0, kVL = 1 };

inline const std::array<std::string, 6>& state_names() {
  static const std::array<std::string, 6> names{"s", "v", "pitch", "pitch_rate", "heading",
                                                "heading_rate"};
  return names;
}
inline const std::array<std::string, 2>& input_names() {
  static const std::array<std::string, 2> names{"V_R", "V_L"};
  return names;
}

/// Linearization x' = A x + B u about an operating point, in canonical coordinates.
struct LinearModel {
  StateMatrix A = StateMatrix::Zero();  ///< 6x6
  InputMatrix B = InputMatrix::Zero();  ///< 6x2
};

}  // namespace twip
