// The command line reads the experiment file's keys: every controller kind's keys are flags
// (derived from the kind table, read by the file's reader), `twip run --set` takes any key path
// of the file, and an unknown flag gets the file reader's did-you-mean.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "../src/experiment/controller_kinds/kind.hpp"
#include "../src/experiment/file/experiment_schema.hpp"
#include "test_support.hpp"
#include "twip/errors.hpp"
#include "twip/experiment/experiment.hpp"
#include "twip/format.hpp"

namespace {

using nlohmann::json;
using twip::testing::describe;
using twip::testing::RunResult;
using twip::testing::source_file;

/// A value of a key unlike its default `d` (so the test sees whether the key was applied):
/// numbers doubled (0 becomes 1: signs and whole numbers are kept), lists element-wise, a
/// choice key its first other choice. Null when the test has no rule for the key's type.
json changed_value(const json& d, const std::vector<std::string>& choices) {
  if (d.is_number()) return d.get<double>() == 0.0 ? json(1) : json(2 * d.get<double>());
  if (d.is_array()) {
    json out = json::array();
    for (const json& item : d) out.push_back(changed_value(item, {}));
    return out;
  }
  for (const std::string& choice : choices)
    if (d.is_string() && choice != d.get<std::string>()) return choice;
  return nullptr;
}

/// The command-line text of a value: a list of numbers without brackets (1,2,3), else YAML.
std::string flag_text(const json& value) {
  if (value.is_number()) return twip::format_number(value.get<double>());
  if (value.is_string()) return value.get<std::string>();
  const bool flat = value.is_array() && std::all_of(value.begin(), value.end(),
                                                    [](const json& v) { return v.is_number(); });
  if (!flat) return value.dump();
  std::string text;
  for (const json& v : value) text += (text.empty() ? "" : ",") + twip::format_number(v.get<double>());
  return text;
}

class CliKeyFlags : public twip::testing::ScratchDirTest {
 protected:
  /// The experiment of one reduced-model scenario with `controllers` (a YAML list) and `sets`.
  twip::Experiment load(const std::string& controllers, const std::vector<std::string>& sets = {},
                        const std::string& extra = "") {
    write("exp.yaml", "name: flags\nrobot: " + source_file("models/paper.yaml") +
                          "\nmodels: [reduced]\nscenario: {duration: 0.1}\ncontrollers: " +
                          controllers + "\n" + extra);
    return twip::load_experiment(path("exp.yaml").string(), sets);
  }
  /// The kind's keys of the only controller of `controllers`, as experiment.json writes them.
  json file_keys(const twip::ControllerKind& kind, const json& entry) {
    const twip::Experiment e = load("[" + entry.dump() + "]");
    json out;
    kind.write(e.controllers.at(0).kind_options(), out);
    EXPECT_EQ(e.controllers.at(0).options.sample_period_s, 0.005);
    return out;
  }
  RunResult run(const std::vector<std::string>& args) { return twip::testing::run_cli(args, dir_); }
  void expect_refused(const std::vector<std::string>& args, const std::vector<std::string>& fragments) {
    const RunResult r = run(args);
    EXPECT_EQ(r.exit_code, 2) << describe(r);
    for (const std::string& fragment : fragments)
      EXPECT_NE(r.err.find(fragment), std::string::npos) << "lacks " << fragment << ": " << r.err;
  }
};

/// The entries (beyond the key itself) under which the file accepts `key` = `value`: none
/// extra, else one choice of another choice key (poles needs placement: slicot).
std::vector<json> contexts(const twip::ControllerKind& kind, const std::string& key) {
  std::vector<json> out{json::object()};
  for (const auto& [other, names] : kind.choices)
    if (other != key)
      for (const std::string& name : names) out.push_back({{other, name}});
  return out;
}

// Every key of every kind (enumerated from the table: a new kind or key is covered without a
// new test) set on the command line gives the kind options the experiment file gives.
TEST_F(CliKeyFlags, EveryKindKeyFromTheCommandLineEqualsTheFile) {
  write("K.json", R"({"K": [[1, 2, 3, 4, 5, 6], [6, 5, 4, 3, 2, 1]]})");
  int keys_checked = 0;
  for (const twip::ControllerKind& kind : twip::controller_kinds()) {
    json defaults;
    kind.write(*kind.defaults, defaults);
    for (const std::string& key : kind.keys) {
      SCOPED_TRACE(kind.name + "." + key);
      const bool argument = key == kind.argument_key;
      const auto choices = kind.choices.count(key) ? kind.choices.at(key) : std::vector<std::string>{};
      const json value = argument ? json(path("K.json").string()) : changed_value(defaults.at(key), choices);
      ASSERT_FALSE(value.is_null()) << "no test value for this key's type: extend changed_value";
      bool accepted = false;
      for (const json& context : contexts(kind, key)) {
        json entry = context;
        entry.update({{"name", "c"}, {"type", kind.name}, {"control_dt", 0.005}, {key, value}});
        json from_file;
        try {
          from_file = file_keys(kind, entry);
        } catch (const twip::InputError&) {
          continue;  // not a key of this context (poles under the decoupled placement)
        }
        accepted = true;
        std::map<std::string, std::string> flags{{"--control-dt", "0.005"}};
        for (const auto& [k, v] : context.items()) flags[twip::as_flag(k)] = flag_text(v);
        std::string text = kind.name;
        if (argument) text += ":" + value.get<std::string>();
        else flags[twip::as_flag(key)] = flag_text(value);
        const twip::ControllerSpec spec = twip::controller_from_command_line(text, flags);
        json from_flags;
        kind.write(spec.kind_options(), from_flags);
        EXPECT_EQ(from_flags, from_file);
        EXPECT_EQ(from_flags.at(key), value) << "the key was not applied";
        EXPECT_EQ(spec.options.sample_period_s, 0.005);
        ++keys_checked;
        break;
      }
      EXPECT_TRUE(accepted) << "the file refuses " << value << " in every context";
    }
  }
  // The table's keys: lqg has 16, complementary 17; the count guards the loops above.
  EXPECT_GE(keys_checked, 50);
}

// A bad value is refused by the file's own check, the message naming the flag and the value.
TEST_F(CliKeyFlags, BadValuesAreNamedByTheirFlag) {
  twip::testing::expect_input_error(
      [] { twip::controller_from_command_line("lqi", {{"--integral-weight", "-1"}}); },
      {"command line: --integral-weight: -1: must be > 0"});
  twip::testing::expect_input_error(
      [] { twip::controller_from_command_line("lqr", {{"--Q", "1,2,-3,4,5,6"}}); },
      {"command line: --Q[2]: -3: LQR state weights must be >= 0"});
  twip::testing::expect_input_error(
      [] { twip::controller_from_command_line("lqr", {{"--R", "1,2,3"}}); },
      {"command line: --R: [1, 2, 3]: needs 2 numbers"});
  twip::testing::expect_input_error(
      [] { twip::controller_from_command_line("lqi", {{"--anti-windup", "back_calculation"}}); },
      {"command line: --anti-windup: back_calculation: expected conditional or none"});
  twip::testing::expect_input_error(
      [] { twip::controller_from_command_line("lqr", {{"--integral-weight", "5"}}); },
      {"command line: --integral-weight: 5: applies to --controller lqg, lqi or complementary, "
       "not lqr"});
  twip::testing::expect_input_error(
      [] { twip::controller_from_command_line("pp", {{"--poles", "-1,-2,-3,-4,-5,-6"}}); },
      {"--poles", "applies to placement slicot, not decoupled"});
  twip::testing::expect_input_error(
      [] { twip::controller_from_command_line("lqr", {{"--Q", "[1, 2"}}); },
      {"command line: --Q: [1, 2: not a YAML value"});
  twip::testing::expect_input_error(
      [] { twip::controller_from_command_line("lqi", {{"--integral-weight", ""}}); },
      {"command line: --integral-weight: <empty>:"});
  twip::testing::expect_input_error(
      [] { twip::controller_from_command_line("lqr", {{"--Q", ""}}); },
      {"command line: --Q: <empty>: expected a list"});
  twip::testing::expect_input_error(
      [] { twip::controller_from_command_line("lqr", {{"--control-dt", "-0.01"}}); },
      {"command line: --control-dt: -0.01: must be >= 0 s"});
}

// The flags reach the commands: design prints the gain of the flags' weights.
TEST_F(CliKeyFlags, DesignTakesTheKindsKeys) {
  const auto K = [&](const std::vector<std::string>& extra) {
    std::vector<std::string> args{"design", "--model", "reduced", "--json"};
    args.insert(args.end(), extra.begin(), extra.end());
    const RunResult r = run(args);
    EXPECT_EQ(r.exit_code, 0) << describe(r);
    return r.exit_code == 0 ? json::parse(r.out).at("K") : json();
  };
  const json lqr_default = K({"--controller", "lqr"});
  const json lqr_q = K({"--controller", "lqr", "--Q", "100,4,100,1,100,1"});
  // Q[0] enters K: a quarter of the position weight changes the gain (exactly equal is impossible).
  EXPECT_NE(lqr_default, lqr_q);
  EXPECT_EQ(lqr_default, K({"--controller", "lqr", "--Q", "[400, 4, 100, 1, 100, 1]"}));
  EXPECT_NE(K({"--controller", "lqi"}), K({"--controller", "lqi", "--integral-weight", "2000"}));
  expect_refused({"design", "--model", "reduced", "--controller", "lqi", "--integral-weight", "0"},
                 {"command line: --integral-weight: 0: must be > 0"});
}

// --set takes any key path of the file; its value goes where the file's would, so the
// experiment equals the edited file.
TEST_F(CliKeyFlags, SetAnyKeyPathEqualsEditingTheFile) {
  const auto dumped = [](const twip::Experiment& e) {
    json j = json::parse(twip::dump_experiment(e));
    j.erase("source");
    return j;
  };
  const std::string two = "[{name: a, type: lqr}, {name: b, type: pp}]";
  const json by_file = dumped(load("[{name: a, type: lqr, Q: [100, 4, 100, 1, 100, 1]}, {name: b, type: pp}]"));
  EXPECT_EQ(dumped(load(two, {"controllers[0].Q[0]=100"})), by_file);  // Q from the kind's default
  EXPECT_EQ(dumped(load("[{name: a, type: lqr, Q: [1, 4, 100, 1, 100, 1]}, {name: b, type: pp}]",
                        {"controllers[0].Q[0]=100"})),
            by_file);
  EXPECT_EQ(dumped(load(two, {"controllers[0].Q=100,4,100,1,100,1"})), by_file);
  const json scenario = dumped(load(two, {"scenario.duration=0.3", "model_options.accuracy=1e-9",
                                          "robot.chassis_mass=1.5", "wheel_mass=0.04", "seed=7"}));
  write("edited.yaml", "name: flags\nrobot: " + source_file("models/paper.yaml") +
                           "\nset: {chassis_mass: 1.5, wheel_mass: 0.04}\nseed: 7\n"
                           "model_options: {accuracy: 1e-9}\nmodels: [reduced]\n"
                           "scenario: {duration: 0.3}\ncontrollers: " + two + "\n");
  EXPECT_EQ(scenario, dumped(twip::load_experiment(path("edited.yaml").string())));
}

TEST_F(CliKeyFlags, BadSetPathsAndValuesExitTwoNamingPathAndValue) {
  write("exp.yaml", "name: flags\nrobot: " + source_file("models/paper.yaml") +
                        "\nmodels: [reduced]\nscenario: {duration: 0.1}\n"
                        "controllers: [{name: a, type: lqr}]\n");
  const auto set = [&](const std::string& assignment, const std::vector<std::string>& fragments) {
    SCOPED_TRACE(assignment);
    expect_refused({"run", "exp.yaml", "--set", assignment, "--dump"}, fragments);
  };
  set("controllers[0].Q[0]=-1",
      {"exp.yaml: controllers[0].Q[0]: -1: LQR state weights must be >= 0",
       "(set by --set controllers[0].Q[0]=-1)"});
  set("controllers[2].Q[0]=1", {"--set: controllers[2].Q[0]: 1: controllers has 1 items"});
  set("controllers[0].integral_weigth=5",
      {"controllers[0].integral_weigth: 5: unknown key; did you mean integral_weight?"});
  set("controllers[0].integral_weight=5",
      {"controllers[0].integral_weight: 5: not a key of lqr controllers"});
  set("controllers[0].poles[0]=-3",
      {"--set: controllers[0].poles[0]: -3: controllers[0].poles is not in the file, and poles "
       "is no list key of lqr controllers"});
  set("scenario.duration=abc", {"exp.yaml: scenario.duration: abc"});
  set("model_options.accuracy=2", {"model_options", "accuracy", "2"});
  set("sceanrio.duration=1", {"sceanrio", "did you mean scenario?"});
  set("robot.chassis_mass=-1", {"chassis_mass: -1: must be > 0"});
  set("scenario.x0={pitch: 0.1, pitch: 0.2}", {"--set: scenario.x0", "key pitch given twice"});
  set("scenario..duration=1", {"--set: scenario..duration: 1: expected a key path"});
  set("controllers[x]=1", {"--set: controllers[x]: 1: expected an index [N]"});
  set("controllers[0].Q", {"--set: controllers[0].Q", "expected KEY=VALUE"});
  set("scenario.duration.x=1", {"--set: scenario.duration.x: 1: scenario.duration is not a mapping"});
  // simulate's --set is the robot's.
  expect_refused({"simulate", "--model", "reduced", "--set", "controllers[0].Q[0]=1", "-o", "o.csv"},
                 {"--set: controllers[0].Q[0]", "takes robot keys"});
}

TEST_F(CliKeyFlags, SimulateSetTakesTheRobotPrefix) {
  const auto A = [&](const std::string& set) {
    const RunResult r = run({"linearize", "--model", "reduced", "--set", set, "--json"});
    EXPECT_EQ(r.exit_code, 0) << describe(r);
    return r.exit_code == 0 ? json::parse(r.out).at("A") : json();
  };
  EXPECT_EQ(A("robot.chassis_mass=1.5"), A("chassis_mass=1.5"));
  EXPECT_NE(A("robot.chassis_mass=1.5"), A("chassis_mass=1.13"));
}

TEST_F(CliKeyFlags, UnknownFlagsGetTheFileReadersDidYouMean) {
  expect_refused({"simulate", "--model", "reduced", "--controller", "lqi", "--integral-wieght",
                  "5", "-o", "o.csv"},
                 {"command line: --integral-wieght: --integral-wieght: unknown option; did you "
                  "mean --integral-weight? (twip simulate --help)"});
  expect_refused({"run", "exp.yaml", "--jbos", "2"}, {"did you mean --jobs?"});
  expect_refused({"animate", "a.csv", "--fsp", "3", "-o", "a.gif"}, {"did you mean --fps?"});
  expect_refused({"export", "--frmat", "urdf", "-o", "r.urdf"}, {"did you mean --format?"});
}

// Each command's help lists the flags it takes: the kinds' flags from the table where it takes
// a controller, model options where it builds a model, neither for animate, export and merge.
TEST_F(CliKeyFlags, HelpListsOnlyTheCommandsOwnFlags) {
  for (const std::string command : {"animate", "export", "merge", "run"}) {
    const RunResult r = run({command, "--help"});
    EXPECT_EQ(r.exit_code, 0) << describe(r);
    EXPECT_EQ(r.out.find("--mujoco"), std::string::npos) << command << r.out;
    EXPECT_EQ(r.out.find("--integral-weight"), std::string::npos) << command << r.out;
  }
  for (const std::string command : {"simulate", "design", "margins"}) {
    const RunResult r = run({command, "--help"});
    EXPECT_EQ(r.exit_code, 0) << describe(r);
    for (const twip::ControllerKeyFlag& flag : twip::controller_key_flags())
      EXPECT_NE(r.out.find(flag.flag), std::string::npos) << command << " lacks " << flag.flag;
    EXPECT_NE(r.out.find("--anti-windup conditional|none"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("--mujoco-timestep"), std::string::npos) << r.out;
  }
  const RunResult trim = run({"trim", "--help"});
  // The model options' help is their experiment-file declaration (key doc), flag by flag;
  // constraint_tolerance and max_step have no flag (their defaults suit every command).
  for (const auto& key : twip::experiment_schema::model_options_keys()) {
    if (key.name == "constraint_tolerance" || key.name == "max_step") continue;
    EXPECT_NE(trim.out.find(twip::as_flag(key.name)), std::string::npos) << key.name;
    EXPECT_NE(trim.out.find(key.doc), std::string::npos) << key.name << "\n" << trim.out;
  }
  EXPECT_EQ(trim.out.find("--integral-weight"), std::string::npos) << trim.out;
  EXPECT_NE(trim.out.find("--mujoco-timestep"), std::string::npos) << trim.out;
}

// Every flag a command's --help names is one that command takes: its parser does not call it
// an unknown option (the help's sections are the command's own).
// The commands come from `twip --help` (the command table), so a new command is covered: its
// help prints its declared flags (command_flags.cpp), and each must be one its parser takes.
TEST_F(CliKeyFlags, EveryFlagInACommandsHelpIsOneItTakes) {
  const std::regex flag_pattern("--[a-zA-Z][a-zA-Z0-9-]*");
  const std::string usage = run({"--help"}).out;
  const std::regex command_pattern("\n  twip ([a-z]+) ");
  std::vector<std::string> commands;
  for (auto it = std::sregex_iterator(usage.begin(), usage.end(), command_pattern);
       it != std::sregex_iterator(); ++it)
    commands.push_back((*it)[1]);
  EXPECT_EQ(commands.size(), 14u) << usage;  // with view, roa, robustness, identify, compare
  for (const std::string& command : commands) {
    const std::string help = run({command, "--help"}).out;
    EXPECT_NE(help.find("\nflags:\n"), std::string::npos) << command << help;
    ASSERT_FALSE(help.empty()) << command;
    std::set<std::string> flags;
    for (auto it = std::sregex_iterator(help.begin(), help.end(), flag_pattern);
         it != std::sregex_iterator(); ++it)
      flags.insert(it->str());
    flags.erase("--help");
    EXPECT_GE(flags.size(), 1u) << command;  // every help names --quiet at least
    for (const std::string& flag : flags) {
      const RunResult r = run({command, flag, "x"});
      EXPECT_EQ(r.err.find("unknown option"), std::string::npos)
          << "twip " << command << " --help names " << flag << ": " << r.err;
    }
  }
}

// The flags a command's --help calls repeatable (Flag::repeatable, command_flags.cpp) are the
// ones its parser takes twice; any other flag given twice is refused, naming the ones that
// repeat. The commands come from `twip --help`, so a new command is covered.
TEST_F(CliKeyFlags, RepeatableFlagsAreTheOnesTheHelpSaysRepeat) {
  const std::string usage = run({"--help"}).out;
  const std::regex command_pattern("\n  twip ([a-z]+) ");
  const std::regex repeatable_line("\n  (--[a-z][a-z0-9-]*) [^\n]*, repeatable(?=\n)");
  int repeatable = 0;
  for (auto c = std::sregex_iterator(usage.begin(), usage.end(), command_pattern); c != std::sregex_iterator(); ++c) {
    const std::string command = (*c)[1];
    const std::string help = run({command, "--help"}).out;
    for (auto f = std::sregex_iterator(help.begin(), help.end(), repeatable_line); f != std::sregex_iterator(); ++f) {
      ++repeatable;
      const RunResult r = run({command, (*f)[1], "x", (*f)[1], "y"});
      EXPECT_EQ(r.err.find("given twice"), std::string::npos) << command << " " << (*f)[1] << ": " << r.err;
    }
  }
  // --set on the 11 commands that take a robot or a file's keys, identify's --log and
  // --validate, roa's --ray.
  EXPECT_EQ(repeatable, 14);
  const RunResult twice = run({"simulate", "--model", "reduced", "--duration", "1", "--duration", "2"});
  EXPECT_EQ(twice.exit_code, 2);
  EXPECT_NE(twice.err.find("--duration: 1 then 2: given twice; give each flag once (only --set repeat)"),
            std::string::npos)
      << twice.err;
}

}  // namespace
