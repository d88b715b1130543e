// Benchmarks of the `full` plant: 10 s closed-loop runs from a 0.1 rad tilt with a stabilizing
// LQR gain, sampled at 1 kHz (zero-order hold) or continuous, at default and tight tolerances;
// plus the cost of single evaluations.
//
// Counters: rtf = simulated seconds per CPU second (real-time factor), steps / realizations /
// failed = integrator statistics of one run, max_slip_mps = largest contact-point speed seen
// at the observation times, final_pitch_rad = where the run ended (sanity).
// Reference point (from the brief): MuJoCo, 1 ms steps, ~44 ms CPU per 10 s run, slip 3.5e-5.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <string>

#include "twip/models/full_model.hpp"

namespace {

using namespace twip;

constexpr double kRunLength_s = 10.0;

/// LQR gain for the paper robot (Q = diag(10,1,10,1,10,1), R = 0.1 I on the linearization);
/// tests/test_full_model.cpp (FullModelControl.GainStabilizesTheLinearization) verifies that
/// it stabilizes the full model's linearization.
GainMatrix lqr_gain() {
  GainMatrix K;
  K << -7.0710678, -16.12867, -181.25931, -14.983728, 7.0710678, 2.6294849,  //
      -7.0710678, -16.12867, -181.25931, -14.983728, -7.0710678, -2.6294849;
  return K;
}

ModelOptions options_for(const std::string& integrator, bool tight) {
  ModelOptions options;
  options.integrator = integrator;
  if (tight) {
    options.accuracy = 1e-12;
    options.constraint_tolerance = 1e-12;
  }
  return options;
}

State initial_tilt() {
  State y = State::Zero();
  y[kPitch] = 0.1;
  return y;
}

struct RunResult {
  IntegratorStats stats;
  double max_slip_mps = 0.0;
  double final_pitch_rad = 0.0;
};

/// Sampled: observe, set_voltages(-K y), advance 1 ms, 10^4 times.
RunResult sampled_run(FullModel& model, const GainMatrix& K) {
  RunResult result;
  model.reset(initial_tilt());
  const int samples = static_cast<int>(kRunLength_s * 1000);
  for (int k = 0; k < samples; ++k) {
    const Observation ob = model.observe();
    result.max_slip_mps = std::max(result.max_slip_mps, ob.slip_speed_mps);
    model.set_voltages(-K * ob.y);
    model.advance_to(1e-3 * (k + 1));
  }
  result.stats = model.stats();
  result.final_pitch_rad = model.observe().y[kPitch];
  return result;
}

/// Continuous: u = -K y evaluated at every force evaluation, observed every `period_s`.
RunResult continuous_run(FullModel& model, const GainMatrix& K, double period_s) {
  RunResult result;
  model.reset(initial_tilt());
  FeedbackLaw law;
  law.voltages = [K](double, const State& y, const Eigen::VectorXd&) -> Input { return -K * y; };
  model.set_feedback(law);
  const int outputs = static_cast<int>(kRunLength_s / period_s + 0.5);
  for (int k = 1; k <= outputs; ++k) {
    model.advance_to(period_s * k);
    result.max_slip_mps = std::max(result.max_slip_mps, model.observe().slip_speed_mps);
  }
  result.stats = model.stats();
  result.final_pitch_rad = model.observe().y[kPitch];
  return result;
}

void report(benchmark::State& state, const RunResult& result) {
  state.counters["rtf"] =
      benchmark::Counter(kRunLength_s, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["steps"] = static_cast<double>(result.stats.steps);
  state.counters["failed"] = static_cast<double>(result.stats.failed_steps);
  state.counters["realizations"] = static_cast<double>(result.stats.rhs_evaluations);
  state.counters["max_slip_mps"] = result.max_slip_mps;
  state.counters["final_pitch_rad"] = result.final_pitch_rad;
}

void BM_ClosedLoopSampled1kHz(benchmark::State& state, const std::string& integrator,
                              bool tight) {
  FullModel model(RobotParams{}, options_for(integrator, tight));
  const GainMatrix K = lqr_gain();
  RunResult result;
  for (auto _ : state) result = sampled_run(model, K);
  report(state, result);
}

void BM_ClosedLoopContinuous(benchmark::State& state, const std::string& integrator, bool tight,
                             double period_s) {
  FullModel model(RobotParams{}, options_for(integrator, tight));
  const GainMatrix K = lqr_gain();
  RunResult result;
  for (auto _ : state) result = continuous_run(model, K, period_s);
  report(state, result);
}

/// Steady turn at v = 0.5 m/s, 2 rad/s (a 0.25 m circle), continuous LQR tracking it:
/// u = u_trim - K (y - y_ref(t)) with y_ref = [v t, v, 0, 0, w t, w] and u_trim the back-EMF
/// voltages that hold the upright turn exactly (FullModelEquilibrium test). Observed every
/// 10 ms, interpolated (dense output), so the steps are the integrator's own choice: with the
/// old Planar axle (x', y' rotate at w) the same turn took ~3x the steps of the axle
/// mobilizer's (w, v) (docs/performance.md).
RunResult turning_run(FullModel& model, const GainMatrix& K) {
  const RobotParams& p = model.params();
  const double v = 0.5, rate = 2.0, half = 0.5 * p.wheel_track;
  const double scale = p.motor_back_emf_constant / p.wheel_radius;
  const Input trim(scale * (v + half * rate), scale * (v - half * rate));
  RunResult result;
  State y0 = State::Zero();
  y0[kV] = v;
  y0[kHeadingRate] = rate;
  model.reset(y0);
  FeedbackLaw law;
  law.voltages = [K, trim, y0](double t, const State& y, const Eigen::VectorXd&) -> Input {
    State ref = y0;
    ref[kS] = y0[kV] * t;
    ref[kHeading] = y0[kHeadingRate] * t;
    return trim - K * (y - ref);
  };
  model.set_feedback(law);
  for (int k = 1; k <= 1000; ++k) {
    model.advance_to_output(0.01 * k, kRunLength_s);  // dense output: outputs cut no steps
    result.max_slip_mps = std::max(result.max_slip_mps, model.observe().slip_speed_mps);
  }
  result.stats = model.stats();
  result.final_pitch_rad = model.observe().y[kPitch];
  return result;
}

void BM_ClosedLoopTurning(benchmark::State& state) {
  FullModel model(RobotParams{}, ModelOptions{});
  const GainMatrix K = lqr_gain();
  RunResult result;
  for (auto _ : state) result = turning_run(model, K);
  report(state, result);
}

// One realize(Acceleration) at a new state: scratch copy of the Simbody State, q and u set,
// velocity projection, full realization, canonical readout.
void BM_DerivativeAtNewState(benchmark::State& state) {
  FullModel model(RobotParams{}, ModelOptions{});
  State y;
  y << 0.0, 0.3, 0.05, 0.1, 0.2, 0.5;
  double pitch = 0.05;
  for (auto _ : state) {
    y[kPitch] = (pitch += 1e-9);  // a different state every time: nothing cached
    benchmark::DoNotOptimize(model.derivative_at(y, Input(1.0, -1.0)));
  }
}

// Forces and accelerations only (positions and velocities stay realized): what a change of
// held voltages costs before the next step.
void BM_AccelerationAfterVoltageChange(benchmark::State& state) {
  FullModel model(RobotParams{}, ModelOptions{});
  model.reset(initial_tilt());
  double volts = 0.0;
  for (auto _ : state) {
    model.set_voltages(Input(volts, -volts));
    volts += 1e-6;
    benchmark::DoNotOptimize(model.state_derivative());
  }
}

void BM_Linearize(benchmark::State& state) {
  FullModel model(RobotParams{}, ModelOptions{});
  for (auto _ : state) benchmark::DoNotOptimize(model.linearize());
}

void BM_BuildFullModel(benchmark::State& state) {
  for (auto _ : state) {
    FullModel model(RobotParams{}, ModelOptions{});
    benchmark::DoNotOptimize(&model);
  }
}

}  // namespace

BENCHMARK_CAPTURE(BM_ClosedLoopSampled1kHz, rk_merson_default, std::string("rk-merson"), false)
    ->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK_CAPTURE(BM_ClosedLoopSampled1kHz, rk3_default, std::string("rk3"), false)
    ->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK_CAPTURE(BM_ClosedLoopSampled1kHz, rk_merson_tight, std::string("rk-merson"), true)
    ->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK_CAPTURE(BM_ClosedLoopContinuous, rk_merson_default_observe_1ms,
                  std::string("rk-merson"), false, 1e-3)
    ->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK_CAPTURE(BM_ClosedLoopContinuous, rk_merson_default_observe_10ms,
                  std::string("rk-merson"), false, 1e-2)
    ->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK_CAPTURE(BM_ClosedLoopContinuous, rk_merson_tight_observe_10ms, std::string("rk-merson"),
                  true, 1e-2)
    ->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_ClosedLoopTurning)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_DerivativeAtNewState)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_AccelerationAfterVoltageChange)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Linearize)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_BuildFullModel)->Unit(benchmark::kMillisecond);

// twip_bench is one executable built from every bench/*.cpp, linked with benchmark::benchmark
// (no benchmark_main). This main is weak so that a strong main in another bench file, or a
// shared bench/main.cpp, takes precedence without a duplicate-symbol error.
__attribute__((weak)) int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
