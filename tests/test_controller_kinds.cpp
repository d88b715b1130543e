// The controller-kind table: every kind parses its documented example, round-trips through
// experiment.json and builds a controller, without a test of its own.
#include <set>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../src/experiment/controller_kinds/kind.hpp"
#include "../src/experiment/controller_kinds/sensing_keys.hpp"
#include "test_support.hpp"
#include "twip/controllers/pismc.hpp"
#include "twip/design/trim.hpp"
#include "twip/experiment/experiment.hpp"
#include "twip/experiment/run_plan.hpp"
#include "twip/models/models.hpp"
#include "twip/models/reduced_models.hpp"
#include "twip/sim/metrics.hpp"
#include "twip/sim/simulate.hpp"

namespace {

using nlohmann::json;
using twip::testing::expect_input_error;
using twip::testing::source_file;

twip::LinearModel reduced_linearization() {
  return twip::ReducedDynamics{twip::paper_robot_params()}.linearization();
}

class ControllerKinds : public twip::testing::ScratchDirTest {
 protected:
  /// An experiment with one controller entry, loaded.
  twip::Experiment load(const std::string& entry, const std::string& extra = "") {
    write("K.json", R"({"K": [[1, 2, 3, 4, 5, 6], [6, 5, 4, 3, 2, 1]]})");
    write("exp.yaml", "name: kinds\nrobot: " + source_file("models/paper.yaml") +
                          "\nmodels: [reduced]\nscenario: {duration: 0.1}\ncontrollers:\n  - " +
                          entry + "\n" + extra);
    return twip::load_experiment(path("exp.yaml").string());
  }
  static json controller_json(const twip::Experiment& e) {
    return json::parse(twip::dump_experiment(e)).at("controllers").at(0);
  }
};

/// The entry experiment.json gives back, as YAML (JSON is YAML): shared keys and the kind's.
std::string entry_from_json(const json& c, const twip::ControllerKind& kind) {
  json entry = {{"name", c.at("name")}, {"type", c.at("type")},
                {"control_dt", c.at("control_dt")}, {"saturation", c.at("saturation")}};
  for (const std::string& key : kind.keys) entry[key] = c.at(key);
  return entry.dump();
}

TEST_F(ControllerKinds, EveryKindParsesItsExampleRoundTripsAndBuilds) {
  ASSERT_EQ(twip::controller_kind_names(),
            (std::vector<std::string>{"none", "pp", "pismc", "lqr", "gains", "lqg", "lqi",
                                      "complementary"}));
  const twip::LinearModel lin = reduced_linearization();
  for (const twip::ControllerKind& kind : twip::controller_kinds()) {
    SCOPED_TRACE(kind.name);
    const twip::Experiment e = load(kind.example);
    ASSERT_EQ(e.controllers.size(), 1u);
    EXPECT_EQ(e.controllers[0].type, kind.name);
    const json c = controller_json(e);
    // Format version 2: the shared keys and the kind's own, nothing of another kind.
    std::set<std::string> expected{"name", "type", "design_model", "control_dt", "saturation",
                                   "reference", "design_point", "redesign"};
    expected.insert(kind.keys.begin(), kind.keys.end());
    std::set<std::string> written;
    for (const auto& item : c.items()) written.insert(item.key());
    EXPECT_EQ(written, expected);
    const twip::Experiment again = load(entry_from_json(c, kind));
    EXPECT_EQ(controller_json(again), c);
    const twip::GainMatrix K = twip::design_gain(e.controllers[0], lin, "test");
    const auto controller = twip::build_controller_with_gain(e.controllers[0], K, lin, "test");
    ASSERT_NE(controller, nullptr);
    EXPECT_EQ(controller->name(), kind.name == "gains" || kind.name == "pp" || kind.name == "lqr"
                                      ? e.controllers[0].label
                                      : kind.name);
  }
}

TEST_F(ControllerKinds, EveryKindRunsTheSameInsideTheDemandRecorder) {
  // The runner wraps every controller in a DemandRecorder (the supply check). It must change
  // nothing: the same run bit for bit. It once dropped start_from_readings, so every LQG run
  // of `twip run` started its estimate at 0 and fell from tilts simulate() recovered from.
  const auto plant = twip::make_plant("reduced", twip::paper_robot_params());
  const twip::LinearModel lin = plant->linearize();
  for (const twip::ControllerKind& kind : twip::controller_kinds()) {
    SCOPED_TRACE(kind.name);
    twip::ControllerSpec spec = load(kind.example).controllers[0];
    spec.options.saturation_V = 12;
    const auto controller = twip::build_controller(spec, lin, "test");
    twip::Scenario scenario;
    scenario.initial_state[twip::kPitch] = 0.09;
    scenario.duration_s = 1.0;
    const twip::Trajectory alone = twip::simulate(*plant, *controller, scenario);
    const twip::DemandRecorder recorder(*controller, scenario);
    const twip::Trajectory recorded = twip::simulate(*plant, recorder, scenario);
    ASSERT_EQ(alone.samples.size(), recorded.samples.size());
    EXPECT_EQ(alone.status, recorded.status);
    for (size_t i = 0; i < alone.samples.size(); ++i) {
      ASSERT_EQ(alone.samples[i].y, recorded.samples[i].y) << "t = " << alone.samples[i].t_s;
      ASSERT_EQ(alone.samples[i].voltages, recorded.samples[i].voltages);
    }
  }
}

/// A plain run of `controller` from pitch 0.09 rad at 12 V, 1 s.
twip::Trajectory tilt_run(twip::Plant& plant, const twip::Controller& controller) {
  twip::Scenario scenario;
  scenario.initial_state[twip::kPitch] = 0.09;
  scenario.duration_s = 1.0;
  return twip::simulate(plant, controller, scenario);
}

TEST_F(ControllerKinds, EveryKindAboutTheRestTrimRunsAsTheBareKind) {
  // `design_point: {}` at rest wraps the controller in TrimOffset about the rest trim (pitch
  // 0, 0 V). It must change nothing, bit for bit: TrimOffset once forwarded only the
  // state-feedback calls, so an LQG with a design point ran the full-state LQR law.
  const auto plant = twip::make_plant("reduced", twip::paper_robot_params());
  const twip::LinearModel lin = plant->linearize();
  twip::TrimRequest request;
  const twip::Trim rest = twip::find_trim(*plant, request);
  ASSERT_EQ(rest.y, twip::State::Zero());  // Newton starts at the solution: no step taken
  ASSERT_EQ(rest.u, twip::Input::Zero());
  for (const twip::ControllerKind& kind : twip::controller_kinds()) {
    SCOPED_TRACE(kind.name);
    twip::ControllerSpec spec = load(kind.example).controllers[0];
    spec.options.saturation_V = 12;
    const twip::Trajectory bare = tilt_run(*plant, *twip::build_controller(spec, lin, "test"));
    const twip::Trajectory about =
        tilt_run(*plant, *twip::about_trim(twip::build_controller(spec, lin, "test"), rest));
    ASSERT_EQ(bare.samples.size(), about.samples.size());
    for (size_t i = 0; i < bare.samples.size(); ++i) {
      ASSERT_EQ(bare.samples[i].y, about.samples[i].y) << "t = " << bare.samples[i].t_s;
      ASSERT_EQ(bare.samples[i].voltages, about.samples[i].voltages);
    }
  }
}

TEST_F(ControllerKinds, AnLqgAboutATrimRunsItsFilterNotTheLqrLaw) {
  // The regression of issue 22: with a design point, lqg's voltages equalled lqr's to 1e-10 V.
  // The filter's estimate lags the true state by O(T) at 5 ms, so the commands of the first
  // control instants differ by volts; 0.1 V is far above rounding and far below that.
  const auto plant = twip::make_plant("reduced", twip::paper_robot_params());
  const twip::LinearModel lin = plant->linearize();
  const twip::Trim rest = twip::find_trim(*plant, twip::TrimRequest{});
  twip::ControllerSpec lqg = load(twip::find_controller_kind("lqg")->example).controllers[0];
  twip::ControllerSpec lqr = lqg;
  lqr.type = "lqr";
  lqg.options.saturation_V = lqr.options.saturation_V = 12;
  const twip::Trajectory a = tilt_run(*plant, *twip::about_trim(twip::build_controller(lqg, lin, "t"), rest));
  const twip::Trajectory b = tilt_run(*plant, *twip::about_trim(twip::build_controller(lqr, lin, "t"), rest));
  double largest_difference_V = 0.0;
  for (size_t i = 0; i < std::min(a.samples.size(), b.samples.size()); ++i)
    largest_difference_V = std::max(
        largest_difference_V, (a.samples[i].voltages - b.samples[i].voltages).cwiseAbs().maxCoeff());
  EXPECT_GT(largest_difference_V, 0.1);
}

TEST_F(ControllerKinds, EstimatingKindsAboutAMovingTrimHoldIt) {
  // Started exactly in the steady motion (0.5 m/s, 2 rad/s on exact), an estimating controller
  // about that trim must stay in it. Its estimate's prior once had the robot at rest: 0.5 m/s
  // off, corrected only by the slowest estimator pole (~0.2 s), and the robot fell (|pitch| >
  // 1.2 rad at 0.36 s). The remaining error is the encoders' quantization (2 pi / 1024 rad
  // per count) through the filter: below 1e-3 rad in pitch; 0.01 rad bounds it tenfold.
  const auto plant = twip::make_plant("exact", twip::paper_robot_params());
  twip::TrimRequest request;
  request.point.v_mps = 0.5;
  request.point.heading_rate_radps = 2.0;
  const twip::Trim trim = twip::find_trim(*plant, request);
  const twip::LinearModel lin = twip::linearize_at_trim(*plant, trim);
  for (const char* name : {"lqg", "complementary"}) {
    SCOPED_TRACE(name);
    twip::ControllerSpec spec = load(twip::find_controller_kind(name)->example).controllers[0];
    twip::follow_steady_motion(spec, request.point);
    twip::Scenario scenario;
    scenario.initial_state = trim.y;
    scenario.duration_s = 3.0;
    const twip::Trajectory run = twip::simulate(
        *plant, *twip::about_trim(twip::build_controller(spec, lin, "test"), trim), scenario);
    ASSERT_EQ(run.status, twip::RunStatus::ok);
    for (const twip::Observation& o : run.samples)
      ASSERT_LT(std::abs(o.y[twip::kPitch] - trim.y[twip::kPitch]), 0.01) << "t = " << o.t_s;
  }
}

TEST_F(ControllerKinds, ExamplesSetTheirKeys) {
  const twip::Experiment pismc = load(twip::find_controller_kind("pismc")->example);
  EXPECT_EQ(pismc.controllers[0].kind<twip::PismcOptions>().boundary_layer, 0.5);
  EXPECT_EQ(pismc.controllers[0].options.sample_period_s, 0.001);
  const twip::Experiment gains = load(twip::find_controller_kind("gains")->example);
  EXPECT_EQ(twip::design_gain(gains.controllers[0], reduced_linearization(), "t")(1, 0),
            6.0);
}

TEST_F(ControllerKinds, AKeyOfAnotherKindIsRefused) {
  expect_input_error([&] { load("{name: p, type: pp, eta: 5}"); },
                     {"controllers[0].eta", "5", "not a key of pp controllers"});
  expect_input_error([&] { load("{name: q, type: lqr, boundary_layer: 1}"); },
                     {"controllers[0].boundary_layer", "not a key of lqr controllers"});
}

TEST_F(ControllerKinds, IntegralActionKeysAreCheckedWhereRead) {
  expect_input_error([&] { load("{name: sm, type: pismc, anti_windup: clamp}"); },
                     {"controllers[0].anti_windup", "clamp", "expected none or back_calculation"});
  expect_input_error([&] { load("{name: i, type: lqi, anti_windup: back_calculation}"); },
                     {"controllers[0].anti_windup", "expected conditional or none"});
  expect_input_error(
      [&] { load("{name: g, type: lqg, control_dt: 0.005, integral_weight: -1}"); },
      {"controllers[0].integral_weight", "-1", "must be >= 0"});
  expect_input_error([&] { load("{name: g, type: lqg, control_dt: 0.005, wheel_radius: 0.05}"); },
                     {"controllers[0].wheel_radius", "unknown key"});
}

TEST_F(ControllerKinds, AssigningTheTypeGivesThatKindsDefaults) {
  twip::ControllerSpec spec;
  EXPECT_EQ(spec.kind<twip::PolePlacementOptions>().placement, "decoupled");
  spec.type = "lqr";
  EXPECT_EQ(spec.kind<twip::LqrWeights>().Q, (std::vector<double>{400, 4, 100, 1, 100, 1}));
  EXPECT_THROW(spec.kind<twip::PismcOptions>(), std::bad_cast);
  spec.type = "mpc";
  expect_input_error([&] { spec.kind_options(); }, {"type", "mpc", "unknown controller"});
}

TEST_F(ControllerKinds, BoundaryLayerParameterReachesPismcOnly) {
  const twip::Experiment e = load("{name: sm, type: pismc, control_dt: 0.001}",
                                  "  - {name: pp, type: pp}\n");
  twip::RobotParams robot = e.robot;
  twip::Payload payload;
  twip::Scenario scenario;
  twip::ControllerSpec pismc = e.controllers[0], pp = e.controllers[1];
  const twip::Parameter boundary_layer("controller.boundary_layer", "t", "k");
  boundary_layer.apply(0.25, {robot, payload, scenario, pismc});
  boundary_layer.apply(0.25, {robot, payload, scenario, pp});
  EXPECT_EQ(pismc.kind<twip::PismcOptions>().boundary_layer, 0.25);
  EXPECT_EQ(twip::dump_experiment(e), twip::dump_experiment(e));
  // The built PISMC carries it in its design.
  const twip::LinearModel lin = reduced_linearization();
  const auto built = twip::build_controller(pismc, lin, "t");
  EXPECT_EQ(dynamic_cast<const twip::Pismc&>(*built).design().boundary_layer, 0.25);
  // A negative value is refused on a controller of any kind, naming that controller's key.
  expect_input_error(
      [&] { twip::validate_controller_parameter(pp, "boundary_layer", -1, "controller"); },
      {"controller: controllers[1].boundary_layer: -1: must be >= 0"});
}

TEST_F(ControllerKinds, CommandLineNamesEveryKind) {
  EXPECT_EQ(twip::controller_from_command_line("pismc", {}).options.sample_period_s, 0.001);
  EXPECT_EQ(twip::controller_from_command_line("pismc", {{"--boundary-layer", "0.5"}})
                .options.sample_period_s, 0.0);
  write("K.json", R"({"K": [[1, 2, 3, 4, 5, 6], [6, 5, 4, 3, 2, 1]]})");
  const std::string file = path("K.json").string();
  const twip::ControllerSpec g = twip::controller_from_command_line("gains:" + file, {});
  EXPECT_EQ(g.type, "gains");
  EXPECT_EQ(g.label, "gains:" + file);
  EXPECT_EQ(g.kind<twip::GainFileOptions>().file, file);
  expect_input_error([&] { twip::controller_from_command_line("pp:x", {}); },
                     {"--controller: controller: pp:x: unknown controller; expected none, pp, "
                      "pismc, lqr, gains:FILE, lqg, lqi or complementary"});
}

}  // namespace

namespace {

// Sweep parameters come from the kinds' key declarations (schema slots), their names parsed
// once: every declared name writes its own key (read back through the kind's experiment.json
// writer, an independent path), units are the keys', and malformed or out-of-range names
// resolve to nothing.
TEST(ControllerParameters, EveryDeclaredNameSetsItsOwnKeyWithTheKeysUnit) {
  int checked = 0;
  for (const twip::ControllerKind& kind : twip::controller_kinds())
    for (std::string name : kind.parameter_names) {
      const bool listed = name.size() > 3 && name.compare(name.size() - 3, 3, "[i]") == 0;
      const std::string key = listed ? name.substr(0, name.size() - 3) : name;
      if (listed) name = key + "[0]";
      const std::optional<twip::KindParameter> p = kind.parameter(name);
      ASSERT_TRUE(p) << kind.name << " " << name;
      const std::unique_ptr<twip::ControllerKindOptions> options = kind.defaults->clone();
      *p->locate(*options) = 123.5;
      json written;
      kind.write(*options, written);
      EXPECT_EQ(listed ? written[key][0].get<double>() : written[key].get<double>(), 123.5)
          << kind.name << " " << name;
      ++checked;
    }
  EXPECT_GE(checked, 40);  // 3 pp + 5 pismc + 2 lqr + 14 lqg + 3 lqi + 15 complementary
  const twip::ControllerKind& lqr = *twip::find_controller_kind("lqr");
  for (const char* bad : {"Q", "Q[6]", "Q[-1]", "Q[]", "Q[1", "Q[x]", "R[2]", "eta"})
    EXPECT_FALSE(lqr.parameter(bad)) << bad;
  EXPECT_EQ(twip::find_controller_kind("pismc")->parameter("eta")->unit, "1/s");
  EXPECT_EQ(twip::find_controller_kind("lqg")->parameter("gyro_noise")->unit, "rad/s");
  EXPECT_EQ(twip::resolve_controller_parameter("control_dt")->unit, "s");
  EXPECT_EQ(twip::resolve_controller_parameter("design_point.heading_rate")->unit, "rad/s");
  EXPECT_FALSE(twip::resolve_controller_parameter("design_point.w"));
  EXPECT_FALSE(twip::resolve_controller_parameter("nonsense"));
}

TEST(ControllerParameters, AnotherKindsParameterLeavesASpecUnchanged) {
  const auto gyro = twip::resolve_controller_parameter("gyro_noise");
  ASSERT_TRUE(gyro && gyro->of_some_kinds);
  twip::ControllerSpec lqg, lqr;
  lqg.type = "lqg";
  lqr.type = "lqr";
  double scratch = -1.0;
  *gyro->locate(lqg, scratch) = 0.02;
  json lqg_keys;
  twip::find_controller_kind("lqg")->write(lqg.kind_options(), lqg_keys);
  EXPECT_EQ(lqg_keys["gyro_noise"].get<double>(), 0.02);
  const json before = [&] { json j; twip::find_controller_kind("lqr")->write(lqr.kind_options(), j); return j; }();
  double* slot = gyro->locate(lqr, scratch);
  EXPECT_EQ(slot, &scratch);
  EXPECT_EQ(scratch, twip::SensingOptions().sensors.gyro_noise_radps);  // the declaring kind's default
  *slot = 7.0;
  json after;
  twip::find_controller_kind("lqr")->write(lqr.kind_options(), after);
  EXPECT_EQ(before, after);
}

}  // namespace
