// twip._twip: the compiled half of the Python module `twip` (docs/python.md).
#include <algorithm>

#include <pybind11/stl.h>

#include "bindings.hpp"
#include "twip/errors.hpp"
#include "twip/format.hpp"
#include "twip/models/plant.hpp"
#include "twip/version.hpp"

namespace twip::python {

void bind_errors(py::module_& m) {
  // Bad input is a ValueError, a failed integration a RuntimeError: the standard Python
  // meanings, so `except ValueError` works without knowing twip's own classes.
  py::register_exception<InputError>(m, "InputError", PyExc_ValueError);
  py::register_exception<SimulationError>(m, "SimulationError", PyExc_RuntimeError);
  py::register_exception<Interrupted>(m, "Interrupted", PyExc_RuntimeError);
}

std::string repr_for_message(const py::handle& value) {
  return shorten_for_message(py::repr(value).cast<std::string>());
}

double number_from(const py::handle& value, const std::string& source, const std::string& key) {
  if (!py::isinstance<py::bool_>(value)) {
    try {
      return value.cast<double>();
    } catch (const py::cast_error&) {
    }
  }
  throw input_error(source, key, repr_for_message(value), "not a number");
}

long whole_from(const py::handle& value, const std::string& source, const std::string& key, long min,
                long max) {
  const std::string expected = "expected a whole number from " + std::to_string(min) + " to " + std::to_string(max);
  if (py::isinstance<py::bool_>(value) || !py::isinstance<py::int_>(value))
    throw input_error(source, key, repr_for_message(value), expected);
  int overflow = 0;
  const long long v = PyLong_AsLongLongAndOverflow(value.ptr(), &overflow);
  if (overflow != 0 || v < min || v > max) throw input_error(source, key, repr_for_message(value), expected);
  return static_cast<long>(v);
}

State state_from(const py::handle& value, const std::string& source, const std::string& key) {
  State state = State::Zero();
  if (py::isinstance<py::dict>(value)) {
    const std::vector<std::string> names(state_names().begin(), state_names().end());
    for (const auto& [name, item] : value.cast<py::dict>()) {
      const std::string text = py::str(name).cast<std::string>();
      const auto at = std::find(names.begin(), names.end(), text);
      if (at == names.end())
        throw input_error(source, key, text, "unknown state; expected " + one_of(names));
      state[at - names.begin()] = number_from(item, source, key + "." + text);
    }
    return state;
  }
  if (py::isinstance<py::str>(value) || !py::hasattr(value, "__len__"))
    throw input_error(source, key, repr_for_message(value),
                      "expected 6 numbers [s, v, pitch, pitch_rate, heading, heading_rate] "
                      "or a dict by state name");
  const py::list list = py::list(py::reinterpret_borrow<py::object>(value));
  if (list.size() != 6)
    throw input_error(source, key, repr_for_message(value),
                      "expected 6 numbers [s, v, pitch, pitch_rate, heading, heading_rate], got " +
                          std::to_string(list.size()));
  for (size_t i = 0; i < 6; ++i) state[i] = number_from(list[i], source, key + "." + state_names()[i]);
  return state;
}

namespace {

/// pybind11 allocates the C++ value of an instance lazily, uninitialized, when a method meets
/// an instance whose __init__ never ran (`twip.X.__new__(twip.X)`), through the type's
/// operator_new hook: this refuses instead, so no method ever reads an object that was never
/// constructed (the dispatcher raises the TypeError; constructors never take this path).
void* refuse_uninitialized(std::size_t) {
  throw py::type_error(
      "this twip object was never initialized (made by __new__ without __init__): construct it by "
      "calling its class, e.g. twip.Controller('lqr')");
}

/// Every class of the module gets the guard above.
void guard_uninitialized_instances(py::module_& m) {
  for (const auto& item : m.attr("__dict__").cast<py::dict>()) {
    if (!PyType_Check(item.second.ptr())) continue;
    if (py::detail::type_info* info =
            py::detail::get_type_info(reinterpret_cast<PyTypeObject*>(item.second.ptr())))
      info->operator_new = &refuse_uninitialized;
  }
}

}  // namespace

PYBIND11_MODULE(_twip, m) {
  m.doc() = "twip's library from Python: parameters, models, design, controllers, simulation";
  bind_errors(m);
  bind_params(m);
  bind_models(m);
  bind_design(m);
  bind_controllers(m);
  bind_simulate(m);
  bind_simulate_many(m);
  bind_experiments(m);
  bind_analysis(m);
  bind_view(m);
  bind_robustness(m);
  bind_identification(m);
  m.attr("__version__") = version();  // twip --version's string (twip/version.hpp)
  guard_uninitialized_instances(m);
}

}  // namespace twip::python
