// Grey-box identification (twip/identification/identify.hpp) on closed-loop logs that twip
// simulate writes for a perturbed robot on `exact`.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "identification_support.hpp"
#include "twip/format.hpp"
#include "twip/io/table.hpp"
#include "twip/identification/compare.hpp"
#include "twip/identification/identify.hpp"
#include "twip/models/models.hpp"

namespace twip {
namespace {

class Identification : public testing::ScratchDirTest {
 protected:
  IdentificationLog log(const std::string& name, double duration_s = 3.0, double control_dt = 0.005,
                        double sample_dt = 0.005) {
    const std::string file = path(name).string();
    testing::write_closed_loop_log(testing::perturbed_robot(), duration_s, control_dt, sample_dt, file);
    return read_identification_log(file);
  }
  static IdentificationProblem problem(std::vector<std::string> keys) {
    IdentificationProblem p;
    p.model = "exact";
    p.nominal = paper_robot_params();
    p.fit_keys = std::move(keys);
    p.threads = 2;
    return p;
  }
};

// Noise-free: the log is the exact model's own motion (adaptive integration to 1e-8, 12
// digits written), the prediction the same physics by RK4 with its local error ~1e-12: the
// residual at the truth is ~1e-9 of the one-step change, so the keys come out within ~1e-7;
// 1e-4 (the bound) leaves room for the conditioning of the 5-key problem.
TEST_F(Identification, NoiseFreeClosedLoopLogRecoversTheRobot) {
  const IdentificationLog fit_log = log("fit.csv");
  IdentificationProblem p = problem({"chassis_mass", "com_height", "chassis_pitch_inertia",
                                     "motor_torque_constant", "motor_back_emf_constant"});
  // R measured apart (an ohmmeter): with it known, k_m and k_e are each determined.
  p.nominal.motor_resistance = testing::perturbed_robot().motor_resistance;
  const IdentificationResult r = identify(p, {fit_log});
  const RobotParams truth = testing::perturbed_robot();
  ASSERT_TRUE(r.identifiable) << to_json(r).dump(1);
  for (size_t i = 0; i < r.keys.size(); ++i) {
    const double t = truth.*find_robot_param(r.keys[i])->member;
    EXPECT_NEAR(r.estimate[static_cast<Eigen::Index>(i)] / t, 1.0, 1e-4) << r.keys[i];
  }
  for (double e : r.fit.front().nrmse) EXPECT_LT(e, 1e-4);
}

// Uneven sampling and a gap: a 100 Hz controller logged at 200 Hz, every other row dropped
// over the first second (10 ms intervals among 5 ms ones; no control instant falls inside
// an interval, so the hold stays exact) and 0.3 s dropped later (a gap: not predicted
// across). The fit sees only exact intervals, so the noise-free accuracy (1e-4) holds.
TEST_F(Identification, UnevenSamplingAndGapsAreHandled) {
  const std::string full = path("full.csv").string();
  testing::write_closed_loop_log(testing::perturbed_robot(), 2.0, 0.01, 0.005, full);
  std::istringstream in(testing::slurp(full));
  std::string text, line;
  std::getline(in, line);
  text = line + "\n";
  for (int row = 0; std::getline(in, line); ++row)
    if (!((row < 200 && row % 2 == 1) || (row >= 250 && row < 310))) text += line + "\n";
  const IdentificationLog log = parse_identification_log(text, "uneven.csv");
  ASSERT_EQ(std::count(log.gap_after.begin(), log.gap_after.end(), true), 1);
  IdentificationProblem p = problem({"chassis_mass", "com_height", "motor_torque_constant"});
  p.nominal.motor_resistance = testing::perturbed_robot().motor_resistance;
  p.nominal.chassis_pitch_inertia = testing::perturbed_robot().chassis_pitch_inertia;
  p.nominal.motor_back_emf_constant = testing::perturbed_robot().motor_back_emf_constant;
  const IdentificationResult r = identify(p, {log});
  const RobotParams truth = testing::perturbed_robot();
  for (size_t i = 0; i < r.keys.size(); ++i)
    EXPECT_NEAR(r.estimate[static_cast<Eigen::Index>(i)] / (truth.*find_robot_param(r.keys[i])->member), 1.0, 1e-4)
        << r.keys[i];
}

// k_m and R enter only as k_m/R and k_m k_e/R: with k_e fixed, scaling both by one factor
// changes no prediction, so that direction's singular value is at rounding level and the
// verdict names the ratio.
TEST_F(Identification, TorqueConstantWithResistanceIsNotIdentifiable) {
  IdentificationProblem p = problem({"motor_torque_constant", "motor_resistance"});
  p.nominal = testing::perturbed_robot();  // only the fitted keys differ from the log's robot
  p.nominal.motor_torque_constant = 0.006123;
  p.nominal.motor_resistance = 3.0;
  const IdentificationResult r = identify(p, {log("fit.csv", 1.0)});
  ASSERT_FALSE(r.identifiable);
  ASSERT_EQ(r.unidentifiable.size(), 1u);
  EXPECT_EQ(r.unidentifiable[0].combination,
            "only motor_torque_constant/motor_resistance is determined, not each");
  EXPECT_LT(r.unidentifiable[0].singular_value_ratio, 1e-6);
  EXPECT_TRUE(std::isnan(r.standard_error[0]));
  // The ratio itself is what the data fix: the truth's to the same noise-free accuracy.
  const RobotParams truth = testing::perturbed_robot();
  EXPECT_NEAR((r.estimate[0] / r.estimate[1]) /
                  (truth.motor_torque_constant / truth.motor_resistance), 1.0, 1e-4);
}

// A coasting log: spinning in place at upright with 0 V from 2 rad/s of heading rate (the
// spin never pitches, tests/test_actuator.cpp), logged every 5 ms until the wheels' rate
// relative to the chassis is down to 0.05 rad/s (50 times the friction's smoothing speed:
// the Coulomb law is sign(w) to rounding there, and the predictor's 1 ms RK4 steps stay far
// from the stiff stick near w = 0). The decay w(t) = (w0 + c/b) e^{-beta t} - c/b separates
// the Coulomb total c from the viscous total b, so the bearing's Coulomb and viscous friction
// come out to the noise-free accuracy (1e-4); the motor's and the bearing's Coulomb friction
// act on the same relative rate and enter only as eta N c_m + c_b: never separable.
TEST_F(Identification, FrictionFromACoastingLog) {
  RobotParams truth = paper_robot_params();
  truth.gear_ratio = 10.0;
  truth.gear_efficiency = 0.8;
  truth.motor_coulomb_friction = 5e-5;
  truth.bearing_coulomb_friction = 2e-4;
  truth.bearing_viscous_friction = 1e-4;
  truth.friction_smoothing_speed = 1e-3;
  const auto plant = make_plant("exact", truth);
  State y0 = State::Zero();
  y0[kHeadingRate] = 2.0;
  plant->reset(y0);
  plant->set_voltages(Input::Zero());
  std::string text = "t,V_R,V_L,v,pitch,pitch_rate,heading_rate\n";
  for (int k = 0;; ++k) {
    plant->advance_to(0.005 * k);
    const State y = plant->observe().y;
    if (truth.wheel_track * y[kHeadingRate] / (2 * truth.wheel_radius) < 0.05) break;
    text += format_number(0.005 * k) + ",0,0," + format_number(y[kV]) + "," + format_number(y[kPitch]) + "," +
            format_number(y[kPitchRate]) + "," + format_number(y[kHeadingRate]) + "\n";
  }
  const IdentificationLog log = parse_identification_log(text, "coast.csv");
  ASSERT_GT(log.t_s.size(), 20u);
  IdentificationProblem p = problem({"bearing_coulomb_friction", "bearing_viscous_friction"});
  p.nominal = truth;
  p.nominal.bearing_coulomb_friction = 3e-4;  // the starts: 50 % off
  p.nominal.bearing_viscous_friction = 1.5e-4;
  const IdentificationResult r = identify(p, {log});
  ASSERT_TRUE(r.identifiable) << to_json(r).dump(1);
  EXPECT_NEAR(r.estimate[0] / truth.bearing_coulomb_friction, 1.0, 1e-4);
  EXPECT_NEAR(r.estimate[1] / truth.bearing_viscous_friction, 1.0, 1e-4);
  p = problem({"motor_coulomb_friction", "bearing_coulomb_friction"});
  p.nominal = truth;
  const IdentificationResult both = identify(p, {log});
  EXPECT_FALSE(both.identifiable);
  ASSERT_EQ(both.unidentifiable.size(), 1u);
  EXPECT_EQ(both.unidentifiable[0].keys, p.fit_keys);
}

// A known pitch torque (a new value every 5 ms, 0.02 N m std) logged as load_pitch_torque_Nm:
// both predictors include it, so the fit is the noise-free one (1e-4), where the same torque
// unlogged moves the estimates by about their SE (next test). compare replays it as the run's
// disturbances: with the log's robot the run retraces the log (NRMSE < 1e-5, as without any
// load in tests/test_identification_cli.cpp); with the column dropped it does not.
TEST_F(Identification, LoggedLoadsArePredictedAndReplayed) {
  const RobotParams truth = testing::perturbed_robot();
  const std::string file = path("loaded.csv").string();
  testing::write_closed_loop_log(truth, 2.0, 0.005, 0.005, file, Input::Zero(), 0.02, 3, true);
  IdentificationLog log = read_identification_log(file);
  ASSERT_EQ(log.loads.size(), log.t_s.size());
  IdentificationProblem p = problem({"chassis_mass", "com_height", "motor_torque_constant"});
  p.nominal = truth;
  p.nominal.chassis_mass = 1.13;
  p.nominal.com_height = 0.07;
  p.nominal.motor_torque_constant = 0.006123;
  testing::write_sensor_log(file, truth, {}, {"gyro_pitch", "gyro_yaw", "encoder_R", "encoder_L"}, 0.05,
                            path("loaded_sensors.csv").string());
  for (const IdentificationLog& l : {log, read_identification_log(path("loaded_sensors.csv").string())}) {
    const IdentificationResult r = identify(p, {l});
    for (size_t i = 0; i < r.keys.size(); ++i)
      EXPECT_NEAR(r.estimate[static_cast<Eigen::Index>(i)] / (truth.*find_robot_param(r.keys[i])->member), 1.0, 1e-4)
          << r.keys[i] << " " << r.method;
  }
  const RunSpecification run = testing::lqr_run(truth);
  const Comparison replayed = compare_with_log(log, run);
  for (double e : {replayed.nrmse[1], replayed.nrmse[2], replayed.nrmse[3]}) EXPECT_LT(e, 1e-5);
  log.loads.clear();
  EXPECT_GT(compare_with_log(log, run).nrmse[2], 1e-3);
}

// A log whose voltages go linearly from row to row, saying so in its first line: the LQR run's
// commands replayed through a continuous law that interpolates them (open loop from the same
// start: the motion drifts from the closed-loop one but stays logged while |pitch| < 1). The
// predictor interpolates as the log says, so the fit is the noise-free one (1e-4); read as
// held (the line removed), the same rows bias the keys (here by more than 1e-3).
TEST_F(Identification, LinearVoltageHoldIsPredictedAsTheLogSays) {
  const RobotParams truth = testing::perturbed_robot();
  const std::string file = path("commands.csv").string();
  testing::write_closed_loop_log(truth, 1.0, 0.005, 0.005, file);
  const Table commands = parse_csv(testing::slurp(file), file);
  std::vector<double> t;
  std::vector<Input> u;
  for (size_t r = 0; r < commands.rows.size(); ++r) {
    t.push_back(*commands.number(r, "t"));
    u.emplace_back(*commands.number(r, "V_R"), *commands.number(r, "V_L"));
  }
  const auto plant = make_plant("exact", truth);
  State y0 = State::Zero();
  y0[kPitch] = 0.1, y0[kV] = 0.3, y0[kHeadingRate] = 0.5;
  plant->reset(y0);
  FeedbackLaw law;
  law.voltages = [&](double time, const State&, const Eigen::VectorXd&) {
    const size_t k = std::min<size_t>(static_cast<size_t>(std::upper_bound(t.begin(), t.end(), time) - t.begin()),
                                      t.size() - 1);
    if (k == 0) return u.front();
    const double w = (time - t[k - 1]) / (t[k] - t[k - 1]);
    return Input((1 - w) * u[k - 1] + w * u[k]);
  };
  plant->set_feedback(law);
  std::string rows = "t,V_R,V_L,v,pitch,pitch_rate,heading_rate\n";
  for (size_t k = 0; k < t.size(); ++k) {
    plant->advance_to(t[k]);
    const State y = plant->observe().y;
    if (std::abs(y[kPitch]) > 1.0) break;
    rows += format_number(t[k]) + "," + format_number(u[k][0]) + "," + format_number(u[k][1]) + "," +
            format_number(y[kV]) + "," + format_number(y[kPitch]) + "," + format_number(y[kPitchRate]) + "," +
            format_number(y[kHeadingRate]) + "\n";
  }
  IdentificationProblem p = problem({"chassis_mass", "com_height", "motor_torque_constant"});
  p.nominal = truth;
  p.nominal.chassis_mass = 1.13, p.nominal.com_height = 0.07, p.nominal.motor_torque_constant = 0.006123;
  const IdentificationLog linear = parse_identification_log("# a replayed log\n# twip: voltage_hold=linear\n" + rows, "linear.csv");
  ASSERT_EQ(linear.voltage_hold, VoltageHold::linear);
  ASSERT_GT(linear.t_s.size(), 60u);
  const IdentificationResult r = identify(p, {linear});
  const IdentificationResult held = identify(p, {parse_identification_log(rows, "held.csv")});
  double worst_held = 0.0;
  for (size_t i = 0; i < r.keys.size(); ++i) {
    const double truth_i = truth.*find_robot_param(r.keys[i])->member;
    EXPECT_NEAR(r.estimate[static_cast<Eigen::Index>(i)] / truth_i, 1.0, 1e-4) << r.keys[i];
    worst_held = std::max(worst_held, std::abs(held.estimate[static_cast<Eigen::Index>(i)] / truth_i - 1.0));
  }
  EXPECT_GT(worst_held, 1e-3);
  // The settings line is checked: an unknown key or value is refused, naming its line.
  testing::expect_input_error([&] { parse_identification_log("# twip: voltage_hold=cubic\n" + rows, "bad.csv"); },
                              {"bad.csv: line 1", "voltage_hold", "cubic", "zero_order or linear"});
  testing::expect_input_error([&] { parse_identification_log("#\n# twip: hold=linear\n" + rows, "bad.csv"); },
                              {"bad.csv: line 2", "hold", "not a log setting"});
  testing::expect_input_error([&] { parse_identification_log("# c\n" + rows + "1e9,0,0\n", "bad.csv"); },
                              {"bad.csv", "line " + std::to_string(3 + (linear.t_s.size())), "cells"});
}

// Process noise: an unlogged random pitch torque, constant over each 5 ms interval and
// independent between intervals (twip's counter-based normal stream), so the one-step
// residuals of different intervals are independent: the setting whose covariance the fit
// reports. Over 8 seeds each estimate lies within 3 reported SEs of the truth, and the SEs
// match the scatter: the z-scores (estimate - truth) / SE of 8 seeds have an RMS in
// [0.41, 1.66] with 99 % probability when the SEs are right (chi-square, 8 degrees of
// freedom). The SE itself differs between seeds (the closed-loop motion, hence the
// information, does), so the z-scores, not the spread against a mean SE, are the test.
TEST_F(Identification, StandardErrorsMatchTheScatterOverNoiseSeeds) {
  const RobotParams truth = testing::perturbed_robot();
  IdentificationProblem p = problem({"chassis_mass", "com_height", "motor_torque_constant"});
  p.nominal = truth;  // start at the paper's values of the fitted keys only
  p.nominal.chassis_mass = 1.13;
  p.nominal.com_height = 0.07;
  p.nominal.motor_torque_constant = 0.006123;
  std::vector<IdentificationResult> results;
  for (int seed = 1; seed <= 8; ++seed) {
    const std::string file = path("noisy" + std::to_string(seed) + ".csv").string();
    testing::write_closed_loop_log(truth, 2.0, 0.005, 0.005, file, Input(0.8, -0.4), 0.02,
                                   static_cast<std::uint64_t>(seed));
    results.push_back(identify(p, {read_identification_log(file)}));
  }
  testing::expect_z_scores_of_right_standard_errors(results, truth);
}

}  // namespace
}  // namespace twip
