// Experiment files with scenarios, sweeps, sampling and bisection; the run plan; payloads.
// Library level (the CLI end-to-end checks are in test_study_cli.cpp).
#include <cmath>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "test_support.hpp"
#include "twip/errors.hpp"
#include "twip/experiment/experiment.hpp"
#include "twip/experiment/run_plan.hpp"
#include "twip/models/robot_params.hpp"

namespace {

using twip::testing::expect_input_error;
using twip::testing::source_file;

class StudyFile : public twip::testing::ScratchDirTest {
 protected:
  /// An experiment with one reduced model and pp + lqr, plus `extra` lines.
  twip::Experiment load(const std::string& extra) {
    write("study.yaml", "name: study\nrobot: " + source_file("models/paper.yaml") +
                            "\nmodels: [reduced]\ncontrollers:\n  - {name: pp, type: pp}\n"
                            "  - {name: lqr, type: lqr}\n" + extra);
    return twip::load_experiment(path("study.yaml").string());
  }
  void refused(const std::string& extra, const std::vector<std::string>& fragments) {
    expect_input_error([&] { load(extra); }, fragments);
  }
};

TEST_F(StudyFile, ScenariosSweepsAndBisectionResolve) {
  const twip::Experiment e = load(
      "scenarios:\n"
      "  - {name: tilt, x0: {pitch: 0.1}, duration: 2}\n"
      "  - name: push\n"
      "    duration: 3\n"
      "    reference: [{t: 0}, {t: 1, v: 0.5, heading_rate: 2}]\n"
      "    disturbances: [{type: impulse, t: 1, impulse: 0.1, height: 0.07}]\n"
      "sweeps:\n"
      "  - {param: payload.mass, values: [0, 1, 2]}\n"
      "  - {param: robot.com_height, scale: [0.5, 1.5]}\n"
      "  - {param: scenario.x0.pitch, range: [0.1, 0.3], count: 3}\n"
      "bisection: {param: \"scenario.disturbances[0].impulse\", low: 0, high: 5, scenarios: [push]}\n");
  ASSERT_EQ(e.scenarios.size(), 2u);
  EXPECT_EQ(e.scenarios[1].name, "push");
  ASSERT_TRUE(e.scenarios[1].reference.has_value());
  EXPECT_EQ(e.scenarios[1].reference->points[1].heading_rate_radps, 2.0);
  ASSERT_EQ(e.sweeps.size(), 3u);
  // scale multiplies the nominal com_height (0.07 m): exact products of the decimal inputs.
  EXPECT_EQ(e.sweeps[1].values, (std::vector<double>{0.5 * 0.07, 1.5 * 0.07}));
  // range: low + (high - low) k / (n - 1); the endpoints are exact.
  ASSERT_EQ(e.sweeps[2].values.size(), 3u);
  EXPECT_EQ(e.sweeps[2].values.front(), 0.1);
  EXPECT_EQ(e.sweeps[2].values.back(), 0.3);
  EXPECT_NEAR(e.sweeps[2].values[1], 0.2, 1e-16);
  EXPECT_FALSE(e.save_trajectories) << "sweeps default to no trajectories";
  ASSERT_EQ(e.bisections.size(), 1u);
  EXPECT_EQ(e.bisections[0].scenarios, (std::vector<std::string>{"push"}));

  const twip::RunPlan plan(e);
  EXPECT_EQ(plan.point_count(), 3 * 2 * 3);
  EXPECT_EQ(plan.run_count(), 18 * 2 * 2 * 1);  // points x scenarios x controllers x models
}

TEST_F(StudyFile, GridOrderHasTheFirstAxisSlowestAndTheModelFastest) {
  const twip::Experiment e = load(
      "sweeps:\n  - {param: payload.mass, values: [0, 1]}\n"
      "  - {param: scenario.x0.pitch, values: [0.1, 0.2, 0.3]}\n");
  const twip::RunPlan plan(e);
  EXPECT_EQ(plan.point_values(0), (std::vector<double>{0, 0.1}));
  EXPECT_EQ(plan.point_values(2), (std::vector<double>{0, 0.3}));
  EXPECT_EQ(plan.point_values(3), (std::vector<double>{1, 0.1}));
  // group = (point, scenario, controller), controller fastest.
  const twip::RunGroup g = plan.group(5);
  EXPECT_EQ(g.point, 2);
  EXPECT_EQ(g.controller, 1);
  EXPECT_EQ(plan.run_index(g, 0), 5);
  // Sensor-noise seeds: shared by the controllers of a point, different between points.
  EXPECT_EQ(plan.group(4).seed, plan.group(5).seed);
  EXPECT_NE(plan.group(3).seed, plan.group(5).seed);
  const twip::RunSetup s = plan.setup(plan.group(5));
  EXPECT_EQ(s.scenario.initial_state[twip::kPitch], 0.3);
  EXPECT_EQ(s.robot.chassis_mass, twip::paper_robot_params().chassis_mass);
  EXPECT_EQ(s.controller.label, "lqr");
}

TEST_F(StudyFile, RandomSamplingIsSeededAndStaysInTheSpan) {
  const std::string sweeps =
      "sweeps:\n  - {param: payload.mass, values: [0, 2]}\n"
      "  - {param: robot.wheel_radius, scale: [0.9, 1.1]}\n"
      "sampling: {mode: random, count: 500}\n";
  const twip::Experiment a = load(sweeps + "seed: 7\n");
  const twip::Experiment b = load(sweeps + "seed: 7\n");
  const twip::Experiment c = load(sweeps + "seed: 8\n");
  const twip::RunPlan pa(a), pb(b), pc(c);
  ASSERT_EQ(pa.point_count(), 500);
  double mean = 0.0;
  for (long p = 0; p < 500; ++p) {
    const auto v = pa.point_values(p);
    EXPECT_EQ(v, pb.point_values(p));
    EXPECT_NE(v, pc.point_values(p));
    EXPECT_GE(v[0], 0.0);
    EXPECT_LT(v[0], 2.0);
    EXPECT_GE(v[1], 0.9 * 0.051);
    EXPECT_LE(v[1], 1.1 * 0.051);
    mean += v[0] / 500;
  }
  // Uniform on [0, 2]: mean 1, standard error 2/sqrt(12 * 500) = 0.026; 5 standard errors.
  EXPECT_NEAR(mean, 1.0, 5 * 0.026);
}

TEST_F(StudyFile, PayloadKeepsMassFirstAndSecondMomentsAboutTheAxle) {
  // Independent check: mass, first moment M l and pitch inertia about the axle
  // I + M l^2 of chassis + point mass are additive; the new COM and central inertia must
  // reproduce them. 10 eps relative covers the few roundings.
  const twip::RobotParams r = twip::paper_robot_params();
  const twip::Payload p{0.8, 0.15};
  const twip::RobotParams q = twip::with_payload(r, p);
  const double eps = 1e-15;
  EXPECT_NEAR(q.chassis_mass, r.chassis_mass + p.mass_kg, 10 * eps);
  EXPECT_NEAR(q.chassis_mass * q.com_height, r.chassis_mass * r.com_height + p.mass_kg * p.height_m,
              10 * eps);
  const double about_axle = r.chassis_pitch_inertia + r.chassis_mass * r.com_height * r.com_height +
                            p.mass_kg * p.height_m * p.height_m;
  EXPECT_NEAR(q.chassis_pitch_inertia + q.chassis_mass * q.com_height * q.com_height, about_axle,
              10 * eps * about_axle);
  EXPECT_NEAR(q.chassis_roll_inertia - r.chassis_roll_inertia,
              q.chassis_pitch_inertia - r.chassis_pitch_inertia, 10 * eps);
  EXPECT_EQ(q.chassis_yaw_inertia, r.chassis_yaw_inertia);  // on the yaw axis
  EXPECT_NO_THROW(twip::validate_robot_params(q, "test"));
  const twip::RobotParams same = twip::with_payload(r, twip::Payload{0.0, 0.3});
  EXPECT_EQ(same.com_height, r.com_height);
}

TEST_F(StudyFile, BadStudyFilesNameTheKeyPathAndValue) {
  refused("sweeps:\n  - {param: payload.mass, values: [0, 1]}\n"
          "  - {param: robot.wheel_radius, values: [0.05, -0.05]}\n",
          {"study.yaml", "sweeps[1].values", "-0.05", "wheel_radius"});
  refused("sweeps:\n  - {param: robot.wheel_radus, values: [0.05]}\n",
          {"sweeps[0].param", "robot.wheel_radus", "unknown parameter"});
  refused("sweeps:\n  - {param: payload.mass, values: [0, 1], range: [0, 1], count: 2}\n",
          {"sweeps[0]", "exactly one of values, scale or range"});
  refused("sweeps:\n  - {param: payload.mass, values: [0, 1], count: 2}\n",
          {"sweeps[0].count", "count belongs to range"});
  refused("sweeps:\n  - {param: payload.mass, range: [0, 1], count: 1.5}\n",
          {"sweeps[0].count", "1.5", "whole number"});
  refused("sweeps:\n  - {param: payload.mass, values: []}\n", {"sweeps[0].values", "at least one"});
  refused("sweeps:\n  - {param: payload.mass, values: [-1]}\n", {"sweeps[0].values", "-1", "payload.mass"});
  refused("sweeps:\n  - {param: payload.mass, values: [1]}\n  - {param: payload.mass, values: [2]}\n",
          {"sweeps[1].param", "swept twice"});
  refused("sweeps:\n  - {param: payload.mass, valeus: [1]}\n", {"sweeps[0].valeus", "did you mean values"});
  refused("sweeps:\n  - {param: \"scenario.disturbances[0].impulse\", values: [1]}\n",
          {"sweeps[0].param", "scenario.disturbances[0].impulse", "unknown parameter"});
  refused("sweeps:\n  - {param: controller.control_dt, values: [-0.001]}\n",
          {"sweeps[0].values", "-0.001", "control_dt"});
  refused("sampling: {mode: random, count: 10}\n", {"sampling", "needs sweeps"});
  refused("sweeps:\n  - {param: payload.mass, values: [0, 1]}\nsampling: {mode: lhs}\n",
          {"sampling.mode", "lhs", "grid or random"});
  refused("sweeps:\n  - {param: payload.mass, range: [0, 1], count: 1000000}\n"
          "  - {param: robot.com_height, range: [0.05, 0.1], count: 100}\n",
          {"sweeps", "more than 1e6 runs"});
  refused("scenarios:\n  - {name: a}\n  - {name: a}\n", {"scenarios[1].name", "duplicate"});
  refused("scenarios:\n  - {duration: 1}\n", {"scenarios[0].name", "needs a name"});
  refused("scenario: {duration: 1}\nscenarios: [{name: a}]\n", {"scenarios", "either"});
  refused("scenario: {reference: [{t: 1}, {t: 0.5}]}\n", {"scenario.reference[1].t", "increase"});
  refused("scenario: {measurement: {delay: -0.1}}\n", {"scenario.measurement.delay", "-0.1"});
  refused("scenario: {measurement: {noise: {tilt: 0.1}}}\n", {"scenario.measurement.noise.tilt", "unknown key"});
  refused("scenario: {disturbances: [{type: impulse, t: 1, impulse: 1}]}\n"
          "bisection: {param: \"scenario.disturbances[0].impulse\", low: 2, high: 1}\n",
          {"bisection.high", "must be > low"});
  refused("bisection: {param: robot.chassis_mass, low: 1, high: 2}\n",
          {"bisection.param", "robot.chassis_mass", "scenario.* or controller.*"});
  refused("bisection: {param: controller.saturation, low: -1, high: 3.5}\n",
          {"bisection.low", "-1", "saturation"});
  refused("bisection: {param: scenario.x0.pitch, low: 0, high: 1, scenarios: [nope]}\n",
          {"bisection.scenarios[0]", "nope", "no scenario"});
  // A list of searches: each scenario at most once, a search without scenarios alone.
  refused("scenarios: [{name: a}, {name: b}]\nbisection:\n"
          "  - {param: scenario.x0.pitch, low: 0, high: 1, scenarios: [a, b]}\n"
          "  - {param: scenario.x0.pitch, low: 0, high: 1, scenarios: [b]}\n",
          {"bisection[1].scenarios", "scenario b is already bisected by bisection[0]"});
  refused("scenarios: [{name: a}, {name: b}]\nbisection:\n"
          "  - {param: scenario.x0.pitch, low: 0, high: 1}\n"
          "  - {param: scenario.x0.v, low: 0, high: 1, scenarios: [b]}\n",
          {"bisection[1]", "already bisected by bisection[0]"});
  refused("bisection: []\n", {"bisection", "at least one search"});
  refused("scenarios: [{name: a}]\nbisection:\n  - {param: scenario.x0.pitch, low: 2, high: 1}\n",
          {"bisection[0].high", "must be > low"});
  refused("animations: [{controller: pp, models: [full], file: a.gif}]\n",
          {"animations[0].models[0]", "full", "not one of the experiment's models"});
  refused("animations: [{controller: pp, models: [reduced], file: ../a.gif}]\n",
          {"animations[0].file", "../a.gif"});
  refused("payload: {mass: -0.5}\n", {"payload.mass", "-0.5", ">= 0"});
  refused("trajectories: some\n", {"trajectories", "some", "all or none"});
  refused("report: paper\nscenarios: [{name: a}, {name: b}]\n", {"report", "one scenario"});
}

TEST_F(StudyFile, EachScenarioHasItsOwnSearch) {
  const twip::Experiment e = load(
      "scenarios:\n  - {name: tilt, duration: 2}\n"
      "  - {name: push, duration: 3, disturbances: [{type: impulse, t: 1, impulse: 0.1}]}\n"
      "bisection:\n  - {param: \"scenario.disturbances[0].impulse\", low: 0, high: 5, scenarios: [push]}\n"
      "  - {param: scenario.x0.pitch, low: 0, high: 1, scenarios: [tilt]}\n");
  ASSERT_EQ(e.bisections.size(), 2u);
  EXPECT_EQ(twip::bisection_of(e, "push")->param, "scenario.disturbances[0].impulse");
  EXPECT_EQ(twip::bisection_of(e, "tilt")->param, "scenario.x0.pitch");
  const nlohmann::json j = nlohmann::json::parse(twip::dump_experiment(e));
  ASSERT_EQ(j["bisections"].size(), 2u);
  EXPECT_EQ(j["bisections"][1]["scenarios"], nlohmann::json::array({"tilt"}));
  EXPECT_EQ(twip::bisection_of(load("scenarios: [{name: a}]\n"), "a"), nullptr);
}

TEST_F(StudyFile, DumpHasEveryResolvedDefault) {
  const twip::Experiment e = load("sweeps:\n  - {param: payload.mass, values: [0, 1]}\n");
  const nlohmann::json j = nlohmann::json::parse(twip::dump_experiment(e));
  EXPECT_EQ(j["counts"]["runs"], 4);
  EXPECT_EQ(j["controllers"][1]["Q"].size(), 6u);
  EXPECT_EQ(j["scenarios"][0]["name"], "default");
  EXPECT_EQ(j["scenarios"][0]["duration"], 10.0);
  EXPECT_EQ(j["robot"]["chassis_mass"], 1.13);
  EXPECT_EQ(j["trajectories"], "none");
}

}  // namespace
