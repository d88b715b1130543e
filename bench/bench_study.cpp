// Benchmarks of whole studies through the CLI (a subprocess each, so peak memory is the
// study's own): a 1000-run mass-variation sweep of the reduced model and a 100-run sweep of
// the full model, each with --jobs 1 and --jobs 2; the reduced sweep also at 250 and 4000
// runs to show memory flat in the number of runs; and a single full run for the cost model
// "full sweep ~ single-run cost x runs / cores".
//
// Counters: wall_s = wall time of the study (tables only, --no-report), cpu_s = its user +
// system CPU (comparable on a loaded machine, where wall_s is not), runs, runs_per_s,
// peak_rss_MB = the child's maximum resident set size.
// Targets (issue 4): 1000-run reduced sweep < 5 s on this 2-core machine; the full sweep near
// single-run cost x runs / cores; memory flat in the number of runs.
#include <benchmark/benchmark.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "twip/models/models.hpp"

namespace {

namespace fs = std::filesystem;

/// n evenly spaced values on [lo, hi] as a YAML list ([lo] for n = 1).
std::string values(double lo, double hi, long n) {
  std::string list = "[";
  for (long k = 0; k < n; ++k)
    list += (k ? ", " : "") + std::to_string(n > 1 ? lo + (hi - lo) * k / (n - 1) : lo);
  return list + "]";
}

/// A mass-variation study: payload mass x COM height grid, LQR from 15 deg, 5 s.
std::string study(const std::string& model, long mass_points, long height_points) {
  return "name: bench\nrobot: " + std::string(TWIP_SOURCE_DIR) +
         "/models/paper.yaml\npayload: {height: 0.15}\nmodels: [" + model +
         "]\ncontrollers: [{name: lqr, type: lqr}]\n"
         "scenario: {x0: {pitch: 0.2618}, duration: 5, sample_dt: 0.01}\nsweeps:\n"
         "  - {param: payload.mass, values: " + values(0, 2, mass_points) + "}\n"
         "  - {param: robot.com_height, values: " + values(0.035, 0.105, height_points) + "}\n";
}

struct Child {
  double wall_s = 0;
  double cpu_s = 0;  ///< user + system CPU of the child: a load-independent cost figure
  double peak_rss_MB = 0;
  int status = -1;
};

Child run_cli(const std::vector<std::string>& args) {
  std::vector<std::string> argv_text{TWIP_CLI};
  argv_text.insert(argv_text.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : argv_text) argv.push_back(a.data());
  argv.push_back(nullptr);
  const auto start = std::chrono::steady_clock::now();
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::freopen("/dev/null", "w", stderr);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  int status = 0;
  rusage usage{};
  ::wait4(pid, &status, 0, &usage);
  Child c;
  c.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  c.peak_rss_MB = usage.ru_maxrss / 1024.0;  // Linux: kilobytes
  const auto seconds = [](const timeval& tv) { return tv.tv_sec + 1e-6 * tv.tv_usec; };
  c.cpu_s = seconds(usage.ru_utime) + seconds(usage.ru_stime);
  c.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return c;
}

void BM_Study(benchmark::State& state, const std::string& model, long mass_points,
              long height_points) {
  const int jobs = static_cast<int>(state.range(0));
  const fs::path dir = fs::temp_directory_path() / ("twip_bench_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "study.yaml") << study(model, mass_points, height_points);
  Child c;
  for (auto _ : state) {
    c = run_cli({"run", (dir / "study.yaml").string(), "-o", (dir / "out").string(), "--jobs",
                 std::to_string(jobs), "--no-report", "--quiet"});
    state.SetIterationTime(c.wall_s);
  }
  if (c.status != 0) state.SkipWithError("twip run failed");
  state.SetLabel(model);
  const double runs = static_cast<double>(mass_points * height_points);
  state.counters["wall_s"] = c.wall_s;
  state.counters["cpu_s"] = c.cpu_s;
  state.counters["runs"] = runs;
  state.counters["runs_per_s"] = runs / c.wall_s;
  state.counters["peak_rss_MB"] = c.peak_rss_MB;
  fs::remove_all(dir);
}

}  // namespace

BENCHMARK_CAPTURE(BM_Study, reduced_1000_runs, std::string("reduced"), 40, 25)
    ->Arg(1)->Arg(2)->UseManualTime()->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Study, reduced_250_runs, std::string("reduced"), 10, 25)
    ->Arg(2)->UseManualTime()->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Study, reduced_4000_runs, std::string("reduced"), 160, 25)
    ->Arg(2)->UseManualTime()->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Study, full_100_runs, std::string("full"), 10, 10)
    ->Arg(1)->Arg(2)->UseManualTime()->Iterations(1)->Unit(benchmark::kMillisecond);
// Issue 12: sweep throughput of the full model and of the fastest exact model ("exact" when
// registered, else "reduced": the model name is printed in the benchmark's label).
std::string fast_model() {
  const std::vector<std::string>& names = twip::model_names();
  return std::find(names.begin(), names.end(), "exact") != names.end() ? "exact" : "reduced";
}
BENCHMARK_CAPTURE(BM_Study, full_1000_runs, std::string("full"), 40, 25)
    ->Arg(1)->Arg(2)->UseManualTime()->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Study, fast_model_10000_runs, fast_model(), 100, 100)
    ->Arg(1)->Arg(2)->UseManualTime()->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Study, full_1_run, std::string("full"), 1, 1)
    ->Arg(1)->UseManualTime()->Iterations(1)->Unit(benchmark::kMillisecond);

// Issue 25: experiments/robustness.yaml as a user runs it (report and figures included), with
// --jobs 2; target <= 10 min on 2 cores.
static void BM_RobustnessStudy(benchmark::State& state) {
  const fs::path out = fs::temp_directory_path() / ("twip_bench_robustness_" + std::to_string(::getpid()));
  Child c;
  for (auto _ : state) {
    c = run_cli({"run", std::string(TWIP_SOURCE_DIR) + "/experiments/robustness.yaml", "-o",
                 out.string(), "--jobs", "2", "--quiet"});
    state.SetIterationTime(c.wall_s);
  }
  if (c.status != 0) state.SkipWithError("twip run experiments/robustness.yaml failed");
  state.counters["wall_s"] = c.wall_s;
  state.counters["cpu_s"] = c.cpu_s;
  state.counters["peak_rss_MB"] = c.peak_rss_MB;
  fs::remove_all(out);
}
BENCHMARK(BM_RobustnessStudy)->UseManualTime()->Iterations(1)->Unit(benchmark::kSecond);
