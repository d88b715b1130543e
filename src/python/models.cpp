// Models from Python: ModelOptions, model_names, linearize (at rest or about a trim), trim.
#include "models.hpp"

#include <algorithm>

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "twip/errors.hpp"
#include "twip/format.hpp"
#include "twip/io/results.hpp"
#include "yaml_text.hpp"
#include "../experiment/file/experiment_schema.hpp"

#include <yaml-cpp/yaml.h>
#include <Eigen/Eigenvalues>

namespace twip::python {

std::unique_ptr<Plant> plant_from(const std::string& model, const std::optional<RobotParams>& params,
                                  const std::optional<ModelOptions>& options,
                                  const std::string& source) {
  return make_plant(model, params.value_or(paper_robot_params()), options.value_or(ModelOptions{}),
                    source);
}

OperatingPoint operating_point_from(const py::dict& about, const std::string& source,
                                    const std::string& key) {
  OperatingPoint point;
  const std::vector<std::string> keys{"v", "heading_rate", "slope"};
  double* members[] = {&point.v_mps, &point.heading_rate_radps, &point.slope_rad};
  for (const auto& [name, value] : about) {
    const std::string text = py::str(name).cast<std::string>();
    const auto at = std::find(keys.begin(), keys.end(), text);
    if (at == keys.end())
      throw input_error(source, key, text, "unknown key; expected " + one_of(keys));
    *members[at - keys.begin()] = number_from(value, source, key + "." + text);
  }
  return point;
}

namespace {

/// linearize()'s result: A, B and, about an operating point, the trim they hold at.
struct Linearization {
  LinearModel model;
  std::optional<Trim> trim;
  std::string model_name;
};

/// What a Linearization holds, in one line: the model, where, and its open-loop poles.
std::string repr_of(const Linearization& l) {
  const Eigen::VectorXcd poles = Eigen::MatrixXd(l.model.A).eigenvalues();
  double fastest_unstable = 0.0;
  for (Eigen::Index i = 0; i < poles.size(); ++i) fastest_unstable = std::max(fastest_unstable, poles[i].real());
  const std::string where =
      l.trim ? "about the trim v=" + format_number(l.trim->y[kV]) + " m/s, heading_rate=" +
                   format_number(l.trim->y[kHeadingRate]) + " rad/s, slope=" +
                   format_number(l.trim->load.ground_slope_rad) + " rad (pitch " +
                   format_number(l.trim->y[kPitch]) + " rad, V_R " + format_number(l.trim->u[kVR]) +
                   " V, V_L " + format_number(l.trim->u[kVL]) + " V)"
             : "at upright rest";
  return "Linearization(" + l.model_name + " " + where + ": A 6x6, B 6x2 over states [" +
         "s, v, pitch, pitch_rate, heading, heading_rate], inputs [V_R, V_L]; largest open-loop "
         "pole real part " + format_number(fastest_unstable) + " 1/s)";
}

Trim trim_of(const Plant& plant, const OperatingPoint& point, const std::string& source,
             const std::string& key) {
  TrimRequest request;
  request.point = point;
  request.source = source;
  request.key = key;
  return find_trim(plant, request);
}

Linearization linearize(const std::string& model, const std::optional<RobotParams>& params,
                        const py::object& about, const std::optional<ModelOptions>& options) {
  const std::string source = "twip.linearize";
  const auto plant = plant_from(model, params, options, source);
  if (about.is_none()) {
    py::gil_scoped_release release;
    return {plant->linearize(), std::nullopt, model};
  }
  if (!py::isinstance<Trim>(about) && !py::isinstance<py::dict>(about))
    throw input_error(source, "about", repr_for_message(about),
                      "expected a Trim or a dict {v, heading_rate, slope}");
  const Trim trim = py::isinstance<Trim>(about)
                        ? about.cast<Trim>()
                        : trim_of(*plant, operating_point_from(about.cast<py::dict>(), source,
                                                               "about"), source, "about");
  py::gil_scoped_release release;
  return {linearize_at_trim(*plant, trim), trim, model};
}

Trim trim(const std::string& model, const std::optional<RobotParams>& params, double v,
          double heading_rate, double slope, const std::optional<ModelOptions>& options) {
  const auto plant = plant_from(model, params, options, "twip.trim");
  OperatingPoint point;
  point.v_mps = v;
  point.heading_rate_radps = heading_rate;
  point.slope_rad = slope;
  return trim_of(*plant, point, "twip.trim", "operating point");
}

/// ModelOptions(**keys): the experiment file's model_options keys (mujoco_* included), read
/// by its reader, so the keys, checks and messages are the file's.
ModelOptions model_options_of(const py::kwargs& keys) {
  const std::string source = "twip.ModelOptions";
  std::string text = "{";
  for (const auto& [name, value] : keys) {
    if (value.is_none()) continue;
    const std::string key = py::str(name).cast<std::string>();
    text += (text.size() > 1 ? ", " : "") + yaml_text(py::str(key), source, key) + ": " +
            yaml_text(value, source, key);
  }
  const yaml::Field f{YAML::Load(text + "}"), "", source};
  f.only_keys(schema::names(experiment_schema::model_options_keys()));
  ModelOptions o;
  schema::read(f, experiment_schema::model_options_keys(), o);
  validate_model_options(o, source, "mujoco");  // the mujoco_* keys are checked whatever runs
  return o;
}

py::object options_dict(const ModelOptions& o) {
  const std::string text = schema::to_json(experiment_schema::model_options_keys(), o).dump();
  return py::module_::import("json").attr("loads")(text);
}

void bind_model_options(py::module_& m) {
  py::class_<ModelOptions>(m, "ModelOptions",
                           "ModelOptions(**keys): integration and contact options, the experiment "
                           "file's model_options keys (accuracy, constraint_tolerance, max_step, "
                           "integrator, max_steps_per_run, mujoco_timestep, mujoco_integrator, "
                           "mujoco_contact, mujoco_friction, mujoco_solref, mujoco_solimp).")
      .def(py::init(&model_options_of))
      .def_readonly("accuracy", &ModelOptions::accuracy, "relative local error tolerance")
      .def_readonly("constraint_tolerance", &ModelOptions::constraint_tolerance, "m, rad (full)")
      .def_readonly("max_step", &ModelOptions::max_step_s, "s; 0 = none")
      .def_readonly("integrator", &ModelOptions::integrator, "full model: rk-merson (\"\"), ...")
      .def_readonly("max_steps_per_run", &ModelOptions::max_steps_per_run, "work budget")
      .def("to_dict", &options_dict, "Every key with its value, as experiment.json writes them.")
      .def("__repr__", [](const ModelOptions& o) {
        return "twip.ModelOptions(" + schema::to_json(experiment_schema::model_options_keys(), o).dump() + ")";
      });
}

}  // namespace

void bind_models(py::module_& m) {
  m.def("model_names", &model_names, "The registered models: paper, reduced, exact, full, mujoco.");
  m.def("state_names", [] { return std::vector<std::string>(state_names().begin(), state_names().end()); });
  m.def("input_names", [] { return std::vector<std::string>(input_names().begin(), input_names().end()); });
  bind_model_options(m);

  py::class_<Trim>(m, "Trim", "An equilibrium (steady motion) and the voltages that hold it.")
      .def_property_readonly("y", [](const Trim& t) { return Eigen::VectorXd(t.y); },
                             "state [s, v, pitch, pitch_rate, heading, heading_rate]")
      .def_property_readonly("u", [](const Trim& t) { return Eigen::VectorXd(t.u); }, "[V_R, V_L], V")
      .def_readonly("residual", &Trim::residual, "max |v'|, |pitch''|, |heading''| at (y, u)")
      .def_readonly("iterations", &Trim::iterations, "Newton steps")
      .def_property_readonly("slope", [](const Trim& t) { return t.load.ground_slope_rad; }, "rad")
      .def("__repr__", [](const Trim& t) {
        return "Trim(pitch=" + format_number(t.y[kPitch]) + ", V_R=" + format_number(t.u[kVR]) +
               ", V_L=" + format_number(t.u[kVL]) + ", residual=" + format_number(t.residual) + ")";
      });

  py::class_<Linearization>(m, "Linearization",
                            "x' = A x + B u (deviations from the operating point); unpacks as "
                            "A, B = twip.linearize(...)")
      .def_property_readonly("A", [](const Linearization& l) { return Eigen::MatrixXd(l.model.A); }, "6x6")
      .def_property_readonly("B", [](const Linearization& l) { return Eigen::MatrixXd(l.model.B); }, "6x2")
      .def_readonly("trim", &Linearization::trim, "the trim (None at upright rest)")
      .def_property_readonly("state_names", [](const Linearization&) {
        return std::vector<std::string>(state_names().begin(), state_names().end());
      }, "rows of A and B, columns of A")
      .def_property_readonly("input_names", [](const Linearization&) {
        return std::vector<std::string>(input_names().begin(), input_names().end());
      }, "columns of B")
      .def("__iter__", [](const Linearization& l) {
        return py::iter(py::make_tuple(Eigen::MatrixXd(l.model.A), Eigen::MatrixXd(l.model.B)));
      })
      .def("__len__", [](const Linearization&) { return 2; })
      .def_readonly("model", &Linearization::model_name, "the model linearized")
      .def("__repr__", &repr_of)
      .def("json", [](const Linearization& l, int indent) { return to_json(l.model).dump(indent); },
           py::arg("indent") = -1,
           "{\"states\",\"inputs\",\"A\",\"B\"} as `twip linearize` writes them (--json: indent -1)");

  m.def("linearize", &linearize, py::arg("model"), py::arg("params") = py::none(),
        py::arg("about") = py::none(), py::kw_only(), py::arg("options") = py::none(),
        "A, B of `model` at upright rest, or about the trim of `about` (a Trim, or a dict "
        "{v, heading_rate, slope} as the CLI's --about).");
  m.def("trim", &trim, py::arg("model"), py::arg("params") = py::none(), py::kw_only(),
        py::arg("v") = 0.0, py::arg("heading_rate") = 0.0, py::arg("slope") = 0.0,
        py::arg("options") = py::none(),
        "The equilibrium of `model` driving at v (m/s), turning at heading_rate (rad/s) or "
        "straight up a slope (rad); ValueError when none exists.");
}

}  // namespace twip::python
