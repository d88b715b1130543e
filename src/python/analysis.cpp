// twip.margins and twip.bode: `twip margins` from Python, through the same analyse_pairing
// (twip/analysis/pairing_margins.hpp), so the numbers are the CLI's.
#include <cmath>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <pybind11/stl.h>

#include "bindings.hpp"
#include "controllers.hpp"
#include "models.hpp"
#include "twip/analysis/pairing_margins.hpp"
#include "twip/errors.hpp"
#include "twip/format.hpp"

namespace twip::python {
namespace {

PairingRequest request_from(const std::string& model, const py::handle& controller,
                            const std::optional<RobotParams>& params,
                            const std::optional<ModelOptions>& options, double delay_s,
                            const py::object& about, const std::string& source) {
  if (!py::isinstance<BuiltInController>(controller))
    throw input_error(source, "controller", repr_for_message(controller),
                      "expected a built-in controller (twip.LQR, ...): a Python law has no "
                      "linear part to analyse");
  const BuiltInController& c = controller.cast<const BuiltInController&>();
  PairingRequest r;
  r.spec = c.spec;
  r.gain = c.gain;
  r.model = model;
  r.robot = params ? *params : paper_robot_params();
  r.spec.design_robot = r.robot;  // the estimators' geometry (as the CLI's --params)
  r.options = options ? *options : ModelOptions{};
  r.source = source;
  r.about_key = "about";
  if (!(delay_s >= 0.0) || !std::isfinite(delay_s) ||
      (delay_s > 0.0 && !(r.spec.options.sample_period_s > 0.0)))
    throw input_error(source, "delay", format_number(delay_s),
                      "must be >= 0, and > 0 only for a sampled controller (control_dt > 0)");
  if (delay_s > 100.0 * r.spec.options.sample_period_s && delay_s > 0.0)
    throw input_error(source, "delay", format_number(delay_s), "must be at most 100 control_dt");
  r.delay_s = delay_s;
  if (!about.is_none()) {
    if (!py::isinstance<py::dict>(about))
      throw input_error(source, "about", repr_for_message(about), "expected a dict {v, heading_rate, slope}");
    r.about = operating_point_from(about.cast<py::dict>(), source, "about");
  }
  return r;
}

/// A JSON value as the Python object json.loads makes of it (floats round-trip exactly).
py::object python_of(const nlohmann::json& j) {
  return py::module_::import("json").attr("loads")(j.dump());
}

/// The CLI's --bode CSV as {loop: {column: [numbers]}} (the same formatted numbers).
py::dict bode_of(const std::string& csv) {
  std::istringstream lines(csv);
  std::string line;
  std::getline(lines, line);
  std::vector<std::string> header;
  for (std::istringstream cells(line); std::getline(cells, line, ',');) header.push_back(line);
  std::map<std::string, std::map<std::string, std::vector<double>>> loops;
  while (std::getline(lines, line)) {
    std::istringstream cells(line);
    std::string loop, cell;
    std::getline(cells, loop, ',');
    for (size_t i = 1; std::getline(cells, cell, ',') && i < header.size(); ++i)
      loops[loop][header[i]].push_back(std::stod(cell));
  }
  py::dict out;
  for (const auto& [loop, columns] : loops) out[py::str(loop)] = py::cast(columns);
  return out;
}

}  // namespace

void bind_analysis(py::module_& m) {
  m.def(
      "margins",
      [](const std::string& model, const py::object& controller, const std::optional<RobotParams>& params,
         const std::optional<ModelOptions>& options, double delay, const py::object& about) {
        const PairingRequest r = request_from(model, controller, params, options, delay, about, "twip.margins");
        py::gil_scoped_release release;
        const nlohmann::json j = analyse_pairing(r).json;
        py::gil_scoped_acquire acquire;
        return python_of(j);
      },
      py::arg("model"), py::arg("controller"), py::kw_only(), py::arg("params") = py::none(),
      py::arg("options") = py::none(), py::arg("delay") = 0.0, py::arg("about") = py::none(),
      "Loop margins of `controller` on `model` as `twip margins --json` prints them (a dict): "
      "continuous and sampled loops broken at the motor inputs, per input and MIMO (skewed "
      "disks), `delay` s of extra measurement delay, at upright rest or the trims of `about` "
      "({v, heading_rate, slope}).");
  m.def(
      "bode",
      [](const std::string& model, const py::object& controller, const std::optional<RobotParams>& params,
         const std::optional<ModelOptions>& options, double delay, const py::object& about,
         int points_per_decade) {
        if (points_per_decade < 2 || points_per_decade > 1000)
          throw input_error("twip.bode", "points_per_decade", std::to_string(points_per_decade),
                            "must be in 2..1000");
        const PairingRequest r = request_from(model, controller, params, options, delay, about, "twip.bode");
        std::string csv;
        {
          py::gil_scoped_release release;
          const PairingLoops loops = analyse_pairing(r, false).loops;
          try {  // a periodic loop has no transfer function: refused by name, as the CLI's --bode
            csv = frequency_response_csv(loops, points_per_decade);
          } catch (const std::invalid_argument& e) {
            throw input_error("twip.bode", "controller", r.spec.label, e.what());
          }
        }
        return bode_of(csv);
      },
      py::arg("model"), py::arg("controller"), py::kw_only(), py::arg("params") = py::none(),
      py::arg("options") = py::none(), py::arg("delay") = 0.0, py::arg("about") = py::none(),
      py::arg("points_per_decade") = 50,
      "The loop's frequency response as `twip margins --bode` writes it: {loop: {omega_radps, "
      "re_V_R, im_V_R, re_V_L, im_V_L, sigma_max_S, sigma_max_T}}, the loop at each input "
      "broken with the other closed.");
}

}  // namespace twip::python
