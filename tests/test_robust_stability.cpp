// Parametric robust stability (twip/analysis/robust_stability.hpp): the closed form the
// enclosure is built on against the model's own linearization; the bounds against a one-
// parameter bisection and a brute-force grid; the destabilising point against the nonlinear
// simulation; the command line.
#include <cmath>
#include <random>

#include <gtest/gtest.h>
#include <Eigen/Eigenvalues>
#include <nlohmann/json.hpp>

#include "../src/analysis/robust_polynomial.hpp"
#include "robust_grid.hpp"
#include "test_support.hpp"
#include "twip/analysis/robust_stability.hpp"
#include "twip/design/control_design.hpp"
#include "twip/experiment/bisect.hpp"
#include "twip/errors.hpp"
#include "twip/experiment/run_pipeline.hpp"
#include "twip/models/models.hpp"

namespace twip {
namespace {

GainMatrix default_lqr_K() {
  ControllerSpec spec;
  spec.type = spec.label = "lqr";
  return design_controller(spec, "exact", paper_robot_params(), {}, 0.0, std::nullopt, {}).K;
}

/// The default LQR of the paper robot over a box of `vary`.
RobustRequest lqr_request(const std::string& vary) {
  RobustRequest r;
  r.nominal = paper_robot_params();
  r.K = default_lqr_K();
  r.ranges = parse_parameter_ranges(vary, r.nominal, "test", "--vary");
  return r;
}

RobotParams perturbed(int k) {
  RobotParams p = paper_robot_params();
  const double f = 1.0 + 0.1 * std::sin(1.7 * k + 0.3);
  p.chassis_mass *= f, p.com_height /= f, p.wheel_radius *= 2.0 - f, p.motor_resistance *= f * f;
  p.chassis_pitch_inertia *= 2.0 - f, p.wheel_inertia *= f, p.chassis_yaw_inertia *= f;
  return p;
}

// The enclosure is of the closed form; it is the model's linearization: same formulas, so
// equal to a few ulps of the largest entry (1e-12 relative allows the matrix inverse's order).
// Robots 6-11 add the actuator keys the linearization has (gear, efficiency, smooth Coulomb
// and viscous friction at the motor and the bearing): the closed form's slopes are
// wheel_torque_slopes' at rest.
TEST(RobustStability, ClosedFormIsExactsLinearization) {
  for (int k = 0; k < 12; ++k) {
    RobotParams p = perturbed(k);
    if (k >= 6) {
      p.gear_ratio = 1.0 + 0.3 * k, p.gear_efficiency = 0.95 - 0.05 * (k - 6);
      p.motor_viscous_friction = 1e-5 * k, p.bearing_viscous_friction = 3e-4 * (k - 5);
      p.motor_coulomb_friction = k % 2 ? 2e-4 : 0.0, p.bearing_coulomb_friction = 1e-3;
      p.friction_smoothing_speed = 0.02 * (k - 4);
    }
    const LinearModel closed = exact_upright_linearization(p),
                      model = make_plant("exact", p)->linearize();
    EXPECT_LE((closed.A - model.A).norm(), 1e-12 * model.A.norm()) << k;
    EXPECT_LE((closed.B - model.B).norm(), 1e-12 * model.B.norm()) << k;
  }
}

// The characteristic polynomial from the 3x3 quadratic determinant (times det(mass) > 0) has
// the closed loop's eigenvalues as roots, and a degenerate interval encloses the point value.
TEST(RobustStability, CharacteristicPolynomialHasTheClosedLoopEigenvalues) {
  const GainMatrix K = default_lqr_K();
  const RobotParams p = paper_robot_params();
  const auto c = robust::characteristic_polynomial(
      robust::upright_equations(robust::upright_params<double>(p)), K);
  const LinearModel lin = exact_upright_linearization(p);
  const Eigen::VectorXcd eig = (lin.A - lin.B * K).eigenvalues();
  testing::expect_roots({c.begin(), c.end()}, eig);
  EXPECT_TRUE(robust::routh_stable(c));
  EXPECT_TRUE(robust::kharitonov_stable(robust::characteristic_polynomial(
      robust::upright_equations(robust::upright_params<interval::Interval>(p)), K)));
  const auto enclosure = robust::characteristic_polynomial(
      robust::upright_equations(robust::upright_params<interval::Interval>(p)), K);
  for (int j = 0; j < 7; ++j) EXPECT_TRUE(enclosure[j].lo <= c[j] && c[j] <= enclosure[j].hi) << j;
}

// One parameter: the margin equals a bisection of the loop rate along it (the stability
// number runs.csv records per robot, closed_loop_rate), to the bisection's tolerance, and
// the certified lower bound is within 1 % below.
TEST(RobustStability, OneParameterMarginEqualsItsBisection) {
  const RobustRequest r = lqr_request("com_height=0.07..0.57");
  const RobustMargin m = robust_margin(r);
  testing::expect_upper_is_com_height_bisection(
      m, [&](const RobotParams& p) { return loop_rate_at(r, p) < 0.0; }, r.nominal);
  ASSERT_TRUE(m.lower_certified);
  EXPECT_LE(m.lower, m.upper);
  EXPECT_LE(m.upper - m.lower, 0.01 * m.upper);
}

// Two parameters: the bounds against a 25 x 25 brute-force grid of the loop rate
// (robust_grid.hpp).
TEST(RobustStability, BoundsAgreeWithABruteForceGrid) {
  const RobustRequest r = lqr_request("com_height=±50%,motor_torque_constant=±50%");
  testing::expect_bounds_agree_with_grid(r, robust_margin(r), 24,
                                         [&](const RobotParams& p) { return loop_rate_at(r, p); });
}

// The actuator enters the margin: over the gear's efficiency (the LQR designed for the plain
// motor loses torque gain, and back-EMF damping with it) the upper bound equals a bisection of
// the loop rate along it, the certified lower bound is within 1 %,
// the nonlinear run beyond the point does not recover, and a bearing's viscous friction on
// top keeps the proof. Keys the linearization leaves out
// (a dead band) are refused by name, and so are ranges making a friction negative.
TEST(RobustStability, ActuatorKeysEnterTheMargin) {
  RobustRequest r = lqr_request("gear_efficiency=0.1..1");
  const RobustMargin m = robust_margin(r);
  ASSERT_FALSE(m.max_scale_reached);
  const auto stable = [&](double eta) {
    RobotParams p = r.nominal;
    p.gear_efficiency = eta;
    return loop_rate_at(r, p) < 0.0;
  };
  ASSERT_TRUE(stable(1.0));
  ASSERT_FALSE(stable(0.1));
  const BisectionBracket b = bisect_bracket(1.0, 0.1, 1e-10, 100, stable);
  // The search bisects the critical scale k to 1e-6 relative: eta = 1 - 0.9 k moves by at most
  // 0.9e-6 k < 1e-6.
  EXPECT_NEAR(m.point.at(0), b.smallest_failed, 1e-6) << b.largest_ok;
  ASSERT_TRUE(m.lower_certified);
  EXPECT_LE(m.upper - m.lower, 0.01 * m.upper);
  // The nonlinear exact model with the actuator law: the gain designed for the plain motor
  // recovers from 0.01 rad at the nominal robot and not at 1.2 times the point's deviation.
  RunSpecification run;
  run.model = "exact";
  run.controller.type = run.controller.label = "gains";
  run.given_K = r.K;
  run.scenario.scenario.initial_state[kPitch] = 0.01;
  run.robot = r.nominal;
  ASSERT_EQ(run_pipeline(run).run.trajectory.status, RunStatus::ok);
  run.robot.gear_efficiency = 1.0 - 1.2 * (1.0 - m.point[0]);
  EXPECT_NE(run_pipeline(run).run.trajectory.status, RunStatus::ok);
  r = lqr_request("gear_efficiency=0.1..1,bearing_viscous_friction=0..0.01");
  EXPECT_TRUE(robust_margin(r).lower_certified);
  RobustRequest dead = lqr_request("gear_efficiency=0.1..1");
  dead.nominal.motor_voltage_dead_band = 0.2;
  EXPECT_THROW(
      {
        try {
          robust_margin(dead);
        } catch (const InputError& e) {
          EXPECT_NE(std::string(e.what()).find("motor_voltage_dead_band"), std::string::npos);
          throw;
        }
      },
      InputError);
  EXPECT_THROW(lqr_request("bearing_viscous_friction=-0.01..0.01"), InputError);
  EXPECT_THROW(lqr_request("bearing_viscous_friction=±0.01"), InputError);
  EXPECT_THROW(lqr_request("gear_efficiency=±10%"), InputError);  // above 1
}

// Five parameters at ±20 %: the continuous proof's mean-value form of the polynomial reaches
// the 1 % gap (the plain interval evaluation stopped at a 50 % gap within the 400000-box
// budget for lqr, and proved nothing for pp). The certified box holds no unstable loop among
// its 32 vertices and 500 random points; the destabilising point is unstable.
TEST(RobustStability, FiveParametersReachTheOnePercentGap) {
  const RobustRequest r = lqr_request(
      "chassis_mass=±20%,com_height=±20%,chassis_pitch_inertia=±20%,motor_torque_constant=±20%,"
      "motor_resistance=±20%");
  const RobustMargin m = robust_margin(r);
  ASSERT_TRUE(m.lower_certified);
  ASSERT_FALSE(m.max_scale_reached);
  EXPECT_LE(m.upper - m.lower, 0.01 * m.upper);
  EXPECT_GE(m.rate_at_point, 0.0);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int k = 0; k < 32 + 500; ++k) {
    std::vector<double> w(5);
    for (int i = 0; i < 5; ++i) w[i] = k < 32 ? ((k >> i) & 1 ? 1.0 : -1.0) : unit(rng);
    EXPECT_LT(loop_rate_at(r, robot_at(r, w, m.lower)), 0.0) << k;
  }
}

// Beyond the destabilising point the nonlinear loop diverges: the robot at 1.2 times the
// point's deviation (rate well above 0) falls from 0.01 rad without saturation, where the
// nominal robot recovers.
TEST(RobustStability, DestabilisingPointMakesTheNonlinearSimulationDiverge) {
  const RobustRequest r = lqr_request("com_height=±50%,motor_torque_constant=±50%");
  const RobustMargin m = robust_margin(r);
  RunSpecification run;
  run.model = "exact";
  run.controller.type = run.controller.label = "gains";
  run.given_K = r.K;
  run.scenario.scenario.initial_state[kPitch] = 0.01;
  run.scenario.scenario.duration_s = 10.0;
  run.robot = r.nominal;
  ASSERT_EQ(run_pipeline(run).run.trajectory.status, RunStatus::ok);
  run.robot.com_height = r.nominal.com_height + 1.2 * (m.point[0] - r.nominal.com_height);
  run.robot.motor_torque_constant =
      r.nominal.motor_torque_constant + 1.2 * (m.point[1] - r.nominal.motor_torque_constant);
  ASSERT_GT(loop_rate_at(r, run.robot), 0.0);
  const Trajectory t = run_pipeline(run).run.trajectory;
  EXPECT_NE(t.status, RunStatus::ok) << "final pitch " << t.samples.back().y[kPitch];
}

TEST(RobustStability, CliPrintsTheLibrarysBoundsAndRefusesBadInput) {
  using testing::run_cli;
  const auto dir = std::filesystem::temp_directory_path();
  const auto out = run_cli({"robustness", "--model", "exact", "--controller", "lqr", "--vary",
                            "com_height=0.07..0.57", "--json"},
                           dir);
  ASSERT_EQ(out.exit_code, 0) << testing::describe(out);
  const RobustRequest r = lqr_request("com_height=0.07..0.57");
  const RobustMargin m = robust_margin(r);
  const auto j = nlohmann::json::parse(out.out);
  EXPECT_EQ(j["continuous"]["upper"].get<double>(), m.upper);
  EXPECT_EQ(j["continuous"]["lower"].get<double>(), m.lower);
  for (const std::string vary :
       {"chassis_mas=±20%", "wheel_friction=±20%", "com_height=±-3%", "com_height=0.1..0.2", ""}) {
    const auto bad =
        run_cli({"robustness", "--model", "exact", "--controller", "lqr", "--vary", vary}, dir);
    EXPECT_EQ(bad.exit_code, 2) << vary << testing::describe(bad);
    EXPECT_NE(bad.err.find("--vary"), std::string::npos) << bad.err;
  }
  // lqg runs only sampled: no continuous section, the sampled loop's bounds instead (the
  // proof's budget cut to one box: its certification is tested in test_robust_dynamic.cpp).
  const auto dynamic = run_cli({"robustness", "--model", "exact", "--controller", "lqg", "--vary",
                                "com_height=±20%", "--max-boxes", "1", "--json"},
                               dir);
  ASSERT_EQ(dynamic.exit_code, 0) << testing::describe(dynamic);
  const auto jd = nlohmann::json::parse(dynamic.out);
  EXPECT_FALSE(jd.contains("continuous"));
  EXPECT_GT(jd["sampled"]["upper"].get<double>(), 0.0);
}

}  // namespace
}  // namespace twip
