#pragma once
// Python values as YAML text for the experiment file's readers (yaml_text.cpp).
#include <string>

#include "bindings.hpp"

namespace twip::python {

using namespace pybind11::literals;

/// `v` (None, bool, number, str, list/tuple, NumPy array, dict) in YAML flow style; InputError
/// naming source and key for anything else.
std::string yaml_text(const py::handle& v, const std::string& source, const std::string& key);

/// A square matrix (2-D array or nested list, n >= 2) as its diagonal list when it is
/// diagonal, InputError naming the first off-diagonal entry otherwise; `value` itself when it
/// is not a square matrix (the reader then checks it as written).
py::object diagonal_if_square(const py::handle& value, const std::string& source,
                              const std::string& key);

}  // namespace twip::python
