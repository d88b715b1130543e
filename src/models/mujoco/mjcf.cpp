// MJCF generation for the mujoco plant, and the checks of its options.
#include <string>

#include "twip/errors.hpp"
#include "twip/format.hpp"
#include "twip/models/mujoco_model.hpp"

namespace twip {
namespace {

/// Shortest text that reads back as the same double (MJCF is text): format_number.
std::string exact(double value) { return format_number(value); }

bool known(const std::vector<std::string>& names, const std::string& name) {
  for (const std::string& n : names)
    if (n == name) return true;
  return false;
}

std::string list_text(const std::vector<double>& values) {
  std::string text;
  for (double v : values) text += (text.empty() ? "" : " ") + format_number(v);
  return "[" + text + "]";
}

/// The contact attributes every wheel and the ground carry (MuJoCo mixes a pair's values:
/// equal on both sides, they are used as given).
std::string contact_attributes(const MujocoOptions& o) {
  return "condim=\"3\" friction=\"" + exact(o.friction) + " 0 0\" solref=\"" +
         exact(o.solref[0]) + " " + exact(o.solref[1]) + "\" solimp=\"" + exact(o.solimp[0]) +
         " " + exact(o.solimp[1]) + " " + exact(o.solimp[2]) + " 0.5 2\"";
}

/// The actuator's viscous friction on the hinge (docs/actuator.md): eta N^2 b_m + b_b,
/// N m s/rad, as MuJoCo's joint damping (a torque -b q', the same law). None by default.
std::string joint_damping(const RobotParams& p) {
  const double N = p.gear_ratio, damping = p.gear_efficiency * N * p.motor_viscous_friction * N +
                                           p.bearing_viscous_friction;
  return damping == 0.0 ? "" : " damping=\"" + exact(damping) + "\"";
}

/// One wheel body: hinge about the chassis axle (+y), spin inertia I_w, diametral I_w/2.
std::string wheel_body(const RobotParams& p, const MujocoOptions& o, const std::string& side,
                       double y_m) {
  const double r = p.wheel_radius, half_width = 0.1 * r;
  const std::string shape =
      o.contact == "cylinder"
          ? "type=\"cylinder\" fromto=\"0 " + exact(-half_width) + " 0 0 " + exact(half_width) +
                " 0\" size=\"" + exact(r) + "\""
          : "type=\"sphere\" size=\"" + exact(r) + "\"";
  return "      <body name=\"wheel_" + side + "\" pos=\"0 " + exact(y_m) + " 0\">\n" +
         "        <joint name=\"wheel_" + side + "\" type=\"hinge\" axis=\"0 1 0\"" +
         joint_damping(p) + "/>\n" +
         "        <inertial pos=\"0 0 0\" mass=\"" + exact(p.wheel_mass) + "\" diaginertia=\"" +
         exact(p.wheel_inertia / 2) + " " + exact(p.wheel_inertia) + " " +
         exact(p.wheel_inertia / 2) + "\"/>\n" + "        <geom name=\"wheel_" + side + "\" " +
         shape + " contype=\"1\" conaffinity=\"0\" " + contact_attributes(o) + "/>\n" +
         "      </body>\n";
}

/// tau = eta N clamp((k_m/R) V - (k_m k_e/R) N q', +-k_m i_max) on the hinge, q' = phi_i' -
/// pitch' (the wheel's rate relative to the chassis): the actuator law of docs/actuator.md
/// without friction (its viscous part is the joint's damping) or dead band (refused by
/// MujocoModel). The current limit is MuJoCo's force range: clamping eta N tau_m to
/// +-eta N k_m i_max is clamping tau_m to +-k_m i_max.
std::string motor(const RobotParams& p, const std::string& side) {
  const double N = p.gear_ratio, gear = p.gear_efficiency * N;
  const double gain = gear * (p.motor_torque_constant / p.motor_resistance);
  const double limit = gear * p.motor_torque_constant * p.motor_current_limit;
  const std::string force_range =
      p.motor_current_limit > 0.0
          ? "forcelimited=\"true\" forcerange=\"" + exact(-limit) + " " + exact(limit) + "\""
          : "forcelimited=\"false\"";
  return "    <general name=\"motor_" + side + "\" joint=\"wheel_" + side +
         "\" ctrllimited=\"false\" " + force_range + " gaintype=\"fixed\" gainprm=\"" +
         exact(gain) + "\" biastype=\"affine\" biasprm=\"0 0 " +
         exact(-gain * p.motor_back_emf_constant * N) + "\"/>\n";
}

}  // namespace

const std::vector<std::string>& mujoco_integrators() {
  static const std::vector<std::string> names{"euler", "rk4"};
  return names;
}

const std::vector<std::string>& mujoco_contact_shapes() {
  static const std::vector<std::string> names{"sphere", "cylinder"};
  return names;
}

void validate_mujoco_options(const MujocoOptions& o, const std::string& source,
                             const KeyNamer& key_of) {
  if (!(o.timestep_s > 0.0 && o.timestep_s <= 0.01))
    throw input_error(source, key_name(key_of, "mujoco_timestep"), format_number(o.timestep_s),
                      "must be in (0, 0.01] s");
  if (!known(mujoco_integrators(), o.integrator))
    throw input_error(source, key_name(key_of, "mujoco_integrator"), o.integrator,
                      "unknown; expected " + one_of(mujoco_integrators()));
  if (!known(mujoco_contact_shapes(), o.contact))
    throw input_error(source, key_name(key_of, "mujoco_contact"), o.contact,
                      "unknown; expected " + one_of(mujoco_contact_shapes()));
  if (!(o.friction > 0.0 && o.friction <= 100.0))
    throw input_error(source, key_name(key_of, "mujoco_friction"), format_number(o.friction),
                      "must be in (0, 100]");
  const std::vector<double>& ref = o.solref;
  // MuJoCo silently raises a time constant below 2 steps to 2 steps: refused instead, so the
  // contact used is the one asked for.
  if (ref.size() != 2 || !(ref[0] >= 2.0 * o.timestep_s && ref[0] <= 1.0) ||
      !(ref[1] > 0.0 && ref[1] <= 100.0))
    throw input_error(source, key_name(key_of, "mujoco_solref"), list_text(ref),
                      "needs [time constant in [2 timesteps = " +
                          format_number(2.0 * o.timestep_s) + ", 1] s, damping ratio in (0, 100]]");
  const std::vector<double>& imp = o.solimp;
  if (imp.size() != 3 || !(imp[0] > 0.0 && imp[0] <= imp[1] && imp[1] < 1.0) ||
      !(imp[2] > 0.0 && imp[2] <= 1.0))
    throw input_error(source, key_name(key_of, "mujoco_solimp"), list_text(imp),
                      "needs [d_min, d_max, width] with 0 < d_min <= d_max < 1 and width in (0, 1] m");
}

std::string mujoco_mjcf(const RobotParams& p, const MujocoOptions& o) {
  const double half_track = 0.5 * p.wheel_track;
  return "<mujoco model=\"twip\">\n"
         "  <compiler angle=\"radian\" inertiafromgeom=\"false\"/>\n"
         "  <option timestep=\"" + exact(o.timestep_s) + "\" integrator=\"" +
         (o.integrator == "rk4" ? "RK4" : "Euler") + "\" gravity=\"0 0 " + exact(-p.gravity) +
         "\" cone=\"pyramidal\"/>\n"
         "  <worldbody>\n"
         "    <geom name=\"ground\" type=\"plane\" size=\"0 0 1\" contype=\"0\" conaffinity=\"1\" " +
         contact_attributes(o) + "/>\n"
         "    <body name=\"chassis\" pos=\"0 0 " + exact(p.wheel_radius) + "\">\n"
         "      <freejoint name=\"chassis\"/>\n"
         "      <inertial pos=\"0 0 " + exact(p.com_height) + "\" mass=\"" + exact(p.chassis_mass) +
         "\" diaginertia=\"" + exact(p.chassis_roll_inertia) + " " +
         exact(p.chassis_pitch_inertia) + " " + exact(p.chassis_yaw_inertia) + "\"/>\n" +
         // What a viewer shows of the chassis: the URDF export's box, no contact and (with
         // inertiafromgeom false) no mass, so the dynamics are the inertial line's alone.
         "      <geom name=\"chassis\" type=\"box\" pos=\"0 0 " + exact(p.com_height) +
         "\" size=\"" + exact(0.25 * p.wheel_radius) + " " + exact(0.4 * p.wheel_track) + " " +
         exact(p.com_height) + "\" contype=\"0\" conaffinity=\"0\" group=\"1\" " +
         "rgba=\"0.6 0.6 0.7 1\"/>\n" +
         wheel_body(p, o, "R", -half_track) + wheel_body(p, o, "L", half_track) +
         "    </body>\n"
         "  </worldbody>\n"
         "  <actuator>\n" + motor(p, "R") + motor(p, "L") +
         "  </actuator>\n"
         "</mujoco>\n";
}

}  // namespace twip
