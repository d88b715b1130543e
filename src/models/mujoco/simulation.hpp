#pragma once
// The MuJoCo side of the mujoco plant: owning handles of mjModel/mjData and the maps between
// MuJoCo's generalized coordinates and the canonical state (docs/conventions.md).
//
// qpos = [O (3, world), chassis quaternion (4), hinge_R, hinge_L]; qvel = [O' (3, world),
// chassis angular velocity (3, chassis frame), hinge rates (2)]. A hinge coordinate is the motor
// angle phi_i - pitch. Chassis orientation R = Rz(heading) Ry(pitch) Rx(roll).
#include <memory>
#include <optional>
#include <string>

#include <Eigen/Core>
#include <mujoco/mujoco.h>

#include "twip/models/mujoco_model.hpp"
#include "twip/models/plant.hpp"
#include "twip/models/robot_params.hpp"
#include "twip/types.hpp"

namespace twip::mujoco_detail {

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};

/// Chassis orientation angles (rad) and their rates (rad/s) from qpos/qvel; heading in
/// (-pi, pi].
struct ChassisMotion {
  double heading = 0, pitch = 0, roll = 0;
  double heading_rate = 0, pitch_rate = 0, roll_rate = 0;
  Eigen::Vector3d position, velocity;  ///< of O, world frame
  Eigen::Matrix3d rotation;            ///< chassis frame -> world
  Eigen::Vector3d angular_velocity;    ///< world frame
};
ChassisMotion chassis_motion(const mjModel* m, const mjData* d);

struct Simulation {
  std::unique_ptr<mjModel, ModelDeleter> model;
  std::unique_ptr<mjData, DataDeleter> data;     ///< the plant's state
  std::unique_ptr<mjData, DataDeleter> scratch;  ///< derivative_at's evaluations
  int chassis_body = -1;
  // What is already computed for data's current qpos/qvel; whoever changes them (or the
  // gravity) clears it. An observation computes the position and velocity stages for the
  // contacts, and the next Euler step (mj_step2) continues from them instead of repeating them.
  bool stage1_current = false;          ///< mj_step1's stages are those of qpos/qvel
  std::optional<ChassisMotion> motion;  ///< chassis_motion(model, data)
  void state_changed() {
    stage1_current = false;
    motion.reset();
  }
  /// MuJoCo's pipeline on data: it renormalizes the chassis quaternion in qpos (rounding), so
  /// the motion is read again afterwards. `full` = mj_forward, else mj_step1.
  void run_pipeline(bool full) {
    full ? mj_forward(model.get(), data.get()) : mj_step1(model.get(), data.get());
    stage1_current = true;
    motion.reset();
  }
  const ChassisMotion& current_motion() {
    if (!motion) motion = chassis_motion(model.get(), data.get());
    return *motion;
  }
};

/// Compiles the MJCF text (from memory). Throws std::runtime_error with MuJoCo's message.
std::unique_ptr<Simulation> load_simulation(const std::string& mjcf);

/// qpos/qvel from canonical y with O at height `axle_height_m` above (x, y) = 0, the wheels
/// rolling without slip about their contact on the plane (hinge rates from v and
/// heading_rate over the rolling radius (r + axle_height_m)/2: MuJoCo's contact point lies
/// midway between the wheel surface and the plane), roll zero.
void set_canonical(const RobotParams& p, const State& y, double axle_height_m, mjData* d);

/// set_canonical at the motion's axle height, then its contact state: roll (R = Rz Ry Rx),
/// side slip (O' = v a1 + lateral a2), angular velocity heading' z + pitch' a2 in the rolled
/// frame, and the creeps added to the rolling hinge rates.
void set_contact_state(const RobotParams& p, const MujocoSteadyMotion& motion, const State& y,
                       mjData* d);

/// Canonical dy/dt from qacc (after mj_forward), with s' = v.
State canonical_derivative(const mjModel* m, const mjData* d);

/// The largest horizontal speed of a wheel's material point at the contact straight below its
/// centre (midway between wheel surface and plane), m/s.
double wheel_slip_speed(const RobotParams& p, const mjModel* m, const mjData* d);

/// The deepest penetration over the current contacts (after mj_forward), m; 0 without contact.
double deepest_penetration(const mjData* d);

/// Sum of the contacts' normal forces (after mj_forward), N.
double contact_normal_force(const mjModel* m, const mjData* d);

/// Gravity tilted by the slope (ground rises along +x) and the chassis load as a force and
/// torque at the chassis COM (xfrc_applied of `chassis`), from the chassis pose in d.
void apply_load(const RobotParams& p, const ExternalLoad& load, mjModel* m, mjData* d,
                int chassis);

/// True once MuJoCo has reported a non-finite or huge qpos/qvel/qacc (it then resets its data).
bool went_bad(const mjData* d);

}  // namespace twip::mujoco_detail
