// twip.LQR, PolePlacement, PISMC, Gains: the experiment layer's controller kinds
// (ControllerSpec, build_controller) with their defaults, checks and messages.
#include "controllers.hpp"

#include <cmath>

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "twip/errors.hpp"
#include "twip/experiment/controller_kinds.hpp"
#include "twip/format.hpp"
#include "twip/sim/simulate.hpp"

namespace twip::python {
namespace {

/// One reference point from {t, s, v, heading, heading_rate, ramp} (ReferencePoint's meaning).
ReferencePoint reference_point(const py::dict& entry, const std::string& source,
                               const std::string& key) {
  ReferencePoint point;
  for (const auto& [name, value] : entry) {
    const std::string field = py::str(name).cast<std::string>();
    const std::string item = key + "." + field;
    try {
      if (field == "t") point.t_s = value.cast<double>();
      else if (field == "s") point.s_m = value.cast<double>();
      else if (field == "v") point.v_mps = value.cast<double>();
      else if (field == "heading") point.heading_rad = value.cast<double>();
      else if (field == "heading_rate") point.heading_rate_radps = value.cast<double>();
      else if (field == "ramp") point.ramp = value.cast<bool>();
      else
        throw input_error(source, key, field,
                          "unknown key; expected " + one_of({"t", "s", "v", "heading", "heading_rate", "ramp"}));
    } catch (const py::cast_error&) {
      throw input_error(source, item, repr_for_message(value), field == "ramp" ? "not a bool" : "not a number");
    }
  }
  return point;
}

Reference reference_from(const py::object& points, const std::string& source) {
  Reference reference;
  if (points.is_none()) return reference;
  size_t i = 0;
  for (const py::handle entry : points) {
    const std::string key = "reference[" + std::to_string(i++) + "]";
    if (!py::isinstance<py::dict>(entry))
      throw input_error(source, key, repr_for_message(entry), "expected a dict {t, s, v, heading, heading_rate, ramp}");
    reference.points.push_back(reference_point(entry.cast<py::dict>(), source, key));
  }
  validate_reference(reference, source, "reference");
  return reference;
}

/// A spec of `type` with the options every kind takes; checked once the kind's are set.
ControllerSpec spec_of(const std::string& type, const std::string& label, double control_dt,
                       double saturation, const std::optional<std::string>& design_model,
                       const py::object& reference, const std::string& source) {
  ControllerSpec spec;
  spec.type = type;
  spec.label = label;
  spec.design_model = design_model.value_or("");
  spec.options.sample_period_s = control_dt;
  spec.options.saturation_V = saturation;
  spec.options.reference = reference_from(reference, source);
  return spec;
}

std::vector<double> numbers_or(const std::optional<std::vector<double>>& given,
                               const std::vector<double>& fallback, size_t count,
                               const std::string& source, const std::string& key) {
  if (!given) return fallback;
  if (given->size() != count)
    throw input_error(source, key, std::to_string(given->size()) + " numbers",
                      "expected " + std::to_string(count));
  return *given;
}

void set_placement(PolePlacementOptions& o, const std::string& placement,
                   const std::optional<std::vector<double>>& balance,
                   const std::optional<std::vector<double>>& heading,
                   const std::optional<std::vector<double>>& poles, const std::string& source) {
  if (placement != "decoupled" && placement != "slicot")
    throw input_error(source, "placement", placement, "expected " + one_of({"decoupled", "slicot"}));
  o.placement = placement;
  o.balance_poles = numbers_or(balance, o.balance_poles, 4, source, "balance_poles");
  o.heading_poles = numbers_or(heading, o.heading_poles, 2, source, "heading_poles");
  o.poles = numbers_or(poles, o.poles, 6, source, "poles");
}

/// A 2x6 matrix (rows V_R, V_L; columns the states) or InputError naming `key`.
Eigen::Matrix<double, 2, 6> two_by_six(const Eigen::MatrixXd& m, const std::string& source,
                                       const std::string& key) {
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

BuiltInController checked(ControllerSpec spec, const std::string& source,
                          std::optional<GainMatrix> gain = std::nullopt) {
  validate_controller_options(spec, source);
  return {std::move(spec), gain};
}

BuiltInController make_lqr(std::optional<std::vector<double>> Q, std::optional<std::vector<double>> R,
                           double control_dt, double saturation,
                           std::optional<std::string> design_model, py::object reference,
                           std::string label) {
  const std::string source = "twip.LQR";
  ControllerSpec spec = spec_of("lqr", label, control_dt, saturation, design_model, reference, source);
  LqrWeights& w = spec.kind<LqrWeights>();
  w.Q = numbers_or(Q, w.Q, 6, source, "Q");
  w.R = numbers_or(R, w.R, 2, source, "R");
  return checked(std::move(spec), source);
}

BuiltInController make_pole_placement(std::optional<std::vector<double>> balance,
                                      std::optional<std::vector<double>> heading,
                                      std::optional<std::vector<double>> poles,
                                      std::string placement, double control_dt, double saturation,
                                      std::optional<std::string> design_model,
                                      py::object reference, std::string label) {
  const std::string source = "twip.PolePlacement";
  ControllerSpec spec = spec_of("pp", label, control_dt, saturation, design_model, reference, source);
  set_placement(spec.kind<PolePlacementOptions>(), placement, balance, heading, poles, source);
  return checked(std::move(spec), source);
}

BuiltInController make_pismc(double eta, double boundary_layer,
                             std::optional<Eigen::MatrixXd> C,
                             std::optional<std::vector<double>> balance,
                             std::optional<std::vector<double>> heading,
                             std::optional<double> control_dt, double saturation,
                             std::optional<std::string> design_model, py::object reference,
                             std::string label) {
  const std::string source = "twip.PISMC";
  // As the CLI: sgn switching runs at 1 kHz unless a boundary layer smooths it.
  const double period = control_dt.value_or(boundary_layer > 0.0 ? 0.0 : 0.001);
  ControllerSpec spec = spec_of("pismc", label, period, saturation, design_model, reference, source);
  PismcOptions& o = spec.kind<PismcOptions>();
  o.eta = eta;
  o.boundary_layer = boundary_layer;
  if (C) o.sliding_surface = two_by_six(*C, source, "C");
  set_placement(o.placement, "decoupled", balance, heading, std::nullopt, source);
  return checked(std::move(spec), source);
}

BuiltInController make_gains(const Eigen::MatrixXd& K, double control_dt, double saturation,
                             py::object reference, std::string label) {
  const std::string source = "twip.Gains";
  const GainMatrix gain = two_by_six(K, source, "K");
  ControllerSpec spec = spec_of("gains", label, control_dt, saturation, std::nullopt, reference, source);
  return checked(std::move(spec), source, gain);
}

LinearModel design_model_of(const BuiltInController& c, const std::string& model,
                            const RobotParams& params, const ModelOptions& options) {
  const std::string name = c.spec.design_model.empty() ? model : c.spec.design_model;
  return make_plant(name, params, options, "design_model")->linearize();
}

GainMatrix gain_of(const BuiltInController& c, const std::string& model,
                   const std::optional<RobotParams>& params) {
  if (c.gain) return *c.gain;
  const LinearModel design = design_model_of(c, model, params.value_or(paper_robot_params()), {});
  py::gil_scoped_release release;
  return design_gain(c.spec, design, "twip." + c.spec.type);
}

}  // namespace

std::unique_ptr<Controller> build_for_run(const py::handle& controller, const std::string& model,
                                          const RobotParams& params, const ModelOptions& options,
                                          std::optional<double> control_dt,
                                          const std::string& source) {
  if (py::isinstance<PythonLaw>(controller)) {
    const PythonLaw& law = controller.cast<const PythonLaw&>();
    if (control_dt) throw input_error(source, "control_dt", format_number(*control_dt),
                                      "set it on the PythonController");
    return std::make_unique<CallbackController>(law);
  }
  BuiltInController c = controller.is_none()
                            ? BuiltInController{spec_of("none", "none", 0.0, 0.0, std::nullopt, py::none(), source), std::nullopt}
                            : controller.cast<BuiltInController>();
  if (control_dt) c.spec.options.sample_period_s = *control_dt;
  c.spec.design_robot = params;  // the estimators' geometry (as the runner and the CLI)
  const LinearModel design = design_model_of(c, model, params, options);
  py::gil_scoped_release release;
  return c.gain ? build_controller_with_gain(c.spec, *c.gain, design, source)
                : build_controller(c.spec, design, source);
}

void bind_controllers(py::module_& m) {
  bind_python_controller(m);
  py::class_<BuiltInController>(m, "Controller", "A built-in controller (an experiment file's kind)")
      .def_property_readonly("type", [](const BuiltInController& c) { return c.spec.type; })
      .def_property_readonly("label", [](const BuiltInController& c) { return c.spec.label; })
      .def_property_readonly("control_dt", [](const BuiltInController& c) { return c.spec.options.sample_period_s; }, "s; 0 = continuous")
      .def_property_readonly("saturation", [](const BuiltInController& c) { return c.spec.options.saturation_V; }, "V; 0 = none")
      .def("gain", &gain_of, py::arg("model") = "paper", py::arg("params") = py::none(),
           "The 2x6 state-feedback gain K (u = -K e) designed on `model`'s linearization "
           "(or design_model's) for `params`, as a run on `model` uses it.")
      .def("__repr__", [](const BuiltInController& c) {
        return "twip.Controller(type=" + c.spec.type + ", label=" + c.spec.label +
               ", control_dt=" + format_number(c.spec.options.sample_period_s) + ")";
      });
  m.def("LQR", &make_lqr, py::arg("Q") = py::none(), py::arg("R") = py::none(), py::kw_only(),
        py::arg("control_dt") = 0.0, py::arg("saturation") = 0.0,
        py::arg("design_model") = py::none(), py::arg("reference") = py::none(),
        py::arg("label") = "lqr",
        "LQR with diagonal weights Q (6, >= 0) and R (2, > 0); defaults Bryson's rule "
        "(docs/experiment_files.md).");
  m.def("PolePlacement", &make_pole_placement, py::arg("balance_poles") = py::none(),
        py::arg("heading_poles") = py::none(), py::kw_only(), py::arg("poles") = py::none(),
        py::arg("placement") = "decoupled", py::arg("control_dt") = 0.0,
        py::arg("saturation") = 0.0, py::arg("design_model") = py::none(),
        py::arg("reference") = py::none(), py::arg("label") = "pp",
        "Pole placement: decoupled (4 balance + 2 heading poles) or slicot (6 poles).");
  m.def("PISMC", &make_pismc, py::kw_only(), py::arg("eta") = 100.0,
        py::arg("boundary_layer") = 0.0, py::arg("C") = py::none(),
        py::arg("balance_poles") = py::none(), py::arg("heading_poles") = py::none(),
        py::arg("control_dt") = py::none(), py::arg("saturation") = 0.0,
        py::arg("design_model") = py::none(), py::arg("reference") = py::none(),
        py::arg("label") = "pismc",
        "Proportional-integral sliding mode control; control_dt defaults to 1 ms unless "
        "boundary_layer > 0 (as the CLI).");
  m.def("Gains", &make_gains, py::arg("K"), py::kw_only(), py::arg("control_dt") = 0.0,
        py::arg("saturation") = 0.0, py::arg("reference") = py::none(),
        py::arg("label") = "gains", "State feedback u = -K e with a given 2x6 K.");
}

}  // namespace twip::python
