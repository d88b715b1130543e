// URDF of the robot, and the dispatch of `twip export` (twip/io/robot_description.hpp).
#include "twip/io/robot_description.hpp"

#include <stdexcept>

#include "twip/format.hpp"
#include "twip/models/mujoco_model.hpp"

namespace twip {
namespace {

// Numbers: format_number, the shortest text that reads back as the same double (the
// round-trip test compares exactly).

std::string inertial(double mass, const std::string& origin, double ixx, double iyy, double izz) {
  return "    <inertial>\n      <origin xyz=\"" + origin + "\" rpy=\"0 0 0\"/>\n      <mass value=\"" +
         format_number(mass) + "\"/>\n      <inertia ixx=\"" + format_number(ixx) + "\" ixy=\"0\" ixz=\"0\" iyy=\"" +
         format_number(iyy) + "\" iyz=\"0\" izz=\"" + format_number(izz) + "\"/>\n    </inertial>\n";
}

/// A wheel: URDF cylinders lie along z, rolled by pi/2 about x to lie along the axle (y).
std::string wheel_link(const RobotParams& p, const std::string& side) {
  const std::string cylinder = "      <origin xyz=\"0 0 0\" rpy=\"1.5707963267948966 0 0\"/>\n"
                               "      <geometry><cylinder radius=\"" + format_number(p.wheel_radius) +
                               "\" length=\"" + format_number(0.2 * p.wheel_radius) + "\"/></geometry>\n";
  return "  <link name=\"wheel_" + side + "\">\n" +
         inertial(p.wheel_mass, "0 0 0", p.wheel_inertia / 2, p.wheel_inertia, p.wheel_inertia / 2) +
         "    <visual>\n" + cylinder + "    </visual>\n    <collision>\n" + cylinder +
         "    </collision>\n  </link>\n";
}

std::string wheel_joint(const std::string& side, double y_m) {
  return "  <joint name=\"wheel_" + side + "\" type=\"continuous\">\n    <parent link=\"chassis\"/>\n"
         "    <child link=\"wheel_" + side + "\"/>\n    <origin xyz=\"0 " + format_number(y_m) +
         " 0\" rpy=\"0 0 0\"/>\n    <axis xyz=\"0 1 0\"/>\n  </joint>\n";
}

}  // namespace

std::string robot_urdf(const RobotParams& p) {
  const double half_track = 0.5 * p.wheel_track;
  return "<?xml version=\"1.0\"?>\n"
         "<!-- twip robot (docs/conventions.md frames): chassis frame at the axle midpoint, x\n"
         "     forward, y to the left wheel, z up; the axle is wheel_radius = " + format_number(p.wheel_radius) +
         " m above\n     the ground at rest. Motors (not modelled by URDF): k_m = " +
         format_number(p.motor_torque_constant) + " N m/A, k_e = " + format_number(p.motor_back_emf_constant) +
         " V s/rad,\n     R = " + format_number(p.motor_resistance) + " ohm, between chassis and wheel. g = " +
         format_number(p.gravity) + " m/s^2. -->\n"
         "<robot name=\"twip\">\n"
         "  <!-- A floating base: the chassis moves freely above the world (MuJoCo's URDF import\n"
         "       makes the joint a freejoint; without it the root link is welded in place). -->\n"
         "  <link name=\"world\"/>\n"
         "  <joint name=\"base\" type=\"floating\">\n    <parent link=\"world\"/>\n"
         "    <child link=\"chassis\"/>\n    <origin xyz=\"0 0 " + format_number(p.wheel_radius) +
         "\" rpy=\"0 0 0\"/>\n  </joint>\n"
         "  <link name=\"chassis\">\n" +
         inertial(p.chassis_mass, "0 0 " + format_number(p.com_height), p.chassis_roll_inertia,
                  p.chassis_pitch_inertia, p.chassis_yaw_inertia) +
         "    <visual>\n      <origin xyz=\"0 0 " + format_number(p.com_height) + "\" rpy=\"0 0 0\"/>\n"
         "      <geometry><box size=\"" + format_number(0.5 * p.wheel_radius) + " " +
         format_number(0.8 * p.wheel_track) + " " + format_number(2 * p.com_height) + "\"/></geometry>\n"
         "    </visual>\n  </link>\n" +
         wheel_link(p, "R") + wheel_link(p, "L") + wheel_joint("R", -half_track) +
         wheel_joint("L", half_track) + "</robot>\n";
}

const std::vector<std::string>& robot_description_formats() {
  static const std::vector<std::string> names{"urdf", "mjcf"};
  return names;
}

std::string robot_description(const RobotParams& params, const std::string& format) {
  if (format == "urdf") return robot_urdf(params);
  if (format == "mjcf") return mujoco_mjcf(params, MujocoOptions{});
  throw std::invalid_argument("robot_description: unknown format " + format);
}

}  // namespace twip
