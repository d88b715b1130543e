// Contact forces, lift-off and friction demand (issue 15): the full model (Simbody multipliers
// and the Planar mobilizer's reaction) and the exact model (closed-form Newton-Euler) against
// the closed forms of docs/models.md ("Contact forces") and against each other.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <regex>

#include "test_support.hpp"
#include "twip/controllers/state_feedback.hpp"
#include "twip/design/trim.hpp"
#include "twip/io/results.hpp"
#include "twip/models/models.hpp"
#include "twip/sim/metrics.hpp"
#include "twip/sim/simulate.hpp"

namespace twip {
namespace {

const RobotParams kPaper = paper_robot_params();
const double kTotalMass = kPaper.chassis_mass + 2.0 * kPaper.wheel_mass;  // M, kg

ContactForces contact_at(Plant& plant, const State& y, const Input& u,
                         const ExternalLoad& load = {}) {
  plant.reset(y);
  plant.set_voltages(u);
  plant.set_external_load(load);
  const Observation o = plant.observe();
  EXPECT_TRUE(o.contact.has_value()) << plant.name();
  return o.contact.value_or(ContactForces{});
}

/// The moment arm of the load transfer in a steady turn (docs/models.md): the height of the
/// robot's COM over the ground times its mass, plus the wheels' gyroscopic share, kg m.
double turn_transfer_arm(const RobotParams& p, double pitch) {
  const double M = p.chassis_mass + 2.0 * p.wheel_mass;
  return p.chassis_mass * p.com_height * std::cos(pitch) + M * p.wheel_radius +
         2.0 * p.wheel_inertia / p.wheel_radius;
}

/// Closed form of a steady turn at (v, heading rate): N_R - N_L = (2/D) v w arm.
double steady_turn_right_minus_left(const RobotParams& p, double v, double rate, double pitch) {
  return 2.0 / p.wheel_track * v * rate * turn_transfer_arm(p, pitch);
}

class BothRollingModels : public ::testing::TestWithParam<std::string> {
 protected:
  std::unique_ptr<Plant> plant_ = make_plant(GetParam(), kPaper);
};

TEST_P(BothRollingModels, StaticUprightCarriesHalfTheChassisAndOneWheelEach) {
  const ContactForces f = contact_at(*plant_, State::Zero(), Input::Zero());
  const double each = (kPaper.chassis_mass / 2.0 + kPaper.wheel_mass) * kPaper.gravity;
  // 1e-12 relative: a few roundings of sums of ~10 N (Simbody's articulated-body recursion
  // over 4 bodies, or the closed form's dozen terms), each ~1e-15 N.
  EXPECT_NEAR(f.normal_R_N, each, 1e-12 * each);
  EXPECT_NEAR(f.normal_L_N, each, 1e-12 * each);
  EXPECT_NEAR(f.long_R_N, 0.0, 1e-12 * each);
  EXPECT_NEAR(f.long_L_N, 0.0, 1e-12 * each);
  EXPECT_NEAR(f.lateral_N, 0.0, 1e-12 * each);
  EXPECT_EQ(friction_required(f), 0.0);
}

TEST_P(BothRollingModels, SteadyTurnTransfersTheCentripetalMomentToTheOuterWheel) {
  const double v = 1.0, rate = 2.0;
  TrimRequest request;
  request.point.v_mps = v;
  request.point.heading_rate_radps = rate;
  const Trim trim = find_trim(*plant_, request);
  const ContactForces f = contact_at(*plant_, trim.y, trim.u);
  const double pitch = trim.y[kPitch], weight = kTotalMass * kPaper.gravity;
  // Tolerance 1e-9 of the weight: the trim's residual (<= 1e-12 rad/s^2, m/s^2) times masses
  // and inertias < 2, and for full Simbody's constraint residual (1e-10 m/s projection
  // tolerance) is far below; measured deviations ~1e-13.
  const double tol = 1e-9 * weight;
  EXPECT_NEAR(f.normal_R_N + f.normal_L_N, weight, tol);
  const double expected_transfer = steady_turn_right_minus_left(kPaper, v, rate, pitch);
  EXPECT_NEAR(f.normal_R_N - f.normal_L_N, expected_transfer, tol);
  EXPECT_GT(expected_transfer, 1.0);  // the right (outer) wheel is loaded in a left turn
  // The ground supplies the whole centripetal force, and the chassis COM's centripetal pull
  // towards the axle (-l sin(pitch) w^2 along a1) comes from the longitudinal forces.
  EXPECT_NEAR(f.lateral_N, kTotalMass * v * rate, tol);
  EXPECT_NEAR(f.long_R_N + f.long_L_N,
              -kPaper.chassis_mass * kPaper.com_height * std::sin(pitch) * rate * rate, tol);

  // Mutation check: the closed form without the chassis' centripetal term M_p v w (in the
  // lateral force and in the chassis' roll moment) misses M_p (l cos(pitch) + r) v w (2/D) ~ 2 N
  // of the transfer, 1e9 times the tolerance the check above allows: that variant turns the
  // check red (as would a model that dropped the term).
  const double chassis_centripetal = kPaper.chassis_mass * v * rate;
  const double mutated = f.normal_R_N - f.normal_L_N -
                         2.0 / kPaper.wheel_track * chassis_centripetal *
                             (kPaper.com_height * std::cos(pitch) + kPaper.wheel_radius);
  EXPECT_GT(std::abs(mutated - expected_transfer), 1e6 * tol);
}

TEST_P(BothRollingModels, OnASlopeTheNormalsCarryCosAndTheTractionBalancesSin) {
  const double slope = 0.0524;  // 3 degrees
  TrimRequest request;
  request.point.slope_rad = slope;
  const Trim trim = find_trim(*plant_, request);
  const ContactForces f = contact_at(*plant_, trim.y, trim.u, trim.load);
  const double weight = kTotalMass * kPaper.gravity, tol = 1e-9 * weight;  // as the turn's
  EXPECT_NEAR(f.normal_R_N + f.normal_L_N, weight * std::cos(slope), tol);
  EXPECT_NEAR(f.normal_R_N, f.normal_L_N, tol);
  // At rest the wheels' traction holds the downhill pull M g sin(slope), equally shared.
  EXPECT_NEAR(f.long_R_N + f.long_L_N, weight * std::sin(slope), tol);
  EXPECT_NEAR(f.long_R_N, f.long_L_N, tol);
  EXPECT_NEAR(f.lateral_N, 0.0, tol);
  EXPECT_GT(trim.y[kPitch], 0.01);  // the robot leans uphill: a case that is not upright
}

INSTANTIATE_TEST_SUITE_P(Contact, BothRollingModels, ::testing::Values("full", "exact"));

TEST(ContactForces, FullAndExactAgreeAtRandomStatesVoltagesAndLoads) {
  // Two independent derivations: Simbody's multipliers and mobilizer reaction, the closed form
  // given Kane's accelerations. Their accelerations agree to ~2e-13 relative (docs/models.md);
  // forces are sums of those times masses: 1e-9 of the weight leaves a wide margin.
  const std::unique_ptr<Plant> full = make_plant("full", kPaper);
  const std::unique_ptr<Plant> exact = make_plant("exact", kPaper);
  std::mt19937 random(15);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const double scale = kTotalMass * kPaper.gravity;
  double worst = 0.0;
  for (int k = 0; k < 40; ++k) {
    State y;
    y << unit(random), 2.0 * unit(random), 0.6 * unit(random), 3.0 * unit(random),
        3.0 * unit(random), 4.0 * unit(random);
    const Input u(6.0 * unit(random), 6.0 * unit(random));
    ExternalLoad load;
    load.force_N = 2.0 * unit(random);
    load.force_height_m = 0.1 * (1.0 + unit(random));
    load.pitch_torque_Nm = 0.2 * unit(random);
    load.ground_slope_rad = 0.1 * unit(random);
    const ContactForces a = contact_at(*full, y, u, load), b = contact_at(*exact, y, u, load);
    for (const auto& [x, z] : {std::pair{a.normal_R_N, b.normal_R_N}, {a.normal_L_N, b.normal_L_N},
                              {a.long_R_N, b.long_R_N}, {a.long_L_N, b.long_L_N},
                              {a.lateral_N, b.lateral_N}})
      worst = std::max(worst, std::abs(x - z) / scale);
  }
  EXPECT_LE(worst, 1e-9);
  std::cout << "[ measured ] full vs exact contact forces: max |difference| / (M g) = " << worst
            << "\n";
}

TEST(ContactForces, FrictionDemandIsTheWorstRatioAndEmptyForALiftedWheel) {
  ContactForces f{4.0, 2.0, 1.0, -1.0, 1.2};  // ratios 0.25, 0.5, 0.2
  EXPECT_DOUBLE_EQ(friction_required(f).value(), 0.5);
  f.normal_L_N = 0.0;
  EXPECT_FALSE(friction_required(f).has_value());
}

TEST(ContactForces, OnlyTheRollingModelsReportThem) {
  for (const std::string name : {"paper", "reduced"}) {
    const std::unique_ptr<Plant> plant = make_plant(name, kPaper);
    plant->reset(State::Zero());
    EXPECT_FALSE(plant->observe().contact.has_value()) << name;
  }
}

// ------------------------------------------------------------------ run statuses

/// A left turn at 2 rad/s with the forward speed ramped up at 0.2 m/s^2 from t = 1 s, tracked
/// by the default LQR of the exact model (continuous control: an event every output sample).
struct TurningRamp {
  double rate = 2.0, ramp_start_s = 1.0, ramp_end_s = 31.0, end_v = 6.0;
  Scenario scenario;
  std::unique_ptr<StateFeedback> controller;
  TurningRamp(const Plant& plant, double duration_s) {
    scenario.duration_s = duration_s;
    ControllerOptions options;
    ReferencePoint start, turning, top;
    turning.t_s = ramp_start_s;
    turning.heading_rate_radps = top.heading_rate_radps = rate;
    start.heading_rate_radps = rate;
    top.t_s = ramp_end_s;
    top.v_mps = end_v;
    top.ramp = true;
    options.reference.points = {start, turning, top};
    controller = std::make_unique<StateFeedback>(
        "lqr", testing::default_lqr_gain(plant.linearize()), options);
  }
};

class TurningRampOf : public ::testing::TestWithParam<std::string> {};

TEST_P(TurningRampOf, LiftsTheInnerWheelAtTheClosedFormSpeed) {
  const std::unique_ptr<Plant> plant = make_plant(GetParam(), kPaper);
  const TurningRamp ramp(*plant, 31.0);
  const Trajectory traj = simulate(*plant, *ramp.controller, ramp.scenario);
  ASSERT_EQ(traj.status, RunStatus::lifted) << traj.reason;
  const std::regex when("left wheel lifted at t = ([0-9.e+-]+) s");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(traj.reason, m, when)) << traj.reason;
  const double t_lift = std::stod(m[1].str());
  size_t k = 0;
  while (k < traj.samples.size() && traj.samples[k].t_s < t_lift) ++k;
  ASSERT_TRUE(k > 0 && k < traj.samples.size());
  const Observation& after = traj.samples[k];
  const Observation& before = traj.samples[k - 1];
  ASSERT_EQ(after.t_s, t_lift);
  EXPECT_LE(after.contact->normal_L_N, 0.0);
  EXPECT_GT(before.contact->normal_L_N, 0.0);
  // Closed form: N_L = 0 when (2/D) v w arm(pitch) = M g.
  const auto lift_speed = [](const Observation& o) {
    return kTotalMass * kPaper.gravity * kPaper.wheel_track /
           (2.0 * o.y[kHeadingRate] * turn_transfer_arm(kPaper, o.y[kPitch]));
  };
  const double predicted = lift_speed(after);
  std::cout << "[ measured ] " << GetParam() << ", 2 rad/s: lifted at t = " << t_lift << " s, v = "
            << after.y[kV] << " m/s (previous sample " << before.y[kV]
            << "), closed form " << predicted << " m/s\n";
  // Resolution: one output period of the ramp, 0.2 m/s^2 * 0.01 s = 2 mm/s; plus the
  // quasi-steady error of the ramp (v' = 0.2 m/s^2, small pitch motion), measured ~1e-4 m/s.
  EXPECT_GE(predicted, before.y[kV] - 1e-3);
  EXPECT_LE(predicted, after.y[kV] + 1e-3);
  EXPECT_LE(traj.contact.min_normal_force_N.value(), 0.0);
  EXPECT_LE(compute_metrics(traj).min_normal_force_N.value(), 0.0);
}

INSTANTIATE_TEST_SUITE_P(Contact, TurningRampOf, ::testing::Values("exact", "full"));

TEST(ContactRuns, AGivenWheelFrictionMarksTheRunSlippedAndOnlyThen) {
  // The same ramp to 8 s (v <= 1.4 m/s, lateral demand v w / g <= 0.29, no lift-off).
  RobotParams robot = kPaper;
  const std::unique_ptr<Plant> free = make_plant("exact", robot);
  const TurningRamp ramp(*free, 8.0);
  const Trajectory unjudged = simulate(*free, *ramp.controller, ramp.scenario);
  EXPECT_EQ(unjudged.status, RunStatus::ok) << unjudged.reason;
  const double demand = unjudged.contact.max_friction_required.value();
  EXPECT_GT(demand, 0.2);
  robot.wheel_friction = 0.2;
  const std::unique_ptr<Plant> judged = make_plant("exact", robot);
  const Trajectory slipped = simulate(*judged, *ramp.controller, ramp.scenario);
  EXPECT_EQ(slipped.status, RunStatus::slipped);
  EXPECT_NE(slipped.reason.find("exceeded wheel_friction 0.2 at t = "), std::string::npos)
      << slipped.reason;
  EXPECT_EQ(compute_metrics(slipped).max_friction_required, demand);
}

class ContactFiles : public testing::ScratchDirTest {};

TEST_F(ContactFiles, OnlyModelsWithContactForcesWriteTheColumnsAndNeverNaN) {
  // paper computes no contact forces: the file keeps the old columns; exact adds six numbers,
  // friction_required -1 on rows with a lifted wheel (none here). No cell is "nan".
  for (const std::string name : {"paper", "exact"}) {
    const std::unique_ptr<Plant> plant = make_plant(name, kPaper);
    Scenario scenario;
    scenario.duration_s = 0.05;
    scenario.initial_state[kPitch] = 0.05;
    const StateFeedback lqr("lqr", testing::stabilizing_gain());
    const Trajectory traj = simulate(*plant, lqr, scenario);
    const std::string path = this->path(name + ".csv").string();
    write_trajectory_csv(traj, path);
    const std::string text = testing::slurp_existing(path);
    EXPECT_EQ(text.find("nan"), std::string::npos) << name;
    const bool contact = name == "exact";
    EXPECT_EQ(text.rfind(trajectory_csv_header(contact) + "\n", 0), 0u) << name;
    const std::string last_line = text.substr(text.rfind('\n', text.size() - 2) + 1);
    EXPECT_EQ(std::count(last_line.begin(), last_line.end(), ','), contact ? 20 : 14) << last_line;
    EXPECT_EQ(compute_metrics(traj).min_normal_force_N.has_value(), contact);
  }
}

TEST(ContactRuns, WheelFrictionIsAValidatedOptionalRobotKey) {
  EXPECT_EQ(paper_robot_params().wheel_friction, 0.0);
  EXPECT_EQ(apply_param_overrides(kPaper, {"wheel_friction=0.8"}).wheel_friction, 0.8);
  testing::expect_input_error([] { apply_param_overrides(kPaper, {"wheel_friction=-0.1"}); },
                              {"--set", "wheel_friction", "-0.1", "must be >= 0"});
  testing::expect_input_error([] { apply_param_overrides(kPaper, {"wheel_friction=nan"}); },
                              {"wheel_friction", "nan"});
}

}  // namespace
}  // namespace twip
