// Benchmarks of the ODE models: right-hand side per call, and a 10 s closed-loop run.
// Run: build/twip_bench --benchmark_filter=Reduced|Paper
#include <benchmark/benchmark.h>

#include "twip/experiment/controller_spec.hpp"
#include "twip/models/reduced_models.hpp"
#include "twip/sim/simulate.hpp"

namespace twip {
namespace {

template <class Dynamics>
void rhs_benchmark(benchmark::State& state) {
  const Dynamics dynamics{RobotParams{}};
  State y;
  y << 0.1, 0.2, 0.3, -0.4, 0.5, 0.6;
  Input u(1.0, -2.0);
  for (auto _ : state) {
    benchmark::DoNotOptimize(y);
    benchmark::DoNotOptimize(dynamics.derivative(y, u));
  }
}
void BM_ReducedRhs(benchmark::State& s) { rhs_benchmark<ReducedDynamics>(s); }
void BM_PaperRhs(benchmark::State& s) { rhs_benchmark<PaperDynamics>(s); }
BENCHMARK(BM_ReducedRhs);
BENCHMARK(BM_PaperRhs);

/// 10 s LQR run from 0.1 rad; arg 0 = continuous control, else sampled at arg microseconds.
void BM_ReducedClosedLoop10s(benchmark::State& state) {
  auto plant = make_reduced_model(RobotParams{}, ModelOptions{});
  const LinearModel lin = plant->linearize();
  ControllerSpec spec;  // the project's default LQR (Bryson weights)
  spec.type = "lqr";
  spec.options.sample_period_s = state.range(0) * 1e-6;
  const auto lqr_controller = build_controller(spec, lin, "bench");
  Scenario scenario;
  scenario.initial_state[kPitch] = 0.1;
  scenario.duration_s = 10.0;
  scenario.output_period_s = 0.01;
  long steps = 0;
  for (auto _ : state) {
    const Trajectory t = simulate(*plant, *lqr_controller, scenario);
    steps = t.stats.steps;
    if (t.status != RunStatus::ok) state.SkipWithError("run did not finish ok");
  }
  state.counters["steps"] = static_cast<double>(steps);
  state.counters["real_time_factor"] = benchmark::Counter(
      10.0 * state.iterations(), benchmark::Counter::kIsRate);  // simulated s per CPU s
}
BENCHMARK(BM_ReducedClosedLoop10s)->Arg(0)->Arg(1000)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace twip

BENCHMARK_MAIN();
