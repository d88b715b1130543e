#pragma once
// The pieces of the twip._twip extension, one bind_* per topic (params, models, design,
// controllers, simulate, experiments); module.cpp calls them in order.
#include <string>

#include <pybind11/pybind11.h>

#include "twip/types.hpp"

namespace twip::python {

namespace py = pybind11;

void bind_errors(py::module_& m);
void bind_params(py::module_& m);
void bind_models(py::module_& m);
void bind_design(py::module_& m);
void bind_controllers(py::module_& m);
void bind_simulate(py::module_& m);
void bind_simulate_many(py::module_& m);
void bind_experiments(py::module_& m);
void bind_analysis(py::module_& m);  ///< analysis.cpp: margins, bode
void bind_view(py::module_& m);      ///< view.cpp: the viewer page
void bind_robustness(py::module_& m);  ///< robustness.cpp: roa_rays, roa_slice, roa_certify, robust_margin
void bind_identification(py::module_& m);  ///< identification.cpp: identify

/// A state given as 6 numbers in canonical order or a dict by state name (absent: 0).
/// Throws InputError(source, key, value, problem) for a wrong length, name or non-number.
State state_from(const py::handle& value, const std::string& source, const std::string& key);

/// A Python number (not a bool: True as a mass is a mistake, not 1) as a double; InputError
/// (source, key, repr, "not a number") otherwise.
double number_from(const py::handle& value, const std::string& source, const std::string& key);

/// A Python int (not a bool, not a float) in [min, max]; InputError(source, key, repr, "expected
/// a whole number from min to max") otherwise — never pybind's generic TypeError or overflow.
long whole_from(const py::handle& value, const std::string& source, const std::string& key, long min,
                long max);

/// The value as the user wrote it, for messages: repr(), shortened.
std::string repr_for_message(const py::handle& value);

}  // namespace twip::python
