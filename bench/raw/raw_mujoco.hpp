#pragma once
/// @file MuJoCo at its fastest for twip's robot (issue 28 part 1): the baseline every ratio in
/// docs/performance.md is taken against.
///
/// The same model as the `mujoco` plant (its MJCF from mujoco_mjcf, its initial contact state:
/// the static penetration, rolling hinge rates), then a minimal loop with no twip layer:
/// mj_step1, the law u = -K y on a minimal read-out of the state, mj_step2. The law is
/// evaluated every control period (held between, as a 1 kHz ZOH controller; 0 = every MuJoCo
/// step, which is how the plant runs a continuous law) and the state stored every output
/// period, in preallocated memory.
#include <vector>

#include "twip/models/models.hpp"
#include "twip/models/robot_params.hpp"
#include "twip/types.hpp"

namespace twip::bench {

struct RawMujocoSpec {
  RobotParams params;
  MujocoOptions mujoco;          ///< timestep, integrator ("euler": the split; "rk4": mj_step)
  GainMatrix K = GainMatrix::Zero();
  State initial_state = State::Zero();
  double duration_s = 10.0;
  double control_dt_s = 0.0;     ///< 0 = the law at every MuJoCo step
  double output_dt_s = 0.01;
};

struct RawMujocoRun {
  std::vector<double> t_s;       ///< output instants
  std::vector<State> y;          ///< canonical state there (s along the heading, straight runs)
  long steps = 0;
  double cpu_s = 0.0;            ///< process CPU of the loop alone (set-up excluded)
};

/// Runs the loop. Throws std::runtime_error if MuJoCo reports a bad state.
RawMujocoRun run_raw_mujoco(const RawMujocoSpec& spec);

}  // namespace twip::bench
