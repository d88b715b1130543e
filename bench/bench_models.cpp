// Every registered model side by side, in one process and interleaved (issue 12 part 4): the
// 10 s closed loop (LQR from a 0.1 rad tilt, 10 ms output) in each control mode (continuous;
// 1 kHz zero-order hold). Runs: build/twip_bench --benchmark_filter=SideBySide
//
// The models come from model_names(), so models registered later join by themselves. The
// reference of every ratio is `mujoco_raw`: MuJoCo at its fastest for the same robot and law
// (bench/raw/raw_mujoco.hpp: mj_step1, the law, mj_step2, no twip layer; issue 28), so the
// `mujoco` row is twip's plant against the engine under it. Every model runs the same gain
// (the project's default LQR designed on `reduced`'s linearization: a soft-contact plant need
// not have a linearization of its own).
// Rounds interleave all (model, mode) pairs, so a load change on the shared machine hits all
// of them alike; each figure is the median over the rounds of the process CPU time per run.
//
// Printed per (model, mode): CPU per run, integrator steps and right-hand-side evaluations
// (Simbody realizations for `full`), evaluations per simulated second, CPU per evaluation,
// the largest wheel contact-point speed (slip) at the output samples, and each figure's ratio
// to the same mode's run of `mujoco_raw`.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "support/process_cpu.hpp"
#include "raw/raw_mujoco.hpp"
#include "support/doc_section.hpp"
#include "twip/experiment/controller_spec.hpp"
#include "twip/models/models.hpp"
#include "twip/sim/simulate.hpp"

namespace twip {
namespace {

using bench::process_cpu_s;

constexpr double kRunLength_s = 10.0;
constexpr int kRounds = 5;

constexpr const char* kReference = "mujoco_raw";

Scenario closed_loop_scenario() {
  Scenario scenario;
  scenario.initial_state[kPitch] = 0.1;
  scenario.duration_s = kRunLength_s;
  scenario.output_period_s = 0.01;
  return scenario;
}

/// One (model, control mode) pair and what its runs measured.
struct Pair {
  std::string model;           ///< a registered model, or kReference
  double control_dt_s = 0.0;  ///< 0 = continuous
  std::unique_ptr<Plant> plant;
  std::unique_ptr<Controller> controller;
  std::vector<double> cpu_s;  ///< one per round
  IntegratorStats stats;
  double max_slip_mps = 0.0;
  std::string status;

  std::string mode() const { return control_dt_s > 0 ? "1 kHz ZOH" : "continuous"; }
  double median_cpu_s() const {
    std::vector<double> sorted = cpu_s;
    std::sort(sorted.begin(), sorted.end());
    return sorted[sorted.size() / 2];
  }
};

std::vector<Pair> make_pairs() {
  const RobotParams params;
  const LinearModel design = make_plant("reduced", params)->linearize();
  std::vector<std::string> names = model_names();
  names.push_back(kReference);
  std::vector<Pair> pairs;
  for (const std::string& name : names)
    for (const double control_dt_s : {0.0, 1e-3}) {
      Pair pair;
      pair.model = name;
      pair.control_dt_s = control_dt_s;
      if (name != kReference) pair.plant = make_plant(name, params);
      ControllerSpec spec;
      spec.type = "lqr";  // the default Bryson weights
      spec.options.sample_period_s = control_dt_s;
      pair.controller = build_controller(spec, design, "bench");
      pairs.push_back(std::move(pair));
    }
  return pairs;
}

/// The reference: the same law (K of the pair's controller) in the raw loop, 1 ms steps.
void run_raw(Pair& pair, const Scenario& scenario) {
  bench::RawMujocoSpec spec;
  spec.K = pair.controller->linear_part(0.0)->compensator.D;
  spec.initial_state = scenario.initial_state;
  spec.duration_s = scenario.duration_s;
  spec.control_dt_s = pair.control_dt_s;
  spec.output_dt_s = scenario.output_period_s;
  const bench::RawMujocoRun run = bench::run_raw_mujoco(spec);
  pair.cpu_s.push_back(run.cpu_s);
  pair.stats.steps = pair.stats.rhs_evaluations = run.steps;
  pair.status = std::abs(run.y.back()[kPitch]) < 1e-3 ? "ok" : "did not settle";
}

void run_once(Pair& pair, const Scenario& scenario) {
  if (pair.model == kReference) return run_raw(pair, scenario);
  const double start = process_cpu_s();
  const Trajectory traj = simulate(*pair.plant, *pair.controller, scenario);
  pair.cpu_s.push_back(process_cpu_s() - start);
  pair.stats = traj.stats;
  pair.status = to_string(traj.status);
  pair.max_slip_mps = 0.0;
  for (const Observation& ob : traj.samples)
    pair.max_slip_mps = std::max(pair.max_slip_mps, ob.slip_speed_mps);
}

/// The reference pair of each mode ("continuous", "1 kHz ZOH").
std::map<std::string, const Pair*> reference_runs(const std::vector<Pair>& pairs) {
  std::map<std::string, const Pair*> by_mode;
  for (const Pair& pair : pairs)
    if (pair.model == kReference) by_mode[pair.mode()] = &pair;
  return by_mode;
}

double ratio(double value, double reference) { return reference > 0 ? value / reference : 0.0; }

void print_table(const std::vector<Pair>& pairs) {
  const std::map<std::string, const Pair*> reference_run = reference_runs(pairs);
  std::printf("\nSide by side, 10 s LQR from 0.1 rad, 10 ms output, median of %d interleaved "
              "rounds; ratios (x) to `%s` in the same mode\n",
              kRounds, kReference);
  std::printf("%-8s %-10s %10s %7s %8s %8s %9s %10s %9s %8s %8s %8s %s\n", "model", "mode",
              "CPU_ms", "steps", "evals", "evals/s", "us/eval", "slip_mps", "CPU_x", "evals_x",
              "eval_x", "slip_x", "status");
  for (const Pair& p : pairs) {
    const Pair& ref = *reference_run.at(p.mode());
    const double cpu = p.median_cpu_s(), ref_cpu = ref.median_cpu_s();
    const double evals = static_cast<double>(p.stats.rhs_evaluations);
    const double ref_evals = static_cast<double>(ref.stats.rhs_evaluations);
    const double per_eval = evals > 0 ? cpu / evals : 0.0;
    const double ref_per_eval = ref_evals > 0 ? ref_cpu / ref_evals : 0.0;
    std::printf("%-8s %-10s %10.2f %7ld %8ld %8.0f %9.3f %10.3g %9.3f %8.3f %8.3f %8.3g %s\n",
                p.model.c_str(), p.mode().c_str(), 1e3 * cpu, p.stats.steps,
                p.stats.rhs_evaluations, evals / kRunLength_s, 1e6 * per_eval, p.max_slip_mps,
                ratio(cpu, ref_cpu), ratio(evals, ref_evals), ratio(per_eval, ref_per_eval),
                ratio(p.max_slip_mps, ref.max_slip_mps), p.status.c_str());
  }
  std::fflush(stdout);
}

/// The table of docs/performance.md "Against raw MuJoCo" (TWIP_UPDATE_DOCS=1).
std::string markdown_table(const std::vector<Pair>& pairs) {
  const std::map<std::string, const Pair*> reference_run = reference_runs(pairs);
  std::string out =
      "| model | mode | CPU per run | steps | evaluations | µs per evaluation | CPU vs raw MuJoCo | status |\n"
      "|---|---|---|---|---|---|---|---|\n";
  char row[256];
  for (const Pair& p : pairs) {
    const double cpu = p.median_cpu_s(), evals = static_cast<double>(p.stats.rhs_evaluations);
    std::snprintf(row, sizeof row, "| %s | %s | %.3g ms | %ld | %ld | %.3g | %.3gx | %s |\n",
                  p.model.c_str(), p.mode().c_str(), 1e3 * cpu, p.stats.steps, p.stats.rhs_evaluations,
                  evals > 0 ? 1e6 * cpu / evals : 0.0, ratio(cpu, reference_run.at(p.mode())->median_cpu_s()),
                  p.status.c_str());
    out += row;
  }
  return out;
}

void BM_SideBySide(benchmark::State& state) {
  std::vector<Pair> pairs = make_pairs();
  const Scenario scenario = closed_loop_scenario();
  for (auto _ : state)
    for (int round = 0; round < kRounds; ++round)
      for (Pair& pair : pairs) run_once(pair, scenario);
  print_table(pairs);
  if (bench::updating_docs()) bench::replace_doc_section("side-by-side table", "bench_models.cpp", markdown_table(pairs));
  for (const Pair& p : pairs) {
    const std::string key = p.model + (p.control_dt_s > 0 ? "_zoh" : "_cont");
    state.counters[key + "_ms"] = 1e3 * p.median_cpu_s();
  }
}
BENCHMARK(BM_SideBySide)->Iterations(1)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace twip
