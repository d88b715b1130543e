// twip.run_experiment: an experiment file run as `twip run` runs it (output folder and all).
#include <sstream>

#include <pybind11/stl.h>

#include "bindings.hpp"
#include "interruptible.hpp"
#include "twip/errors.hpp"
#include "twip/input_file.hpp"
#include "twip/experiment/experiment.hpp"
#include "twip/experiment/run_checks.hpp"
#include "twip/io/atomic_file.hpp"

namespace twip::python {
namespace {

int run(const std::string& path, const std::string& out, const py::object& jobs,
        const std::vector<std::string>& overrides, std::optional<std::pair<int, int>> shard,
        bool resume, bool report, bool progress) {
  const std::string source = "twip.run_experiment";
  // The checks `twip run` makes, shared: the output folder (never "" = the root), the jobs.
  check_output_folder(out, source, "out");
  RunOptions options;
  options.jobs = static_cast<int>(whole_from(jobs, source, "jobs", 0, kMaxJobs));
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
  // Ctrl-C (and a SIGTERM handler that raises) stops the runs as in the CLI: the finished
  // ones are kept, interrupted.json says what is missing, resume=True finishes the study.
  const int failed = run_interruptibly([&](const std::atomic<bool>* stop) {
    RunOptions with_stop = options;
    with_stop.stop = stop;
    return run_experiment(experiment, out, log, with_stop);
  });
  // The log (warnings, progress) goes to Python's stderr, where a notebook shows it.
  if (!log.str().empty())
    py::print(log.str(), py::arg("file") = py::module_::import("sys").attr("stderr"),
              py::arg("end") = "");
  return failed;
}

}  // namespace

void bind_experiments(py::module_& m) {
  // The one input opener (twip/input_file.hpp) for the pure-Python readers (load_results,
  // read_csv): regular files only, bounded, a FIFO refused at once; InputError (ValueError).
  m.def("_read_input_file", [](const std::string& path) {
          std::string text = read_input_file(path, kOutputFile);
          return py::bytes(text);
        }, py::arg("path"), "The bytes of a twip output file, read by twip's one input opener.");
  m.def("run_experiment", &run, py::arg("path"), py::arg("out"), py::kw_only(),
        py::arg("jobs") = py::int_(0), py::arg("overrides") = std::vector<std::string>{},
        py::arg("shard") = py::none(), py::arg("resume") = false, py::arg("report") = true,
        py::arg("progress") = false,
        "Runs an experiment file into the folder `out` as `twip run FILE -o OUT` does (jobs: "
        "worker threads, 0 = the CPUs this process may run on: affinity, cgroup quota; "
        "overrides: robot 'key=value' as --set; shard (I, N)). "
        "Returns the number of runs that did not finish ok; read the folder with load_results.");
}

}  // namespace twip::python
