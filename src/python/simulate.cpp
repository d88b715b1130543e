// twip.simulate: one closed-loop run (the library's simulate loop, GIL released) and its
// result as NumPy columns named as the trajectory CSV's (docs/conventions.md).
#include <functional>

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "controllers.hpp"
#include "models.hpp"
#include "scenario.hpp"
#include "twip/io/results.hpp"
#include "twip/sim/metrics.hpp"

namespace twip::python {
namespace {

struct SimulationResult {
  Trajectory trajectory;
  RunMetrics metrics;
};

using ColumnOf = std::function<double(const Observation&)>;

/// The trajectory CSV's columns in its order, then penetration (mujoco's soft contact).
const std::vector<std::pair<std::string, ColumnOf>>& columns() {
  static const std::vector<std::pair<std::string, ColumnOf>> table = [] {
    std::vector<std::pair<std::string, ColumnOf>> out{{"t", [](const Observation& o) { return o.t_s; }}};
    for (int i = 0; i < 6; ++i)
      out.emplace_back(state_names()[i], [i](const Observation& o) { return o.y[i]; });
    out.emplace_back("x", [](const Observation& o) { return o.x_m; });
    out.emplace_back("y", [](const Observation& o) { return o.y_m; });
    out.emplace_back("V_R", [](const Observation& o) { return o.voltages[kVR]; });
    out.emplace_back("V_L", [](const Observation& o) { return o.voltages[kVL]; });
    out.emplace_back("wheel_angle_R", [](const Observation& o) { return o.wheel_angle_R_rad; });
    out.emplace_back("wheel_angle_L", [](const Observation& o) { return o.wheel_angle_L_rad; });
    out.emplace_back("slip_speed", [](const Observation& o) { return o.slip_speed_mps; });
    out.emplace_back("constraint_error", [](const Observation& o) { return o.constraint_error; });
    out.emplace_back("penetration", [](const Observation& o) { return o.penetration_m; });
    return out;
  }();
  return table;
}

Eigen::VectorXd column(const Trajectory& trajectory, const ColumnOf& value) {
  Eigen::VectorXd out(static_cast<Eigen::Index>(trajectory.samples.size()));
  for (size_t k = 0; k < trajectory.samples.size(); ++k) out[k] = value(trajectory.samples[k]);
  return out;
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

SimulationResult run(const std::string& model, const std::optional<RobotParams>& params_given,
                     const py::object& controller, const ScenarioArguments& arguments,
                     std::optional<double> control_dt, const std::optional<ModelOptions>& options_given) {
  const std::string source = "twip.simulate";
  const RobotParams params = params_given.value_or(paper_robot_params());
  const ModelOptions options = options_given.value_or(ModelOptions{});
  const Scenario scenario = scenario_from(arguments, source);
  auto plant = plant_from(model, params, options, source);
  const auto law = build_for_run(controller, model, params, options, control_dt, source);
  // The demand recorder only watches the law (the runs.csv supply_demand_ratio metric).
  const DemandRecorder recorder(*law, scenario);
  SimulationResult result;
  {
    py::gil_scoped_release release;
    result.trajectory = simulate(*plant, recorder, scenario, source);
  }
  if (const auto* callback = dynamic_cast<const CallbackController*>(law.get()))
    callback->rethrow_if_failed();
  result.metrics = compute_metrics(result.trajectory, law->options().reference);
  result.metrics.supply_demand_ratio =
      supply_demand_ratio(recorder.peak_demand_V(), params.motor_supply_voltage);
  return result;
}

py::object to_pandas(const SimulationResult& r) {
  py::dict data;
  for (const auto& [name, value] : columns()) data[name.c_str()] = column(r.trajectory, value);
  return py::module_::import("pandas").attr("DataFrame")(data);
}

void bind_result(py::module_& m) {
  py::class_<SimulationResult> cls(m, "SimulationResult",
                                   "A run: NumPy columns (res.t, res.pitch, ... as the trajectory "
                                   "CSV), status, reason, metrics, stats.");
  for (const auto& [name, value] : columns()) {
    const ColumnOf of = value;
    cls.def_property_readonly(name.c_str(), [of](const SimulationResult& r) { return column(r.trajectory, of); });
  }
  cls.def_property_readonly_static("columns", [](const py::object&) {
       std::vector<std::string> names;
       for (const auto& entry : columns()) names.push_back(entry.first);
       return names;
     })
      .def_property_readonly("status", [](const SimulationResult& r) { return std::string(to_string(r.trajectory.status)); },
                             "ok, fell, diverged or saturated")
      .def_property_readonly("reason", [](const SimulationResult& r) { return r.trajectory.reason; },
                             "why the run stopped early; '' when ok")
      .def_property_readonly("model", [](const SimulationResult& r) { return r.trajectory.model; })
      .def_property_readonly("controller", [](const SimulationResult& r) { return r.trajectory.controller; })
      .def_property_readonly("metrics", [](const SimulationResult& r) { return metrics_dict(r.metrics); },
                             "runs.csv's metrics by column name (None = never)")
      .def_property_readonly("stats", [](const SimulationResult& r) {
        const IntegratorStats& s = r.trajectory.stats;
        return py::dict(py::arg("steps") = s.steps, py::arg("failed_steps") = s.failed_steps,
                        py::arg("rhs_evaluations") = s.rhs_evaluations, py::arg("projections") = s.projections);
      }, "integrator statistics")
      .def_property_readonly("z", [](const SimulationResult& r) {
        const auto& samples = r.trajectory.samples;
        const Eigen::Index dim = samples.empty() ? 0 : samples.front().z.size();
        Eigen::MatrixXd out(static_cast<Eigen::Index>(samples.size()), dim);
        for (size_t k = 0; k < samples.size(); ++k)
          if (samples[k].z.size() == dim) out.row(k) = samples[k].z.transpose();
        return out;
      }, "controller state at each sample (rows), continuous control; empty otherwise")
      .def("__len__", [](const SimulationResult& r) { return r.trajectory.samples.size(); })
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
         py::object x0, double duration, std::optional<double> control_dt, double sample_dt,
         py::object disturbances, py::object measurement, py::object voltage_offset, double slope,
         double stop_pitch, double max_saturated, double divergence_rate_limit,
         const std::optional<ModelOptions>& options) {
        ScenarioArguments a;
        a.x0 = std::move(x0);
        a.duration = duration;
        a.sample_dt = sample_dt;
        a.disturbances = std::move(disturbances);
        a.measurement = std::move(measurement);
        a.voltage_offset = std::move(voltage_offset);
        a.slope = slope;
        a.stop_pitch = stop_pitch;
        a.max_saturated = max_saturated;
        a.divergence_rate_limit = divergence_rate_limit;
        return run(model, params, controller, a, control_dt, options);
      },
      py::arg("model"), py::arg("params") = py::none(), py::arg("controller") = py::none(),
      py::kw_only(), py::arg("x0") = py::none(), py::arg("duration") = 10.0,
      py::arg("control_dt") = py::none(), py::arg("sample_dt") = 0.01,
      py::arg("disturbances") = py::none(), py::arg("measurement") = py::none(),
      py::arg("voltage_offset") = py::none(), py::arg("slope") = 0.0, py::arg("stop_pitch") = 1.2,
      py::arg("max_saturated") = 1.0, py::arg("divergence_rate_limit") = 1e3,
      py::arg("options") = py::none(),
      "One closed-loop run of `model` (docs/python.md). Keys as an experiment file's scenario: "
      "x0 (6 numbers or {state: value}), duration, sample_dt (output period), disturbances "
      "[{type, t, ...}], measurement {noise, delay, seed}, voltage_offset {R, L, from}, slope, "
      "stop_pitch, max_saturated. control_dt replaces a built-in controller's period.");
}

}  // namespace twip::python
