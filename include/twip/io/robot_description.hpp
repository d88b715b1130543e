#pragma once
/// @file The robot as a description file for other tools: URDF (ROS/RViz, Drake, Pinocchio)
/// and MJCF (MuJoCo: the `mujoco` plant's own document, mujoco_mjcf).
#include <string>
#include <vector>

#include "twip/models/robot_params.hpp"

namespace twip {

/// URDF 1.0 of the robot with the geometry of the `full` model (src/models/full/robot_bodies.cpp):
/// link "chassis" with its frame at the axle midpoint O (x forward, y along the axle to the
/// left wheel, z up), its COM com_height above O, central inertia diag(roll, pitch, yaw);
/// links "wheel_R" / "wheel_L" at y = -/+ wheel_track/2 on continuous joints about +y (the
/// motor angle phi_i - pitch), mass wheel_mass, spin inertia wheel_inertia about y and
/// wheel_inertia/2 diametral; cylinder visual and collision of radius wheel_radius (width
/// 0.2 wheel_radius, as the mujoco model's cylinder). The chassis is the root (a floating
/// base for the tools); the motors are not described (URDF has no DC-motor model: their
/// constants are in a comment). Numbers print in the shortest form that reads back exactly.
std::string robot_urdf(const RobotParams& params);

/// "urdf", "mjcf": the formats of `twip export`.
const std::vector<std::string>& robot_description_formats();

/// The document of `format` (one of robot_description_formats()): robot_urdf, or mujoco_mjcf
/// with default MujocoOptions (sphere wheel contact, 1 ms Euler step).
std::string robot_description(const RobotParams& params, const std::string& format);

}  // namespace twip
