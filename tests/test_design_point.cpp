// Design at an operating point (issue 13 part 3): a controller designed about a trim holds
// the steady motion with zero deviation and u = u_trim, a rest-designed one on a slope settles
// where its linear closed loop says; design points in experiment files, sweeps and the CLI.
#include <cmath>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "test_support.hpp"
#include "twip/controllers/trim_offset.hpp"
#include "twip/design/control_design.hpp"
#include "twip/design/trim.hpp"
#include "twip/experiment/controller_kinds.hpp"
#include "twip/experiment/experiment.hpp"
#include "twip/experiment/run_plan.hpp"
#include "twip/io/table.hpp"
#include "twip/models/models.hpp"
#include "twip/sim/simulate.hpp"

namespace twip {
namespace {

using testing::describe;
using testing::expect_input_error;
using testing::source_file;

constexpr double kSlope3deg = 3.0 * M_PI / 180.0;

OperatingPoint point_of(double v, double w, double slope) {
  OperatingPoint p;
  p.v_mps = v;
  p.heading_rate_radps = w;
  p.slope_rad = slope;
  return p;
}

/// The LQR spec (Bryson weights) with a design point given in full.
ControllerSpec lqr_at(const OperatingPoint& p) {
  ControllerSpec spec;
  spec.type = spec.label = "lqr";
  spec.design_point = DesignPoint{p.v_mps, p.heading_rate_radps, p.slope_rad};
  return spec;
}

/// spec designed about its point on `plant` and closed about the trim, as the runner does it.
std::unique_ptr<Controller> designed_about(ControllerSpec spec, const Plant& plant,
                                           double slope_rad, Trim& trim) {
  const OperatingPoint point = resolve_design_point(spec, slope_rad, "test");
  TrimRequest request;
  request.point = point;
  trim = find_trim(plant, request);
  follow_steady_motion(spec, point);
  return about_trim(build_controller(spec, linearize_at_trim(plant, trim), "test"), trim);
}

Scenario scenario_on(double slope_rad, const State& x0, double duration_s) {
  Scenario s;
  s.ground_slope_rad = slope_rad;
  s.initial_state = x0;
  s.duration_s = duration_s;
  s.output_period_s = 0.05;
  return s;
}

/// Max over the samples of |y - steady motion| (s = v t, heading = w t, the trim's pitch)
/// and of |u - u_trim|.
std::pair<double, double> deviation_from(const Trajectory& traj, const Trim& trim) {
  double state = 0.0, volts = 0.0;
  for (const Observation& o : traj.samples) {
    State expected = trim.y;
    expected[kS] = trim.y[kV] * o.t_s;
    expected[kHeading] = trim.y[kHeadingRate] * o.t_s;
    state = std::max(state, (o.y - expected).cwiseAbs().maxCoeff());
    volts = std::max(volts, (o.voltages - trim.u).cwiseAbs().maxCoeff());
  }
  return {state, volts};
}

TEST(DesignPoint, AtTheTrimTheControllerHoldsTheSteadyMotionWithZeroDeviation) {
  // Started on the trim, the deviation is zero, so u = u_trim exactly at t = 0 (K times an
  // exact zero); afterwards it grows only with the trim residual (<= 1e-12 rad/s^2) and the
  // integrator's error: at accuracy 1e-12 (relative, of s up to 1.5 m) well below 1e-9 over
  // 3 s, and the voltage deviation K times that (pp's gains reach ~1e3 V per unit: < 1e-6 V).
  // pp, lqr and pismc (its integral z integrates the zero deviation, its switching term sees
  // sigma = 0).
  const RobotParams robot;
  ModelOptions tight;
  tight.accuracy = 1e-12;
  struct Case { const char* model; OperatingPoint point; const char* kind; };
  for (const Case& c : {Case{"reduced", point_of(0, 0, kSlope3deg), "lqr"},
                        Case{"exact", point_of(0.5, 2.0, 0), "lqr"},
                        Case{"exact", point_of(0.3, 0, kSlope3deg), "pp"},
                        Case{"reduced", point_of(0.5, 0, kSlope3deg), "pismc"}}) {
    SCOPED_TRACE(std::string(c.model) + " " + c.kind + " at " + operating_point_text(c.point));
    auto plant = make_plant(c.model, robot, tight);
    ControllerSpec spec = lqr_at(c.point);
    spec.type = spec.label = c.kind;
    if (spec.type == "pismc") {
      spec.kind<PismcOptions>().boundary_layer = 1.0;  // smooth: the adaptive integrator steps
      if (std::string(c.model) == "reduced") spec.kind<PismcOptions>().eta = 10;
    }
    Trim trim;
    const auto controller = designed_about(spec, *plant, c.point.slope_rad, trim);
    const Eigen::VectorXd z0 = Eigen::VectorXd::Zero(controller->state_dim());
    const Input u0 = controller->voltages(0.0, trim.y, z0);
    EXPECT_EQ(u0[kVR], trim.u[kVR]);
    EXPECT_EQ(u0[kVL], trim.u[kVL]);
    const Trajectory traj = simulate(*plant, *controller, scenario_on(c.point.slope_rad, trim.y, 3.0));
    ASSERT_EQ(traj.status, RunStatus::ok) << traj.reason;
    const auto [state, volts] = deviation_from(traj, trim);
    EXPECT_LT(state, 1e-9);
    EXPECT_LT(volts, 1e-6);
  }
}

TEST(DesignPoint, ARestDesignOnASlopeSettlesAtTheOffsetItsLinearLoopPredicts) {
  // The rest-designed u = -K0 y about the slope trim (y_t, u_t), x = y - y_t:
  // x' = A x + B (-K0 x - K0 y_t - u_t), so x* = (A - B K0)^-1 B (u_t + K0 y_t). A's s column is
  // zero (nothing depends on where the robot is), and the nonlinear equilibrium is the trim
  // shifted in s, so this linear x* is the exact one: it must have only an s component. After
  // 40 s the slowest closed-loop pole (-0.9 1/s) has decayed by e^-36: 1e-9 m of the offset.
  // The design at the point has no offset: s -> 0, pitch -> the trim's.
  const RobotParams robot;
  auto plant = make_plant("reduced", robot, ModelOptions{});
  TrimRequest request;
  request.point = point_of(0, 0, kSlope3deg);
  const Trim trim = find_trim(*plant, request);
  const LinearModel at = linearize_at_trim(*plant, trim);
  ControllerSpec rest;
  rest.type = rest.label = "lqr";
  const GainMatrix K0 = design_gain(rest, plant->linearize(), "test");
  const StateMatrix closed = at.A - at.B * K0;
  const State predicted = trim.y + State(closed.lu().solve(at.B * (trim.u + K0 * trim.y)));
  EXPECT_LT(std::abs(predicted[kPitch] - trim.y[kPitch]), 1e-12);
  EXPECT_GT(std::abs(predicted[kS]), 0.01);  // a centimetre-scale offset downhill or up
  const double slowest = closed.eigenvalues().real().maxCoeff();
  ASSERT_LT(slowest, -0.9);

  const Scenario from_rest = scenario_on(kSlope3deg, State::Zero(), 40.0);
  const auto rest_controller = build_controller(rest, plant->linearize(), "test");
  const Observation end_rest = simulate(*plant, *rest_controller, from_rest).samples.back();
  EXPECT_NEAR(end_rest.y[kS], predicted[kS], 1e-7);
  EXPECT_NEAR(end_rest.y[kPitch], trim.y[kPitch], 1e-7);

  Trim same;
  const auto at_point = designed_about(lqr_at(request.point), *plant, kSlope3deg, same);
  const Observation end_point = simulate(*plant, *at_point, from_rest).samples.back();
  EXPECT_NEAR(end_point.y[kS], 0.0, 1e-7);
  EXPECT_NEAR(end_point.y[kPitch], trim.y[kPitch], 1e-7);
  EXPECT_NEAR(end_point.voltages[kVR], trim.u[kVR], 1e-6);
}

TEST(DesignPoint, UnsetKeysTakeTheScenariosAndAMismatchIsRefusedNamingTheKey) {
  ControllerSpec spec;
  spec.type = spec.label = "lqr";
  spec.key_path = "controllers[0]";
  spec.design_point = DesignPoint{};
  ReferencePoint circle;
  circle.v_mps = 0.5;
  circle.heading_rate_radps = 2.0;
  spec.options.reference.points = {circle};
  const OperatingPoint p = resolve_design_point(spec, 0.0, "f.yaml");
  EXPECT_EQ(p.v_mps, 0.5);
  EXPECT_EQ(p.heading_rate_radps, 2.0);
  EXPECT_EQ(resolve_design_point(spec, 0.1, "f.yaml").slope_rad, 0.1);
  spec.design_point->slope_rad = 0.05;
  expect_input_error([&] { resolve_design_point(spec, 0.0, "f.yaml"); },
                     {"f.yaml: controllers[0].design_point.slope: 0.05", "the scenario's slope is 0"});
  spec.design_point = DesignPoint{0.3, std::nullopt, std::nullopt};
  expect_input_error([&] { resolve_design_point(spec, 0.0, "f.yaml"); },
                     {"controllers[0].design_point.v: 0.3", "v = 0.5", "reference[0]"});
  spec.options.reference.points.front().ramp = true;
  spec.design_point = DesignPoint{};
  expect_input_error([&] { resolve_design_point(spec, 0.0, "f.yaml"); }, {"no ramps"});
}

class DesignPointStudy : public testing::ScratchDirTest {
 protected:
  std::string study(const std::string& controllers, const std::string& rest) const {
    write("s.yaml", "name: s\nrobot: " + source_file("models/paper.yaml") +
                        "\nmodels: [reduced]\ncontrollers: " + controllers + "\n" + rest);
    return path("s.yaml").string();
  }
  testing::RunResult run(const std::vector<std::string>& args) { return testing::run_cli(args, dir_); }
};

TEST_F(DesignPointStudy, DesignPointSweepAndKeysAreReadAndValidated) {
  const std::string scenario =
      "scenarios:\n  - {name: up, slope: 0.05, duration: 1}\n";
  const Experiment e = load_experiment(study(
      "[{name: rest, type: lqr}, {name: op, type: lqr, design_point: {}, redesign: per_point}]",
      scenario + "sweeps: [{param: controller.design_point.v, values: [0, 0.2]}]\n"));
  EXPECT_FALSE(e.controllers[0].design_point);
  ASSERT_TRUE(e.controllers[1].design_point);
  EXPECT_TRUE(e.controllers[1].redesign_per_point);
  const RunPlan plan(e);
  // Group order (point, scenario, controller): group 3 is point 1 of `op`.
  EXPECT_EQ(plan.setup(plan.group(3)).controller.design_point->v_mps, 0.2);
  expect_input_error([&] { load_experiment(study("[{name: op, type: lqr, design_point: {speed: 1}}]", scenario)); },
                     {"controllers[0].design_point", "speed"});
  expect_input_error([&] { load_experiment(study("[{name: op, type: lqr, redesign: always}]", scenario)); },
                     {"controllers[0].redesign", "always", "nominal or per_point"});
  expect_input_error([&] { load_experiment(study("[{name: rest, type: lqr}]",
                                                 scenario + "sweeps: [{param: controller.design_point.v, values: [1]}]\n")); },
                     {"sweeps[0].param", "controller.design_point.v", "no controller of this experiment has it"});
}

TEST_F(DesignPointStudy, PerPointRedesignIsTheDesignOnThatPointsRobot) {
  // closed_loop_max_real_1ps is max Re eig(A_p - B_p K) of the point's robot: with
  // `redesign: per_point` K is the LQR on that robot itself (as `twip design` computes it),
  // with the nominal design K is the nominal robot's. Both to the CSV's 17 digits (1e-12).
  const std::string file = study(
      "[{name: fixed, type: lqr}, {name: own, type: lqr, redesign: per_point}]",
      "scenario: {x0: {pitch: 0.1}, duration: 1}\nsweeps: [{param: robot.chassis_mass, values: [1.13, 2.5]}]\n");
  const testing::RunResult r = run({"run", file, "-o", "out", "--quiet", "--no-report"});
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  const Table runs = read_csv_file(path("out/runs.csv"));
  ASSERT_EQ(runs.rows.size(), 4u);
  RobotParams heavy;
  heavy.chassis_mass = 2.5;
  const LinearModel lin = make_plant("reduced", heavy, ModelOptions{})->linearize();
  const LinearModel nominal = make_plant("reduced", RobotParams{}, ModelOptions{})->linearize();
  ControllerSpec lqr;
  lqr.type = "lqr";
  const auto rate = [&lin](const GainMatrix& K) {
    return Eigen::MatrixXd(lin.A - lin.B * K).eigenvalues().real().maxCoeff();
  };
  const double own = rate(design_gain(lqr, lin, "test"));
  const double fixed = rate(design_gain(lqr, nominal, "test"));
  // Rows: point 1 is groups 2 (fixed) and 3 (own).
  EXPECT_NEAR(*runs.number(3, "closed_loop_max_real_1ps"), own, 1e-12 * std::abs(own));
  EXPECT_NEAR(*runs.number(2, "closed_loop_max_real_1ps"), fixed, 1e-12 * std::abs(fixed));
  EXPECT_GT(std::abs(own - fixed), 1e-3);  // the re-design matters
  EXPECT_EQ(runs.cell(0, "closed_loop_max_real_1ps"), runs.cell(1, "closed_loop_max_real_1ps"));
}

TEST_F(DesignPointStudy, SimulateAboutRefusesABadKeyNamingIt) {
  const testing::RunResult bad = run({"simulate", "--model", "reduced", "--controller", "lqr",
                                      "--about", "v=0.5,speed=2", "-o", "t.csv"});
  EXPECT_EQ(bad.exit_code, 2) << describe(bad);
  EXPECT_NE(bad.err.find("--about"), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("speed"), std::string::npos) << bad.err;
  EXPECT_FALSE(std::filesystem::exists(path("t.csv")));
  const testing::RunResult ok = run({"simulate", "--model", "reduced", "--controller", "lqr",
                                     "--about", "v=0.5,slope=0.05", "--duration", "4", "-o", "t.csv"});
  ASSERT_EQ(ok.exit_code, 0) << describe(ok);
  // From upright rest onto the steady motion (s_ref = 0.5 t): after 4 s (LQR settling ~1 s) on it.
  const Table t = read_csv_file(path("t.csv"));
  EXPECT_NEAR(*t.number(t.rows.size() - 1, "v"), 0.5, 0.01);
  EXPECT_NEAR(*t.number(t.rows.size() - 1, "s"), 2.0, 0.01);
}

}  // namespace
}  // namespace twip

namespace twip {
namespace {

TEST_F(DesignPointStudy, TheOperatingPointsStudyCutDownAnswersInItsTable) {
  // experiments/operating_points.yaml on reduced only, without pushes: the slope's rest design
  // keeps the s offset its linear loop predicts (~ -0.115 m, the test above derives it), the
  // design at the point none (its residual is the 8 s settling: e^(-2.1 x 8) ~ 1e-8 of 0.1 m).
  std::string text = testing::slurp_existing(source_file("experiments/operating_points.yaml"));
  const auto replace = [&text](const std::string& from, const std::string& to) {
    const size_t at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
  };
  replace("models: [reduced, exact, full]", "models: [reduced]");
  replace("values: [0, 1, 2, 3, 4]", "values: [0]");
  replace("robot: ../models/paper.yaml", "robot: " + source_file("models/paper.yaml"));
  write("op.yaml", text);
  const testing::RunResult r = run({"run", path("op.yaml").string(), "-o", "out", "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  const Table runs = read_csv_file(path("out/runs.csv"));
  ASSERT_EQ(runs.rows.size(), 4u);  // groups: slope3 rest, slope3 op, circle rest, circle op
  EXPECT_NEAR(*runs.number(0, "final_s_error_m"), -0.115, 0.002);
  EXPECT_LT(std::abs(*runs.number(1, "final_s_error_m")), 1e-7);
  EXPECT_LT(std::abs(*runs.number(3, "final_s_error_m")), 1e-9);
  EXPECT_GT(std::abs(*runs.number(2, "final_s_error_m")), 1e-4);  // behind without the feedforward
  const std::string report = testing::slurp_existing(path("out/report.md"));
  EXPECT_NE(report.find("## Designing at the operating point"), std::string::npos);
  EXPECT_NE(report.find("| slope3 | reduced | lqr_op | v 0 m/s, ω 0 rad/s, slope 0.0524 rad"),
            std::string::npos) << report;
}

}  // namespace
}  // namespace twip
