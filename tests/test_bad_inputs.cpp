// The bad-input corpus (issue "Hardening", item 1): every kind of broken input a user can hand
// twip — model files, experiment files, gain files, trajectory CSVs for `animate`, and the flags
// of every subcommand — each run through the built CLI as a subprocess, one ctest entry per
// case (BadInput/Corpus.Rejected/<case>).
//
// The contract (README, "Command line"): exit status 2; a message on stderr naming the file or
// flag, the key path and the offending value; and no output file left behind. Each case lists
// the fragments its message must hold; every case also checks that stderr ends in one short
// `twip: error: ...` line (no traceback, no "internal error", no megabyte of echoed input),
// that stdout is empty, that the scratch directory holds exactly what the case put there (no
// output, no `.tmp.` file), and that twip answered in bounded time.
//
// Inputs are the files of tests/bad_inputs/ (copied into a fresh scratch directory) or made
// by the case itself (huge, binary and /dev files, fake shard folders). Every scratch directory
// also holds robot.yaml (models/paper.yaml), ok_experiment.yaml, ok_trajectory.csv,
// ok_gains.json, file.txt (a regular file: `file.txt/out` cannot be created, even by root) and
// adir/ (an empty directory).
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <ostream>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>

#include "test_support.hpp"

namespace fs = std::filesystem;
using twip::testing::slurp;

namespace {

using twip::testing::describe;
using twip::testing::run_cli;
using twip::testing::RunResult;
using twip::testing::source_file;

using Make = std::function<void(const fs::path& dir)>;

struct Case {
  std::string name;                    ///< the test name: BadInput/Corpus.Rejected/<name>
  std::vector<std::string> args;       ///< the twip command line (without "twip")
  std::vector<std::string> fragments;  ///< stderr must contain each
  std::vector<std::string> inputs;     ///< files of tests/bad_inputs/ copied into the scratch dir
  Make make;                           ///< makes further inputs in the scratch dir (may be empty)
  int exit_code = 2;
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

// ------------------------------------------------------------------ generated inputs

constexpr std::size_t k50MB = 50 * 1000 * 1000;

/// Writes `head`, then `line` repeated until the file holds at least `bytes`, then `tail`.
void big_file(const fs::path& path, const std::string& head, const std::string& line,
              std::size_t bytes, const std::string& tail = "") {
  std::ofstream out(path, std::ios::binary);
  out << head;
  std::string block;
  while (block.size() < (1u << 20)) block += line;
  std::size_t written = head.size();
  while (written < bytes) {
    out.write(block.data(), static_cast<std::streamsize>(block.size()));
    written += block.size();
  }
  out << tail;
}

/// 4 KiB of deterministic binary garbage (every byte value, NULs and invalid UTF-8 included).
void garbage_file(const fs::path& path) {
  std::string bytes(4096, '\0');
  std::uint32_t x = 2463534242u;
  for (char& c : bytes) {
    x ^= x << 13, x ^= x >> 17, x ^= x << 5;
    c = static_cast<char>(x & 0xff);
  }
  bytes[0] = '\x89';  // not a YAML/JSON/CSV opener, whatever the generator gives
  std::ofstream(path, std::ios::binary) << bytes;
}

/// A folder shaped like `twip run`'s output, with the given files (what merge reads).
void fake_shard(const fs::path& dir, const std::string& experiment_json,
                const std::string& runs_csv) {
  fs::create_directories(dir);
  std::ofstream(dir / "experiment.json") << experiment_json;
  std::ofstream(dir / "linearizations.json") << "{}\n";
  std::ofstream(dir / "runs.csv") << runs_csv;
}

const std::string kShardJson = R"({"format_version": 2, "counts": {"runs": 2}, "models": ["reduced"]})" "\n";
const std::string kTrajectoryHeader =
    "t,s,v,pitch,pitch_rate,heading,heading_rate,x,y,V_R,V_L,wheel_angle_R,wheel_angle_L,"
    "slip_speed,constraint_error\n";
const std::string kTrajectoryRow =
    "0.001,0.00360938096462,0.111623435366,0.0693864432918,-0.9015424153,-2.37019453643e-14,"
    "-8.86894505328e-13,0.00360938096462,-3.77001670914e-17,7.06961481826,7.06961481826,"
    "0.0707721757769,0.070772175777,0,0\n";

// ------------------------------------------------------------------ case builders

/// `twip linearize` with a model file of the corpus (<name>.yaml).
Case model(const std::string& name, std::vector<std::string> fragments) {
  fragments.insert(fragments.begin(), name + ".yaml");
  return {name, {"linearize", "--model", "reduced", "--params", name + ".yaml", "--json"},
          fragments, {name + ".yaml"}};
}

/// `twip run` of an experiment file of the corpus (<name>.yaml); `extra` inputs it refers to.
Case experiment(const std::string& name, std::vector<std::string> fragments,
                std::vector<std::string> extra = {}) {
  fragments.insert(fragments.begin(), name + ".yaml");
  extra.push_back(name + ".yaml");
  return {name, {"run", name + ".yaml", "-o", "out", "--quiet"}, fragments, extra};
}

/// `twip simulate --controller gains:FILE` with a gain file of the corpus (<name>.json).
Case gains(const std::string& name, std::vector<std::string> fragments) {
  fragments.insert(fragments.begin(), name + ".json");
  return {name,
          {"simulate", "--model", "reduced", "--controller", "gains:" + name + ".json",
           "--duration", "0.05", "-o", "out.csv"},
          fragments,
          {name + ".json"}};
}

/// `twip animate` of a trajectory CSV of the corpus (<name>.csv).
Case csv(const std::string& name, std::vector<std::string> fragments) {
  fragments.insert(fragments.begin(), name + ".csv");
  return {name, {"animate", name + ".csv", "-o", "out.gif"}, fragments, {name + ".csv"}};
}

/// Any command line; inputs made by `make`, if given.
Case cli(const std::string& name, std::vector<std::string> args,
         std::vector<std::string> fragments, Make make = nullptr) {
  return {name, std::move(args), std::move(fragments), {}, std::move(make)};
}

const std::vector<std::string> kSimulate = {"simulate", "--model", "reduced", "--duration", "0.05"};
/// kSimulate plus `more`; a flag of kSimulate that `more` gives again is taken from `more`
/// only (a flag given twice is refused).
std::vector<std::string> simulate(std::vector<std::string> more) {
  std::vector<std::string> args;
  for (size_t i = 0; i < kSimulate.size(); ++i) {
    const bool flag = kSimulate[i].rfind("--", 0) == 0;
    if (flag && std::find(more.begin(), more.end(), kSimulate[i]) != more.end()) {
      ++i;  // skip the default value too
      continue;
    }
    args.push_back(kSimulate[i]);
  }
  args.insert(args.end(), more.begin(), more.end());
  return args;
}
std::vector<std::string> run_ok(std::vector<std::string> more) {
  std::vector<std::string> args{"run", "ok_experiment.yaml", "--quiet"};
  args.insert(args.end(), more.begin(), more.end());
  return args;
}

// ------------------------------------------------------------------ the corpus

std::vector<Case> model_cases() {
  std::vector<Case> c = {
      model("model_empty", {"file is empty"}),
      model("model_malformed_yaml", {"malformed YAML", "line 8"}),
      model("model_top_level_list", {"top level is a list"}),
      model("model_two_documents", {"2 YAML documents"}),
      model("model_unknown_key", {"chassis_mas", "1.13", "did you mean chassis_mass"}),
      model("model_missing_key", {"wheel_radius", "<missing>", "required key is missing"}),
      model("model_duplicated_key", {"chassis_mass", "1.2", "duplicated key (lines 7 and 8)"}),
      model("model_nan", {"chassis_mass", ".nan", "must be finite"}),
      model("model_inf", {"wheel_radius", ".inf", "must be finite"}),
      model("model_zero_mass", {"chassis_mass", ": 0:", "must be > 0 (kg)"}),
      model("model_negative_radius", {"wheel_radius", "-0.051", "must be > 0 (m)"}),
      model("model_negative_inertia", {"chassis_pitch_inertia", "-0.0041", "must be >= 0"}),
      model("model_gear_efficiency_above_one", {"gear_efficiency", "1.2", "must be in (0, 1]"}),
      model("model_triangle_inequality",
            {"chassis_roll_inertia", "0.01", "triangle inequality", "chassis_pitch_inertia 0.0041"}),
      model("model_quoted_number", {"chassis_mass", "\"1.13\"", "quoted"}),
      model("model_tagged_number", {"chassis_mass", "!!str 1.13", "tagged"}),
      model("model_list_value", {"wheel_track", "[0.2, 0.3]", "not a list"}),
      model("model_unit_suffix", {"chassis_mass", "1.13 kg", "no unit: kg is implied"}),
      model("model_hex_number", {"motor_resistance", "0x3", "plain decimal"}),
      model("model_overflow", {"gravity", "1e999", "outside the range of double"}),
      model("model_nonscalar_key", {"[chassis_mass]", "unknown key"}),
  };
  const std::vector<std::string> lin{"linearize", "--model", "reduced", "--json", "--params"};
  auto with = [&](std::string file) {
    std::vector<std::string> a = lin;
    a.push_back(std::move(file));
    return a;
  };
  c.push_back(cli("model_binary_garbage", with("garbage.bin"), {"garbage.bin", "malformed YAML"},
                  [](const fs::path& d) { garbage_file(d / "garbage.bin"); }));
  c.push_back(cli("model_path_is_directory", with("adir"), {"adir", "is a directory, not a model file"}));
  c.push_back(cli("model_nonexistent", with("nope.yaml"), {"nope.yaml", "No such file"}));
  c.push_back(cli("model_dev_zero", with("/dev/zero"), {"/dev/zero", "not a regular file (a character device)"}));
  c.push_back(cli("model_huge_50mb", with("huge.yaml"), {"huge.yaml", "larger than 1048576 bytes"},
                  [](const fs::path& d) {
                    big_file(d / "huge.yaml", slurp(source_file("models/paper.yaml")),
                             "# padding padding padding padding padding padding padding\n",
                             k50MB);
                  }));
  // A 500 kB number: refused as not a number, and the message quotes only its start.
  c.push_back(cli("model_huge_value", with("long.yaml"),
                  {"long.yaml", "chassis_mass", "(500005 characters)", "plain decimal"},
                  [](const fs::path& d) {
                    std::ofstream(d / "long.yaml")
                        << "chassis_mass: " << std::string(500000, '1') << "kg_kg\n";
                  }));
  return c;
}

std::vector<Case> experiment_cases() {
  std::vector<Case> c = {
      experiment("experiment_empty", {"file is empty"}),
      experiment("experiment_malformed_yaml", {"yaml", "line 5", "end of sequence flow"}),
      experiment("experiment_unknown_top_key", {"sweep", "did you mean sweeps"}),
      experiment("experiment_missing_name", {"name", "<missing>", "required"}),
      experiment("experiment_missing_models", {"models", "<missing>", "required list"}),
      experiment("experiment_unknown_model", {"models[1]", "simulink", "unknown model"}),
      experiment("experiment_wrong_type_models", {"models", "reduced", "expected a list"}),
      experiment("experiment_duplicated_key", {"name", "other", "duplicated key (lines 2 and 9)"}),
      experiment("experiment_duplicated_nested_key",
                 {"scenarios[0].duration", "5", "duplicated key (lines 9 and 10)"}),
      experiment("experiment_nonscalar_key", {"[a, b]", "line 9", "plain name"}),
      experiment("experiment_alias_bomb", {"bomb", "aliases", "more than 1000000 nodes"}),
      // robot
      experiment("experiment_robot_is_directory", {"robot", "adir", "is a directory, not a model file"}),
      experiment("experiment_robot_missing", {"robot", "nope.yaml", "No such file"}),
      experiment("experiment_robot_invalid",
                 {"robot", "model_negative_radius.yaml", "wheel_radius", "-0.051", "> 0"},
                 {"model_negative_radius.yaml"}),
      experiment("experiment_set_negative", {"set", "chassis_mass", "-1", "must be > 0"}),
      experiment("experiment_set_nonscalar_key", {"set.[chassis_mass]", "plain name"}),
      experiment("experiment_set_quoted", {"set.chassis_mass", "\"1.2\"", "quoted"}),
      experiment("experiment_set_unknown_key", {"set", "chassis_mas", "did you mean chassis_mass"}),
      // scenarios
      experiment("experiment_scenarios_negative_duration",
                 {"scenarios[0].duration", "-1", "must be > 0 s"}),
      experiment("experiment_scenarios_zero_sample_dt", {"scenarios[0].sample_dt", ": 0:", "> 0 s"}),
      experiment("experiment_scenarios_negative_sample_dt",
                 {"scenarios[0].sample_dt", "-0.01", "> 0 s"}),
      experiment("experiment_scenarios_duplicate_name",
                 {"scenarios[1].name", "tilt", "duplicate scenario name"}),
      experiment("experiment_scenarios_missing_name",
                 {"scenarios[1].name", "<missing>", "needs a name"}),
      experiment("experiment_scenarios_unknown_state", {"scenarios[0].x0.tilt", "1", "unknown key"}),
      experiment("experiment_scenarios_x0_inf", {"scenarios[0].x0.pitch", ".inf", "finite"}),
      experiment("experiment_scenarios_quoted_number",
                 {"scenarios[0].duration", "\"5\"", "quoted"}),
      experiment("experiment_scenarios_stop_pitch_out_of_range",
                 {"scenarios[0].stop_pitch", "4", "(0, pi)"}),
      experiment("experiment_scenarios_not_a_list", {"scenarios", "{name: tilt", "expected a list"}),
      experiment("experiment_scenarios_empty", {"scenarios", "[]", "at least one scenario"}),
      experiment("experiment_scenario_and_scenarios", {"scenarios", "not both"}),
      experiment("experiment_scenarios_too_many_samples",
                 {"scenarios[0].sample_dt", "1e-06", "more than 1e6 output samples"}),
      experiment("experiment_scenarios_bad_name", {"scenarios[0].name", "a b", "it becomes a file name"}),
      experiment("experiment_measurement_negative_delay",
                 {"scenarios[0].measurement.delay", "-0.001", ">= 0 s"}),
      experiment("experiment_measurement_negative_noise",
                 {"scenarios[0].measurement.noise.pitch", "-1", ">= 0"}),
      experiment("experiment_measurement_continuous_controller",
                 {"scenarios[0].measurement", "pitch: 0.01", "sampled controller",
                  "controllers[0] (lqr)"}),
      experiment("experiment_measurement_unknown_key",
                 {"scenarios[0].measurement.lag", "0.01", "unknown key"}),
      experiment("experiment_reference_not_increasing",
                 {"scenarios[0].reference[1].t", "0.5", "must increase"}),
      experiment("experiment_reference_not_a_list",
                 {"scenarios[0].reference", "{t: 1}", "expected a list"}),
      experiment("experiment_reference_negative_time",
                 {"scenarios[0].reference[0].t", "-1", ">= 0 s"}),
      experiment("experiment_disturbance_unknown_type",
                 {"scenarios[0].disturbances[0].type", "shove", "unknown disturbance"}),
      experiment("experiment_disturbance_zero_width",
                 {"scenarios[0].disturbances[0].width", ": 0:", "> 0 s"}),
      experiment("experiment_disturbance_missing_field",
                 {"scenarios[0].disturbances[0].impulse", "<missing>", "required"}),
      // sweeps and sampling
      experiment("experiment_sweep_negative_radius",
                 {"sweeps[0].values", "-0.01", "robot.wheel_radius", "must be > 0"}),
      experiment("experiment_sweep_unknown_param",
                 {"sweeps[0].param", "robot.wheel_radus", "unknown parameter"}),
      experiment("experiment_sweep_two_forms", {"sweeps[0]", "exactly one of values, scale or range"}),
      experiment("experiment_sweep_range_count_one", {"sweeps[0].count", "1", "whole number in [2"}),
      experiment("experiment_sweep_empty_values", {"sweeps[0].values", "[]", "at least one value"}),
      experiment("experiment_sweep_scale_negative",
                 {"sweeps[0].scale", "-0.07", "robot.com_height", "must be > 0"}),
      experiment("experiment_sweep_nan_value", {"sweeps[0].values[1]", ".nan", "finite"}),
      experiment("experiment_sweep_triangle",
                 {"sweeps[0].values", "0.1", "chassis_roll_inertia", "triangle inequality"}),
      experiment("experiment_sweep_too_many_runs",
                 {"sweeps", "count: 1000000", "runs", "split the study"}),
      experiment("experiment_sweep_twice", {"sweeps[1].param", "scenario.x0.pitch", "swept twice"}),
      experiment("experiment_sweep_negative_duration",
                 {"sweeps[0].values", "-1", "scenario.duration", "> 0 s"}),
      experiment("experiment_sweep_negative_payload",
                 {"sweeps[0].values", "-1", "payload.mass", ">= 0 kg"}),
      experiment("experiment_sweep_not_a_list", {"sweeps", "{param:", "expected a list"}),
      experiment("experiment_sampling_unknown_mode", {"sampling.mode", "lhs", "grid or random"}),
      experiment("experiment_sampling_zero_count", {"sampling.count", ": 0:", "whole number"}),
      experiment("experiment_sampling_without_sweeps",
                 {"sampling", "mode: random", "needs sweeps"}),
      experiment("experiment_sampling_fractional_count", {"sampling.count", "2.5", "whole number"}),
      experiment("experiment_sampling_grid_with_count",
                 {"sampling.count", "3", "count belongs to mode: random"}),
      experiment("experiment_seed_negative", {"seed", "-1", "whole number"}),
      // bisection
      experiment("experiment_bisection_high_below_low", {"bisection.high", "0.5", "must be > low"}),
      experiment("experiment_bisection_zero_tolerance", {"bisection.tolerance", ": 0:", "(0, 1)"}),
      experiment("experiment_bisection_unknown_scenario",
                 {"bisection.scenarios[0]", "push", "no scenario of that name"}),
      experiment("experiment_bisection_robot_param",
                 {"bisection.param", "robot.chassis_mass", "scenario.* or controller.*"}),
      experiment("experiment_bisection_impossible_low",
                 {"bisection.low", "-1", "scenario.duration", "> 0 s"}),
      experiment("experiment_bisection_missing_low", {"bisection.low", "<missing>", "required"}),
      experiment("experiment_bisection_infinite_high", {"bisection.high", ".inf", "finite"}),
      experiment("experiment_bisection_zero_iterations",
                 {"bisection.max_iterations", ": 0:", "whole number in [1, 200]"}),
      // animations
      experiment("experiment_animations_unknown_controller",
                 {"animations[0].controller", "pp", "no controller of that name"}),
      experiment("experiment_animations_path_in_file",
                 {"animations[0].file", "../a.gif", "file name ending in .gif"}),
      experiment("experiment_animations_model_not_run",
                 {"animations[0].models[0]", "full", "not one of the experiment's models"}),
      experiment("experiment_animations_three_models",
                 {"animations[0].models", "[reduced, reduced, reduced]", "one or two models"}),
      experiment("experiment_animations_not_gif", {"animations[0].file", "a.png", ".gif"}),
      experiment("experiment_animations_unknown_key", {"animations[0].fps", "10", "unknown key"}),
      experiment("experiment_animations_unknown_scenario",
                 {"animations[0].scenario", "nope", "no scenario of that name"}),
      experiment("experiment_animations_without_trajectories",
                 {"animations", "a.gif", "need trajectories: all"}),
      // payload
      experiment("experiment_payload_negative_mass", {"payload.mass", "-0.5", ">= 0 kg"}),
      experiment("experiment_payload_unknown_key", {"payload.hieght", "0.1", "did you mean height"}),
      experiment("experiment_payload_infinite", {"payload.mass", ".inf", "finite"}),
      experiment("experiment_payload_not_a_mapping", {"payload", "1", "expected a mapping"}),
      experiment("experiment_payload_overflow",
                 {"payload", "mass: 1e300", "impossible payload", "chassis_pitch_inertia", "inf"}),
      // controllers
      experiment("experiment_controller_unknown_type",
                 {"controllers[0].type", "mpc", "unknown controller"}),
      experiment("experiment_controller_missing_type",
                 {"controllers[0].type", "<missing>", "required"}),
      experiment("experiment_controller_eta_list",
                 {"controllers[0].eta", "[1, 2]", "expected a number"}),
      experiment("experiment_controller_q_wrong_length",
                 {"controllers[0].Q", "[1, 2, 3]", "needs 6 numbers"}),
      experiment("experiment_controller_r_zero", {"controllers[0].R[0]", ": 0:", "must be > 0"}),
      experiment("experiment_controller_q_negative", {"controllers[0].Q[5]", "-1", "must be >= 0"}),
      experiment("experiment_controller_positive_pole",
                 {"controllers[0].balance_poles", "[1,-9,-50,-80]", "negative"}),
      experiment("experiment_controller_negative_control_dt",
                 {"controllers[0].control_dt", "-0.001", ">= 0 s"}),
      experiment("experiment_controller_negative_saturation",
                 {"controllers[0].saturation", "-12", ">= 0 V"}),
      experiment("experiment_controller_duplicate_name",
                 {"controllers[1].name", "x", "duplicate controller name"}),
      experiment("experiment_controller_singular_c",
                 {"controllers[0].C", "[[0, 0, 0, 0, 0, 0], [0, 0, 0, 0, 0, 0]]", "singular"}),
      experiment("experiment_controller_c_one_row",
                 {"controllers[0].C", "[[1, 2, 3, 4, 5, 6]]", "2 rows of 6 numbers"}),
      experiment("experiment_controller_unknown_design_model",
                 {"controllers[0].design_model", "simulink", "unknown model"}),
      experiment("experiment_controllers_empty", {"controllers", "[]", "at least one controller"}),
      experiment("experiment_gains_wrong_shape",
                 {"controllers[0].gains", "gains_three_rows.json", "K", "2 rows of 6 numbers"},
                 {"gains_three_rows.json"}),
      experiment("experiment_gains_missing_file",
                 {"controllers[0].gains", "nope.json", "No such file"}),
      experiment("experiment_gains_without_file", {"controllers[0].gains", "<missing>", "required"}),
      experiment("experiment_gains_directory",
                 {"controllers[0].gains", "adir", "is a directory"}),
  };
  const auto run_file = [](const std::string& file) {
    return std::vector<std::string>{"run", file, "-o", "out", "--quiet"};
  };
  c.push_back(cli("experiment_binary_garbage", run_file("garbage.bin"), {"garbage.bin", "yaml"},
                  [](const fs::path& d) { garbage_file(d / "garbage.bin"); }));
  c.push_back(cli("experiment_path_is_directory", run_file("adir"), {"adir", "is a directory"}));
  c.push_back(cli("experiment_nonexistent", run_file("nope.yaml"), {"nope.yaml", "No such file"}));
  c.push_back(cli("experiment_dev_zero", run_file("/dev/zero"),
                  {"/dev/zero", "not a regular file (a character device)"}));
  c.push_back(cli("experiment_huge_50mb", run_file("huge.yaml"),
                  {"huge.yaml", "larger than 1048576 bytes"}, [](const fs::path& d) {
                    big_file(d / "huge.yaml", slurp(d / "ok_experiment.yaml") + "notes: |\n",
                             "  a line of notes, fifty million bytes of them in the end\n",
                             k50MB);
                  }));
  return c;
}

std::vector<Case> gain_cases() {
  std::vector<Case> c = {
      gains("gains_malformed", {"json", "malformed JSON", "line 2"}),
      gains("gains_three_rows", {"K", "[[1,2,3,4,5,6],[1,2,3,4,5,6],[1,2,3,4,5,6]]", "2 rows of 6"}),
      gains("gains_short_row", {"K[0]", "[1,2,3,4,5]", "6 numbers"}),
      gains("gains_column_vector", {"K", "[[1],[2],[3],[4],[5],[6]]", "2 rows of 6"}),
      gains("gains_string_entry", {"K[0][5]", "\"6\"", "not a number"}),
      gains("gains_bool_entry", {"K[1][5]", "true", "not a number"}),
      gains("gains_overflow", {"1e999", "number overflow"}),
      gains("gains_nan_literal", {"NaN", "malformed JSON"}),
      gains("gains_missing_k", {"K", "\"k\"", "expected an object with key K"}),
      gains("gains_empty", {"<empty file>", "malformed JSON"}),
      gains("gains_duplicated_key", {"K", "duplicated key"}),
      gains("gains_unknown_key", {"poles", "[-1,-2]", "unknown key"}),
      gains("gains_trailing_garbage", {"malformed JSON", "last read", "expected end of input"}),
      gains("gains_top_level_array", {"K", "expected an object with key K"}),
  };
  const auto sim_gains = [](const std::string& file) {
    return simulate({"--controller", "gains:" + file, "-o", "out.csv"});
  };
  c.push_back(cli("gains_binary_garbage", sim_gains("garbage.bin"),
                  {"garbage.bin", "malformed JSON"},
                  [](const fs::path& d) { garbage_file(d / "garbage.bin"); }));
  c.push_back(cli("gains_path_is_directory", sim_gains("adir"), {"adir", "is a directory"}));
  c.push_back(cli("gains_nonexistent", sim_gains("nope.json"), {"nope.json", "No such file"}));
  c.push_back(cli("gains_empty_path", sim_gains(""), {"--controller gains:FILE", "path", "is empty"}));
  c.push_back(cli("gains_dev_zero", sim_gains("/dev/zero"), {"/dev/zero", "not a regular file (a character device)"}));
  c.push_back(cli("gains_huge_50mb", sim_gains("huge.json"), {"huge.json", "larger than 65536"},
                  [](const fs::path& d) {
                    big_file(d / "huge.json", "{\"K\": [[1, 2, 3, 4, 5, 6], [1, 2, 3, 4, 5, 6]], \"pad\": [",
                             "0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,\n",
                             k50MB, "0]}\n");
                  }));
  return c;
}

std::vector<Case> animate_cases() {
  std::vector<Case> c = {
      csv("csv_empty", {"empty file"}),
      csv("csv_missing_column", {"row 1", "header", "missing required column(s) v"}),
      csv("csv_nan_cell", {"row 3", "column pitch", "nan", "not finite"}),
      csv("csv_inf_cell", {"row 3", "column V_R", "-inf", "not finite"}),
      csv("csv_text_cell", {"row 3", "column v", "abc", "not a number"}),
      csv("csv_empty_cell", {"row 3", "column heading", "<empty>", "not a number"}),
      csv("csv_ragged_row", {"row 3", "2 cells", "0.1,0.01", "expected 11 cells"}),
      csv("csv_time_not_increasing", {"row 3", "column t", ": 0:", "t must increase"}),
      csv("csv_one_row", {"1 data row", "at least 2"}),
      csv("csv_header_only", {"0 data rows", "at least 2"}),
      csv("csv_duplicate_column", {"row 1", "header", "duplicate column(s) V_L"}),
      csv("csv_semicolons", {"row 1", "header", "t;s;v", "missing required column(s)"}),
  };
  const auto animate = [](std::vector<std::string> more) {
    std::vector<std::string> args{"animate"};
    args.insert(args.end(), more.begin(), more.end());
    return args;
  };
  const std::string ok = "ok_trajectory.csv";
  c.push_back(cli("csv_binary_garbage", animate({"garbage.bin", "-o", "out.gif"}),
                  {"garbage.bin", "row 1", "header", "missing required column(s)"},
                  [](const fs::path& d) { garbage_file(d / "garbage.bin"); }));
  c.push_back(cli("csv_path_is_directory", animate({"adir", "-o", "out.gif"}),
                  {"adir", "trajectory", "is a directory"}));
  c.push_back(cli("csv_nonexistent", animate({"nope.csv", "-o", "out.gif"}),
                  {"nope.csv", "No such file"}));
  c.push_back(cli("csv_dev_zero", animate({"/dev/zero", "-o", "out.gif"}),
                  {"/dev/zero", "not a regular file (a character device)"}));
  // 50 MB without a line break: refused at the first 64 KiB, and not echoed back.
  c.push_back(cli("csv_huge_50mb_one_line", animate({"huge.csv", "-o", "out.gif"}),
                  {"huge.csv", "row 1", "line longer than 65536 characters"},
                  [](const fs::path& d) {
                    big_file(d / "huge.csv", "t,s,v,", "pitch_pitch_pitch_pitch_pitch_", k50MB);
                  }));
  // 50 MB of rows with a bad cell in row 3: named at once, not after reading everything.
  c.push_back(cli("csv_huge_50mb_bad_row", animate({"huge.csv", "-o", "out.gif"}),
                  {"huge.csv", "row 3", "column pitch", "tilt", "not a number"},
                  [](const fs::path& d) {
                    std::string bad = kTrajectoryRow;
                    bad.replace(bad.find(",0.0693864432918,"), 17, ",tilt,");
                    big_file(d / "huge.csv",
                             kTrajectoryHeader + "0," + kTrajectoryRow.substr(6) + bad,
                             kTrajectoryRow, k50MB);
                  }));
  c.push_back(cli("animate_output_not_gif", animate({ok, "-o", "out.png"}),
                  {"-o", "out.png", "must end in .gif"}));
  c.push_back(cli("animate_output_under_regular_file", animate({ok, "-o", "file.txt/out.gif"}),
                  {"file.txt/out.gif", "is not a directory"}));
  c.push_back(cli("animate_output_in_proc", animate({ok, "-o", "/proc/out.gif"}),
                  {"/proc/out.gif", "cannot write"}));
  c.push_back(cli("animate_output_is_directory", animate({ok, "-o", "d.gif"}),
                  {"d.gif", "Is a directory"},
                  [](const fs::path& d) { fs::create_directory(d / "d.gif"); }));
  c.push_back(cli("animate_output_missing_directory", animate({ok, "-o", "nodir/out.gif"}),
                  {"nodir/out.gif", "does not exist"}));
  c.push_back(cli("animate_missing_output", animate({ok}), {"-o", "required"}));
  c.push_back(cli("animate_fps_zero", animate({ok, "--fps", "0", "-o", "out.gif"}),
                  {"--fps", ": 0:", "> 0"}));
  c.push_back(cli("animate_fps_negative", animate({ok, "--fps", "-5", "-o", "out.gif"}),
                  {"--fps", "-5", "> 0"}));
  c.push_back(cli("animate_speed_nan", animate({ok, "--speed", "nan", "-o", "out.gif"}),
                  {"--speed", "nan", "finite"}));
  c.push_back(cli("animate_max_frames_one", animate({ok, "--max-frames", "1", "-o", "out.gif"}),
                  {"--max-frames", "1", "from 2 to 5000"}));
  c.push_back(cli("animate_max_frames_fraction",
                  animate({ok, "--max-frames", "10.5", "-o", "out.gif"}),
                  {"--max-frames", "10.5", "integer"}));
  c.push_back(cli("animate_labels_mismatch", animate({ok, "--labels", "a,b", "-o", "out.gif"}),
                  {"--labels", "a,b", "need 1"}));
  c.push_back(cli("animate_three_inputs", animate({ok, ok, ok, "-o", "out.gif"}),
                  {"trajectories", "3 given", "one or two"}));
  c.push_back(cli("animate_unknown_flag", animate({ok, "--colour", "red", "-o", "out.gif"}),
                  {"--colour", "unknown option"}));
  c.push_back(cli("animate_params_directory", animate({ok, "--params", "adir", "-o", "out.gif"}),
                  {"adir", "--params", "is a directory"}));
  c.push_back(cli("animate_params_negative",
                  animate({ok, "--params", "model_negative_radius.yaml", "-o", "out.gif"}),
                  {"model_negative_radius.yaml", "wheel_radius", "-0.051", "> 0"}));
  c.back().inputs = {"model_negative_radius.yaml"};
  c.push_back(cli("animate_params_duplicated_key",
                  animate({ok, "--params", "params_duplicated_key.yaml", "-o", "out.gif"}),
                  {"params_duplicated_key.yaml", "line 5", "wheel_radius", "0.5", "duplicated key"}));
  c.back().inputs = {"params_duplicated_key.yaml"};
  c.push_back(cli("animate_params_binary_garbage",
                  animate({ok, "--params", "garbage.bin", "-o", "out.gif"}),
                  {"garbage.bin", "missing key(s) wheel_radius, com_height, wheel_track"},
                  [](const fs::path& d) { garbage_file(d / "garbage.bin"); }));
  return c;
}

std::vector<Case> flag_cases() {
  const std::vector<std::string> lin{"linearize", "--model", "reduced", "--json"};
  auto linearize = [&](std::vector<std::string> more) {
    std::vector<std::string> args = lin;
    args.insert(args.end(), more.begin(), more.end());
    return args;
  };
  return {
      cli("cli_no_command", {}, {}),  // prints the usage, exit 2 (checked specially below)
      cli("cli_unknown_command", {"simulat"}, {"command", "simulat", "unknown command"}),
      // linearize
      // The message names the flag the user typed (--model), not only the key "model".
      cli("linearize_unknown_model", {"linearize", "--model", "simulink"},
          {"--model", "simulink", "unknown model"}),
      cli("linearize_missing_model", {"linearize", "--json"}, {"--model", "required"}),
      cli("linearize_unknown_flag", linearize({"--frobnicate"}), {"--frobnicate", "unknown option"}),
      cli("linearize_flag_without_value", linearize({"--params"}), {"--params", "needs a value"}),
      cli("linearize_set_not_a_number", linearize({"--set", "chassis_mass=abc"}),
          {"--set chassis_mass=abc", "chassis_mass", "abc", "plain decimal"}),
      cli("linearize_set_without_equals", linearize({"--set", "chassis_mass"}),
          {"--set chassis_mass", "expected key=value"}),
      cli("linearize_set_unknown_key", linearize({"--set", "mass=1"}),
          {"--set mass=1", "mass", "unknown key"}),
      cli("linearize_set_zero_resistance", linearize({"--set", "motor_resistance=0"}),
          {"--set", "motor_resistance", "0", "must be > 0"}),
      cli("linearize_set_triangle", linearize({"--set", "chassis_roll_inertia=1"}),
          {"--set", "chassis_roll_inertia", "1", "triangle inequality"}),
      cli("linearize_accuracy_negative", linearize({"--accuracy", "-1"}),
          {"--accuracy", "-1", "(0, 1)"}),
      cli("linearize_unknown_integrator", {"linearize", "--model", "full", "--integrator", "euler"},
          {"--integrator", "euler", "unknown"}),  // names the flag, not only the key
      cli("linearize_extra_argument", linearize({"extra"}), {"argument", "extra", "unexpected"}),
      // simulate
      cli("simulate_negative_duration", simulate({"--duration", "-1", "-o", "out.csv"}),
          {"--duration", "-1", "> 0 s"}),
      cli("simulate_zero_duration", simulate({"--duration", "0", "-o", "out.csv"}),
          {"--duration", ": 0:", "> 0 s"}),
      cli("simulate_zero_sample_dt", simulate({"--sample-dt", "0", "-o", "out.csv"}),
          {"--sample-dt", ": 0:", "> 0 s"}),
      cli("simulate_negative_sample_dt", simulate({"--sample-dt", "-0.01", "-o", "out.csv"}),
          {"--sample-dt", "-0.01", "> 0 s"}),
      cli("simulate_negative_control_dt", simulate({"--control-dt", "-0.001", "-o", "out.csv"}),
          {"--control-dt", "-0.001", ">= 0"}),
      cli("simulate_nan_control_dt", simulate({"--control-dt", "nan", "-o", "out.csv"}),
          {"--control-dt", "nan", "finite"}),
      cli("simulate_inf_saturation", simulate({"--saturation", "inf", "-o", "out.csv"}),
          {"--saturation", "inf", "finite"}),
      cli("simulate_duration_with_unit", simulate({"--duration", "5s", "-o", "out.csv"}),
          {"duration", "5s", "plain decimal"}),
      cli("simulate_unknown_controller", simulate({"--controller", "mpc", "-o", "out.csv"}),
          {"--controller", "mpc", "unknown controller"}),
      cli("simulate_x0_unknown_state", simulate({"--x0", "tilt=1", "-o", "out.csv"}),
          {"--x0", "tilt", "unknown key"}),
      cli("simulate_x0_nan", simulate({"--x0", "pitch=nan", "-o", "out.csv"}),
          {"--x0", "pitch", "nan", "finite"}),
      cli("simulate_x0_without_value", simulate({"--x0", "pitch", "-o", "out.csv"}),
          {"--x0", "pitch", "key=value"}),
      cli("simulate_voltage_offset_unknown_key",
          simulate({"--voltage-offset", "R=1,Q=2", "-o", "out.csv"}),
          {"--voltage-offset", "Q", "unknown key"}),
      cli("simulate_stop_pitch_zero", simulate({"--stop-pitch", "0", "-o", "out.csv"}),
          {"--stop-pitch", ": 0:", "(0, pi)"}),
      cli("simulate_unknown_design_model", simulate({"--design-model", "simulink", "-o", "out.csv"}),
          {"--design-model", "simulink", "unknown model"}),
      cli("simulate_params_directory", simulate({"--params", "adir", "-o", "out.csv"}),
          {"adir", "is a directory, not a model file"}),
      cli("simulate_missing_output", simulate({}), {"-o", "required"}),
      cli("simulate_output_under_regular_file", simulate({"-o", "file.txt/out.csv"}),
          {"file.txt/out.csv", "Not a directory"}),
      cli("simulate_output_in_proc", simulate({"-o", "/proc/out.csv"}), {"/proc/out.csv", "cannot"}),
      cli("simulate_output_is_directory", simulate({"-o", "adir"}), {"adir", "Is a directory"}),
      cli("simulate_output_missing_directory", simulate({"-o", "nodir/out.csv"}),
          {"nodir/out.csv", "No such file"}),
      cli("simulate_output_empty", simulate({"-o", ""}), {"output path is empty"}),
      // run
      cli("run_jobs_zero", run_ok({"--jobs", "0", "-o", "out"}),
          {"--jobs", ": 0:", "whole number from 1 to 1024"}),
      cli("run_jobs_negative", run_ok({"--jobs", "-1", "-o", "out"}), {"--jobs", "-1", "whole number"}),
      cli("run_jobs_fraction", run_ok({"--jobs", "2.5", "-o", "out"}), {"--jobs", "2.5", "whole number"}),
      cli("run_shard_3_of_2", run_ok({"--shard", "3/2", "-o", "out"}),
          {"--shard", "3/2", "1 <= I <= N"}),
      cli("run_shard_0_of_2", run_ok({"--shard", "0/2", "-o", "out"}),
          {"--shard", "0/2", "1 <= I <= N"}),
      cli("run_shard_of_0", run_ok({"--shard", "1/0", "-o", "out"}), {"--shard", "1/0", "1 <= I <= N"}),
      cli("run_shard_malformed", run_ok({"--shard", "1/2/3", "-o", "out"}),
          {"--shard", "1/2/3", "expected I/N"}),
      cli("run_run_negative", run_ok({"--run", "-1", "-o", "out"}), {"--run", "-1", "whole number"}),
      cli("run_run_out_of_range", run_ok({"--run", "5", "-o", "out"}),
          {"--run", "5", "runs 0..0"}),
      cli("run_run_with_shard", run_ok({"--run", "0", "--shard", "1/2", "-o", "out"}),
          {"--shard", "1/2", "exclude each other"}),
      cli("run_no_file", {"run", "-o", "out"}, {"run", "0 files", "exactly one experiment file"}),
      cli("run_two_files", run_ok({"ok_experiment.yaml", "-o", "out"}),
          {"run", "2 files", "exactly one experiment file"}),
      cli("run_output_under_regular_file", run_ok({"-o", "file.txt/out"}),
          {"file.txt/out", "cannot create directory", "Not a directory"}),
      cli("run_output_in_proc", run_ok({"-o", "/proc/out"}), {"/proc/out", "cannot create directory"}),
      cli("run_output_is_regular_file", run_ok({"-o", "file.txt"}),
          {"file.txt", "cannot create directory"}),
      cli("run_set_negative", run_ok({"--set", "chassis_mass=-1", "-o", "out"}),
          {"--set chassis_mass=-1", "chassis_mass", "-1", "> 0"}),
      cli("run_unknown_flag", run_ok({"--sets", "x", "-o", "out"}), {"--sets", "unknown option"}),
      // merge
      cli("merge_missing_output_flag", {"merge", "adir"}, {"-o", "required"}),
      cli("merge_no_folders", {"merge", "-o", "out"}, {"DIR", "shard folders"}),
      cli("merge_nonexistent_folder", {"merge", "-o", "out", "nope"},
          {"nope/experiment.json", "not the output folder of twip run"}),
      cli("merge_not_a_shard_folder", {"merge", "-o", "out", "adir"},
          {"adir/experiment.json", "not the output folder of twip run"}),
      cli("merge_regular_file", {"merge", "-o", "out", "file.txt"},
          {"file.txt/experiment.json", "not the output folder"}),
      cli("merge_same_shard_twice", {"merge", "-o", "out", "s1", "s1"},
          {"s1/runs.csv", "run", ": 0:", "merge each shard once"},
          [](const fs::path& d) { fake_shard(d / "s1", kShardJson, "run,group\n0,0\n1,1\n"); }),
      cli("merge_malformed_experiment_json", {"merge", "-o", "out", "s1", "s2"},
          {"s1/experiment.json", "not an experiment.json written by twip run", "parse error"},
          [](const fs::path& d) {
            fake_shard(d / "s1", "{\"counts\": ", "run,group\n0,0\n");
            fake_shard(d / "s2", "{\"counts\": ", "run,group\n1,1\n");
          }),
      cli("merge_experiment_json_without_counts", {"merge", "-o", "out", "s1", "s2"},
          {"s1/experiment.json", "counts.runs", "not an experiment.json written by twip run"},
          [](const fs::path& d) {
            fake_shard(d / "s1", "{}\n", "run,group\n0,0\n");
            fake_shard(d / "s2", "{}\n", "run,group\n1,1\n");
          }),
      cli("merge_bad_run_cell", {"merge", "-o", "out", "s1", "s2"},
          {"s2/runs.csv", "run", "one", "whole number"},
          [](const fs::path& d) {
            fake_shard(d / "s1", kShardJson, "run,group\n0,0\n");
            fake_shard(d / "s2", kShardJson, "run,group\none,1\n");
          }),
      cli("merge_unterminated_quote", {"merge", "-o", "out", "s1"},
          {"s1/runs.csv", "line 2", "unterminated quoted cell"},
          [](const fs::path& d) { fake_shard(d / "s1", kShardJson, "run,group\n0,\"0\n1,1\n"); }),
      cli("merge_missing_shard", {"merge", "-o", "out", "s1"},
          {"runs.csv", "run", "1", "hold 1 of 2 runs"},
          [](const fs::path& d) { fake_shard(d / "s1", kShardJson, "run,group\n0,0\n"); }),
      cli("merge_different_experiments", {"merge", "-o", "out", "s1", "s2"},
          {"s2/experiment.json", "a different experiment"},
          [](const fs::path& d) {
            fake_shard(d / "s1", kShardJson, "run,group\n0,0\n");
            fake_shard(d / "s2", R"({"counts": {"runs": 3}})", "run,group\n1,1\n");
          }),
      cli("merge_output_under_regular_file", {"merge", "-o", "file.txt/out", "s1", "s2"},
          {"file.txt/out", "cannot create directory"},
          [](const fs::path& d) {
            fake_shard(d / "s1", kShardJson, "run,group\n0,0\n");
            fake_shard(d / "s2", kShardJson, "run,group\n1,1\n");
          }),
  };
}

// ------------------------------------------------------------------ issue 23 (round three)

/// A FIFO named `name` in the scratch directory: opening it for reading would block forever.
Make fifo(const std::string& name) {
  return [name](const fs::path& d) { ASSERT_EQ(::mkfifo((d / name).c_str(), 0666), 0); };
}
/// A character device with /dev/null's numbers (needs root, as CI runs).
void char_device(const fs::path& p) { ASSERT_EQ(::mknod(p.c_str(), S_IFCHR | 0666, makedev(1, 3)), 0); }

/// Two shard folders of one two-run study with trajectories (made by the built twip), then
/// `damage` applied to shard 2.
Make shards(std::function<void(const fs::path& shard2)> damage) {
  return [damage](const fs::path& d) {
    std::ofstream(d / "study.yaml")
        << "name: study\nrobot: robot.yaml\nmodels: [reduced]\ncontrollers: [{name: lqr, type: lqr}]\n"
           "trajectories: all\nscenarios:\n  - {name: a, x0: {pitch: 0.1}, duration: 0.2}\n"
           "  - {name: b, x0: {pitch: 0.05}, duration: 0.2}\n";
    for (const char* shard : {"1/2", "2/2"}) {
      const std::string out = std::string("s") + shard[0];
      const auto r = run_cli({"run", "study.yaml", "-o", out, "--shard", shard, "--quiet"}, d);
      ASSERT_EQ(r.exit_code, 0) << describe(r);
    }
    fs::remove(d / "study.yaml");
    damage(d / "s2");
  };
}
fs::path only_trajectory(const fs::path& shard) {
  for (const auto& e : fs::directory_iterator(shard / "trajectories"))
    if (e.path().extension() == ".csv") return e.path();
  return {};
}

std::vector<Case> round_three_cases() {
  const std::string huge(300, 'x');
  std::vector<Case> c = {
      // 3: every input path opened by the one opener: a FIFO refused at once.
      cli("experiment_fifo", {"run", "in.fifo", "-o", "out", "--quiet"},
          {"in.fifo", "not a regular file (a FIFO)"}, fifo("in.fifo")),
      cli("model_params_fifo", {"linearize", "--model", "reduced", "--params", "in.fifo", "--json"},
          {"in.fifo", "not a regular file (a FIFO)"}, fifo("in.fifo")),
      cli("gains_fifo", simulate({"--controller", "gains:in.fifo", "-o", "out.csv"}),
          {"in.fifo", "not a regular file (a FIFO)"}, fifo("in.fifo")),
      cli("animate_csv_fifo", {"animate", "in.fifo", "-o", "out.gif"},
          {"in.fifo", "not a regular file (a FIFO)"}, fifo("in.fifo")),
      cli("animate_params_fifo", {"animate", "ok_trajectory.csv", "--params", "in.fifo", "-o", "out.gif"},
          {"in.fifo", "not a regular file (a FIFO)"}, fifo("in.fifo")),
      // 4, 12: animate through the one output-path check.
      cli("animate_output_char_device", {"animate", "ok_trajectory.csv", "-o", "node.gif"},
          {"node.gif", "cannot write: a character device"},
          [](const fs::path& d) { char_device(d / "node.gif"); }),
      cli("animate_output_symlink_to_dev_null", {"animate", "ok_trajectory.csv", "-o", "null.gif"},
          {"null.gif", "its target /dev/null is a character device"},
          [](const fs::path& d) { fs::create_symlink("/dev/null", d / "null.gif"); }),
      cli("animate_output_fifo", {"animate", "ok_trajectory.csv", "-o", "f.gif"},
          {"f.gif", "cannot write: a FIFO"}, fifo("f.gif")),
      // 7: the folder lock never deletes or writes through what it did not create.
      cli("run_lock_is_fifo", run_ok({"-o", "out"}), {"out", ".twip.lock", "is a FIFO", "not twip's lock file"},
          [](const fs::path& d) {
            fs::create_directory(d / "out");
            ASSERT_EQ(::mkfifo((d / "out/.twip.lock").c_str(), 0666), 0);
          }),
      cli("run_lock_is_char_device", run_ok({"-o", "out"}), {"out", ".twip.lock", "is a character device"},
          [](const fs::path& d) {
            fs::create_directory(d / "out");
            char_device(d / "out/.twip.lock");
          }),
      cli("run_lock_is_symlink", run_ok({"-o", "out"}), {"out", ".twip.lock", "is a symlink"},
          [](const fs::path& d) {
            fs::create_directory(d / "out");
            fs::create_symlink("../file.txt", d / "out/.twip.lock");
          }),
      // 5: one character rule for every name that becomes a file name.
      cli("experiment_scenario_name_nul", {"run", "nul.yaml", "-o", "out", "--quiet"},
          {"nul.yaml", "scenarios[0].name", "A-Z a-z 0-9 . _ - + = @ only"},
          [](const fs::path& d) {
            std::ofstream(d / "nul.yaml")
                << "name: n\nrobot: robot.yaml\nmodels: [reduced]\ncontrollers: [{type: lqr}]\n"
                   "scenarios:\n  - {name: \"a\\x00b\", duration: 0.1}\n";
          }),
      cli("experiment_controller_name_newline", {"run", "nl.yaml", "-o", "out", "--quiet"},
          {"nl.yaml", "controllers[0].name", "A-Z a-z 0-9 . _ - + = @ only"},
          [](const fs::path& d) {
            std::ofstream(d / "nl.yaml")
                << "name: n\nrobot: robot.yaml\nmodels: [reduced]\ncontrollers: [{name: \"a\\nb\", type: lqr}]\n"
                   "scenarios:\n  - {name: s, duration: 0.1}\n";
          }),
      cli("experiment_scenario_name_dotdot", {"run", "dot.yaml", "-o", "out", "--quiet"},
          {"dot.yaml", "scenarios[0].name", "not starting with '.'"},
          [](const fs::path& d) {
            std::ofstream(d / "dot.yaml")
                << "name: n\nrobot: robot.yaml\nmodels: [reduced]\ncontrollers: [{type: lqr}]\n"
                   "scenarios:\n  - {name: \"..\", duration: 0.1}\n";
          }),
      // 6: merge verifies what it copies.
      cli("merge_truncated_trajectory", {"merge", "-o", "out", "s1", "s2"},
          {"s2/trajectories/", ".csv", "truncated"}, shards([](const fs::path& s2) {
            const fs::path t = only_trajectory(s2);
            const std::string text = slurp(t);
            std::ofstream(t, std::ios::trunc) << text.substr(0, text.size() - 7);
          })),
      cli("merge_trajectory_ragged_row", {"merge", "-o", "out", "s1", "s2"},
          {"s2/trajectories/", "line 3", "not a complete row"}, shards([](const fs::path& s2) {
            const fs::path t = only_trajectory(s2);
            std::string text = slurp(t);
            const size_t second = text.find('\n', text.find('\n') + 1);
            text.replace(text.find(',', second), 1, "");
            std::ofstream(t, std::ios::trunc) << text;
          })),
      cli("merge_sidecar_malformed", {"merge", "-o", "out", "s1", "s2"},
          {"s2/trajectories/", ".csv.json", "not a sidecar written by twip run"},
          shards([](const fs::path& s2) { std::ofstream(only_trajectory(s2).string() + ".json") << "{\"x\":"; })),
      cli("merge_sidecar_other_run", {"merge", "-o", "out", "s1", "s2"},
          {"s2/trajectories/", ".csv.json", "scenario", "does not describe run 1"},
          shards([](const fs::path& s2) {
            const fs::path sidecar = only_trajectory(s2).string() + ".json";
            std::string text = slurp(sidecar);
            const size_t at = text.find("\"name\": \"b\"");
            ASSERT_NE(at, std::string::npos) << text.substr(0, 2000);
            text.replace(at, 11, "\"name\": \"a\"");
            std::ofstream(sidecar, std::ios::trunc) << text;
          })),
      cli("merge_trajectory_fifo", {"merge", "-o", "out", "s1", "s2"},
          {"s2/trajectories/", "not a regular file (a FIFO)"}, shards([](const fs::path& s2) {
            const fs::path t = only_trajectory(s2);
            fs::remove(t);
            ASSERT_EQ(::mkfifo(t.c_str(), 0666), 0);
          })),
      // 2: a robot MuJoCo cannot compile, refused before any work, on every command.
      cli("linearize_mujoco_uncompilable", {"linearize", "--model", "mujoco", "--set", "wheel_inertia=1e-15", "--json"},
          {"wheel_inertia", "1e-15", "mjMINVAL"}),
      cli("simulate_mujoco_uncompilable",
          simulate({"--model", "mujoco", "--set", "chassis_mass=1e-16", "--controller", "lqr", "-o", "out.csv"}),
          {"chassis_mass", "1e-16", "mjMINVAL"}),
      cli("trim_mujoco_uncompilable", {"trim", "--model", "mujoco", "--set", "wheel_mass=1e-20", "--json"},
          {"wheel_mass", "1e-20", "mjMINVAL"}),
      cli("margins_mujoco_uncompilable",
          {"margins", "--model", "mujoco", "--set", "wheel_inertia=1e-15", "--controller", "lqr", "--json"},
          {"wheel_inertia", "mjMINVAL"}),
      cli("run_mujoco_uncompilable", {"run", "mj.yaml", "-o", "out", "--quiet"}, {"wheel_inertia", "mjMINVAL"},
          [](const fs::path& d) {
            std::ofstream(d / "mj.yaml")
                << "name: n\nrobot: robot.yaml\nset: {wheel_inertia: 1e-15}\nmodels: [mujoco]\n"
                   "controllers: [{type: lqr}]\nscenarios:\n  - {name: s, duration: 0.1}\n";
          }),
      // 1: one --delay validation for design and margins.
      cli("margins_delay_too_long",
          {"margins", "--model", "paper", "--controller", "lqr", "--control-dt", "0.01", "--delay", "1e9", "--json"},
          {"--delay", "1e9", "at most 100 --control-dt"}),
      cli("margins_pismc_delay_too_long",
          {"margins", "--model", "paper", "--controller", "pismc", "--control-dt", "0.01", "--delay", "1e6", "--json"},
          {"--delay", "1e6", "at most 100 --control-dt"}),
      // minors
      cli("simulate_gyro_period_below_control_dt",
          simulate({"--controller", "lqg", "--control-dt", "0.001", "--gyro-period", "1e-12", "-o", "out.csv"}),
          {"gyro_period", "1e-12", "whole multiple of control_dt"}),
      cli("simulate_encoder_counts_fraction",
          simulate({"--controller", "lqg", "--control-dt", "0.001", "--encoder-counts", "0.5", "-o", "out.csv"}),
          {"encoder_counts", "0.5", "whole number of counts"}),
      cli("simulate_encoder_counts_tiny",
          simulate({"--controller", "lqg", "--control-dt", "0.001", "--encoder-counts", "1e-300", "-o", "out.csv"}),
          {"encoder_counts", "1e-300", "whole number of counts"}),
      cli("design_q_overflow",
          {"design", "--model", "reduced", "--controller", "lqr", "--Q", "1e308,1e308,1,1,1,1", "--json"},
          {"lqr", "SB02OD"}),  // before: "smallest eigenvalue -nan"
  };
  return c;
}

std::vector<Case> corpus() {
  std::vector<Case> all;
  for (auto part : {model_cases(), experiment_cases(), gain_cases(), animate_cases(), flag_cases(),
                    round_three_cases()})
    all.insert(all.end(), part.begin(), part.end());
  return all;
}

// ------------------------------------------------------------------ the test

class Corpus : public twip::testing::ScratchDirTest, public ::testing::WithParamInterface<Case> {
 protected:
  void copy_input(const std::string& name) {
    fs::copy_file(source_file("tests/bad_inputs/" + name), path(name),
                  fs::copy_options::overwrite_existing);
  }
};

TEST_P(Corpus, Rejected) {
  const Case& c = GetParam();
  fs::copy_file(source_file("models/paper.yaml"), path("robot.yaml"));
  for (const char* name : {"ok_experiment.yaml", "ok_trajectory.csv", "ok_gains.json"})
    copy_input(name);
  write("file.txt", "a regular file: nothing can be created under it\n");
  fs::create_directory(path("adir"));
  for (const std::string& name : c.inputs) copy_input(name);
  if (c.make) c.make(dir_);
  const std::set<std::string> before = listing();

  const auto start = std::chrono::steady_clock::now();
  const RunResult r = run_cli(c.args, dir_);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cout << "[  message ] " << r.err.substr(0, 2000) << "[  elapsed ] " << seconds << " s\n";

  EXPECT_EQ(r.signal, 0) << describe(r);
  EXPECT_EQ(r.exit_code, c.exit_code) << describe(r);
  // The time to refuse is printed above, not asserted: speed belongs in the benchmarks; a
  // hang is caught by the child's alarm and the ctest timeout.

  if (c.args.empty()) {  // bare `twip`: the usage text on stdout, exit 2
    EXPECT_NE(r.out.find("usage:"), std::string::npos) << describe(r);
  } else {
    EXPECT_TRUE(r.out.empty()) << "bad input printed to stdout\n" << describe(r);
    // One short error line at the end (progress or log lines may precede it).
    std::string text = r.err;
    while (!text.empty() && text.back() == '\n') text.pop_back();
    const std::string last = text.substr(text.rfind('\n') == std::string::npos ? 0 : text.rfind('\n') + 1);
    EXPECT_EQ(last.rfind("twip: error: ", 0), 0u) << "the last stderr line is no error message\n"
                                                  << describe(r);
    EXPECT_LT(last.size(), 1000u) << "the message echoes too much input";
    EXPECT_EQ(r.err.find("internal error"), std::string::npos) << describe(r);
    EXPECT_EQ(r.err.find("Traceback"), std::string::npos) << describe(r);
    for (const std::string& fragment : c.fragments)
      EXPECT_NE(r.err.find(fragment), std::string::npos)
          << "stderr lacks \"" << fragment << "\"\n" << describe(r);
  }

  const std::set<std::string> after = listing();
  for (const std::string& name : after) {
    EXPECT_EQ(name.find(".tmp"), std::string::npos) << "temporary file left behind: " << name;
    EXPECT_TRUE(before.count(name)) << "output left behind: " << name;
  }
  for (const std::string& name : before) EXPECT_TRUE(after.count(name)) << "input removed: " << name;
}

INSTANTIATE_TEST_SUITE_P(BadInput, Corpus, ::testing::ValuesIn(corpus()),
                         [](const ::testing::TestParamInfo<Case>& info) { return info.param.name; });

/// The corpus is as wide as the issue asks: at least 45 cases, every category represented,
/// every file of tests/bad_inputs/ used by some case, and no two cases with one name.
TEST(BadInputCorpus, CoversEveryCategoryAndFile) {
  const std::vector<Case> all = corpus();
  EXPECT_GE(all.size(), 45u);
  std::set<std::string> names, used{"ok_experiment.yaml", "ok_trajectory.csv", "ok_gains.json"};
  for (const Case& c : all) {
    EXPECT_TRUE(names.insert(c.name).second) << "two cases named " << c.name;
    used.insert(c.inputs.begin(), c.inputs.end());
  }
  for (const char* prefix : {"model_", "experiment_", "gains_", "csv_", "animate_", "linearize_",
                             "simulate_", "run_", "merge_"})
    EXPECT_TRUE(std::any_of(names.begin(), names.end(),
                            [&](const std::string& n) { return n.rfind(prefix, 0) == 0; }))
        << "no case for " << prefix;
  for (const auto& entry : fs::directory_iterator(source_file("tests/bad_inputs")))
    EXPECT_TRUE(used.count(entry.path().filename().string()))
        << "tests/bad_inputs/" << entry.path().filename().string() << " is used by no case";
}

}  // namespace
