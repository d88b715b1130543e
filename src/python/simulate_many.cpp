// twip.simulate_many: N runs of one simulate() specification with their own initial states
// and robots, on C++ threads with the GIL released (run_batch.hpp), as stacked NumPy arrays
// named by the one trajectory-column declaration (trajectory_columns()).
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "controllers.hpp"
#include "interruptible.hpp"
#include "simulate.hpp"
#include "twip/errors.hpp"
#include "twip/experiment/run_batch.hpp"
#include "twip/format.hpp"
#include "twip/io/results.hpp"
#include "twip/sim/metrics.hpp"

namespace twip::python {
namespace {

constexpr double kMissing = std::numeric_limits<double>::quiet_NaN();

std::string join(const std::vector<std::string>& names, const char* separator) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : separator) + n;
  return out;
}

/// What is kept of run i: its selected columns, status, reason and metrics.
struct KeptRun {
  std::vector<std::vector<double>> columns;  ///< per selected column, one value per sample
  std::string status, reason;
  std::vector<double> metrics;               ///< metric_columns() order; NaN = never
};

struct BatchResult {
  std::vector<std::string> column_names;
  std::vector<Eigen::MatrixXd> columns;      ///< (N, T) each; NaN after a run's last sample
  std::vector<std::string> status, reason;
  Eigen::VectorXi n_samples;
  Eigen::MatrixXd metrics;                   ///< (N, metrics)
};

std::vector<const TrajectoryColumn*> selected_columns(const py::object& names, const std::string& source) {
  std::vector<const TrajectoryColumn*> out;
  std::vector<std::string> known;
  for (const TrajectoryColumn& c : trajectory_columns()) known.push_back(c.name);
  if (names.is_none()) {
    for (const TrajectoryColumn& c : trajectory_columns()) out.push_back(&c);
    return out;
  }
  for (const py::handle& item : names) {
    const std::string name = py::str(item).cast<std::string>();
    const auto at = std::find(known.begin(), known.end(), name);
    if (at == known.end()) throw input_error(source, "columns", name, "unknown column; expected " + one_of(known));
    out.push_back(&trajectory_columns()[static_cast<size_t>(at - known.begin())]);
  }
  return out;
}

KeptRun keep(MeasuredRun&& run, const std::vector<const TrajectoryColumn*>& columns) {
  KeptRun kept;
  const bool contact = has_contact_columns(run.trajectory);
  for (const TrajectoryColumn* c : columns) {
    std::vector<double> values;
    if (c->group != ColumnGroup::contact || contact) {
      values.reserve(run.trajectory.samples.size());
      for (const Observation& o : run.trajectory.samples) values.push_back(c->value(o));
    }
    kept.columns.push_back(std::move(values));  // empty: the model computes no such column
  }
  kept.status = to_string(run.trajectory.status);
  kept.reason = run.trajectory.reason;
  for (const MetricColumn& m : metric_columns()) {
    const std::optional<double> value =
        m.value ? std::optional<double>(run.metrics.*(m.value)) : run.metrics.*(m.maybe);
    kept.metrics.push_back(value.value_or(kMissing));
  }
  return kept;
}

BatchResult stack(std::vector<KeptRun>& runs, const std::vector<const TrajectoryColumn*>& columns) {
  BatchResult out;
  const Eigen::Index n = static_cast<Eigen::Index>(runs.size());
  out.n_samples.resize(n);
  size_t longest = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const size_t samples = runs[i].columns.empty() ? 0 : runs[i].columns.front().size();
    out.n_samples[i] = static_cast<int>(samples);
    longest = std::max(longest, samples);
  }
  for (size_t k = 0; k < columns.size(); ++k) {
    if (std::all_of(runs.begin(), runs.end(), [k](const KeptRun& r) { return r.columns[k].empty(); })) continue;
    Eigen::MatrixXd m = Eigen::MatrixXd::Constant(n, static_cast<Eigen::Index>(longest), kMissing);
    for (Eigen::Index i = 0; i < n; ++i) {
      std::vector<double>& values = runs[i].columns[k];
      for (size_t j = 0; j < values.size(); ++j) m(i, static_cast<Eigen::Index>(j)) = values[j];
      std::vector<double>().swap(values);  // freed as it is copied: peak memory ~ one copy
    }
    out.column_names.push_back(columns[k]->name);
    out.columns.push_back(std::move(m));
  }
  out.metrics.resize(n, static_cast<Eigen::Index>(metric_columns().size()));
  for (Eigen::Index i = 0; i < n; ++i) {
    out.status.push_back(runs[i].status);
    out.reason.push_back(runs[i].reason);
    for (size_t j = 0; j < runs[i].metrics.size(); ++j) out.metrics(i, static_cast<Eigen::Index>(j)) = runs[i].metrics[j];
  }
  return out;
}

std::vector<State> states_from(const py::object& given, const std::string& source) {
  std::vector<State> out;
  if (given.is_none()) return out;
  const Eigen::MatrixXd x = given.cast<Eigen::MatrixXd>();
  if (x.cols() != 6)
    throw input_error(source, "initial_states", std::to_string(x.rows()) + " x " + std::to_string(x.cols()),
                      "must be an N x 6 array (s, v, pitch, pitch_rate, heading, heading_rate per run)");
  for (Eigen::Index i = 0; i < x.rows(); ++i) {
    if (!x.row(i).allFinite()) {
      std::string row;
      for (Eigen::Index j = 0; j < 6; ++j) row += (j ? ", " : "") + format_number(x(i, j));
      throw input_error(source, "initial_states[" + std::to_string(i) + "]", "[" + row + "]", "must be finite");
    }
    out.emplace_back(x.row(i).transpose());
  }
  return out;
}

BatchResult simulate_many(const std::string& model, const std::optional<RobotParams>& params,
                          const py::object& controller, py::kwargs keys) {
  const std::string source = "twip.simulate_many";
  const auto take = [&keys](const char* name) {
    py::object value = keys.contains(name) ? py::object(keys[name]) : py::object(py::none());
    if (keys.contains(name)) PyDict_DelItemString(keys.ptr(), name);
    return value;
  };
  BatchSpecification batch;
  batch.initial_states = states_from(take("initial_states"), source);
  const py::object robots = take("robots"), names = take("columns"), jobs = take("jobs");
  if (!robots.is_none()) batch.robots = robots.cast<std::vector<RobotParams>>();
  if (!jobs.is_none()) {
    const double j = number_from(jobs, source, "jobs");
    if (!(j >= 1 && j == std::floor(j) && j <= 4096))
      throw input_error(source, "jobs", format_number(j), "must be a whole number of threads in [1, 4096]");
    batch.jobs = static_cast<int>(j);
  }
  if (!controller.is_none() && !py::isinstance<BuiltInController>(controller))
    throw input_error(source, "controller", repr_for_message(controller),
                      "simulate_many runs built-in controllers (twip.Controller, twip.LQR, ...) on "
                      "threads without Python; a Python law runs through twip.simulate");
  const std::vector<const TrajectoryColumn*> columns = selected_columns(names, source);
  batch.base = built_in_specification(model, params.value_or(paper_robot_params()), controller,
                                      arguments_from(keys, source), source);
  std::vector<KeptRun> runs(static_cast<size_t>(batch_size(batch, source)));
  run_interruptibly([&](const std::atomic<bool>* stop) {
    run_batch(batch, stop, [&](long i, MeasuredRun&& run) { runs[static_cast<size_t>(i)] = keep(std::move(run), columns); });
    return 0;
  });
  return stack(runs, columns);
}

const Eigen::MatrixXd& column(const BatchResult& r, const std::string& name) {
  const auto at = std::find(r.column_names.begin(), r.column_names.end(), name);
  if (at == r.column_names.end())
    throw py::attribute_error(name + ": not in this result (columns: " + join(r.column_names, ", ") + ")");
  return r.columns[static_cast<size_t>(at - r.column_names.begin())];
}

}  // namespace

void bind_simulate_many(py::module_& m) {
  py::class_<BatchResult> cls(m, "BatchResult",
                              "Runs of simulate_many: each column an (N, T) array (run, sample), "
                              "NaN after a run's last sample (n_samples); status, reason, metrics.");
  for (const TrajectoryColumn& c : trajectory_columns()) {
    const std::string name = c.name;
    cls.def_property_readonly(name.c_str(), [name](const BatchResult& r) { return column(r, name); }, c.unit.c_str());
  }
  cls.def_readonly("columns", &BatchResult::column_names, "the column names this result has")
      .def_readonly("status", &BatchResult::status, "per run: ok, fell, diverged or saturated")
      .def_readonly("reason", &BatchResult::reason, "per run: why it stopped early; '' when ok")
      .def_readonly("n_samples", &BatchResult::n_samples, "per run: its number of samples")
      .def_property_readonly("metrics", [](const BatchResult& r) {
             py::dict out;
             for (size_t j = 0; j < metric_columns().size(); ++j)
               out[metric_columns()[j].name] = Eigen::VectorXd(r.metrics.col(static_cast<Eigen::Index>(j)));
             return out;
           }, "runs.csv's metrics by column name, one value per run (NaN = never)")
      .def("__len__", [](const BatchResult& r) { return r.status.size(); })
      .def("__repr__", [](const BatchResult& r) {
        const long ok = std::count(r.status.begin(), r.status.end(), "ok");
        return "BatchResult(" + std::to_string(r.status.size()) + " runs, " + std::to_string(ok) +
               " ok; columns: " + join(r.column_names, ", ") + ")";
      });
  m.def("simulate_many", &simulate_many, py::arg("model"), py::arg("params") = py::none(),
        py::arg("controller") = py::none(),
        "simulate_many(model, params=None, controller=None, *, initial_states=None, robots=None, "
        "columns=None, jobs=None, **simulate keywords): N runs of one simulate() specification, "
        "run i from initial_states[i] (an N x 6 array) on robots[i] (a list of N "
        "twip.RobotParams; either or both), on `jobs` C++ threads (default: the usable CPUs) "
        "without the per-run Python cost. Run i equals twip.simulate(model, robots[i], "
        "controller, x0=initial_states[i], ...) exactly. columns: the trajectory columns to "
        "keep (default all; memory N x T x columns x 8 bytes). Built-in controllers only.");
}

}  // namespace twip::python
