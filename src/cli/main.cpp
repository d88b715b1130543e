// twip command line: linearize, simulate, run. Usage: twip --help.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <csignal>
#include <cstring>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "twip/errors.hpp"
#include "twip/format.hpp"
#include "twip/experiment/controller_spec.hpp"
#include "twip/experiment/experiment.hpp"
#include "twip/io/atomic_file.hpp"
#include "twip/io/results.hpp"
#include "twip/models/models.hpp"
#include "twip/sim/metrics.hpp"
#include "twip/sim/simulate.hpp"

namespace twip {
namespace {

constexpr const char* kUsage = R"(usage:
  twip linearize --model NAME [--params FILE] [--set k=v ...] --json
  twip simulate --model NAME [--params FILE] [--set k=v ...]
                [--x0 s=..,v=..,pitch=..,pitch_rate=..,heading=..,heading_rate=..]
                [--controller none|pp|pismc|lqr|gains:FILE] [--design-model NAME]
                [--voltage-offset R=V,L=V,from=T] [--duration T] [--stop-pitch RAD]
                [--control-dt DT] [--sample-dt DT] [--saturation V] [--boundary-layer PHI]
                [--accuracy TOL] [--integrator NAME] -o OUT.csv
                (pismc without --boundary-layer defaults to --control-dt 0.001)
  twip run EXPERIMENT.yaml [-o DIR] [--set k=v ...] [--jobs N] [--shard I/N] [--run INDEX]
           [--dump] [--quiet] [--no-report] [--resume]
           (--jobs: threads, default all cores, same results for any N; --shard: only shard
            I of N, for job arrays; --run: only that run's group, trajectories saved;
            --dump: print the resolved experiment as JSON and exit; SIGINT/SIGTERM stop
            within a second keeping every finished run, exit 130/143, and --resume
            then runs only the missing ones)
  twip merge -o OUT SHARD_DIR...   (shard folders of one experiment => one run's folder)
  twip animate TRAJ.csv [TRAJ2.csv --labels A,B] [--params FILE] [--fps N] [--speed X]
               [--max-frames N] -o OUT.gif
models: paper, reduced, full. Units: SI, radians. Exit: 0 ok, 2 bad input,
3 (simulate) the run did not finish ok: fell or diverged, its data is still written;
run records such runs in its report and exits 0. 1 internal error.
)";

/// Flags as (name, values); a flag may repeat (--set).
struct Args {
  std::vector<std::string> positional;
  std::multimap<std::string, std::string> flags;

  bool has(const std::string& f) const { return flags.count(f) > 0; }
  std::string get(const std::string& f, const std::string& fallback = "") const {
    auto range = flags.equal_range(f);
    if (range.first == range.second) return fallback;
    return std::prev(range.second)->second;  // the last one wins
  }
  std::vector<std::string> all(const std::string& f) const {
    std::vector<std::string> v;
    for (auto [it, end] = flags.equal_range(f); it != end; ++it) v.push_back(it->second);
    return v;
  }
  double number(const std::string& f, double fallback) const {
    return has(f) ? parse_number(get(f), f, f.substr(2)) : fallback;
  }
};

Args parse_args(int argc, char** argv, const std::vector<std::string>& valued,
                const std::vector<std::string>& switches) {
  Args a;
  for (int i = 2; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg.rfind('-', 0) != 0 || arg == "-") {
      a.positional.push_back(arg);
      continue;
    }
    if (std::find(switches.begin(), switches.end(), arg) != switches.end()) {
      a.flags.emplace(arg, "true");
      continue;
    }
    if (std::find(valued.begin(), valued.end(), arg) == valued.end())
      throw input_error("command line", arg, arg, "unknown option (twip --help)");
    if (i + 1 >= argc) throw input_error("command line", arg, "", "needs a value");
    a.flags.emplace(arg, argv[++i]);
  }
  return a;
}

/// "k=v,k=v" => map, keys checked against `allowed`.
std::map<std::string, double> parse_assignments(const std::string& text, const std::string& flag,
                                                const std::vector<std::string>& allowed) {
  std::map<std::string, double> values;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    const auto eq = item.find('=');
    if (eq == std::string::npos)
      throw input_error(flag, item, text, "expected key=value pairs separated by commas");
    const std::string key = item.substr(0, eq);
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      throw input_error(flag, key, item, "unknown key; expected one of " + list);
    }
    values[key] = parse_number(item.substr(eq + 1), flag, key);
  }
  return values;
}

/// A flag's number, refused unless finite and >= 0, naming the flag and the text as written.
double non_negative(const Args& a, const std::string& flag, double fallback) {
  const double v = a.number(flag, fallback);
  if (!(v >= 0.0)) throw input_error("command line", flag, a.get(flag), "must be >= 0");
  return v;
}

RobotParams robot_from(const Args& a) {
  const RobotParams base = a.has("--params") ? load_robot_params(a.get("--params"))
                                             : paper_robot_params();
  return apply_param_overrides(base, a.all("--set"), "--set");
}

/// --accuracy and --integrator, checked for each model that will be built (the plant and the
/// design model), naming the flag.
ModelOptions model_options_from(const Args& a, const std::vector<std::string>& models) {
  ModelOptions o;
  o.accuracy = a.number("--accuracy", o.accuracy);
  o.integrator = a.get("--integrator", o.integrator);
  for (const std::string& model : models) validate_model_options(o, "command line", model, "--");
  return o;
}

std::string require_model(const Args& a) {
  if (!a.has("--model")) throw input_error("command line", "--model", "", "required (" + one_of(model_names()) + ")");
  return a.get("--model");
}

int linearize_command(int argc, char** argv) {
  const Args a = parse_args(argc, argv, {"--model", "--params", "--set", "--accuracy", "--integrator"},
                            {"--json"});
  if (!a.positional.empty()) throw input_error("command line", "argument", a.positional[0], "unexpected");
  const std::string model = require_model(a);
  auto plant = make_plant(model, robot_from(a), model_options_from(a, {model}));
  std::cout << to_json(plant->linearize()).dump(a.has("--json") ? -1 : 2) << "\n";
  return 0;
}

int simulate_command(int argc, char** argv) {
  const Args a = parse_args(
      argc, argv,
      {"--model", "--params", "--set", "--x0", "--controller", "--design-model", "--voltage-offset",
       "--duration", "--stop-pitch", "--control-dt", "--sample-dt", "--saturation",
       "--boundary-layer", "--accuracy", "--integrator", "-o"},
      {});
  if (!a.positional.empty()) throw input_error("command line", "argument", a.positional[0], "unexpected");
  if (!a.has("-o")) throw input_error("command line", "-o", "", "required: the output CSV path");
  const std::string model = require_model(a);
  const RobotParams robot = robot_from(a);
  const ModelOptions options = model_options_from(a, {model, a.get("--design-model", model)});

  Scenario scenario;
  if (a.has("--x0")) {
    const std::vector<std::string> keys(state_names().begin(), state_names().end());
    for (const auto& [k, v] : parse_assignments(a.get("--x0"), "--x0", keys))
      scenario.initial_state[std::find(keys.begin(), keys.end(), k) - keys.begin()] = v;
  }
  if (a.has("--voltage-offset")) {
    const auto v = parse_assignments(a.get("--voltage-offset"), "--voltage-offset", {"R", "L", "from"});
    scenario.voltage_offset_V = Input(v.count("R") ? v.at("R") : 0.0, v.count("L") ? v.at("L") : 0.0);
    scenario.voltage_offset_from_s = v.count("from") ? v.at("from") : 0.0;
  }
  scenario.duration_s = a.number("--duration", scenario.duration_s);
  scenario.stop_pitch_rad = a.number("--stop-pitch", scenario.stop_pitch_rad);
  scenario.output_period_s = a.number("--sample-dt", scenario.output_period_s);
  validate_scenario(scenario, "command line", [](std::string field) {  // as flags: --sample-dt
    std::replace(field.begin(), field.end(), '_', '-');
    return "--" + field;
  });

  ControllerSpec spec;
  const std::string controller = a.get("--controller", "none");
  if (controller.rfind("gains:", 0) == 0) {
    spec.type = "gains";
    spec.gains_file = controller.substr(6);
  } else {
    spec.type = controller;
  }
  spec.label = controller;
  spec.design_model = a.get("--design-model", model);
  // PISMC's sgn switching makes a continuous loop's right-hand side discontinuous: unless a
  // boundary layer smooths it, it runs as a 1 kHz digital controller by default.
  const bool smooth = a.has("--boundary-layer") || spec.type != "pismc";
  spec.options.sample_period_s = non_negative(a, "--control-dt", smooth ? 0.0 : 0.001);
  spec.options.saturation_V = non_negative(a, "--saturation", 0.0);
  spec.options.boundary_layer = non_negative(a, "--boundary-layer", 0.0);
  if (spec.type != "none" && spec.type != "gains" && spec.type != "pp" && spec.type != "lqr" &&
      spec.type != "pismc")
    throw input_error("--controller", "controller", controller,
                      "unknown controller; expected none, pp, pismc, lqr or gains:FILE");

  {
    AtomicFile probe(a.get("-o"));  // an unwritable -o fails now, not after the simulation
  }
  auto plant = make_plant(model, robot, options);
  const LinearModel design = spec.design_model == model
                                 ? plant->linearize()
                                 : make_plant(spec.design_model, robot, options, "--design-model")->linearize();
  const auto ctrl = build_controller(spec, design, "command line");
  const Trajectory traj = simulate(*plant, *ctrl, scenario, "command line");
  write_trajectory_csv(traj, a.get("-o"));
  const RunMetrics m = compute_metrics(traj);
  std::cerr << "twip simulate: " << model << " / " << controller << ": " << to_string(traj.status)
            << (traj.reason.empty() ? "" : " (" + traj.reason + ")") << "; peak |V| "
            << m.peak_abs_voltage_V << " V; wrote " << a.get("-o") << "\n";
  return traj.status == RunStatus::ok ? 0 : 3;
}

/// A whole number flag in [min, max], naming the flag and the text as written.
long whole_number(const Args& a, const std::string& flag, long fallback, long min, long max) {
  if (!a.has(flag)) return fallback;
  const double v = a.number(flag, 0.0);
  if (v != std::floor(v) || v < min || v > max)
    throw input_error("command line", flag, a.get(flag),
                      "expected a whole number from " + std::to_string(min) + " to " +
                          std::to_string(max));
  return static_cast<long>(v);
}

/// Set by SIGINT/SIGTERM during `run`: the one process-wide flag a signal handler may touch
/// (lock-free atomics are async-signal-safe). The runner polls it through RunOptions::stop.
std::atomic<bool> g_stop{false};
volatile std::sig_atomic_t g_signal = 0;

extern "C" void on_stop_signal(int signal) {
  g_signal = signal;
  g_stop.store(true);
}

int run_command(int argc, char** argv) {
  // Handlers first: a signal during loading or design also ends the run cleanly. One-shot
  // (SA_RESETHAND): if that clean stop is slow, the same signal again (a second Ctrl-C) kills
  // with the default action.
  struct sigaction action {};
  action.sa_handler = on_stop_signal;
  action.sa_flags = SA_RESETHAND;
  sigemptyset(&action.sa_mask);
  ::sigaction(SIGINT, &action, nullptr);
  ::sigaction(SIGTERM, &action, nullptr);
  const Args a = parse_args(argc, argv, {"-o", "--set", "--jobs", "--shard", "--run"},
                            {"--dump", "--quiet", "--no-report", "--resume"});
  if (a.positional.size() != 1)
    throw input_error("command line", "run", std::to_string(a.positional.size()) + " files",
                      "expected exactly one experiment file");
  RunOptions options;
  options.jobs = static_cast<int>(whole_number(a, "--jobs", 0, 1, 1024));
  options.only_run = whole_number(a, "--run", -1, 0, 1L << 40);
  options.progress = !a.has("--quiet");
  options.write_report = !a.has("--no-report");
  options.resume = a.has("--resume");
  if (a.has("--shard")) {
    const std::string text = a.get("--shard");
    const auto slash = text.find('/');
    const auto digits = [](const std::string& s) {
      return !s.empty() && s.size() < 7 && s.find_first_not_of("0123456789") == std::string::npos;
    };
    if (slash == std::string::npos || !digits(text.substr(0, slash)) || !digits(text.substr(slash + 1)))
      throw input_error("command line", "--shard", text, "expected I/N, e.g. 2/8");
    options.shard_index = std::stoi(text.substr(0, slash));
    options.shard_count = std::stoi(text.substr(slash + 1));
    if (options.shard_count < 1 || options.shard_index < 1 || options.shard_index > options.shard_count)
      throw input_error("command line", "--shard", text, "expected I/N with 1 <= I <= N");
    if (options.only_run >= 0)
      throw input_error("command line", "--shard", text, "--run and --shard exclude each other");
  }
  const Experiment e = load_experiment(a.positional[0], a.all("--set"));
  if (a.has("--dump")) {
    std::cout << dump_experiment(e);
    return 0;
  }
  const std::string out = a.get("-o", "results/" + e.name);
  options.stop = &g_stop;
  // Runs that fell or diverged are results of the study (recorded in the report), not a
  // failure of the command. An interruption keeps the finished runs: exit 128 + signal.
  try {
    run_experiment(e, out, std::cerr, options);
  } catch (const Interrupted& stop) {
    std::cerr << "twip: " << stop.what() << "\n";
    return 128 + (g_signal ? static_cast<int>(g_signal) : SIGINT);
  }
  return 0;
}

int merge_command(int argc, char** argv) {
  const Args a = parse_args(argc, argv, {"-o"}, {});
  if (!a.has("-o")) throw input_error("command line", "-o", "", "required: the merged folder");
  if (a.positional.empty()) throw input_error("command line", "DIR", "", "give the shard folders");
  merge_shards(a.positional, a.get("-o"), std::cerr);
  return 0;
}

}  // namespace
}  // namespace twip

int main(int argc, char** argv) {
  using namespace twip;
  if (argc < 2 || !std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h")) {
    std::cout << kUsage;
    return argc < 2 ? 2 : 0;
  }
  const std::string command = argv[1];
  try {
    if (command == "linearize") return linearize_command(argc, argv);
    if (command == "simulate") return simulate_command(argc, argv);
    if (command == "run") return run_command(argc, argv);
    if (command == "merge") return merge_command(argc, argv);
    if (command == "animate") return animate_command(argc, argv);
    throw input_error("command line", "command", command, "unknown command (twip --help)");
  } catch (const InputError& e) {
    std::cerr << "twip: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "twip: internal error: " << e.what() << "\n";
    return 1;
  }
}
