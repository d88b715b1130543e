// Exports for notebooks and other tools (issue 14, parts 4 and 5): linearize/design as
// .npz/.mat equal to their JSON, the robot as URDF (parsed by liburdfdom) and MJCF (loaded by
// MuJoCo), the JSON sidecar beside every trajectory CSV, and --quiet.
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>
#include <nlohmann/json.hpp>
#include <urdf_parser/urdf_parser.h>

#include "test_support.hpp"
#include "twip/io/robot_description.hpp"
#include "twip/format.hpp"
#include "twip/io/results.hpp"
#include "twip/models/mujoco_model.hpp"
#include "twip/models/robot_params.hpp"
#include "twip/version.hpp"

namespace {

namespace fs = std::filesystem;
using twip::testing::describe;
using twip::testing::RunResult;
using twip::testing::slurp;
using twip::testing::source_file;

/// A robot whose every value has a full 17-digit mantissa, so a value printed with fewer
/// digits than a double needs fails the exact round trips below.
twip::RobotParams odd_robot() {
  return twip::apply_param_overrides(
      twip::paper_robot_params(),
      {"chassis_mass=1.1300000000000001", "chassis_pitch_inertia=0.0041234567890123456",
       "chassis_yaw_inertia=0.00018765432109876543", "chassis_roll_inertia=0.0040123456789012345",
       "com_height=0.070123456789012345", "wheel_mass=0.030123456789012345",
       "wheel_inertia=3.9123456789012345e-05", "wheel_track=0.20123456789012345"});
}

class Exports : public twip::testing::ScratchDirTest {
 protected:
  RunResult run(const std::vector<std::string>& args) { return twip::testing::run_cli(args, dir_); }
  void run_ok(const std::vector<std::string>& args) {
    const RunResult r = run(args);
    ASSERT_EQ(r.exit_code, 0) << describe(r);
  }
  /// Runs /usr/bin/python3 on `script` with `args` (in the scratch folder); its output, or
  /// a failure with that output.
  std::string python_ok(const std::string& script, const std::string& args) {
    const std::string log = path("python.log").string();
    const std::string command = "cd '" + dir_.string() + "' && /usr/bin/python3 '" + script + "' " +
                                args + " > '" + log + "' 2>&1";
    const int status = std::system(command.c_str());
    EXPECT_EQ(status, 0) << slurp(log);
    return slurp(log);
  }
};

// ------------------------------------------------------------------ npz / mat

TEST_F(Exports, LinearizeAndDesignNpzAndMatEqualTheirJsonToTheLastBit) {
  const std::vector<std::vector<std::string>> commands{
      {"linearize", "--model", "paper"},
      {"linearize", "--model", "reduced", "--about", "v=0.3"},
      {"design", "--model", "paper", "--controller", "lqr", "--control-dt", "0.005"},
      {"design", "--model", "reduced", "--controller", "pismc"}};
  for (size_t i = 0; i < commands.size(); ++i) {
    const std::string base = "out" + std::to_string(i);
    for (const char* format : {"json", "npz", "mat"}) {
      std::vector<std::string> args = commands[i];
      args.insert(args.end(), {"--format", format, "-o", base + "." + format});
      run_ok(args);
    }
    // JSON to -o is the stdout text (the flag only redirects it).
    const RunResult stdout_json = run(commands[i]);
    ASSERT_EQ(stdout_json.exit_code, 0) << describe(stdout_json);
    EXPECT_EQ(stdout_json.out, slurp(path(base + ".json")));
    const std::string log = python_ok(source_file("tests/exports/check_arrays.py"),
                                      base + ".json " + base + ".npz " + base + ".mat");
    EXPECT_NE(log.find("equal to the last bit: A"), std::string::npos) << log;
    EXPECT_NE(log.find("equal to the last bit: state_names"), std::string::npos) << log;
    if (commands[i][0] == "design") {
      EXPECT_NE(log.find("equal to the last bit: K"), std::string::npos) << log;
      EXPECT_NE(log.find("equal to the last bit: closed_loop_eigenvalues"), std::string::npos) << log;
      EXPECT_NE(log.find("eig(A - B K)"), std::string::npos) << log;
    }
  }
  // Deterministic bytes: the same command writes the same .npz and .mat (no time stamps).
  run_ok({"linearize", "--model", "paper", "--format", "npz", "-o", "again.npz"});
  run_ok({"linearize", "--model", "paper", "--format", "mat", "-o", "again.mat"});
  EXPECT_EQ(slurp(path("again.npz")), slurp(path("out0.npz")));
  EXPECT_EQ(slurp(path("again.mat")), slurp(path("out0.mat")));
}

TEST_F(Exports, BadFormatFlagsAreInputErrors) {
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases{
      {{"linearize", "--model", "paper", "--format", "xml"},
       "command line: --format: xml: expected json, npz or mat"},
      {{"design", "--model", "paper", "--controller", "lqr", "--format", "npz"},
       "command line: --format: npz: needs -o FILE"},
      {{"linearize", "--model", "paper", "--format", "mat", "-o", "no/such/dir/a.mat"}, "no/such/dir"},
      {{"export", "--format", "sdf", "-o", "r.sdf"}, "command line: --format: sdf: expected urdf or mjcf"},
      {{"export", "--format", "urdf"}, "command line: -o"}};
  for (const auto& [args, message] : cases) {
    const RunResult r = run(args);
    EXPECT_EQ(r.exit_code, 2) << describe(r);
    EXPECT_NE(r.err.find(message), std::string::npos) << describe(r);
  }
  EXPECT_FALSE(fs::exists(path("r.sdf")));
}

// ------------------------------------------------------------------ URDF / MJCF

TEST(RobotDescription, UrdfParsesWithUrdfdomAndMassesAndInertiasRoundTripExactly) {
  const twip::RobotParams p = odd_robot();
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(twip::robot_urdf(p));
  ASSERT_TRUE(model) << "liburdfdom refused the URDF";
  EXPECT_EQ(model->getName(), "twip");
  // A floating base: world -> chassis by a floating joint at the axle height.
  EXPECT_EQ(model->getRoot()->name, "world");
  const urdf::JointConstSharedPtr base = model->getJoint("base");
  ASSERT_TRUE(base);
  EXPECT_EQ(base->type, urdf::Joint::FLOATING);
  EXPECT_EQ(base->child_link_name, "chassis");
  EXPECT_EQ(base->parent_to_joint_origin_transform.position.z, p.wheel_radius);
  const urdf::InertialSharedPtr chassis = model->getLink("chassis")->inertial;
  // Exact equality: the file prints 17 significant digits, which read back as the same double.
  EXPECT_EQ(chassis->mass, p.chassis_mass);
  EXPECT_EQ(chassis->ixx, p.chassis_roll_inertia);
  EXPECT_EQ(chassis->iyy, p.chassis_pitch_inertia);
  EXPECT_EQ(chassis->izz, p.chassis_yaw_inertia);
  EXPECT_EQ(chassis->ixy + chassis->ixz + chassis->iyz, 0.0);
  EXPECT_EQ(chassis->origin.position.z, p.com_height);  // COM l above the axle midpoint O
  for (const auto& [side, y] : {std::pair<std::string, double>{"R", -0.5 * p.wheel_track}, {"L", 0.5 * p.wheel_track}}) {
    const urdf::LinkConstSharedPtr wheel = model->getLink("wheel_" + side);
    ASSERT_TRUE(wheel) << side;
    EXPECT_EQ(wheel->inertial->mass, p.wheel_mass);
    EXPECT_EQ(wheel->inertial->iyy, p.wheel_inertia);  // spin about the axle
    EXPECT_EQ(wheel->inertial->ixx, p.wheel_inertia / 2);
    EXPECT_EQ(wheel->inertial->izz, p.wheel_inertia / 2);
    const auto* cylinder = dynamic_cast<const urdf::Cylinder*>(wheel->collision->geometry.get());
    ASSERT_NE(cylinder, nullptr);
    EXPECT_EQ(cylinder->radius, p.wheel_radius);
    const urdf::JointConstSharedPtr joint = model->getJoint("wheel_" + side);
    EXPECT_EQ(joint->type, urdf::Joint::CONTINUOUS);
    EXPECT_EQ(joint->parent_link_name, "chassis");
    EXPECT_EQ(joint->axis.y, 1.0);  // about +y = a2, the axle
    EXPECT_EQ(joint->parent_to_joint_origin_transform.position.y, y);  // R at -D/2 (conventions)
  }
}

TEST_F(Exports, UrdfLoadsInMujocoWithAFreeChassisAndEveryMass) {
  const twip::RobotParams p = twip::paper_robot_params();
  write("robot.urdf", twip::robot_urdf(p));
  char error[1000] = "";
  mjModel* m = mj_loadXML(path("robot.urdf").c_str(), nullptr, error, sizeof error);
  ASSERT_NE(m, nullptr) << error;
  // The chassis is not welded to the world: a free joint (7 position coordinates) and the two
  // wheel hinges, and the whole robot's mass (not only the wheels').
  EXPECT_EQ(m->nq, 9);
  EXPECT_EQ(m->nv, 8);
  EXPECT_EQ(m->jnt_type[0], mjJNT_FREE);
  EXPECT_NEAR(mj_getTotalmass(m), p.chassis_mass + 2 * p.wheel_mass, 1e-12);
  mj_deleteModel(m);
}

TEST_F(Exports, MjcfGivesTheChassisAVisualGeomAndShortestNumbers) {
  const twip::RobotParams p = twip::paper_robot_params();
  const std::string mjcf = twip::mujoco_mjcf(p, twip::MujocoOptions{});
  EXPECT_NE(mjcf.find("<geom name=\"chassis\" type=\"box\""), std::string::npos) << mjcf;
  // The shortest round-trip form: the paper's 0.03 kg wheel prints as 0.03, not with %.17g's
  // 0.029999999999999999.
  EXPECT_EQ(twip::format_number(p.wheel_mass), "0.03");
  EXPECT_NE(mjcf.find("mass=\"0.03\""), std::string::npos) << mjcf;
  EXPECT_EQ(mjcf.find("0.0299999"), std::string::npos) << mjcf;
  write("robot.xml", mjcf);
  char error[1000] = "";
  mjModel* m = mj_loadXML(path("robot.xml").c_str(), nullptr, error, sizeof error);
  ASSERT_NE(m, nullptr) << error;
  const int chassis = mj_name2id(m, mjOBJ_GEOM, "chassis");
  ASSERT_GE(chassis, 0);
  EXPECT_EQ(m->geom_contype[chassis], 0);  // visual only
  EXPECT_EQ(m->geom_conaffinity[chassis], 0);
  EXPECT_EQ(m->body_mass[m->geom_bodyid[chassis]], p.chassis_mass);  // mass from <inertial>
  mj_deleteModel(m);
}

TEST_F(Exports, MjcfIsTheMujocoPlantsDocumentAndLoadsWithTheSameMasses) {
  write("robot.yaml", slurp(source_file("models/paper.yaml")));
  run_ok({"export", "--format", "mjcf", "--params", "robot.yaml", "--set", "wheel_mass=0.05",
          "-o", "robot.xml"});
  run_ok({"export", "--format", "urdf", "--params", "robot.yaml", "-o", "robot.urdf"});
  twip::RobotParams p = twip::paper_robot_params();
  p.wheel_mass = 0.05;
  EXPECT_EQ(slurp(path("robot.xml")), twip::mujoco_mjcf(p, twip::MujocoOptions{}));
  EXPECT_EQ(slurp(path("robot.urdf")), twip::robot_urdf(twip::paper_robot_params()));
  char error[1000] = "";
  mjModel* m = mj_loadXML(path("robot.xml").c_str(), nullptr, error, sizeof error);
  ASSERT_NE(m, nullptr) << error;
  const auto body = [&](const char* name) { return mj_name2id(m, mjOBJ_BODY, name); };
  ASSERT_GE(body("chassis"), 0);
  EXPECT_EQ(m->body_mass[body("chassis")], p.chassis_mass);
  EXPECT_EQ(m->body_mass[body("wheel_R")], 0.05);
  EXPECT_EQ(m->body_mass[body("wheel_L")], 0.05);
  // MuJoCo's total: chassis + two wheels (mjModel sums the tree below the world body).
  EXPECT_NEAR(mj_getTotalmass(m), p.chassis_mass + 2 * 0.05, 1e-15);
  EXPECT_EQ(m->body_inertia[3 * body("chassis") + 1], p.chassis_pitch_inertia);
  EXPECT_EQ(m->body_inertia[3 * body("wheel_R") + 1], p.wheel_inertia);
  mj_deleteModel(m);
}

// ------------------------------------------------------------------ sidecars

TEST_F(Exports, SimulateWritesASidecarNamingRobotControllerGainScenarioAndColumnUnits) {
  run_ok({"simulate", "--model", "reduced", "--controller", "lqr", "--set", "chassis_mass=1.4",
          "--x0", "pitch=0.1", "--duration", "0.5", "-o", "t.csv"});
  const nlohmann::json side = nlohmann::json::parse(slurp(path("t.csv.json")));
  EXPECT_EQ(side["model"], "reduced");
  EXPECT_EQ(side["robot"]["chassis_mass"].get<double>(), 1.4);
  EXPECT_EQ(side["robot_units"]["chassis_mass"], "kg");
  EXPECT_EQ(side["controller"]["type"], "lqr");
  EXPECT_EQ(side["scenario"]["duration"].get<double>(), 0.5);
  EXPECT_EQ(side["status"], "ok");
  // The columns are the CSV's, in order, each with a unit.
  std::string header = slurp(path("t.csv"));
  header = header.substr(0, header.find('\n'));
  std::string names;
  for (const auto& c : side["columns"]) {
    names += (names.empty() ? "" : ",") + c["name"].get<std::string>();
    EXPECT_FALSE(c["unit"].get<std::string>().empty()) << c;
  }
  EXPECT_EQ(names, header);
  // K is the gain the run used: design's LQR gain for the same robot, to the last bit.
  const RunResult design = run({"design", "--model", "reduced", "--controller", "lqr",
                                "--set", "chassis_mass=1.4", "--json"});
  ASSERT_EQ(design.exit_code, 0) << describe(design);
  EXPECT_EQ(side["controller"]["K"], nlohmann::json::parse(design.out)["K"]);
  EXPECT_EQ(side["twip_version"], twip::version());  // twip --version: test_version.cpp
}

TEST_F(Exports, StudySidecarsCarryThePointsRobotAndMergeCopiesThem) {
  write("s.yaml", "name: s\nrobot: " + source_file("models/paper.yaml") +
                      "\nmodels: [reduced]\ncontrollers: [{name: lqr, type: lqr}]\n"
                      "scenarios: [{name: tilt, x0: {pitch: 0.1}, duration: 0.3}]\n"
                      "sweeps: [{param: robot.chassis_mass, values: [1.0, 1.5]}]\ntrajectories: all\n");
  run_ok({"run", "s.yaml", "-o", "whole", "--no-report"});
  run_ok({"run", "s.yaml", "-o", "a", "--shard", "1/2"});
  run_ok({"run", "s.yaml", "-o", "b", "--shard", "2/2"});
  run_ok({"merge", "-o", "merged", "a", "b"});
  for (const char* point : {"p0", "p1"}) {
    const std::string name = std::string("trajectories/reduced_lqr_") + point + ".csv.json";
    const std::string whole = slurp(path("whole") / name);
    ASSERT_FALSE(whole.empty()) << name;
    EXPECT_EQ(slurp(path("merged") / name), whole) << name;
    const double mass = nlohmann::json::parse(whole)["robot"]["chassis_mass"].get<double>();
    EXPECT_EQ(mass, point == std::string("p0") ? 1.0 : 1.5) << name;
  }
}

TEST_F(Exports, AnimateReadsTheRobotFromTheSidecar) {
  run_ok({"simulate", "--model", "paper", "--controller", "lqr", "--x0", "pitch=0.1",
          "--duration", "0.2", "-o", "t.csv"});
  nlohmann::json side = nlohmann::json::parse(slurp(path("t.csv.json")));
  side["robot"]["wheel_radius"] = -1;  // a sidecar animate read would be refused
  write("t.csv.json", side.dump(1));
  const RunResult r = run({"animate", "t.csv", "-o", "t.gif"});
  EXPECT_EQ(r.exit_code, 2) << describe(r);
  EXPECT_NE(r.err.find("t.csv.json: robot.wheel_radius: -1: must be a finite number > 0"),
            std::string::npos) << describe(r);
  // --params wins over the sidecar (the sidecar is then not read).
  write("robot.yaml", slurp(source_file("models/paper.yaml")));
  run_ok({"animate", "t.csv", "--params", "robot.yaml", "--max-frames", "2", "--quiet", "-o", "t.gif"});
  EXPECT_TRUE(fs::exists(path("t.gif")));
}

// ------------------------------------------------------------------ --quiet

TEST_F(Exports, QuietSilencesEverythingButErrors) {
  write("s.yaml", "name: s\nrobot: " + source_file("models/paper.yaml") +
                      "\nmodels: [reduced]\ncontrollers: [{name: lqr, type: lqr}]\n"
                      "scenario: {x0: {pitch: 0.1}, duration: 0.2}\n");
  const std::vector<std::vector<std::string>> commands{
      {"simulate", "--model", "reduced", "--controller", "lqr", "--duration", "0.2", "-o", "t.csv"},
      {"export", "--format", "urdf", "-o", "r.urdf"},
      {"run", "s.yaml", "-o", "out", "--no-report"}};  // merge logs through the same stream
  for (std::vector<std::string> args : commands) {
    const RunResult loud = run(args);
    EXPECT_EQ(loud.exit_code, 0) << describe(loud);
    EXPECT_FALSE(loud.err.empty()) << args[0] << " says what it did without --quiet";
    args.push_back("--quiet");
    const RunResult quiet = run(args);
    EXPECT_EQ(quiet.exit_code, 0) << describe(quiet);
    EXPECT_EQ(quiet.err, "") << args[0];
  }
  const RunResult bad = run({"simulate", "--quiet", "--model", "nope", "-o", "t.csv"});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("twip: error: "), std::string::npos) << "errors stay: " << describe(bad);
}

}  // namespace
