// The raw MuJoCo loop (raw_mujoco.hpp).
#include "raw_mujoco.hpp"

#include <cmath>
#include <stdexcept>

#include "../../src/models/mujoco/simulation.hpp"
#include "../support/process_cpu.hpp"
#include "twip/models/mujoco_model.hpp"

namespace twip::bench {
namespace {

/// Steps of `step_s` in `period_s` (0 -> 1): a whole number, or the spec cannot be run as is.
long steps_per(double period_s, double step_s, const char* what) {
  if (period_s <= 0.0) return 1;
  const double n = period_s / step_s;
  if (std::abs(n - std::round(n)) > 1e-9 || std::round(n) < 1)
    throw std::invalid_argument(std::string("raw MuJoCo: the ") + what +
                                " period is not a whole number of timesteps");
  return std::lround(n);
}

/// The state the law reads, as cheaply as MuJoCo's arrays give it: heading and pitch from the
/// chassis's forward axis, the rates from the world angular velocity (exact at zero roll,
/// which a straight run of the symmetric robot keeps), s along the heading from the origin.
State read_state(const mjData* d) {
  mjtNum R[9];
  mju_quat2Mat(R, d->qpos + 3);
  const double heading = std::atan2(R[3], R[0]);
  const double pitch = std::atan2(-R[6], std::hypot(R[0], R[3]));
  const double ch = std::cos(heading), sh = std::sin(heading);
  const mjtNum* w = d->qvel + 3;  // body frame
  const double wy = R[3] * w[0] + R[4] * w[1] + R[5] * w[2];
  const double wx = R[0] * w[0] + R[1] * w[1] + R[2] * w[2];
  const double wz = R[6] * w[0] + R[7] * w[1] + R[8] * w[2];
  State y;
  y << ch * d->qpos[0] + sh * d->qpos[1], ch * d->qvel[0] + sh * d->qvel[1], pitch,
      -sh * wx + ch * wy, heading, wz;
  return y;
}

}  // namespace

RawMujocoRun run_raw_mujoco(const RawMujocoSpec& spec) {
  ModelOptions options;
  options.mujoco = spec.mujoco;
  const double penetration_m = MujocoModel(spec.params, options).static_penetration_m();
  auto sim = mujoco_detail::load_simulation(mujoco_mjcf(spec.params, spec.mujoco));
  mjModel* m = sim->model.get();
  mjData* d = sim->data.get();
  mujoco_detail::set_canonical(spec.params, spec.initial_state, spec.params.wheel_radius - penetration_m, d);
  const double h = spec.mujoco.timestep_s;
  const long total = std::lround(spec.duration_s / h);
  const long control_every = steps_per(spec.control_dt_s, h, "control");
  const long output_every = steps_per(spec.output_dt_s, h, "output");
  const bool split = spec.mujoco.integrator == "euler";
  RawMujocoRun run;
  run.t_s.reserve(static_cast<size_t>(total / output_every) + 1);
  run.y.reserve(run.t_s.capacity());
  const double start = process_cpu_s();
  for (long k = 0; k <= total; ++k) {
    if (k % output_every == 0) {
      run.t_s.push_back(static_cast<double>(k) * h);
      run.y.push_back(read_state(d));
    }
    if (k == total) break;
    if (split) mj_step1(m, d);
    if (k % control_every == 0) {
      const Input u = -spec.K * read_state(d);
      d->ctrl[0] = u[0];
      d->ctrl[1] = u[1];
    }
    split ? mj_step2(m, d) : mj_step(m, d);
    if (d->warning[mjWARN_BADQACC].number > 0 || d->warning[mjWARN_BADQPOS].number > 0)
      throw std::runtime_error("raw MuJoCo: bad state");
  }
  run.cpu_s = process_cpu_s() - start;
  run.steps = total;
  return run;
}

}  // namespace twip::bench
