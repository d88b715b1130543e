// twip.Controller(type, **keys): every controller kind of the kind table, its keyword
// arguments read as an experiment file's controller entry (read_controller: the kind's own
// reader, then the keys every controller takes), so the checks and messages are the file's.
// The typed wrappers (twip.LQR, PolePlacement, PISMC, Gains: twip/__init__.py) call the same.
#include "controllers.hpp"

#include <cmath>

#include <pybind11/eigen.h>
#include <pybind11/stl.h>
#include <yaml-cpp/yaml.h>

#include "../experiment/file/entries.hpp"
#include "../experiment/file/experiment_schema.hpp"
#include "../experiment/controller_kinds/kind.hpp"
#include "twip/errors.hpp"
#include "twip/experiment/controller_kinds.hpp"
#include "twip/experiment/run_pipeline.hpp"
#include "twip/format.hpp"
#include "yaml_text.hpp"

namespace twip::python {
namespace {

/// A list of reference points (Python's form, read as a scenario's `reference`; an
/// experiment file's controller takes a constant {s, heading}, which goes through its reader).
Reference reference_from(const py::handle& points, const std::string& source) {
  const yaml::Field f{YAML::Load(yaml_text(points, source, "reference")), "reference", source};
  Reference reference = experiment_schema::read_reference(f);
  validate_reference(reference, source, "reference");
  return reference;
}

/// A 2x6 matrix (rows V_R, V_L; columns the states) or InputError naming `key`.
GainMatrix two_by_six(const py::handle& value, const std::string& source, const std::string& key) {
  Eigen::MatrixXd m;
  try {
    m = value.cast<Eigen::MatrixXd>();
  } catch (const py::cast_error&) {
    throw input_error(source, key, repr_for_message(value), "expected a 2x6 matrix of numbers");
  }
  if (m.rows() != 2 || m.cols() != 6)
    throw input_error(source, key, std::to_string(m.rows()) + "x" + std::to_string(m.cols()),
                      "expected 2 rows (V_R, V_L) of 6 numbers (the states)");
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 6; ++j)
      if (!std::isfinite(m(i, j)))
        throw input_error(source, key + "[" + input_names()[i] + "][" + state_names()[j] + "]",
                          format_number(m(i, j)), "must be finite");
  return m;
}

/// The keys Python spells its own way, taken out of `keys` before the entry is read: `label`
/// (the file's `name`), `reference` as a list of points, gains' `K` (a matrix, not a file).
struct PythonOnlyKeys {
  py::object reference = py::none();
  std::optional<GainMatrix> K;
};

PythonOnlyKeys take_python_keys(const std::string& type, py::dict& keys, const std::string& source) {
  PythonOnlyKeys out;
  if (keys.contains("label")) {
    if (keys.contains("name"))
      throw input_error(source, "label", repr_for_message(keys["label"]), "give label or name, not both");
    keys["name"] = keys["label"];
    PyDict_DelItemString(keys.ptr(), "label");
  }
  if (keys.contains("reference") && !py::isinstance<py::dict>(keys["reference"])) {
    out.reference = keys["reference"];
    PyDict_DelItemString(keys.ptr(), "reference");
  }
  if (type == "gains" && keys.contains("K")) {
    if (keys.contains("gains")) throw input_error(source, "K", "", "give K or a gains file, not both");
    out.K = two_by_six(keys["K"], source, "K");
    PyDict_DelItemString(keys.ptr(), "K");
  }
  return out;
}

/// {type, <keys>} as YAML text; None values are left out (the kind's default applies).
std::string entry_text(const std::string& type, const py::dict& keys, const std::string& source) {
  std::string text = "{\"type\": " + yaml_text(py::str(type), source, "type");
  for (const auto& [name, value] : keys) {
    if (value.is_none()) continue;
    const std::string key = py::str(name).cast<std::string>();
    text += ", " + yaml_text(py::str(key), source, key) + ": " +
            yaml_text(diagonal_if_square(value, source, key), source, key);
  }
  return text + "}";
}

}  // namespace

BuiltInController make_controller(const std::string& type, py::dict keys, const std::string& source) {
  keys = py::dict(keys);  // a copy: the caller's dict is not changed
  const PythonOnlyKeys own = take_python_keys(type, keys, source);
  // A given K replaces the gains file: the entry is read as kind `none` (the shared keys).
  const bool given_gain = own.K.has_value();
  const yaml::Field entry{YAML::Load(entry_text(given_gain ? "none" : type, keys, source)), "", source};
  ControllerSpec spec = read_controller(entry);
  if (given_gain) {
    spec.type = "gains";
    if (!keys.contains("name")) spec.label = "gains";
  }
  if (!own.reference.is_none()) spec.options.reference = reference_from(own.reference, source);
  validate_controller_options(spec, source);
  return {std::move(spec), own.K};
}

DesignedController design_for(const BuiltInController& c, const std::string& model,
                              const RobotParams& params, const ModelOptions& options,
                              double slope_rad, const std::string& source) {
  ControllerSpec spec = c.spec;
  spec.design_robot = params;  // the estimators' geometry (as the runner and the CLI)
  py::gil_scoped_release release;
  return design_controller(spec, model, params, options, slope_rad, c.gain, {source, "design_point"});
}

namespace {

GainMatrix gain_of(const BuiltInController& c, const std::string& model,
                   const std::optional<RobotParams>& params, double slope) {
  return design_for(c, model, params.value_or(paper_robot_params()), {}, slope,
                    "twip." + c.spec.type).K;
}

/// The kind's own keys with their defaults, as experiment.json writes them (the kind table's
/// declaration: a new key appears here without an edit).
py::object kind_keys_of(const std::string& type) {
  const ControllerKind* kind = find_controller_kind(type);
  if (!kind)
    throw input_error("twip.controller_keys", "type", type,
                      "unknown controller; expected " + one_of(controller_kind_names()));
  nlohmann::json keys = nlohmann::json::object();
  kind->write(*kind->defaults, keys);
  return py::module_::import("json").attr("loads")(keys.dump());
}

std::string repr_of(const BuiltInController& c) {
  std::string text = "twip.Controller(\"" + c.spec.type + "\", label=\"" + c.spec.label +
                     "\", control_dt=" + format_number(c.spec.options.sample_period_s);
  if (c.spec.options.saturation_V > 0) text += ", saturation=" + format_number(c.spec.options.saturation_V);
  if (!c.spec.design_model.empty()) text += ", design_model=\"" + c.spec.design_model + "\"";
  if (c.spec.design_point) text += ", design_point={...}";
  return text + ")";
}

}  // namespace

void bind_controllers(py::module_& m) {
  bind_python_controller(m);
  py::class_<BuiltInController>(
      m, "Controller",
      "Controller(type, **keys): a built-in controller kind (twip.controller_kinds()) with "
      "the keys of an experiment file's controller entry (docs/experiment_files.md): the "
      "kind's own, and name (or label), design_model, control_dt, saturation, reference, "
      "design_point, redesign. Read and checked by the file's reader. A square diagonal "
      "matrix is taken for its diagonal (Q, R); gains takes K (2x6) instead of a file.")
      .def(py::init([](const std::string& type, const py::kwargs& keys) {
             return make_controller(type, keys, "twip.Controller");
           }),
           py::arg("type"))
      .def_property_readonly("type", [](const BuiltInController& c) { return c.spec.type; })
      .def_property_readonly("label", [](const BuiltInController& c) { return c.spec.label; })
      .def_property_readonly("control_dt", [](const BuiltInController& c) { return c.spec.options.sample_period_s; }, "s; 0 = continuous")
      .def_property_readonly("saturation", [](const BuiltInController& c) { return c.spec.options.saturation_V; }, "V; 0 = none")
      .def("gain", &gain_of, py::arg("model") = "paper", py::arg("params") = py::none(),
           py::arg("slope") = 0.0,
           "The 2x6 state-feedback gain K (u = -K e) designed on `model`'s linearization "
           "(or design_model's; at the design point's trim, unset keys from a scenario on "
           "`slope`) for `params`, as a run on `model` uses it.")
      .def("__repr__", &repr_of);
  m.def("_make_controller", &make_controller, py::arg("type"), py::arg("keys"), py::arg("source"),
        "twip.Controller with the messages' source named (the typed wrappers').");
  m.def("controller_keys", &kind_keys_of, py::arg("type"),
        "The keys of controller kind `type` with their defaults (docs/experiment_files.md); "
        "twip.Controller(type, ...) takes each of them, and the keys every controller takes.");
  m.def("controller_kinds", &controller_kind_names,
        "The controller kinds twip.Controller(type, ...) takes, in the kind table's order.");
}

}  // namespace twip::python
