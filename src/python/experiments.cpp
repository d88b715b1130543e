// twip.run_experiment: an experiment file run as `twip run` runs it (output folder and all).
#include <sstream>

#include <pybind11/stl.h>

#include "bindings.hpp"
#include "twip/errors.hpp"
#include "twip/experiment/experiment.hpp"

namespace twip::python {
namespace {

int run(const std::string& path, const std::string& out, int jobs,
        const std::vector<std::string>& overrides, std::optional<std::pair<int, int>> shard,
        bool resume, bool report, bool progress) {
  RunOptions options;
  options.jobs = jobs;
  if (shard) {
    const auto [index, count] = *shard;
    if (count < 1 || index < 1 || index > count)
      throw input_error("twip.run_experiment", "shard",
                        std::to_string(index) + "/" + std::to_string(count),
                        "expected (I, N) with 1 <= I <= N");
    options.shard_index = index;
    options.shard_count = count;
  }
  const Experiment experiment = load_experiment(path, overrides);
  options.resume = resume;
  options.write_report = report;
  options.progress = progress;
  std::ostringstream log;
  int failed = 0;
  {
    py::gil_scoped_release release;
    failed = run_experiment(experiment, out, log, options);
  }
  // The log (warnings, progress) goes to Python's stderr, where a notebook shows it.
  if (!log.str().empty())
    py::print(log.str(), py::arg("file") = py::module_::import("sys").attr("stderr"),
              py::arg("end") = "");
  return failed;
}

}  // namespace

void bind_experiments(py::module_& m) {
  m.def("run_experiment", &run, py::arg("path"), py::arg("out"), py::kw_only(),
        py::arg("jobs") = 0, py::arg("overrides") = std::vector<std::string>{},
        py::arg("shard") = py::none(), py::arg("resume") = false, py::arg("report") = true,
        py::arg("progress") = false,
        "Runs an experiment file into the folder `out` as `twip run FILE -o OUT` does (jobs: "
        "worker threads, 0 = the CPUs this process may run on: affinity, cgroup quota; "
        "overrides: robot 'key=value' as --set; shard (I, N)). "
        "Returns the number of runs that did not finish ok; read the folder with load_results.");
}

}  // namespace twip::python
