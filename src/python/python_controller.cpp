// twip.PythonController: a control law written in Python, run inside the C++ loop.
#include <cmath>

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "controllers.hpp"
#include "twip/errors.hpp"
#include "twip/format.hpp"

namespace twip::python {
namespace {

py::array_t<double> as_array(const Eigen::VectorXd& v) {
  return py::array_t<double>(v.size(), v.data());  // a copy: the law may keep or change it
}

/// The callback's return value as `size` finite numbers; ValueError naming the call otherwise.
Eigen::VectorXd numbers_of(const py::object& out, Eigen::Index size, const char* what, double t_s) {
  const auto fail = [&](const std::string& problem) {
    return py::value_error("PythonController: " + std::string(what) + " at t = " +
                           format_number(t_s) + " s returned " + repr_for_message(out) + ": " +
                           problem);
  };
  using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;
  const Array array = Array::ensure(out);  // empty (error cleared) when not numbers
  if (!array || array.ndim() > 1 || array.size() != size)
    throw fail("expected " + std::to_string(size) + " numbers");
  Eigen::VectorXd values(size);
  for (Eigen::Index i = 0; i < size; ++i) {
    values[i] = array.data()[i];
    if (!std::isfinite(values[i])) throw fail("not finite");
  }
  return values;
}

PythonLaw make_python_law(py::function law, int state_dim, py::object state_rate,
                          py::object update, double control_dt, double saturation,
                          std::string label) {
  const std::string source = "twip.PythonController";
  if (state_dim < 0)
    throw input_error(source, "state_dim", std::to_string(state_dim), "must be >= 0");
  if (!(control_dt >= 0.0) || !std::isfinite(control_dt))
    throw input_error(source, "control_dt", format_number(control_dt), "must be >= 0 s (0 = continuous)");
  if (!(saturation >= 0.0) || !std::isfinite(saturation))
    throw input_error(source, "saturation", format_number(saturation), "must be >= 0 V");
  for (const auto& [key, f] : {std::pair{"state_rate", &state_rate}, std::pair{"update", &update}})
    if (!f->is_none() && !PyCallable_Check(f->ptr()))
      throw input_error(source, key, repr_for_message(*f), "not callable");
  if (state_dim > 0 && state_rate.is_none() && (update.is_none() || control_dt == 0.0))
    throw input_error(source, "state_rate", "None",
                      "a controller state (state_dim > 0) needs state_rate, or update with control_dt > 0");
  PythonLaw out;
  out.law = std::move(law);
  out.state_rate = std::move(state_rate);
  out.update = std::move(update);
  out.state_dim = state_dim;
  out.options.sample_period_s = control_dt;
  out.options.saturation_V = saturation;
  out.label = std::move(label);
  return out;
}

}  // namespace

CallbackController::CallbackController(const PythonLaw& law) : Controller(law.options), law_(law) {}

template <class Call>
Eigen::VectorXd CallbackController::call(const char* what, Call&& python_call) const {
  py::gil_scoped_acquire gil;
  if (failure_) throw SimulationError("PythonController: stopped after an earlier error");
  try {
    return python_call();
  } catch (const std::exception& error) {
    // Kept for rethrow_if_failed; the SimulationError only unwinds the integrator.
    failure_ = std::current_exception();
    throw SimulationError(std::string("PythonController: ") + what + " raised: " + error.what());
  }
}

Input CallbackController::law(double t_s, const State& error, const Eigen::VectorXd& z) const {
  return call("law", [&] {
    return numbers_of(law_.law(t_s, as_array(error), as_array(z)), 2, "law", t_s);
  });
}

Eigen::VectorXd CallbackController::state_rate(double t_s, const State& error,
                                               const Eigen::VectorXd& z) const {
  if (law_.state_dim == 0) return {};
  return call("state_rate", [&] {
    return numbers_of(law_.state_rate(t_s, as_array(error), as_array(z)), law_.state_dim,
                      "state_rate", t_s);
  });
}

Eigen::VectorXd CallbackController::update(double t_s, const State& error,
                                           const Eigen::VectorXd& z, double period_s) const {
  if (law_.update.is_none()) return Controller::update(t_s, error, z, period_s);
  return call("update", [&] {
    return numbers_of(law_.update(t_s, as_array(error), as_array(z), period_s), law_.state_dim,
                      "update", t_s);
  });
}

void CallbackController::rethrow_if_failed() const {
  if (failure_) std::rethrow_exception(failure_);
}

void bind_python_controller(py::module_& m) {
  py::class_<PythonLaw>(m, "PythonController",
                        "A control law in Python: law(t, e, z) -> [V_R, V_L] (V) with e the "
                        "tracking error y - reference(t) (= y: the reference is rest) and z the "
                        "controller state (state_dim numbers). Continuous (control_dt = 0): the "
                        "plant's integrator calls law and state_rate(t, e, z) -> dz/dt at every "
                        "stage. Sampled: law once per period T, z[k+1] = update(t, e, z, T) "
                        "(default z + T state_rate). An exception in a callback ends the run and "
                        "is raised by simulate().")
      .def(py::init(&make_python_law), py::arg("law"), py::kw_only(), py::arg("state_dim") = 0,
           py::arg("state_rate") = py::none(), py::arg("update") = py::none(),
           py::arg("control_dt") = 0.0, py::arg("saturation") = 0.0,
           py::arg("label") = "python")
      .def_readonly("state_dim", &PythonLaw::state_dim)
      .def_readonly("label", &PythonLaw::label)
      .def_property_readonly("control_dt", [](const PythonLaw& l) { return l.options.sample_period_s; })
      .def("__repr__", [](const PythonLaw& l) {
        return "twip.PythonController(" + repr_for_message(l.law) + ", label=\"" + l.label +
               "\", state_dim=" + std::to_string(l.state_dim) +
               ", control_dt=" + format_number(l.options.sample_period_s) +
               ", saturation=" + format_number(l.options.saturation_V) + ")";
      });
}

}  // namespace twip::python
