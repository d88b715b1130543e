#include "experiment_schema.hpp"

#include <algorithm>

#include "../controller_kinds/kind.hpp"
#include "twip/experiment/disturbance_kinds.hpp"
#include "twip/io/file_names.hpp"

namespace twip::experiment_schema {
namespace {

using nlohmann::json;
using schema::Field;
using schema::Key;

json state_json(const State& y) {
  json j;
  for (int i = 0; i < 6; ++i) j[state_names()[i]] = y[i];
  return j;
}

/// A mapping of canonical state names to numbers (absent states are 0), or the list of all
/// six in canonical order.
State read_state(const Field& f) {
  State y = State::Zero();
  if (f.node.IsSequence()) {
    if (f.node.size() != 6)
      f.fail("expected 6 numbers [s, v, pitch, pitch_rate, heading, heading_rate] or a mapping "
             "by state name, got " + std::to_string(f.node.size()));
    for (int i = 0; i < 6; ++i) y[i] = f.item(static_cast<size_t>(i)).number();
    return y;
  }
  f.only_keys(std::set<std::string>(state_names().begin(), state_names().end()));
  for (int i = 0; i < 6; ++i) y[i] = f.number_or(state_names()[i], 0.0);
  return y;
}

template <class S>
Key<S> custom(std::string name, std::string unit, std::string doc,
              std::function<void(const Field&, S&)> read, std::function<json(const S&)> write) {
  return {std::move(name), std::move(unit), std::move(doc), false, std::move(read), std::move(write)};
}


Key<NamedScenario> voltage_offset_key() {
  return custom<NamedScenario>(
      "voltage_offset", "V, s", "{R, L, from}: volts added to the command from t = from",
      [](const Field& o, NamedScenario& n) {
        o.only_keys({"R", "L", "from"});
        n.scenario.voltage_offset_V = Input(o.number_or("R", 0.0), o.number_or("L", 0.0));
        n.scenario.voltage_offset_from_s = o.number_or("from", 0.0);
      },
      [](const NamedScenario& n) {
        const Scenario& s = n.scenario;
        return json{{"R", s.voltage_offset_V[kVR]}, {"L", s.voltage_offset_V[kVL]},
                    {"from", s.voltage_offset_from_s}};
      });
}

Key<NamedScenario> disturbances_key() {
  return custom<NamedScenario>(
      "disturbances", "", "list of disturbances (table below)",
      [](const Field& list, NamedScenario& n) {
        list.require_sequence();
        for (size_t i = 0; i < list.node.size(); ++i)
          n.scenario.disturbances.push_back(read_disturbance(list.item(i)));
      },
      [](const NamedScenario& n) {
        json d = json::array();
        for (const Disturbance& x : n.scenario.disturbances) d.push_back(disturbance_json(x));
        return d;
      });
}

/// A number member of the scenario.
Key<NamedScenario> scenario_number(std::string name, double Scenario::*member, std::string unit,
                                   std::string doc) {
  return custom<NamedScenario>(
      std::move(name), std::move(unit), std::move(doc),
      [member](const Field& f, NamedScenario& n) { n.scenario.*member = f.number(); },
      [member](const NamedScenario& n) { return json(n.scenario.*member); });
}

schema::Section<NamedScenario> make_scenario_keys() {
  using N = NamedScenario;
  return {
      custom<N>("name", "", "unique among the scenarios; A-Z a-z 0-9 . _ - + = @ only, not starting with '.'",
                [](const Field& f, N& n) {
                  n.name = f.string();
                  if (const std::string problem = file_name_problem(n.name); !problem.empty())
                    f.fail(problem);
                },
                [](const N& n) { return json(n.name); }),
      custom<N>("x0", "m, rad", "initial state by canonical state name (absent: 0), or all six as a list in canonical order",
                [](const Field& f, N& n) { n.scenario.initial_state = read_state(f); },
                [](const N& n) { return state_json(n.scenario.initial_state); }),
      scenario_number("duration", &Scenario::duration_s, "s", "simulated time"),
      scenario_number("sample_dt", &Scenario::output_period_s, "s", "output sample period"),
      scenario_number("stop_pitch", &Scenario::stop_pitch_rad, "rad", "beyond this the robot fell"),
      scenario_number("max_saturated", &Scenario::max_saturated_s, "s",
                      "at the supply limit this long => status saturated (0: never)"),
      voltage_offset_key(),
      scenario_number("slope", &Scenario::ground_slope_rad, "rad", "ground rises along +x"),
      disturbances_key(),
      custom<N>("reference", "m, rad", "reference points (table below): continuous s and heading, v and heading_rate "
                "stepping or ramping; replaces "
                "every controller's reference",
                [](const Field& f, N& n) { n.reference = read_reference(f); },
                [](const N& n) { return n.reference ? reference_json(*n.reference) : json(nullptr); }),
      custom<N>("measurement", "", "sensor noise and delay (table below); sampled controllers only",
                [](const Field& f, N& n) {
                  f.only_keys(schema::names(measurement_keys()));
                  schema::read(f, measurement_keys(), n.scenario.measurement);
                },
                [](const N& n) { return schema::to_json(measurement_keys(), n.scenario.measurement); }),
      custom<N>("excitation", "", "an identification excitation added to the command (table below); "
                "sampled controllers only",
                [](const Field& f, N& n) {
                  f.only_keys(schema::names(excitation_keys()));
                  schema::read(f, excitation_keys(), n.scenario.excitation);
                },
                [](const N& n) { return schema::to_json(excitation_keys(), n.scenario.excitation); }),
  };
}

}  // namespace

const schema::Section<NamedScenario>& scenario_keys() {
  static const schema::Section<NamedScenario> keys = make_scenario_keys();
  return keys;
}

const schema::Section<Measurement>& measurement_keys() {
  static const schema::Section<Measurement> keys{
      custom<Measurement>("noise", "state units", "standard deviation by state name (absent: 0)",
                          [](const Field& f, Measurement& m) { m.noise_std = read_state(f); },
                          [](const Measurement& m) { return state_json(m.noise_std); }),
      schema::number<Measurement>("delay", &Measurement::delay_s, "s",
                                  "the controller sees the state measured this long ago")};
  return keys;
}

const schema::Section<Excitation>& excitation_keys() {
  using E = Excitation;
  static const schema::Section<E> keys{
      schema::text<E>("type", &E::type, "none, prbs (pseudo-random binary) or multisine"),
      schema::number<E>("amplitude", &E::amplitude_V, "V", "bound of the added voltage on each motor"),
      schema::number<E>("bit_period", &E::bit_period_s, "s", "prbs: each bit held this long"),
      schema::number<E>("f_min", &E::f_min_Hz, "Hz", "multisine: lowest tone"),
      schema::number<E>("f_max", &E::f_max_Hz, "Hz", "multisine: highest tone"),
      schema::whole_number<E>("tones", &E::tones, 1, 100, "multisine: tones, log-spaced f_min..f_max"),
      schema::whole_number<E>("seed", &E::seed, 0, 2147483647, "the bits or phases: same seed, same signal"),
      schema::number<E>("from", &E::from_s, "s", "added from this time on")};
  return keys;
}

namespace {

/// An optional number of a reference point: unset = continue from the previous segment.
Key<ReferencePoint> continued(std::string name, std::optional<double> ReferencePoint::*member,
                              std::string unit, std::string doc) {
  return custom<ReferencePoint>(
      std::move(name), std::move(unit), std::move(doc),
      [member](const Field& f, ReferencePoint& r) { r.*member = f.number(); },
      [member](const ReferencePoint& r) { return r.*member ? json(*(r.*member)) : json(nullptr); });
}

}  // namespace

const schema::Section<ReferencePoint>& reference_point_keys() {
  using R = ReferencePoint;
  static const schema::Section<R> keys{
      schema::number<R>("t", &R::t_s, "s", "from this time on (>= 0, increasing)"),
      continued("s", &R::s_m, "m", "position at t (a step to it); null = continue from the "
                "previous segment (continuous)"),
      schema::number<R>("v", &R::v_mps, "m/s", "speed from t on (a step at t, unless `ramp`)"),
      continued("heading", &R::heading_rad, "rad", "heading at t (a step to it); null = continue "
                "from the previous segment (continuous)"),
      schema::number<R>("heading_rate", &R::heading_rate_radps, "rad/s",
                        "heading rate from t on (a step at t, unless `ramp`)"),
      custom<R>("ramp", "", "true: v and heading_rate change linearly from the previous point's "
                "values (rest at t = 0 for the first point) to this point's at t, so s and "
                "heading are quadratic in between; false: they step at t",
                [](const Field& f, R& r) { r.ramp = f.boolean(); },
                [](const R& r) { return json(r.ramp); })};
  return keys;
}

json reference_json(const Reference& r) {
  json points = json::array();
  for (const ReferencePoint& p : r.points) points.push_back(schema::to_json(reference_point_keys(), p));
  return points;
}

Reference read_reference(const Field& f) {
  f.require_sequence();
  if (f.node.size() == 0) f.fail("needs at least one point");
  Reference ref;
  for (size_t i = 0; i < f.node.size(); ++i) {
    const Field p = f.item(i);
    p.only_keys(schema::names(reference_point_keys()));
    ReferencePoint r;
    schema::read(p, reference_point_keys(), r);
    if (!(r.t_s >= 0.0)) p.child("t").fail("must be >= 0 s");
    if (i > 0 && !(r.t_s > ref.points.back().t_s))
      p.child("t").fail("reference times must increase");
    ref.points.push_back(r);
  }
  return ref;
}

Disturbance read_disturbance(const Field& f) {
  f.require_map();
  const Field type = f.child("type");
  const std::string name = type.string();
  const auto& kinds = disturbance_kinds();
  const auto row = std::find_if(kinds.begin(), kinds.end(),
                                [&](const DisturbanceKind& k) { return k.name == name; });
  if (row == kinds.end()) {
    std::vector<std::string> names;
    for (const DisturbanceKind& k : kinds) names.push_back(k.name);
    type.fail("unknown disturbance; expected " + one_of(names));
  }
  Disturbance d;
  d.kind = row->kind;
  d.*disturbance_start_key().member = f.child(disturbance_start_key().name).number();
  std::set<std::string> allowed{"type", disturbance_start_key().name};
  for (const DisturbanceKey& k : row->keys) allowed.insert(k.name);
  f.only_keys(allowed);
  for (const DisturbanceKey& k : row->keys)
    if (k.required || f.has(k.name)) d.*k.member = f.child(k.name).number();
  return d;
}

json disturbance_json(const Disturbance& d) {
  json j{{"type", disturbance_kind(d.kind).name}};
  for (const DisturbanceKey& k : disturbance_members()) j[k.name] = d.*k.member;
  return j;
}

}  // namespace twip::experiment_schema
