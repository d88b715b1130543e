#pragma once
// Logs for the identification tests: closed-loop runs of a perturbed robot on `exact`,
// written by twip's own trajectory writer and read back as logs.
#include <algorithm>
#include <cmath>
#include <iostream>
#include <fstream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "test_support.hpp"
#include "twip/experiment/run_pipeline.hpp"
#include "twip/identification/identify.hpp"
#include "twip/identification/log.hpp"
#include "twip/estimation/sensors.hpp"
#include "twip/io/results.hpp"
#include "twip/io/table.hpp"
#include "twip/models/models.hpp"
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
/// counter-based standard normal (twip/sim/noise.hpp) of `seed` and the interval's index;
/// with `log_torque` the log carries it as its load_pitch_torque_Nm column (sample_dt must then
/// equal control_dt: one row per interval).
inline void write_closed_loop_log(const RobotParams& robot, double duration_s, double control_dt,
                                  double sample_dt, const std::string& path,
                                  const Input& offset = Input(0.8, -0.4),
                                  double torque_noise_Nm = 0.0, std::uint64_t seed = 0,
                                  bool log_torque = false) {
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
  if (!log_torque) return;
  ASSERT_EQ(sample_dt, control_dt);
  Table table = parse_csv(slurp(path), path);
  table.header.push_back("load_pitch_torque_Nm");
  for (size_t k = 0; k < table.rows.size(); ++k)
    table.rows[k].push_back(format_number(torque_noise_Nm * standard_normal(seed, k, 0)));
  std::ofstream(path) << to_csv(table);
}

/// A sensor log from a trajectory CSV (twip simulate's) of `robot` on `exact`: t, V_R, V_L, the
/// state columns `states` and the readings `readings` (log_reading_columns() names) of twip's
/// sensor model (ideal_readings: gyro, the specific force at an IMU `imu_height_m` above the
/// axle with the accelerations under the previous row's voltages, the encoders from the
/// trajectory's wheel angles), each with `noise_std` times a standard normal of `seed` (0: none;
/// indexed by row and channel, states then readings) and the encoders quantized to
/// `encoder_counts` per revolution (0: exact).
inline void write_sensor_log(const std::string& trajectory_csv, const RobotParams& robot,
                             const std::vector<std::string>& states,
                             const std::vector<std::string>& readings, double imu_height_m,
                             const std::string& path, const std::map<std::string, double>& noise_std = {},
                             std::uint64_t seed = 0, double encoder_counts = 0.0) {
  const Table in = parse_csv(slurp(trajectory_csv), trajectory_csv);
  const std::unique_ptr<Plant> plant = make_plant("exact", robot, {}, "test");
  SensorSet sensors;
  sensors.imu_height_m = imu_height_m;
  sensors.encoder_counts_per_rev = encoder_counts;
  const bool loads = in.column("load_pitch_torque_Nm") >= 0;  // a logged torque, passed through
  std::vector<std::string> header{"t", "V_R", "V_L"};
  if (loads) header.push_back("load_pitch_torque_Nm");
  header.insert(header.end(), states.begin(), states.end());
  header.insert(header.end(), readings.begin(), readings.end());
  std::string text = csv_line(header) + "\n";
  Input u_before = Input::Zero();
  ExternalLoad load_before;
  for (size_t r = 0; r < in.rows.size(); ++r) {
    State y;
    for (int i = 0; i < 6; ++i) y[i] = *in.number(r, state_names()[static_cast<size_t>(i)]);
    const Input u(*in.number(r, "V_R"), *in.number(r, "V_L"));
    ExternalLoad load;
    if (loads) load.pitch_torque_Nm = *in.number(r, "load_pitch_torque_Nm");
    if (r == 0) u_before = u, load_before = load;
    const Readings m = ideal_readings(y, plant->derivative_at(y, u_before, load_before),
                                      *in.number(r, "wheel_angle_R"), *in.number(r, "wheel_angle_L"), sensors,
                                      robot.gravity, 0.0);
    u_before = u, load_before = load;
    std::vector<std::string> cells{in.cell(r, "t"), in.cell(r, "V_R"), in.cell(r, "V_L")};
    if (loads) cells.push_back(in.cell(r, "load_pitch_torque_Nm"));
    std::uint64_t channel = 0;
    const auto noisy = [&](const std::string& name, double value) {
      const auto it = noise_std.find(name);
      const double n = it == noise_std.end() ? 0.0 : it->second * standard_normal(seed, r, channel);
      ++channel;
      return format_number(value + n);
    };
    for (const std::string& name : states) {
      const auto i = std::find(state_names().begin(), state_names().end(), name) - state_names().begin();
      cells.push_back(noisy(name, y[i]));
    }
    for (const std::string& name : readings) {
      const auto& columns = log_reading_columns();
      const auto c = std::find_if(columns.begin(), columns.end(), [&](const LogReadingColumn& col) { return name == col.name; });
      cells.push_back(noisy(name, m[c->reading_index]));
    }
    text += csv_line(cells) + "\n";
  }
  std::ofstream(path) << text;
}

/// The run compare replays a log with: LQR at 200 Hz on `exact`, designed for `robot`.
inline RunSpecification lqr_run(const RobotParams& robot) {
  RunSpecification run;
  run.model = "exact";
  run.robot = robot;
  run.controller.type = "lqr";
  run.controller.design_robot = robot;
  run.controller.options.sample_period_s = 0.005;
  return run;
}

/// Fits over 8 noise seeds against `truth`: every estimate within 3 reported SEs, and each
/// key's z-scores (estimate - truth) / SE with an RMS in [0.41, 1.66], the 99 % band of a
/// chi-square with 8 degrees of freedom when the SEs are right. The SE itself differs between
/// seeds (the closed-loop motion, hence the information, does), so the z-scores, not the
/// spread against a mean SE, are the test.
inline void expect_z_scores_of_right_standard_errors(const std::vector<IdentificationResult>& results,
                                                     const RobotParams& truth) {
  ASSERT_EQ(results.size(), 8u);
  const auto keys = static_cast<Eigen::Index>(results.front().keys.size());
  Eigen::VectorXd z_squares = Eigen::VectorXd::Zero(keys);
  for (size_t seed = 0; seed < results.size(); ++seed) {
    const IdentificationResult& r = results[seed];
    ASSERT_TRUE(r.identifiable);
    for (Eigen::Index i = 0; i < keys; ++i) {
      const std::string& key = r.keys[static_cast<size_t>(i)];
      const double z = (r.estimate[i] - truth.*find_robot_param(key)->member) / r.standard_error[i];
      EXPECT_LT(std::abs(z), 3.0) << key << " seed " << seed + 1;
      z_squares[i] += z * z / static_cast<double>(results.size());
    }
  }
  for (Eigen::Index i = 0; i < keys; ++i) {
    const std::string& key = results.front().keys[static_cast<size_t>(i)];
    std::cout << "[  z-score ] " << key << ": RMS " << std::sqrt(z_squares[i]) << "\n";
    EXPECT_GT(std::sqrt(z_squares[i]), 0.41) << key;
    EXPECT_LT(std::sqrt(z_squares[i]), 1.66) << key;
  }
}

}  // namespace twip::testing
