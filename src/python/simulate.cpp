// twip.simulate: one closed-loop run through the run pipeline every front end uses
// (twip/experiment/run_pipeline.hpp; the GIL released) and its result as NumPy columns, named
// and chosen by the one trajectory-column declaration (trajectory_columns()).
#include <functional>

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "simulate.hpp"

#include "controllers.hpp"
#include "interruptible.hpp"
#include "models.hpp"
#include "twip/errors.hpp"
#include "twip/experiment/run_pipeline.hpp"
#include "twip/format.hpp"
#include "twip/io/results.hpp"
#include "twip/sim/metrics.hpp"

namespace twip::python {
namespace {

struct SimulationResult {
  Trajectory trajectory;
  RunMetrics metrics;
};

using Setter = std::function<void(SimulateArguments&, const py::handle&, const std::string& source)>;

/// Every keyword simulate() takes, with where it goes (defaults: ScenarioArguments').
const std::vector<std::pair<std::string, Setter>>& simulate_keywords() {
  using A = SimulateArguments;
  const auto number = [](double ScenarioArguments::*member, const char* key) {
    return [member, key](A& a, const py::handle& v, const std::string& source) {
      a.scenario.*member = number_from(v, source, key);
    };
  };
  const auto object = [](py::object ScenarioArguments::*member) {
    return [member](A& a, const py::handle& v, const std::string&) {
      a.scenario.*member = py::reinterpret_borrow<py::object>(v);
    };
  };
  static const std::vector<std::pair<std::string, Setter>> keywords{
      {"x0", object(&ScenarioArguments::x0)},
      {"duration", number(&ScenarioArguments::duration, "duration")},
      {"sample_dt", number(&ScenarioArguments::sample_dt, "sample_dt")},
      {"disturbances", object(&ScenarioArguments::disturbances)},
      {"measurement", object(&ScenarioArguments::measurement)},
      {"excitation", object(&ScenarioArguments::excitation)},
      {"voltage_offset", object(&ScenarioArguments::voltage_offset)},
      {"slope", number(&ScenarioArguments::slope, "slope")},
      {"stop_pitch", number(&ScenarioArguments::stop_pitch, "stop_pitch")},
      {"max_saturated", number(&ScenarioArguments::max_saturated, "max_saturated")},
      {"divergence_rate_limit", number(&ScenarioArguments::divergence_rate_limit, "divergence_rate_limit")},
      {"control_dt", [](A& a, const py::handle& v, const std::string& source) {
         a.control_dt = number_from(v, source, "control_dt");
       }},
      {"options", [](A& a, const py::handle& v, const std::string& source) {
         if (!py::isinstance<ModelOptions>(v))
           throw input_error(source, "options", repr_for_message(v), "expected a twip.ModelOptions");
         a.options = v.cast<ModelOptions>();
       }}};
  return keywords;
}

}  // namespace

SimulateArguments arguments_from(const py::kwargs& given, const std::string& source) {
  SimulateArguments a;
  std::vector<std::string> names;
  for (const auto& entry : simulate_keywords()) names.push_back(entry.first);
  for (const auto& [name, value] : given) {
    const std::string key = py::str(name).cast<std::string>();
    const auto at = std::find(names.begin(), names.end(), key);
    if (at == names.end())
      throw input_error(source, key, repr_for_message(value), "unknown keyword; expected " + one_of(names));
    if (!value.is_none()) simulate_keywords()[at - names.begin()].second(a, value, source);
  }
  return a;
}

namespace {

/// A Python law (PythonController, or a plain callable taken as PythonController(f)): no
/// design stage; the same measured run.
SimulationResult run_python_law(const PythonLaw& law, Plant& plant, const Scenario& scenario,
                                const RobotParams& params, const std::string& source) {
  const CallbackController controller(law);
  MeasuredRun run;
  {
    py::gil_scoped_release release;
    run = run_measured(plant, controller, scenario, law.options.reference,
                       params.motor_supply_voltage, source);
  }
  controller.rethrow_if_failed();
  return {std::move(run.trajectory), run.metrics};
}

BuiltInController built_in_of(const py::handle& controller, const std::string& source) {
  if (controller.is_none()) return make_controller("none", py::dict(), source);
  if (py::isinstance<BuiltInController>(controller)) return controller.cast<BuiltInController>();
  throw input_error(source, "controller", repr_for_message(controller),
                    "expected None, a twip.Controller (twip.Controller(type, ...), twip.LQR, ...), "
                    "a twip.PythonController or a callable law(t, e, z) -> [V_R, V_L]");
}

}  // namespace

RunSpecification built_in_specification(const std::string& model, const RobotParams& params,
                                        const py::handle& controller, const SimulateArguments& arguments,
                                        const std::string& source) {
  RunSpecification s;
  s.model = model;
  s.robot = params;
  s.options = arguments.options.value_or(ModelOptions{});
  const BuiltInController c = built_in_of(controller, source);
  s.controller = c.spec;
  if (arguments.control_dt) s.controller.options.sample_period_s = *arguments.control_dt;
  s.scenario.scenario = scenario_from(arguments.scenario, source);
  s.given_K = c.gain;
  s.site = {source, "design_point"};
  return s;
}

namespace {

SimulationResult run(const std::string& model, const std::optional<RobotParams>& params_given,
                     const py::object& controller, const SimulateArguments& arguments) {
  const std::string source = "twip.simulate";
  const RobotParams params = params_given.value_or(paper_robot_params());
  const ModelOptions options = arguments.options.value_or(ModelOptions{});
  const Scenario scenario = scenario_from(arguments.scenario, source);
  const bool law = py::isinstance<PythonLaw>(controller);
  if (law || (!controller.is_none() && !py::isinstance<BuiltInController>(controller) &&
              PyCallable_Check(controller.ptr()))) {
    if (arguments.control_dt)
      throw input_error(source, "control_dt", format_number(*arguments.control_dt),
                        "set it on the PythonController");
    PythonLaw wrapped;
    if (!law) wrapped.law = controller.cast<py::function>();
    auto plant = plant_from(model, params, options, source);
    return run_python_law(law ? controller.cast<const PythonLaw&>() : wrapped, *plant, scenario, params, source);
  }
  const RunSpecification s = built_in_specification(model, params, controller, arguments, source);
  // Ctrl-C stops the plant within its polling interval (interruptible.hpp), as in the CLI.
  return run_interruptibly([&s](const std::atomic<bool>* stop) {
    PipelineRun done = run_pipeline(s, stop);
    return SimulationResult{std::move(done.run.trajectory), done.run.metrics};
  });
}

py::dict metrics_dict(const RunMetrics& metrics) {
  py::dict out;
  for (const MetricColumn& c : metric_columns()) {
    if (c.value) out[c.name] = metrics.*(c.value);
    else if (const auto& maybe = metrics.*(c.maybe)) out[c.name] = *maybe;
    else out[c.name] = py::none();
  }
  return out;
}

/// The columns this result has: the CSV's (with the contact columns for full and exact), then
/// those only Python has (penetration).
std::vector<const TrajectoryColumn*> columns_of(const SimulationResult& r) {
  std::vector<const TrajectoryColumn*> out = csv_columns(has_contact_columns(r.trajectory));
  for (const TrajectoryColumn& c : trajectory_columns())
    if (c.group == ColumnGroup::soft_contact) out.push_back(&c);
  return out;
}

Eigen::VectorXd column(const SimulationResult& r, const TrajectoryColumn& c) {
  if (c.group == ColumnGroup::contact && !has_contact_columns(r.trajectory))
    throw py::attribute_error(c.name + ": the " + r.trajectory.model +
                              " model computes no contact forces (full and exact do)");
  Eigen::VectorXd out(static_cast<Eigen::Index>(r.trajectory.samples.size()));
  for (size_t k = 0; k < r.trajectory.samples.size(); ++k) out[k] = c.value(r.trajectory.samples[k]);
  return out;
}

py::object to_pandas(const SimulationResult& r) {
  py::dict data;
  for (const TrajectoryColumn* c : columns_of(r)) data[c->name.c_str()] = column(r, *c);
  return py::module_::import("pandas").attr("DataFrame")(data);
}

std::string repr_of(const SimulationResult& r) {
  const auto& samples = r.trajectory.samples;
  std::string names;
  for (const TrajectoryColumn* c : columns_of(r)) names += (names.empty() ? "" : ", ") + c->name;
  return "SimulationResult(model=" + r.trajectory.model + ", controller=" + r.trajectory.controller +
         ", status=" + to_string(r.trajectory.status) +
         (r.trajectory.reason.empty() ? "" : " (" + r.trajectory.reason + ")") + ", " +
         std::to_string(samples.size()) + " samples" +
         (samples.empty() ? "" : " over t = " + format_number(samples.front().t_s) + ".." +
                                     format_number(samples.back().t_s) + " s") +
         ", peak |V| " + format_number(r.metrics.peak_abs_voltage_V) + " V; columns: " + names + ")";
}

py::dict stats_of(const SimulationResult& r) {
  const IntegratorStats& s = r.trajectory.stats;
  return py::dict(py::arg("steps") = s.steps, py::arg("failed_steps") = s.failed_steps,
                  py::arg("rhs_evaluations") = s.rhs_evaluations, py::arg("projections") = s.projections);
}

Eigen::MatrixXd z_of(const SimulationResult& r) {
  const auto& samples = r.trajectory.samples;
  const Eigen::Index dim = samples.empty() ? 0 : samples.front().z.size();
  Eigen::MatrixXd out(static_cast<Eigen::Index>(samples.size()), dim);
  for (size_t k = 0; k < samples.size(); ++k)
    if (samples[k].z.size() == dim) out.row(k) = samples[k].z.transpose();
  return out;
}

void bind_result(py::module_& m) {
  py::class_<SimulationResult> cls(m, "SimulationResult",
                                   "A run: NumPy columns (res.t, res.pitch, ... as the trajectory "
                                   "CSV), status, reason, metrics, stats.");
  for (const TrajectoryColumn& c : trajectory_columns()) {
    const TrajectoryColumn* of = &c;  // the declaration is static
    cls.def_property_readonly(c.name.c_str(), [of](const SimulationResult& r) { return column(r, *of); },
                              (c.unit + (c.group == ColumnGroup::contact ? "; full and exact only" : "")).c_str());
  }
  cls.def_property_readonly("columns", [](const SimulationResult& r) {
       std::vector<std::string> names;
       for (const TrajectoryColumn* c : columns_of(r)) names.push_back(c->name);
       return names;
     }, "the column names this result has (the CSV's, then penetration)")
      .def_property_readonly("status", [](const SimulationResult& r) { return std::string(to_string(r.trajectory.status)); },
                             "ok, fell, diverged or saturated")
      .def_property_readonly("reason", [](const SimulationResult& r) { return r.trajectory.reason; },
                             "why the run stopped early; '' when ok")
      .def_property_readonly("model", [](const SimulationResult& r) { return r.trajectory.model; })
      .def_property_readonly("controller", [](const SimulationResult& r) { return r.trajectory.controller; })
      .def_property_readonly("metrics", [](const SimulationResult& r) { return metrics_dict(r.metrics); },
                             "runs.csv's metrics by column name (None = never)")
      .def_property_readonly("stats", &stats_of, "integrator statistics")
      .def_property_readonly("z", &z_of, "controller state at each sample (rows), continuous control; empty otherwise")
      .def("__len__", [](const SimulationResult& r) { return r.trajectory.samples.size(); })
      .def("__repr__", &repr_of)
      .def("to_csv", [](const SimulationResult& r, const std::string& path) { write_trajectory_csv(r.trajectory, path); },
           py::arg("path"), "Writes the trajectory CSV exactly as `twip simulate -o` does.")
      .def("to_pandas", &to_pandas, "A pandas.DataFrame of the columns (needs pandas).");
}

}  // namespace

void bind_simulate(py::module_& m) {
  bind_result(m);
  m.def(
      "simulate",
      [](const std::string& model, const std::optional<RobotParams>& params, const py::object& controller,
         const py::kwargs& keys) { return run(model, params, controller, arguments_from(keys, "twip.simulate")); },
      py::arg("model"), py::arg("params") = py::none(), py::arg("controller") = py::none(),
      "simulate(model, params=None, controller=None, *, x0, duration=10, sample_dt=0.01, "
      "disturbances, measurement, voltage_offset, slope=0, stop_pitch=1.2, max_saturated=1, "
      "divergence_rate_limit=1e3, excitation, control_dt, options): one closed-loop run of `model` "
      "(docs/python.md). Keys as an experiment file's scenario: x0 (6 numbers or {state: "
      "value}), disturbances [{type, t, ...}], measurement {noise, delay, seed}, "
      "voltage_offset {R, L, from}. control_dt replaces a built-in controller's period. "
      "controller: a twip.Controller, a twip.PythonController or a callable law(t, e, z).");
}

}  // namespace twip::python
