#include <cmath>
#include <utility>

#include "twip/errors.hpp"
#include "twip/format.hpp"
#include "twip/sim/simulate.hpp"

namespace twip {

const char* to_string(Disturbance::Kind kind) {
  switch (kind) {
    case Disturbance::Kind::force_pulse: return "force_pulse";
    case Disturbance::Kind::impulse: return "impulse";
    case Disturbance::Kind::torque_step: return "torque_step";
    case Disturbance::Kind::torque_pulse: return "torque_pulse";
  }
  return "unknown";
}

bool Measurement::active() const {
  return (noise_std.array() != 0.0).any() || delay_s != 0.0;
}

double end_time(const Disturbance& d) {
  return d.kind == Disturbance::Kind::torque_step ? INFINITY : d.t_s + d.duration_s;
}

namespace {

bool carries_force(const Disturbance& d) {
  return d.kind == Disturbance::Kind::force_pulse || d.kind == Disturbance::Kind::impulse;
}

double force_of(const Disturbance& d) {
  return d.kind == Disturbance::Kind::impulse ? d.impulse_Ns / d.duration_s : d.force_N;
}

}  // namespace

ExternalLoad load_at(const std::vector<Disturbance>& disturbances, double t,
                     double ground_slope_rad) {
  ExternalLoad load;
  load.ground_slope_rad = ground_slope_rad;
  for (const Disturbance& d : disturbances) {
    if (!(d.t_s <= t && t < end_time(d))) continue;
    if (carries_force(d)) {
      load.force_N += force_of(d);
      load.force_height_m = d.height_m;  // validation: overlapping forces share one height
    } else {
      load.pitch_torque_Nm += d.torque_Nm;
    }
  }
  return load;
}

namespace {

/// Builds the InputError of one scenario field, named by the caller's KeyNamer.
struct FieldError {
  const std::string& source;
  const KeyNamer& key_of;
  InputError operator()(const std::string& field, const std::string& value,
                        const std::string& problem) const {
    return input_error(source, key_of(field), value, problem);
  }
};

void validate_run_limits(const Scenario& s, const FieldError& error) {
  if (!s.initial_state.allFinite())
    throw error("x0", "non-finite", "every initial state must be finite");
  if (!(s.duration_s > 0.0 && std::isfinite(s.duration_s)))
    throw error("duration", format_number(s.duration_s), "must be > 0 s and finite");
  if (!(s.output_period_s > 0.0 && std::isfinite(s.output_period_s)))
    throw error("sample_dt", format_number(s.output_period_s), "must be > 0 s");
  // A run keeps its samples in memory (~150 B each; a group keeps one run per model for the
  // comparison with full): 1e6 samples per run bound that to ~150 MB.
  if (s.duration_s / s.output_period_s > 1e6)
    throw error("sample_dt", format_number(s.output_period_s),
                "more than 1e6 output samples per run (the limit: ~150 MB in memory); "
                "choose a larger sample_dt or a shorter duration");
  if (!(s.stop_pitch_rad > 0.0 && s.stop_pitch_rad < M_PI))
    throw error("stop_pitch", format_number(s.stop_pitch_rad), "must be in (0, pi) rad");
  if (!(s.max_saturated_s >= 0.0 && std::isfinite(s.max_saturated_s)))
    throw error("max_saturated", format_number(s.max_saturated_s), "must be >= 0 s (0 = never stop)");
  if (!(s.divergence_rate_limit > 0.0))
    throw error("divergence_rate_limit", format_number(s.divergence_rate_limit), "must be > 0");
  if (!s.voltage_offset_V.allFinite() || !std::isfinite(s.voltage_offset_from_s))
    throw error("voltage_offset", "non-finite", "must be finite");
  if (!(std::abs(s.ground_slope_rad) < M_PI / 2))
    throw error("slope", format_number(s.ground_slope_rad), "must be finite with |slope| < pi/2 rad");
}

/// Disturbance i alone: a known kind, finite fields, t >= 0, a positive duration or width.
void validate_disturbance(const Disturbance& d, const std::string& name, const FieldError& error) {
  using Kind = Disturbance::Kind;
  if (d.kind != Kind::force_pulse && d.kind != Kind::impulse && d.kind != Kind::torque_step &&
      d.kind != Kind::torque_pulse)
    throw error(name + "type", std::to_string(static_cast<int>(d.kind)), "unknown disturbance kind");
  const std::string width = d.kind == Kind::impulse ? "width" : "duration";
  const std::pair<const char*, double> fields[] = {
      {"t", d.t_s},           {width.c_str(), d.duration_s}, {"force", d.force_N},
      {"impulse", d.impulse_Ns}, {"height", d.height_m},     {"torque", d.torque_Nm}};
  for (const auto& [field, value] : fields)
    if (!std::isfinite(value)) throw error(name + field, format_number(value), "must be finite");
  if (!(d.t_s >= 0.0)) throw error(name + "t", format_number(d.t_s), "must be >= 0 s");
  if (d.kind != Kind::torque_step && !(d.duration_s > 0.0))
    throw error(name + width, format_number(d.duration_s), "must be > 0 s");
}

void validate_disturbances(const std::vector<Disturbance>& disturbances, const FieldError& error) {
  if (disturbances.size() > kMaxDisturbances)
    throw error("disturbances", std::to_string(disturbances.size()) + " entries",
                "at most " + std::to_string(kMaxDisturbances) + " disturbances per scenario");
  for (size_t i = 0; i < disturbances.size(); ++i) {
    const Disturbance& d = disturbances[i];
    const std::string name = "disturbances[" + std::to_string(i) + "].";
    validate_disturbance(d, name, error);
    if (!carries_force(d)) continue;
    for (size_t j = 0; j < i; ++j) {  // one ExternalLoad carries one force point
      const Disturbance& e = disturbances[j];
      if (carries_force(e) && e.height_m != d.height_m && d.t_s < end_time(e) &&
          e.t_s < end_time(d))
        throw error(name + "height", format_number(d.height_m),
                    "overlaps in time with the force of disturbances[" + std::to_string(j) +
                        "] at another height (" + format_number(e.height_m) +
                        " m); overlapping forces must share one height");
    }
  }
}

void validate_measurement(const Measurement& m, const FieldError& error) {
  for (int i = 0; i < m.noise_std.size(); ++i)
    if (!(m.noise_std[i] >= 0.0 && std::isfinite(m.noise_std[i])))
      throw error("measurement.noise." + state_names()[i], format_number(m.noise_std[i]),
                  "must be >= 0 and finite (a standard deviation in the state's unit)");
  if (!(m.delay_s >= 0.0 && std::isfinite(m.delay_s)))
    throw error("measurement.delay", format_number(m.delay_s), "must be >= 0 s and finite");
}

}  // namespace

void validate_scenario(const Scenario& scenario, const std::string& source,
                       const KeyNamer& key_of) {
  const FieldError error{source, key_of};
  validate_run_limits(scenario, error);
  validate_disturbances(scenario.disturbances, error);
  validate_measurement(scenario.measurement, error);
  validate_excitation(scenario.excitation, source, key_of);
}

void validate_scenario(const Scenario& scenario, const std::string& source,
                       const std::string& key_prefix) {
  validate_scenario(scenario, source, [&key_prefix](const std::string& field) {
    return key_prefix + field;
  });
}

void validate_reference(const Reference& reference, const std::string& source,
                        const std::string& key_prefix) {
  if (reference.points.size() > kMaxReferencePoints)
    throw input_error(source, key_prefix, std::to_string(reference.points.size()) + " points",
                      "at most " + std::to_string(kMaxReferencePoints) + " reference points");
  for (size_t i = 0; i < reference.points.size(); ++i) {
    const ReferencePoint& p = reference.points[i];
    const std::string key = key_prefix + "[" + std::to_string(i) + "].";
    const std::pair<const char*, double> fields[] = {
        {"t", p.t_s}, {"s", p.s_m.value_or(0.0)}, {"v", p.v_mps},
        {"heading", p.heading_rad.value_or(0.0)}, {"heading_rate", p.heading_rate_radps}};
    for (const auto& [field, value] : fields)
      if (!std::isfinite(value)) throw input_error(source, key + field, format_number(value), "must be finite");
    if (!(p.t_s >= 0.0)) throw input_error(source, key + "t", format_number(p.t_s), "must be >= 0 s");
    if (i > 0 && !(p.t_s > reference.points[i - 1].t_s))
      throw input_error(source, key + "t", format_number(p.t_s),
                        "reference times must increase (the previous point is at " +
                            format_number(reference.points[i - 1].t_s) + " s)");
  }
}

}  // namespace twip
