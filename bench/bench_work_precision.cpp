// Work against precision (issue 28 part 2): CPU per 10 s run against the largest pitch error
// from the exact solution, for `exact` and `full` over their accuracy settings and
// integrators and for raw MuJoCo (bench/raw) over its timesteps and integrators; continuous
// control and 1 kHz ZOH. The figure a user needs to choose a model.
//
//   build/twip_bench --benchmark_filter=WorkPrecision
// prints the table; with TWIP_UPDATE_DOCS=1 it also rewrites the table between the markers in
// docs/performance.md, and bench/work_precision_figure.py draws docs/work_precision.png from
// the CSV it writes (build/work_precision.csv).
//
// The run: the default LQR (designed on `reduced`) from a 0.1 rad tilt, 10 ms output. The
// exact solution is `exact` at accuracy 1e-12 in the same control mode (equal to `full` at
// 1e-12 to 5e-12 rad: tests/test_full_model.cpp); errors are the largest |pitch - pitch_ref|
// over the output samples. CPU: process CPU time of the run (simulate() or the raw loop,
// set-up excluded), the median of 3 for runs under 0.1 s.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "support/process_cpu.hpp"
#include "raw/raw_mujoco.hpp"
#include "support/doc_section.hpp"
#include "twip/experiment/controller_spec.hpp"
#include "twip/models/full_model.hpp"
#include "twip/models/models.hpp"
#include "twip/sim/simulate.hpp"

namespace twip {
namespace {

using bench::process_cpu_s;

constexpr double kRunLength_s = 10.0, kOutput_s = 0.01;

struct Point {
  std::string model, setting, mode;
  double cpu_s = 0.0, max_pitch_error_rad = 0.0;
  long evaluations = 0;
};

std::unique_ptr<Controller> lqr(double control_dt_s) {
  ControllerSpec spec;
  spec.type = "lqr";
  spec.options.sample_period_s = control_dt_s;
  return build_controller(spec, make_plant("reduced", RobotParams{})->linearize(), "bench");
}

Scenario scenario() {
  Scenario s;
  s.initial_state[kPitch] = 0.1;
  s.duration_s = kRunLength_s;
  s.output_period_s = kOutput_s;
  return s;
}

std::vector<double> pitch_of(const Trajectory& t) {
  std::vector<double> out;
  for (const Observation& o : t.samples) out.push_back(o.y[kPitch]);
  return out;
}

double max_error(const std::vector<double>& a, const std::vector<double>& reference) {
  if (a.size() != reference.size()) return INFINITY;  // a run that stopped early
  double worst = 0.0;
  for (size_t i = 0; i < a.size(); ++i) worst = std::max(worst, std::abs(a[i] - reference[i]));
  return worst;
}

/// Runs `once` (returns the pitch samples and the evaluations) 1 or 3 times: the median CPU.
template <class Run>
Point measure(Point p, const std::vector<double>& reference, Run once) {
  std::vector<double> cpu;
  std::vector<double> pitch;
  for (int k = 0; k < 3; ++k) {
    const double start = process_cpu_s();
    pitch = once(p.evaluations);
    cpu.push_back(process_cpu_s() - start);
    if (cpu.front() > 0.1) break;
  }
  std::sort(cpu.begin(), cpu.end());
  p.cpu_s = cpu[cpu.size() / 2];
  p.max_pitch_error_rad = max_error(pitch, reference);
  return p;
}

Point plant_point(const std::string& model, const ModelOptions& options, const std::string& setting,
                  double control_dt_s, const std::vector<double>& reference) {
  const auto plant = make_plant(model, RobotParams{}, options);
  const auto controller = lqr(control_dt_s);
  const Scenario s = scenario();
  Point p{model, setting, control_dt_s > 0 ? "1 kHz ZOH" : "continuous"};
  return measure(p, reference, [&](long& evaluations) {
    const Trajectory t = simulate(*plant, *controller, s);
    evaluations = t.stats.rhs_evaluations;
    return pitch_of(t);
  });
}

Point raw_point(const std::string& integrator, double timestep_s, double control_dt_s,
                const std::vector<double>& reference) {
  bench::RawMujocoSpec spec;
  spec.mujoco.integrator = integrator;
  spec.mujoco.timestep_s = timestep_s;
  spec.K = lqr(0.0)->linear_part(0.0)->compensator.D;
  spec.initial_state = scenario().initial_state;
  spec.control_dt_s = control_dt_s;
  char setting[64];
  std::snprintf(setting, sizeof setting, "%s, h = %g ms", integrator.c_str(), 1e3 * timestep_s);
  Point p{"mujoco_raw", setting, control_dt_s > 0 ? "1 kHz ZOH" : "continuous"};
  return measure(p, reference, [&](long& evaluations) {
    const bench::RawMujocoRun run = bench::run_raw_mujoco(spec);
    evaluations = run.steps * (integrator == "rk4" ? 4 : 1);
    std::vector<double> pitch;
    for (const State& y : run.y) pitch.push_back(y[kPitch]);
    return pitch;
  });
}

std::vector<Point> mode_points(double control_dt_s) {
  ModelOptions tight;
  tight.accuracy = 1e-12;
  const auto reference_plant = make_plant("exact", RobotParams{}, tight);
  const std::vector<double> reference = pitch_of(simulate(*reference_plant, *lqr(control_dt_s), scenario()));
  std::vector<Point> points;
  for (const double accuracy : {1e-4, 1e-6, 1e-8, 1e-10}) {
    ModelOptions o;
    o.accuracy = accuracy;
    char setting[64];
    std::snprintf(setting, sizeof setting, "dopri5, accuracy %g", accuracy);
    points.push_back(plant_point("exact", o, setting, control_dt_s, reference));
    for (const std::string integrator : {"rk-merson", "rk3", "rk-feldberg"}) {
      o.integrator = integrator;
      std::snprintf(setting, sizeof setting, "%s, accuracy %g", integrator.c_str(), accuracy);
      points.push_back(plant_point("full", o, setting, control_dt_s, reference));
      o.integrator.clear();
    }
  }
  for (const std::string integrator : {"euler", "rk4"})
    for (const double h : {2e-3, 1e-3, 5e-4, 2.5e-4, 1e-4}) {
      if (control_dt_s > 0 && std::abs(std::remainder(control_dt_s, h)) > 1e-12) continue;
      points.push_back(raw_point(integrator, h, control_dt_s, reference));
    }
  return points;
}

std::string markdown_table(const std::vector<Point>& points) {
  std::ostringstream out;
  out << "| model | setting | control | CPU per 10 s run | evaluations | max pitch error (rad) |\n"
         "|---|---|---|---|---|---|\n";
  char row[256];
  for (const Point& p : points) {
    std::snprintf(row, sizeof row, "| %s | %s | %s | %.3g ms | %ld | %.2g |\n", p.model.c_str(),
                  p.setting.c_str(), p.mode.c_str(), 1e3 * p.cpu_s, p.evaluations,
                  p.max_pitch_error_rad);
    out << row;
  }
  return out.str();
}

void write_csv(const std::vector<Point>& points, const std::string& path) {
  std::ofstream out(path);
  out << "model,setting,mode,cpu_s,evaluations,max_pitch_error_rad\n";
  for (const Point& p : points)
    out << p.model << ",\"" << p.setting << "\"," << p.mode << "," << p.cpu_s << ","
        << p.evaluations << "," << p.max_pitch_error_rad << "\n";
}

void BM_WorkPrecision(benchmark::State& state) {
  std::vector<Point> points;
  for (auto _ : state)
    for (const double control_dt_s : {0.0, 1e-3}) {
      const std::vector<Point> mode = mode_points(control_dt_s);
      points.insert(points.end(), mode.begin(), mode.end());
    }
  const std::string table = markdown_table(points);
  std::printf("\n%s", table.c_str());
  const std::string csv = std::string(TWIP_BINARY_DIR) + "/work_precision.csv";
  write_csv(points, csv);
  if (bench::updating_docs()) {
    bench::replace_doc_section("work-precision table", "bench_work_precision.cpp", table);
    const std::string script = std::string("/usr/bin/python3 ") + TWIP_SOURCE_DIR +
                               "/bench/work_precision_figure.py " + csv + " " + TWIP_SOURCE_DIR +
                               "/docs/work_precision.png";
    if (std::system(script.c_str()) != 0) std::fprintf(stderr, "the figure script failed\n");
  }
}
BENCHMARK(BM_WorkPrecision)->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace
}  // namespace twip
