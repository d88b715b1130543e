// simulate()'s keyword arguments => Scenario, read as an experiment file's scenario entry
// (read_scenario: x0 as a list or by state name, voltage_offset {R, L, from}, disturbances
// [{type, t, ...}], measurement {noise, delay}), so the checks and messages are the file's.
// Python's own: measurement.seed (the file's is the experiment's seed) and
// divergence_rate_limit (a simulate() option the file does not expose).
#include "scenario.hpp"

#include <yaml-cpp/yaml.h>

#include "../experiment/file/entries.hpp"
#include "twip/errors.hpp"
#include "yaml_text.hpp"

namespace twip::python {
namespace {

/// measurement's "seed", taken out of a copy of the dict (the rest is the file's).
std::optional<std::uint64_t> take_seed(py::object& measurement, const std::string& source) {
  if (measurement.is_none() || !py::isinstance<py::dict>(measurement)) return std::nullopt;
  py::dict d(measurement.cast<py::dict>());  // a copy: the caller's dict is not changed
  measurement = d;
  if (!d.contains("seed")) return std::nullopt;
  const py::object seed = d["seed"];
  PyDict_DelItemString(d.ptr(), "seed");
  try {
    if (!py::isinstance<py::int_>(seed)) throw py::cast_error();
    return seed.cast<std::uint64_t>();
  } catch (const py::cast_error&) {
    throw input_error(source, "measurement.seed", repr_for_message(seed), "expected an integer >= 0");
  }
}

}  // namespace

Scenario scenario_from(const ScenarioArguments& a, const std::string& source) {
  py::object measurement = a.measurement;
  const std::optional<std::uint64_t> seed = take_seed(measurement, source);
  const std::pair<const char*, py::object> keys[] = {
      {"x0", a.x0}, {"duration", py::float_(a.duration)}, {"sample_dt", py::float_(a.sample_dt)},
      {"stop_pitch", py::float_(a.stop_pitch)}, {"max_saturated", py::float_(a.max_saturated)},
      {"voltage_offset", a.voltage_offset}, {"slope", py::float_(a.slope)},
      {"disturbances", a.disturbances}, {"measurement", measurement}, {"excitation", a.excitation}};
  std::string text;
  for (const auto& [key, value] : keys)
    if (!value.is_none())
      text += (text.empty() ? "{" : ", ") + std::string(key) + ": " + yaml_text(value, source, key);
  Scenario s = read_scenario(yaml::Field{YAML::Load(text + "}"), "", source}, "python").scenario;
  s.divergence_rate_limit = a.divergence_rate_limit;
  if (seed) s.measurement.seed = *seed;
  validate_scenario(s, source);
  return s;
}

}  // namespace twip::python
