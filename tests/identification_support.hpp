#pragma once
// Logs for the identification tests: closed-loop runs of a perturbed robot on `exact`,
// written by twip's own trajectory writer and read back as logs.
#include <string>

#include "test_support.hpp"
#include "twip/experiment/run_pipeline.hpp"
#include "twip/identification/log.hpp"
#include "twip/io/results.hpp"
#include "twip/sim/noise.hpp"

namespace twip::testing {

/// The robot the logs come from: every fitted key off the paper's by 5-15 %.
inline RobotParams perturbed_robot() {
  RobotParams r = paper_robot_params();
  r.chassis_mass = 1.25;
  r.com_height = 0.078;
  r.chassis_pitch_inertia = 0.0039;  // below yaw + roll inertia (the triangle inequality)
  r.motor_torque_constant = 0.0068;
  r.motor_back_emf_constant = 0.0065;
  r.motor_resistance = 3.3;
  return r;
}

/// A balancing LQR run, control every `control_dt`, a sample every `sample_dt`, excited by
/// an initial tilt, speed and turn and a turning voltage `offset` from 30% of the run on (no
/// unlogged disturbance: the log's voltages hold everything the motion depends on), written
/// by twip simulate's trajectory writer to `path`. With `torque_noise_Nm` > 0 an unlogged
/// pitch torque acts too, constant over each control interval: `torque_noise_Nm` times the
/// counter-based standard normal (twip/sim/noise.hpp) of `seed` and the interval's index.
inline void write_closed_loop_log(const RobotParams& robot, double duration_s, double control_dt,
                                  double sample_dt, const std::string& path,
                                  const Input& offset = Input(0.8, -0.4),
                                  double torque_noise_Nm = 0.0, std::uint64_t seed = 0) {
  RunSpecification run;
  run.model = "exact";
  run.robot = robot;
  run.controller.type = "lqr";
  run.controller.design_robot = robot;
  run.controller.options.sample_period_s = control_dt;
  Scenario& s = run.scenario.scenario;
  s.duration_s = duration_s;
  s.output_period_s = sample_dt;
  s.initial_state[kPitch] = 0.1;
  s.initial_state[kV] = 0.3;
  s.initial_state[kHeadingRate] = 0.5;
  s.voltage_offset_V = offset;
  s.voltage_offset_from_s = 0.3 * duration_s;
  for (long k = 0; torque_noise_Nm > 0 && (k + 1) * control_dt <= duration_s + 1e-12; ++k) {
    Disturbance d;
    d.kind = Disturbance::Kind::torque_pulse;
    d.t_s = k * control_dt;
    d.duration_s = control_dt;
    d.torque_Nm = torque_noise_Nm * standard_normal(seed, static_cast<std::uint64_t>(k), 0);
    s.disturbances.push_back(d);
  }
  const PipelineRun done = run_pipeline(run);
  ASSERT_EQ(done.run.trajectory.status, RunStatus::ok) << done.run.trajectory.reason;
  write_trajectory_csv(done.run.trajectory, path);
}

}  // namespace twip::testing
