// Benchmark of `twip identify`'s library call (twip/identification/identify.hpp): a 30 s,
// 200 Hz closed-loop log of a perturbed robot on `exact` (LQR at 200 Hz, tilted start, turning
// voltage offset), five keys fitted on 2 threads, by one-step prediction and by the Kalman
// predictor. Target (issue 24): <= 10 s on 2 cores.
//
// Counters: iterations = Levenberg-Marquardt iterations of both weighting stages,
// intervals = predicted log intervals, worst_rel_error = largest |estimate / truth - 1|.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include "twip/experiment/run_pipeline.hpp"
#include "twip/identification/identify.hpp"
#include "twip/io/results.hpp"

namespace {

using namespace twip;

/// The logged robot: the five fitted keys 5-15 % off the paper's (the start of the fit).
RobotParams truth() {
  return apply_param_overrides(paper_robot_params(),
                               {"chassis_mass=1.25", "com_height=0.078", "chassis_pitch_inertia=0.0039",
                                "motor_torque_constant=0.0068", "motor_back_emf_constant=0.0065"},
                               "bench");
}

/// The 30 s log, written by twip simulate's trajectory writer and read back as a log.
IdentificationLog thirty_second_log() {
  RunSpecification run;
  run.model = "exact";
  run.robot = truth();
  run.controller.type = "lqr";
  run.controller.design_robot = run.robot;
  run.controller.options.sample_period_s = 0.005;
  Scenario& s = run.scenario.scenario;
  s.duration_s = 30.0;
  s.output_period_s = 0.005;
  s.initial_state[kPitch] = 0.1;
  s.initial_state[kV] = 0.3;
  s.initial_state[kHeadingRate] = 0.5;
  s.voltage_offset_V = Input(0.8, -0.4);
  s.voltage_offset_from_s = 9.0;
  const PipelineRun done = run_pipeline(run);
  const std::string path = (std::filesystem::temp_directory_path() / "twip_bench_identify.csv").string();
  write_trajectory_csv(done.run.trajectory, path);
  IdentificationLog log = read_identification_log(path);
  std::filesystem::remove(path);
  return log;
}

/// The fit of the five keys with `predictor` ("one-step" or "kalman": the filter through the
/// same log's six state channels, its initial state estimated too).
void identify_five_keys(benchmark::State& state, const std::string& predictor) {
  const IdentificationLog log = thirty_second_log();
  IdentificationProblem problem;
  problem.predictor = predictor;
  problem.model = "exact";
  problem.nominal = paper_robot_params();
  problem.fit_keys = {"chassis_mass", "com_height", "chassis_pitch_inertia", "motor_torque_constant",
                      "motor_back_emf_constant"};
  problem.threads = 2;
  IdentificationResult result;
  for (auto _ : state) result = identify(problem, {log});
  double worst = 0.0;
  const RobotParams t = truth();
  for (size_t i = 0; i < result.keys.size(); ++i)
    worst = std::max(worst, std::abs(result.estimate[static_cast<Eigen::Index>(i)] /
                                         (t.*find_robot_param(result.keys[i])->member) - 1.0));
  state.counters["iterations"] = result.iterations;
  state.counters["intervals"] = static_cast<double>(log.t_s.size() - 1);
  state.counters["worst_rel_error"] = worst;
}
void BM_IdentifyFiveKeys30s200Hz(benchmark::State& state) { identify_five_keys(state, "one-step"); }
void BM_IdentifyKalmanFiveKeys30s200Hz(benchmark::State& state) { identify_five_keys(state, "kalman"); }
BENCHMARK(BM_IdentifyKalmanFiveKeys30s200Hz)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();
BENCHMARK(BM_IdentifyFiveKeys30s200Hz)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

}  // namespace
