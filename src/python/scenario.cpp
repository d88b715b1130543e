// simulate()'s keyword arguments => Scenario: x0, voltage_offset {R, L, from}, disturbances
// [{type, t, ...}] (the experiment file's disturbance table), measurement {noise, delay, seed}.
#include "scenario.hpp"

#include <algorithm>

#include <pybind11/stl.h>

#include "twip/errors.hpp"
#include "twip/experiment/disturbance_kinds.hpp"
#include "twip/format.hpp"

namespace twip::python {
namespace {

py::dict dict_of(const py::handle& value, const std::string& source, const std::string& key,
                 const std::vector<std::string>& keys) {
  if (!py::isinstance<py::dict>(value))
    throw input_error(source, key, repr_for_message(value), "expected a dict with keys " + one_of(keys));
  const py::dict out = value.cast<py::dict>();
  for (const auto& [name, item] : out) {
    const std::string text = py::str(name).cast<std::string>();
    if (std::find(keys.begin(), keys.end(), text) == keys.end())
      throw input_error(source, key, text, "unknown key; expected " + one_of(keys));
  }
  return out;
}

Disturbance disturbance_from(const py::handle& entry, const std::string& source,
                             const std::string& key) {
  std::vector<std::string> kinds;
  for (const DisturbanceKind& kind : disturbance_kinds()) kinds.push_back(kind.name);
  if (!py::isinstance<py::dict>(entry) || !entry.cast<py::dict>().contains("type"))
    throw input_error(source, key, repr_for_message(entry), "expected a dict {type: " + one_of(kinds) + ", t, ...}");
  const py::dict d = entry.cast<py::dict>();
  const std::string type = py::str(d["type"]).cast<std::string>();
  const auto kind = std::find_if(disturbance_kinds().begin(), disturbance_kinds().end(),
                                 [&](const DisturbanceKind& k) { return k.name == type; });
  if (kind == disturbance_kinds().end())
    throw input_error(source, key + ".type", type, "unknown disturbance; expected " + one_of(kinds));
  std::vector<DisturbanceKey> keys{disturbance_start_key()};
  keys.insert(keys.end(), kind->keys.begin(), kind->keys.end());
  std::vector<std::string> names{"type"};
  for (const DisturbanceKey& k : keys) names.push_back(k.name);
  dict_of(d, source, key, names);
  Disturbance out;
  out.kind = kind->kind;
  for (const DisturbanceKey& k : keys) {
    if (d.contains(k.name.c_str())) out.*(k.member) = number_from(d[k.name.c_str()], source, key + "." + k.name);
    else if (k.required) throw input_error(source, key + "." + k.name, "", "required");
  }
  return out;
}

Measurement measurement_from(const py::handle& value, const std::string& source) {
  Measurement out;
  const py::dict d = dict_of(value, source, "measurement", {"noise", "delay", "seed"});
  if (d.contains("noise")) out.noise_std = state_from(d["noise"], source, "measurement.noise");
  if (d.contains("delay")) out.delay_s = number_from(d["delay"], source, "measurement.delay");
  if (d.contains("seed")) {
    try {
      out.seed = d["seed"].cast<std::uint64_t>();
    } catch (const py::cast_error&) {
      throw input_error(source, "measurement.seed", repr_for_message(d["seed"]), "expected an integer >= 0");
    }
  }
  return out;
}

}  // namespace

Scenario scenario_from(const ScenarioArguments& a, const std::string& source) {
  Scenario s;
  if (!a.x0.is_none()) s.initial_state = state_from(a.x0, source, "x0");
  s.duration_s = a.duration;
  s.output_period_s = a.sample_dt;
  s.stop_pitch_rad = a.stop_pitch;
  s.max_saturated_s = a.max_saturated;
  s.ground_slope_rad = a.slope;
  s.divergence_rate_limit = a.divergence_rate_limit;
  if (!a.voltage_offset.is_none()) {
    const py::dict d = dict_of(a.voltage_offset, source, "voltage_offset", {"R", "L", "from"});
    const auto get = [&](const char* k) {
      return d.contains(k) ? number_from(d[k], source, std::string("voltage_offset.") + k) : 0.0;
    };
    s.voltage_offset_V = Input(get("R"), get("L"));
    s.voltage_offset_from_s = get("from");
  }
  if (!a.disturbances.is_none()) {
    size_t i = 0;
    for (const py::handle entry : a.disturbances)
      s.disturbances.push_back(disturbance_from(entry, source, "disturbances[" + std::to_string(i++) + "]"));
  }
  if (!a.measurement.is_none()) s.measurement = measurement_from(a.measurement, source);
  validate_scenario(s, source);
  return s;
}

}  // namespace twip::python
