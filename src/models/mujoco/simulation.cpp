// MuJoCo handles and the coordinate maps of the mujoco plant (simulation.hpp).
#include "simulation.hpp"

#include <cmath>
#include <mutex>
#include <stdexcept>

#include <Eigen/Dense>
#include <Eigen/Geometry>

namespace twip::mujoco_detail {
namespace {

// MuJoCo's default error handler exits the process; its warnings print to stdout. A run's
// failure must be an exception and its output ours: errors throw, warnings are read from
// mjData::warning (went_bad). These are MuJoCo's process-wide hooks, set once.
void throw_mujoco_error(const char* message) { throw std::runtime_error(std::string("MuJoCo: ") + message); }
void ignore_mujoco_warning(const char*) {}

void install_handlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_error = throw_mujoco_error;
    mju_user_warning = ignore_mujoco_warning;
  });
}

Eigen::Vector3d to_vector(const mjtNum* v) { return {v[0], v[1], v[2]}; }

/// R = Rz(heading) Ry(pitch) as a MuJoCo quaternion (w, x, y, z).
void heading_pitch_quaternion(double heading, double pitch, mjtNum* quat) {
  const double ch = std::cos(heading / 2), sh = std::sin(heading / 2);
  const double cp = std::cos(pitch / 2), sp = std::sin(pitch / 2);
  // (ch, 0, 0, sh) * (cp, 0, sp, 0)
  quat[0] = ch * cp;
  quat[1] = -sh * sp;
  quat[2] = ch * sp;
  quat[3] = sh * cp;
}

/// The basis in which omega = heading' z + pitch' e2 + roll' b (ZYX angle rates): columns
/// z, e2 = Rz(heading) y, b = R x (the chassis forward axis).
Eigen::Matrix3d angle_rate_basis(double heading, const Eigen::Matrix3d& rotation) {
  Eigen::Matrix3d basis;
  basis.col(0) = Eigen::Vector3d::UnitZ();
  basis.col(1) = Eigen::Vector3d(-std::sin(heading), std::cos(heading), 0.0);
  basis.col(2) = rotation.col(0);
  return basis;
}

}  // namespace

std::unique_ptr<Simulation> load_simulation(const std::string& mjcf) {
  install_handlers();
  auto vfs = std::make_unique<mjVFS>();  // ~2 MB: on the heap
  mj_defaultVFS(vfs.get());
  const char* file = "twip.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), file, static_cast<int>(mjcf.size())) != 0)
    throw std::runtime_error("MuJoCo: cannot create the in-memory MJCF file");
  const int index = mj_findFileVFS(vfs.get(), file);
  std::copy(mjcf.begin(), mjcf.end(), static_cast<char*>(vfs->filedata[index]));
  char error[1000] = "";
  mjModel* raw = nullptr;
  {
    static std::mutex parser;  // MuJoCo keeps the last parsed model in a global (mj_saveLastXML)
    const std::lock_guard<std::mutex> lock(parser);
    raw = mj_loadXML(file, vfs.get(), error, sizeof error);
  }
  mj_deleteVFS(vfs.get());
  if (!raw) throw std::runtime_error(std::string("MuJoCo: cannot compile the robot: ") + error);
  auto sim = std::make_unique<Simulation>();
  sim->model.reset(raw);
  sim->data.reset(mj_makeData(raw));
  sim->scratch.reset(mj_makeData(raw));
  sim->chassis_body = mj_name2id(raw, mjOBJ_BODY, "chassis");
  return sim;
}

ChassisMotion chassis_motion(const mjModel*, const mjData* d) {
  ChassisMotion c;
  mjtNum mat[9];
  mju_quat2Mat(mat, d->qpos + 3);
  c.rotation = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(mat);
  const Eigen::Vector3d forward = c.rotation.col(0);
  c.heading = std::atan2(forward.y(), forward.x());
  c.pitch = std::atan2(-forward.z(), std::hypot(forward.x(), forward.y()));
  const Eigen::Vector3d up = c.rotation.col(2);
  const Eigen::Vector3d e2(-std::sin(c.heading), std::cos(c.heading), 0.0);
  c.roll = std::asin(std::clamp(up.dot(e2) * -1.0, -1.0, 1.0));
  c.position = to_vector(d->qpos);
  c.velocity = to_vector(d->qvel);
  c.angular_velocity = c.rotation * to_vector(d->qvel + 3);
  const Eigen::Vector3d rates =
      angle_rate_basis(c.heading, c.rotation).partialPivLu().solve(c.angular_velocity);
  c.heading_rate = rates[0];
  c.pitch_rate = rates[1];
  c.roll_rate = rates[2];
  return c;
}

void set_canonical(const RobotParams& p, const State& y, double axle_height_m, mjData* d) {
  const double r = p.wheel_radius, half_track = 0.5 * p.wheel_track;
  const double heading = y[kHeading], pitch = y[kPitch];
  d->qpos[0] = 0.0;
  d->qpos[1] = 0.0;
  d->qpos[2] = axle_height_m;
  heading_pitch_quaternion(heading, pitch, d->qpos + 3);
  d->qpos[7] = (y[kS] + half_track * heading) / r - pitch;
  d->qpos[8] = (y[kS] - half_track * heading) / r - pitch;
  const Eigen::Vector3d a1(std::cos(heading), std::sin(heading), 0.0);
  const Eigen::Vector3d e2(-std::sin(heading), std::cos(heading), 0.0);
  const Eigen::Vector3d omega = y[kHeadingRate] * Eigen::Vector3d::UnitZ() + y[kPitchRate] * e2;
  mjtNum mat[9];
  mju_quat2Mat(mat, d->qpos + 3);
  const Eigen::Matrix3d rotation = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(mat);
  const Eigen::Vector3d velocity = y[kV] * a1, omega_local = rotation.transpose() * omega;
  for (int i = 0; i < 3; ++i) {
    d->qvel[i] = velocity[i];
    d->qvel[3 + i] = omega_local[i];
  }
  // Rolling without slip about MuJoCo's contact point, midway between the wheel's surface and
  // the plane: the rolling radius is r minus half the penetration, not r.
  const double rolling_radius = 0.5 * (p.wheel_radius + axle_height_m);
  d->qvel[6] = (y[kV] + half_track * y[kHeadingRate]) / rolling_radius - y[kPitchRate];
  d->qvel[7] = (y[kV] - half_track * y[kHeadingRate]) / rolling_radius - y[kPitchRate];
}

State canonical_derivative(const mjModel* m, const mjData* d) {
  const ChassisMotion c = chassis_motion(m, d);
  const Eigen::Vector3d a1(std::cos(c.heading), std::sin(c.heading), 0.0);
  const Eigen::Vector3d e2(-std::sin(c.heading), std::cos(c.heading), 0.0);
  const Eigen::Vector3d acceleration = to_vector(d->qacc);
  const Eigen::Vector3d angular_acceleration = c.rotation * to_vector(d->qacc + 3);
  // omega' = heading'' z + pitch'' e2 + roll'' b + pitch' e2' + roll' b', with
  // e2' = heading' z x e2 = -heading' a1 and b' = omega x b.
  const Eigen::Vector3d b = c.rotation.col(0);
  const Eigen::Vector3d known = angular_acceleration + c.pitch_rate * c.heading_rate * a1 -
                                c.roll_rate * c.angular_velocity.cross(b);
  const Eigen::Vector3d second = angle_rate_basis(c.heading, c.rotation).partialPivLu().solve(known);
  State dy;
  dy[kS] = c.velocity.dot(a1);
  dy[kV] = acceleration.dot(a1) + c.heading_rate * c.velocity.dot(e2);  // v = O' . a1
  dy[kPitch] = c.pitch_rate;
  dy[kPitchRate] = second[1];
  dy[kHeading] = c.heading_rate;
  dy[kHeadingRate] = second[0];
  return dy;
}

double wheel_slip_speed(const RobotParams& p, const mjModel* m, const mjData* d) {
  const ChassisMotion c = chassis_motion(m, d);
  const Eigen::Vector3d axle = c.rotation.col(1);
  double worst = 0.0;
  for (int wheel = 0; wheel < 2; ++wheel) {
    const double side = wheel == 0 ? -1.0 : 1.0;  // right wheel at -D/2 along the axle
    const Eigen::Vector3d offset = side * 0.5 * p.wheel_track * axle;
    const Eigen::Vector3d centre_velocity = c.velocity + c.angular_velocity.cross(offset);
    const Eigen::Vector3d spin = c.angular_velocity + d->qvel[6 + wheel] * axle;
    // The material point at MuJoCo's contact straight below the centre: midway between the
    // wheel's surface and the plane.
    const double depth = 0.5 * (p.wheel_radius + c.position.z() + offset.z());
    const Eigen::Vector3d point_velocity =
        centre_velocity + spin.cross(Eigen::Vector3d(0, 0, -depth));
    worst = std::max(worst, std::hypot(point_velocity.x(), point_velocity.y()));
  }
  return worst;
}

double deepest_penetration(const mjData* d) {
  double deepest = 0.0;
  for (int i = 0; i < d->ncon; ++i) deepest = std::max(deepest, -d->contact[i].dist);
  return deepest;
}

double contact_normal_force(const mjModel* m, const mjData* d) {
  double total = 0.0;
  for (int i = 0; i < d->ncon; ++i) {
    mjtNum force[6];
    mj_contactForce(m, d, i, force);
    total += force[0];
  }
  return total;
}

/// Gravity tilted by the slope (ground rises along +x) and the chassis load as a force and
/// torque at the chassis COM (MuJoCo's xfrc_applied): the force F a1 acts at O + h b3, the
/// torque about the horizontal axle direction.
void apply_load(const RobotParams& p, const ExternalLoad& load, mjModel* m, mjData* d,
                int chassis) {
  m->opt.gravity[0] = -p.gravity * std::sin(load.ground_slope_rad);
  m->opt.gravity[1] = 0.0;
  m->opt.gravity[2] = -p.gravity * std::cos(load.ground_slope_rad);
  mjtNum* wrench = d->xfrc_applied + 6 * chassis;
  for (int i = 0; i < 6; ++i) wrench[i] = 0.0;
  if (load.force_N == 0.0 && load.pitch_torque_Nm == 0.0) return;
  const ChassisMotion c = chassis_motion(m, d);
  const Eigen::Vector3d a1(std::cos(c.heading), std::sin(c.heading), 0.0);
  const Eigen::Vector3d a2(-std::sin(c.heading), std::cos(c.heading), 0.0);
  const Eigen::Vector3d force = load.force_N * a1;
  const Eigen::Vector3d lever = (load.force_height_m - p.com_height) * c.rotation.col(2);
  const Eigen::Vector3d torque = lever.cross(force) + load.pitch_torque_Nm * a2;
  for (int i = 0; i < 3; ++i) {
    wrench[i] = force[i];
    wrench[3 + i] = torque[i];
  }
}

bool went_bad(const mjData* d) {
  return d->warning[mjWARN_BADQPOS].number > 0 || d->warning[mjWARN_BADQVEL].number > 0 ||
         d->warning[mjWARN_BADQACC].number > 0;
}

}  // namespace twip::mujoco_detail
