// twip.RobotParams: the robot's parameters, read-only attributes named as the robot-file keys.
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "twip/errors.hpp"
#include "twip/format.hpp"
#include "twip/io/robot_file.hpp"
#include "twip/models/robot_params.hpp"

namespace twip::python {
namespace {

constexpr const char* kReplaceSource = "RobotParams.replace";

/// A copy with `changes` (key=value) applied and checked as a robot file's values are: each
/// value by its field's bound, then the whole robot (inertia triangle inequality).
RobotParams replaced(RobotParams params, const py::kwargs& changes) {
  for (const auto& [name, value] : changes) {
    const std::string key = py::str(name).cast<std::string>();
    const std::string text = repr_for_message(value);
    const ParamField* field = find_robot_param(key);
    if (!field) throw input_error(kReplaceSource, key, text, unknown_robot_param_problem(key));
    const double number = number_from(value, kReplaceSource, key);
    check_robot_param(*field, number, kReplaceSource, text);
    params.*(field->member) = number;
  }
  validate_robot_params(params, kReplaceSource);
  return params;
}

py::dict as_dict(const RobotParams& params) {
  py::dict out;
  for (const ParamField& field : robot_param_fields()) out[field.key] = params.*(field.member);
  return out;
}

}  // namespace

void bind_params(py::module_& m) {
  py::class_<RobotParams> cls(m, "RobotParams",
                              "The robot's physical parameters (SI units, docs/conventions.md). "
                              "Immutable: replace(**changes) returns a checked copy.");
  cls.def(py::init(&paper_robot_params), "The paper's robot (models/paper.yaml).");
  cls.def_static("load", &load_robot_params, py::arg("path"),
                 "Reads a robot file (flat YAML key: value), validated as the CLI's --params.");
  cls.def_static("paper", &paper_robot_params, "The paper's robot.");
  for (const ParamField& field : robot_param_fields()) {
    const auto member = field.member;
    cls.def_property_readonly(
        field.key, [member](const RobotParams& p) { return p.*member; },
        (std::string("unit: ") + field.unit).c_str());
  }
  cls.def("replace", &replaced,
          "A copy with the given keys changed, e.g. replace(chassis_mass=1.5); ValueError "
          "naming the key and value for an unknown key or a value a robot file may not hold.");
  cls.def("to_dict", &as_dict, "{key: value} in docs/conventions.md order.");
  cls.def_static(
      "units",
      [] {
        py::dict out;
        for (const ParamField& field : robot_param_fields()) out[field.key] = field.unit;
        return out;
      },
      "{key: unit}.");
  cls.def("__eq__", [](const RobotParams& a, const RobotParams& b) {
    for (const ParamField& field : robot_param_fields())
      if (a.*(field.member) != b.*(field.member)) return false;
    return true;
  }, py::is_operator());
  cls.def("__repr__", [](const RobotParams& p) {
    std::string text = "RobotParams(";
    for (const ParamField& field : robot_param_fields())
      text += std::string(text.back() == '(' ? "" : ", ") + field.key + "=" +
              format_number(p.*(field.member));
    return text + ")";
  });
}

}  // namespace twip::python
