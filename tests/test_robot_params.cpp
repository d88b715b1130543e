// Robot parameter files: the paper file, every rejection rule, --set overrides, and that the
// layers below the entry points take the params (and model options) as validated.
#include <gtest/gtest.h>

#include "test_support.hpp"
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <initializer_list>
#include <iostream>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "twip/errors.hpp"
#include "twip/format.hpp"
#include "twip/io/robot_file.hpp"
#include "twip/models/models.hpp"
#include "twip/models/robot_params.hpp"
#include "twip/models/plant.hpp"

namespace fs = std::filesystem;
using twip::InputError;
using twip::RobotParams;

namespace {

using twip::testing::expect_input_error;
using twip::testing::source_file;

// The docs/conventions.md "Parameter names" table, typed in independently of the library.
const std::vector<std::pair<std::string, std::string>>& table() {
  static const std::vector<std::pair<std::string, std::string>> rows = {
      {"chassis_mass", "1.13"},
      {"chassis_pitch_inertia", "0.0041"},
      {"chassis_yaw_inertia", "0.00018"},
      {"chassis_roll_inertia", "0.004"},
      {"com_height", "0.07"},
      {"wheel_mass", "0.03"},
      {"wheel_inertia", "0.000039"},
      {"wheel_radius", "0.051"},
      {"wheel_track", "0.2"},
      {"motor_torque_constant", "0.006123"},
      {"motor_back_emf_constant", "0.006087"},
      {"motor_resistance", "3"},
      {"gravity", "9.81"},
  };
  return rows;
}

std::string paper_file() { return std::string(TWIP_SOURCE_DIR) + "/models/paper.yaml"; }


void expect_same_params(const RobotParams& a, const RobotParams& b) {
  for (const twip::ParamField& f : twip::robot_param_fields())
    EXPECT_EQ(a.*(f.member), b.*(f.member)) << f.key;
}

/// A scratch directory per test, removed afterwards.
class RobotParamsFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = std::string(info->test_suite_name()) + "_" + info->name();
    for (char& c : name)
      if (c == '/') c = '_';  // parameterized tests are named "Suite/Test/3"
    dir_ = fs::temp_directory_path() / ("twip_params_" + std::to_string(::getpid()) + "_" + name);
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  /// Writes `text` to <dir>/<name> and returns the path.
  std::string write(const std::string& name, const std::string& text) const {
    const std::string path = (dir_ / name).string();
    std::ofstream(path) << text;
    return path;
  }

  /// The paper's file with `key` given `value` (or dropped if value is null), plus `extra`.
  static std::string paper_text(const std::string& key = "", const char* value = "1",
                                const std::string& extra = "") {
    std::string text;
    for (const auto& [k, v] : table()) {
      if (k == key && value == nullptr) continue;
      text += k + ": " + (k == key ? std::string(value) : v) + "\n";
    }
    return text + extra;
  }

  fs::path dir_;
};

}  // namespace

// ------------------------------------------------------------------ the paper's robot

TEST(RobotParamsPaper, FileEqualsPaperRobotParams) {
  expect_same_params(twip::load_robot_params(paper_file()), twip::paper_robot_params());
}

TEST(RobotParamsPaper, FileMatchesConventionsTable) {
  const RobotParams p = twip::load_robot_params(paper_file());
  EXPECT_EQ(p.chassis_mass, 1.13);
  EXPECT_EQ(p.chassis_pitch_inertia, 0.0041);
  EXPECT_EQ(p.chassis_yaw_inertia, 0.00018);
  EXPECT_EQ(p.chassis_roll_inertia, 0.004);
  EXPECT_EQ(p.com_height, 0.07);
  EXPECT_EQ(p.wheel_mass, 0.03);
  EXPECT_EQ(p.wheel_inertia, 0.000039);
  EXPECT_EQ(p.wheel_radius, 0.051);
  EXPECT_EQ(p.wheel_track, 0.2);
  EXPECT_EQ(p.motor_torque_constant, 0.006123);
  EXPECT_EQ(p.motor_back_emf_constant, 0.006087);
  EXPECT_EQ(p.motor_resistance, 3.0);
  EXPECT_EQ(p.gravity, 9.81);
  EXPECT_EQ(p.motor_inductance, 0.0);
}

TEST(RobotParamsPaper, FieldTableFollowsConventionsOrder) {
  const auto& fields = twip::robot_param_fields();
  // The conventions table, then the optional keys: wheel_friction, motor_supply_voltage,
  // motor_inductance, and the actuator's (docs/actuator.md).
  const std::vector<std::string> optional = {
      "wheel_friction",          "motor_supply_voltage",     "motor_inductance",
      "gear_ratio",              "gear_efficiency",          "motor_current_limit",
      "motor_voltage_dead_band", "motor_coulomb_friction",   "motor_viscous_friction",
      "bearing_coulomb_friction", "bearing_viscous_friction", "gear_backlash",
      "friction_smoothing_speed"};
  ASSERT_EQ(fields.size(), table().size() + optional.size());
  for (std::size_t i = 0; i < table().size(); ++i) {
    EXPECT_EQ(fields[i].key, table()[i].first);
    EXPECT_TRUE(fields[i].required) << fields[i].key;
  }
  for (std::size_t i = 0; i < optional.size(); ++i) {
    EXPECT_EQ(fields[table().size() + i].key, optional[i]);
    EXPECT_FALSE(fields[table().size() + i].required) << optional[i];
  }
}

TEST(RobotParamsPaper, PaperParamsAreValid) {
  EXPECT_NO_THROW(twip::validate_robot_params(twip::paper_robot_params(), "paper"));
}

TEST(MessageText, ShortenKeepsEightyCharactersAndSaysHowLongTheTextWas) {
  EXPECT_EQ(twip::shorten_for_message("0.25 kg"), "0.25 kg");
  EXPECT_EQ(twip::shorten_for_message(std::string(80, 'x')), std::string(80, 'x'));
  EXPECT_EQ(twip::shorten_for_message(std::string(81, 'x')),
            std::string(77, 'x') + "... (81 characters)");
  EXPECT_EQ(twip::shorten_for_message(std::string("a\nb\x01\x7f")), "a?b??");
}

// ------------------------------------------------------------------ file-level errors

TEST_F(RobotParamsFiles, MissingFileNamesPathAndReason) {
  const std::string path = (dir_ / "nope.yaml").string();
  expect_input_error([&] { twip::load_robot_params(path); }, {path, "No such file or directory"});
}

TEST_F(RobotParamsFiles, DirectoryIsNotAFile) {
  const std::string path = dir_.string();
  expect_input_error([&] { twip::load_robot_params(path); }, {path, "is a directory, not a model file"});
}

TEST_F(RobotParamsFiles, LongNonNumericValueIsRefusedInLinearTime) {
  // The unit hint once re-parsed every prefix of the value: quadratic, minutes for this
  // 1,000,000-character value (a hang under fuzzing). Now one pass.
  const std::string path = write("long.yaml", "chassis_mass: " + std::string(1000000, 'a') + "\n");
  expect_input_error([&] { twip::load_robot_params(path); },
                     {path, "chassis_mass", "must be a plain decimal number"});
  const std::string digits = write("digits.yaml", "chassis_mass: " + std::string(500000, '1') +
                                                      std::string(500000, 'x') + "\n");
  expect_input_error([&] { twip::load_robot_params(digits); },
                     {digits, "chassis_mass", "must be a plain decimal number"});
}

TEST_F(RobotParamsFiles, HugeFileIsRefusedWithoutReadingItAll) {
  // /dev/zero as a robot file would otherwise be read until memory runs out: the one input
  // opener takes regular files only.
  expect_input_error([] { twip::load_robot_params("/dev/zero"); },
                     {"/dev/zero", "not a regular file (a character device)"});
  const std::string path = write("big.yaml", std::string(std::size_t{1} << 21, '#'));
  expect_input_error([&] { twip::load_robot_params(path); }, {path, "larger than 1048576 bytes"});
}

TEST_F(RobotParamsFiles, PathWithNulIsRefused) {
  const std::string path = write("paper.yaml", paper_text());
  expect_input_error([&] { twip::load_robot_params(path + std::string(1, '\0') + ".txt"); },
                     {path, "NUL character"});
}

TEST_F(RobotParamsFiles, MalformedYamlGivesLineAndColumn) {
  const std::string path = write("bad.yaml", "chassis_mass: 1.13\nwheel_mass: [0.03\n");
  expect_input_error([&] { twip::load_robot_params(path); }, {path, "malformed YAML", "line 3"});
  const std::string path2 = write("bad2.yaml", "chassis_mass: 1.13\n  wheel_mass: 0.03\n");
  expect_input_error([&] { twip::load_robot_params(path2); },
                     {path2, "malformed YAML at line 2, column 13", "illegal map value"});
}

TEST_F(RobotParamsFiles, TopLevelMustBeAMapping) {
  expect_input_error([&] { twip::load_robot_params(write("list.yaml", "- 1\n- 2\n")); },
                     {"list.yaml", "top level is a list"});
  expect_input_error([&] { twip::load_robot_params(write("scalar.yaml", "hello\n")); },
                     {"scalar.yaml", "'hello'"});
  expect_input_error([&] { twip::load_robot_params(write("empty.yaml", "# nothing\n")); },
                     {"empty.yaml", "file is empty"});
  expect_input_error([&] { twip::load_robot_params(write("null.yaml", "~\n")); },
                     {"null.yaml", "top level is empty"});
  expect_input_error(
      [&] { twip::load_robot_params(write("two.yaml", paper_text() + "---\n" + paper_text())); },
      {"two.yaml", "2 YAML documents"});
}

// ------------------------------------------------------------------ key errors

TEST_F(RobotParamsFiles, MissingRequiredKey) {
  for (const auto& [key, value] : table()) {
    const std::string path = write("missing.yaml", paper_text(key, nullptr));
    expect_input_error([&] { twip::load_robot_params(path); },
                       {path, key + ": <missing>", "required"});
  }
}

TEST_F(RobotParamsFiles, OptionalInductanceMayBeGiven) {
  const RobotParams p =
      twip::load_robot_params(write("l.yaml", paper_text("", "", "motor_inductance: 0.0025\n")));
  EXPECT_EQ(p.motor_inductance, 0.0025);
}

TEST_F(RobotParamsFiles, UnknownKeySuggestsClosest) {
  const std::string path = write("typo.yaml", paper_text("", "", "chasis_mass: 1.2\n"));
  expect_input_error([&] { twip::load_robot_params(path); },
                     {path + ": chasis_mass: 1.2: unknown key; did you mean chassis_mass?"});
  const std::string path2 = write("typo2.yaml", paper_text("", "", "Wheel_Raduis: 0.05\n"));
  expect_input_error([&] { twip::load_robot_params(path2); },
                     {"Wheel_Raduis", "did you mean wheel_radius?"});
}

TEST_F(RobotParamsFiles, UnknownKeyFarFromAllListsKnownKeys) {
  const std::string path = write("far.yaml", paper_text("", "", "battery: 7.4\n"));
  expect_input_error([&] { twip::load_robot_params(path); },
                     {path, "battery: 7.4", "known keys: chassis_mass,", "motor_inductance"});
}

TEST_F(RobotParamsFiles, NonScalarKeyIsUnknown) {
  const std::string path = write("key.yaml", paper_text("", "", "? [a, b]\n: 1\n"));
  expect_input_error([&] { twip::load_robot_params(path); }, {path, "[a, b]", "unknown key"});
}

TEST_F(RobotParamsFiles, DuplicatedKey) {
  const std::string path = write("dup.yaml", paper_text("", "", "wheel_radius: 0.06\n"));
  expect_input_error([&] { twip::load_robot_params(path); },
                     {path + ": wheel_radius: 0.06: duplicated key (lines 8 and 14)"});
}

// ------------------------------------------------------------------ value errors

struct BadValue {
  const char* text;   // as written in the file
  const char* shown;  // as the message must show it
  const char* problem;
};
// Readable test names in ctest and gtest output (not a byte dump of the struct).
void PrintTo(const BadValue& bad, std::ostream* os) { *os << "chassis_mass: " << bad.text; }

class RobotParamsBadValue : public RobotParamsFiles,
                            public ::testing::WithParamInterface<BadValue> {};

TEST_P(RobotParamsBadValue, RejectedNamingFileKeyAndValue) {
  const BadValue& bad = GetParam();
  const std::string path = write("value.yaml", paper_text("chassis_mass", bad.text));
  expect_input_error([&] { twip::load_robot_params(path); },
                     {path + ": chassis_mass: " + bad.shown + ": ", bad.problem});
}

INSTANTIATE_TEST_SUITE_P(
    RobotParamsNotANumber, RobotParamsBadValue,
    ::testing::Values(BadValue{"abc", "abc", "must be a plain decimal number"},
                      BadValue{"[1, 2]", "[1, 2]", "not a list"},
                      BadValue{"{a: 1}", "{a: 1}", "not a mapping"},
                      BadValue{"1.2.3", "1.2.3", "must be a plain decimal number"},
                      BadValue{"12kg", "12kg", "no unit: kg is implied"},
                      BadValue{"1.13 kg", "1.13 kg", "no unit: kg is implied"},
                      BadValue{"", "<empty>", "not empty"}, BadValue{"~", "<empty>", "not empty"},
                      BadValue{"true", "true", "must be a plain decimal number"},
                      BadValue{"\"1.13\"", "\"1.13\"", "quoted or tagged values are strings"},
                      BadValue{"!!str 1.13", "!!str 1.13", "quoted or tagged"},
                      BadValue{"0x10", "0x10", "must be a plain decimal number"},
                      BadValue{"1,13", "1,13", "must be a plain decimal number"},
                      BadValue{"1_000", "1_000", "must be a plain decimal number"},
                      BadValue{"e5", "e5", "must be a plain decimal number"},
                      BadValue{"1e", "1e", "must be a plain decimal number"}));

INSTANTIATE_TEST_SUITE_P(
    RobotParamsNotFinite, RobotParamsBadValue,
    ::testing::Values(
        BadValue{".nan", ".nan", "must be finite"}, BadValue{".NaN", ".NaN", "must be finite"},
        BadValue{"nan", "nan", "must be finite"}, BadValue{".inf", ".inf", "must be finite"},
        BadValue{"-.inf", "-.inf", "must be finite"}, BadValue{"inf", "inf", "must be finite"},
        BadValue{"Infinity", "Infinity", "must be finite"},
        BadValue{"1e999", "1e999", "must be finite (outside the range of double)"}));

// ------------------------------------------------------------------ range errors

struct OutOfRange {
  const char* key;
  const char* text;  // the message must quote it as written
  const char* problem;
};
void PrintTo(const OutOfRange& bad, std::ostream* os) { *os << bad.key << ": " << bad.text; }

class RobotParamsRange : public RobotParamsFiles,
                         public ::testing::WithParamInterface<OutOfRange> {};

TEST_P(RobotParamsRange, RejectedNamingFileKeyAndValue) {
  const OutOfRange& bad = GetParam();
  const std::string path = write("range.yaml", paper_text(bad.key, bad.text));
  expect_input_error([&] { twip::load_robot_params(path); },
                     {path + ": " + bad.key + ": " + bad.text + ": " + bad.problem});
}

INSTANTIATE_TEST_SUITE_P(
    RobotParamsRules, RobotParamsRange,
    ::testing::Values(OutOfRange{"chassis_mass", "-1", "must be > 0 (kg)"},
                      OutOfRange{"chassis_mass", "0", "must be > 0 (kg)"},
                      OutOfRange{"chassis_mass", "-0.0", "must be > 0 (kg)"},
                      OutOfRange{"wheel_mass", "0", "must be > 0 (kg)"},
                      OutOfRange{"com_height", "-0.07", "must be > 0 (m)"},
                      OutOfRange{"com_height", "0", "must be > 0 (m)"},
                      OutOfRange{"wheel_radius", "0", "must be > 0 (m)"},
                      OutOfRange{"wheel_track", "0", "must be > 0 (m)"},
                      OutOfRange{"wheel_track", "-0.2", "must be > 0 (m)"},
                      OutOfRange{"motor_resistance", "0", "must be > 0 (ohm)"},
                      OutOfRange{"chassis_pitch_inertia", "-0.0041", "must be >= 0 (kg m^2)"},
                      OutOfRange{"chassis_yaw_inertia", "-1e-5", "must be >= 0 (kg m^2)"},
                      OutOfRange{"chassis_roll_inertia", "-0.004", "must be >= 0 (kg m^2)"},
                      OutOfRange{"wheel_inertia", "-0.000039", "must be > 0 (kg m^2)"},
                      OutOfRange{"wheel_inertia", "0", "must be > 0 (kg m^2)"},
                      OutOfRange{"motor_torque_constant", "-0.006", "must be >= 0 (N m/A)"},
                      OutOfRange{"motor_back_emf_constant", "-0.006", "must be >= 0 (V s/rad)"},
                      OutOfRange{"gravity", "-9.81", "must be >= 0 (m/s^2)"}));

TEST_F(RobotParamsFiles, NegativeInductanceRejected) {
  const std::string path = write("l.yaml", paper_text("", "", "motor_inductance: -0.001\n"));
  expect_input_error([&] { twip::load_robot_params(path); },
                     {path + ": motor_inductance: -0.001: must be >= 0 (H)"});
}

TEST_F(RobotParamsFiles, ZeroAllowedWhereOnlyNegativeIsWrong) {
  for (const char* key :
       {"motor_torque_constant", "motor_back_emf_constant", "gravity"}) {
    EXPECT_NO_THROW(twip::load_robot_params(write("zero.yaml", paper_text(key, "0")))) << key;
  }
  // A point-mass chassis: all three principal inertias zero satisfy the triangle inequality.
  EXPECT_NO_THROW(twip::apply_param_overrides(
      twip::paper_robot_params(),
      {"chassis_roll_inertia=0", "chassis_pitch_inertia=0", "chassis_yaw_inertia=0"}));
}

// ------------------------------------------------------------------ inertia triangle

TEST_F(RobotParamsFiles, InertiaTriangleNamesAllThreeValues) {
  struct Case {
    const char* key;
    const char* value;
  };
  // Paper: roll 0.004, pitch 0.0041, yaw 0.00018.
  for (const Case c : {Case{"chassis_roll_inertia", "0.01"}, Case{"chassis_pitch_inertia", "0.005"},
                       Case{"chassis_yaw_inertia", "0.009"}}) {
    const std::string path = write("tri.yaml", paper_text(c.key, c.value));
    std::string roll = "0.004", pitch = "0.0041", yaw = "0.00018";
    (std::string(c.key) == "chassis_roll_inertia"    ? roll
     : std::string(c.key) == "chassis_pitch_inertia" ? pitch
                                                     : yaw) = c.value;
    expect_input_error([&] { twip::load_robot_params(path); },
                       {path + ": " + c.key + ": " + c.value + ": ", "triangle inequality",
                        "chassis_roll_inertia " + roll, "chassis_pitch_inertia " + pitch,
                        "chassis_yaw_inertia " + yaw});
  }
}

TEST_F(RobotParamsFiles, InertiaTriangleBoundaryAccepted) {
  // A thin plate: roll = pitch + yaw exactly (in decimal; rounding must not reject it).
  const std::string text = paper_text("chassis_roll_inertia", "0.00428");
  EXPECT_NO_THROW(twip::load_robot_params(write("plate.yaml", text)));
}

TEST(RobotParamsValidate, NonFiniteInStructNamed) {
  RobotParams p = twip::paper_robot_params();
  p.wheel_radius = std::numeric_limits<double>::quiet_NaN();
  expect_input_error([&] { twip::validate_robot_params(p, "built-in"); },
                     {"built-in: wheel_radius: nan: must be finite"});
  p.wheel_radius = -std::numeric_limits<double>::infinity();
  expect_input_error([&] { twip::validate_robot_params(p, "built-in"); },
                     {"wheel_radius: -inf: must be finite"});
}

// ------------------------------------------------------------------ parse_number

TEST(RobotParamsParseNumber, AcceptsPlainDecimals) {
  const std::pair<const char*, double> cases[] = {
      {"1", 1.0},  {"-2.5", -2.5}, {"+3", 3.0},      {".5", 0.5},
      {"5.", 5.0}, {"1e-3", 1e-3}, {"1E+3", 1000.0}, {"0.000039", 0.000039}};
  for (const auto& [text, value] : cases)
    EXPECT_EQ(twip::parse_number(text, "src", "k"), value) << text;
}

TEST(RobotParamsParseNumber, RejectsEverythingElse) {
  for (const char* text :
       {"", " 1", "1 ", "0x10", "1,5", "--1", ".", "-", "e3", "1e+", "1.2.3", "nan", "inf"}) {
    EXPECT_THROW(twip::parse_number(text, "src", "k"), InputError) << '"' << text << '"';
  }
  expect_input_error([] { twip::parse_number("", "src", "chassis_mass"); },
                     {"src: chassis_mass: <empty>: "});
}

TEST(RobotParamsParseNumber, UnitHintOnlyForNumberThenWord) {
  for (const char* text : {"0x10", "1e", "1.2.3", "1_000", "abc"}) {
    try {
      twip::parse_number(text, "src", "chassis_mass");
      ADD_FAILURE() << text;
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()).find("no unit"), std::string::npos) << e.what();
    }
  }
  expect_input_error([] { twip::parse_number("3ohm", "src", "motor_resistance"); },
                     {"(no unit: ohm is implied)"});
}

// ------------------------------------------------------------------ --set overrides

TEST(RobotParamsOverride, EachValidOverrideChangesOnlyItsField) {
  const RobotParams paper = twip::paper_robot_params();
  for (const twip::ParamField& f : twip::robot_param_fields()) {
    // 1% up keeps the chassis inertias inside their triangle.
    const double wanted = f.required ? paper.*(f.member) * 1.01 : 0.002;
    char text[64];
    std::snprintf(text, sizeof text, "%.17g", wanted);
    const RobotParams p = twip::apply_param_overrides(paper, {std::string(f.key) + "=" + text});
    for (const twip::ParamField& g : twip::robot_param_fields())
      EXPECT_EQ(p.*(g.member), &g == &f ? wanted : paper.*(g.member))
          << "--set " << f.key << " changed " << g.key;
  }
}

TEST(RobotParamsOverride, AppliedInOrderAndTrimmed) {
  const RobotParams p = twip::apply_param_overrides(
      twip::paper_robot_params(), {"chassis_mass=2", " chassis_mass = 1.5 ", "gravity=0"});
  EXPECT_EQ(p.chassis_mass, 1.5);
  EXPECT_EQ(p.gravity, 0.0);
  EXPECT_EQ(p.wheel_mass, 0.03);
}

TEST(RobotParamsOverride, NoOverridesIsIdentity) {
  expect_same_params(twip::apply_param_overrides(twip::paper_robot_params(), {}),
                     twip::paper_robot_params());
}

TEST(RobotParamsOverride, SyntaxErrorsNameFlagAndArgument) {
  const RobotParams paper = twip::paper_robot_params();
  expect_input_error([&] { twip::apply_param_overrides(paper, {"chassis_mass1.2"}); },
                     {"--set chassis_mass1.2: expected key=value"});
  expect_input_error([&] { twip::apply_param_overrides(paper, {"=1.2"}); },
                     {"--set =1.2: empty key"});
  expect_input_error([&] { twip::apply_param_overrides(paper, {""}); },
                     {"--set <empty>: expected key=value"});
  expect_input_error(
      [&] { twip::apply_param_overrides(paper, {"chasis_mass=1.2"}); },
      {"--set chasis_mass=1.2: chasis_mass: 1.2: unknown key; did you mean chassis_mass?"});
}

TEST(RobotParamsOverride, ValuesAreValidated) {
  const RobotParams paper = twip::paper_robot_params();
  expect_input_error(
      [&] { twip::apply_param_overrides(paper, {"chassis_mass=12kg"}); },
      {"--set chassis_mass=12kg: chassis_mass: 12kg: must be a plain decimal number"});
  expect_input_error([&] { twip::apply_param_overrides(paper, {"chassis_mass="}); },
                     {"--set chassis_mass=: chassis_mass: <empty>: "});
  expect_input_error([&] { twip::apply_param_overrides(paper, {"wheel_radius=-0.05"}); },
                     {"--set wheel_radius=-0.05: wheel_radius: -0.05: must be > 0 (m)"});
  expect_input_error([&] { twip::apply_param_overrides(paper, {"gravity=.inf"}); },
                     {"--set gravity=.inf: gravity: .inf: must be finite"});
  expect_input_error([&] { twip::apply_param_overrides(paper, {"chassis_yaw_inertia=0.01"}); },
                     {"--set: chassis_yaw_inertia: 0.01: ", "triangle inequality"});
}

TEST(RobotParamsOverride, CustomSourceNamed) {
  expect_input_error(
      [] {
        twip::apply_param_overrides(twip::paper_robot_params(), {"x=1"}, "experiment.json set");
      },
      {"experiment.json set x=1: x: 1: unknown key"});
}

TEST(RobotParamsOverride, CombinedOverridesMayRepairEachOther) {
  // Each alone would break the triangle; together they describe a valid body.
  const RobotParams p = twip::apply_param_overrides(
      twip::paper_robot_params(), {"chassis_roll_inertia=0.01", "chassis_pitch_inertia=0.01"});
  EXPECT_EQ(p.chassis_roll_inertia, 0.01);
  EXPECT_EQ(p.chassis_pitch_inertia, 0.01);
}

// ------------------------------------------------------------------ validate once
// Params are validated where they enter (file, --set); make_plant and the ODE models take them
// as valid. A library caller that skips the gate still gets an exception, never a crash: the
// ODE plants refuse a non-finite state each step, the full model (whose Simbody asserts would
// abort) keeps its own check.

namespace {

/// Zero volts from upright rest for 0.1 s; the paper's robot stays there.
void rest_for_a_tenth_of_a_second(twip::Plant& plant) {
  plant.reset(twip::State::Zero());
  plant.set_voltages(twip::Input::Zero());
  plant.advance_to(0.1);
}

}  // namespace

TEST(RobotParamsValidateOnce, OdeModelWithNonFiniteParamsThrowsInsteadOfCrashing) {
  RobotParams p = twip::paper_robot_params();
  p.chassis_mass = std::numeric_limits<double>::quiet_NaN();
  for (const std::string model : {"paper", "reduced"}) {
    const auto plant = twip::make_plant(model, p);  // no check here: the caller validated
    EXPECT_THROW(rest_for_a_tenth_of_a_second(*plant), twip::SimulationError) << model;
  }
  // The same robot with valid params rests without error, so the throw above is the NaN's.
  for (const std::string model : {"paper", "reduced"})
    EXPECT_NO_THROW(
        rest_for_a_tenth_of_a_second(*twip::make_plant(model, twip::paper_robot_params())));
}

TEST(RobotParamsValidateOnce, FullModelKeepsItsCheckAgainstSimbodyAborts) {
  RobotParams p = twip::paper_robot_params();
  p.wheel_inertia = 0;  // singular wheel-pin mass matrix: Simbody would assert (abort)
  expect_input_error([&] { twip::make_plant("full", p); },
                     {"full model: wheel_inertia: 0: must be > 0 (kg m^2)"});
}

// ------------------------------------------------------------------ model option keys

TEST(ModelOptionNaming, MessagesNameTheKeysTheCallerGives) {
  twip::ModelOptions o;
  o.max_step_s = -1;
  // Default: the experiment-file keys.
  expect_input_error([&] { twip::validate_model_options(o, "exp.yaml: model_options"); },
                     {"exp.yaml: model_options: max_step: -1: must be >= 0 s (0 = unlimited)"});
  const twip::KeyNamer flags = [](const std::string& key) { return twip::as_flag(key); };
  expect_input_error([&] { twip::validate_model_options(o, "command line", "", flags); },
                     {"command line: --max-step: -1: must be >= 0 s (0 = unlimited)"});
  o = twip::ModelOptions{};
  o.integrator = "euler";
  expect_input_error([&] { twip::validate_model_options(o, "command line", "full", flags); },
                     {"command line: --integrator: euler: unknown; expected one of "});
  // The integrator matters to the full model only.
  EXPECT_NO_THROW(twip::validate_model_options(o, "command line", "paper", flags));
}
