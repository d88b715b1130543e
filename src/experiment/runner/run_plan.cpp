#include "twip/experiment/run_plan.hpp"

#include <cmath>
#include <map>
#include <stdexcept>

#include "twip/errors.hpp"
#include "twip/format.hpp"
#include "twip/experiment/disturbance_kinds.hpp"
#include "twip/io/table.hpp"
#include "twip/sim/noise.hpp"

namespace twip {
namespace {

using Slot = Parameter::Slot;
using Locate = Parameter::Locate;

/// A family's answer for a name: where its value lives in a target, and its unit.
struct Resolved {
  Locate locate;
  std::string unit;
  bool kind_parameter = false;
};

/// "reference[3].t" after "reference" => (3, "t"); index -1 when the form does not match.
std::pair<long, std::string> indexed_field(const std::string& rest, const std::string& list) {
  const std::string prefix = list + "[";
  if (rest.rfind(prefix, 0) != 0) return {-1, ""};
  const size_t close = rest.find("].", prefix.size());
  if (close == std::string::npos) return {-1, ""};
  const std::string digits = rest.substr(prefix.size(), close - prefix.size());
  if (digits.empty() || digits.find_first_not_of("0123456789") != std::string::npos ||
      digits.size() > 6)
    return {-1, ""};
  return {std::stol(digits), rest.substr(close + 2)};
}

/// `text` without `prefix`, or "" when it does not start with it.
std::string after(const std::string& text, const std::string& prefix) {
  return text.rfind(prefix, 0) == 0 ? text.substr(prefix.size()) : std::string();
}

constexpr const char* kStateUnits[6] = {"m", "m/s", "rad", "rad/s", "rad", "rad/s"};

int state_index(const std::string& name) {
  for (int i = 0; i < 6; ++i)
    if (state_names()[i] == name) return i;
  return -1;
}

/// The sweepable numbers of a scenario besides its indexed lists: `scenario.<key>`.
struct ScenarioNumber {
  const char* key;
  const char* unit;
  double& (*member)(Scenario&);
};
const std::vector<ScenarioNumber>& scenario_numbers() {
  static const std::vector<ScenarioNumber> numbers{
      {"measurement.delay", "s", [](Scenario& s) -> double& { return s.measurement.delay_s; }},
      {"duration", "s", [](Scenario& s) -> double& { return s.duration_s; }},
      {"slope", "rad", [](Scenario& s) -> double& { return s.ground_slope_rad; }},
      {"voltage_offset.R", "V", [](Scenario& s) -> double& { return s.voltage_offset_V[kVR]; }},
      {"voltage_offset.L", "V", [](Scenario& s) -> double& { return s.voltage_offset_V[kVL]; }}};
  return numbers;
}

/// The fields of a reference point: `scenario.reference[i].<field>`. An unset s or heading
/// is first set to its continuation, so its nominal value is the one the reference had there.
struct ReferenceField {
  const char* field;
  const char* unit;
  Slot (*slot)(Reference&, long index);
};
const std::vector<ReferenceField>& reference_fields() {
  static const std::vector<ReferenceField> fields{
      {"t", "s", [](Reference& r, long i) { return Slot{&r.points[i].t_s, nullptr}; }},
      {"s", "m",
       [](Reference& r, long i) {
         std::optional<double>& s = r.points[i].s_m;
         return Slot{&(s ? *s : s.emplace(r.position_at_point(i).first)), nullptr};
       }},
      {"v", "m/s", [](Reference& r, long i) { return Slot{&r.points[i].v_mps, nullptr}; }},
      {"heading", "rad",
       [](Reference& r, long i) {
         std::optional<double>& h = r.points[i].heading_rad;
         return Slot{&(h ? *h : h.emplace(r.position_at_point(i).second)), nullptr};
       }},
      {"heading_rate", "rad/s",
       [](Reference& r, long i) { return Slot{&r.points[i].heading_rate_radps, nullptr}; }},
      {"ramp", "", [](Reference& r, long i) { return Slot{nullptr, &r.points[i].ramp}; }}};
  return fields;
}

std::optional<Resolved> robot_family(const std::string& name) {
  const ParamField* f = find_robot_param(after(name, "robot."));
  if (!f) return std::nullopt;
  return Resolved{[member = f->member](const ParameterTarget& t, double&) {
                    return Slot{&(t.robot.*member), nullptr};
                  },
                  f->unit};
}

std::optional<Resolved> payload_family(const std::string& name) {
  if (name == "payload.mass")
    return Resolved{[](const ParameterTarget& t, double&) { return Slot{&t.payload.mass_kg, nullptr}; }, "kg"};
  if (name == "payload.height")
    return Resolved{[](const ParameterTarget& t, double&) { return Slot{&t.payload.height_m, nullptr}; }, "m"};
  return std::nullopt;
}

/// scenario.x0.<state>, scenario.measurement.noise.<state>.
std::optional<Resolved> state_family(const std::string& name) {
  for (const bool noise : {false, true}) {
    const int i = state_index(after(name, noise ? "scenario.measurement.noise." : "scenario.x0."));
    if (i < 0) continue;
    return Resolved{[i, noise](const ParameterTarget& t, double&) {
                      return Slot{noise ? &t.scenario.measurement.noise_std[i]
                                        : &t.scenario.initial_state[i],
                                  nullptr};
                    },
                    kStateUnits[i]};
  }
  return std::nullopt;
}

std::optional<Resolved> scenario_number_family(const std::string& name) {
  for (const ScenarioNumber& n : scenario_numbers())
    if (name == std::string("scenario.") + n.key)
      return Resolved{[member = n.member](const ParameterTarget& t, double&) {
                        return Slot{&member(t.scenario), nullptr};
                      },
                      n.unit};
  return std::nullopt;
}

/// scenario.disturbances[i].<field>: `t` or a key of some disturbance kind (the run's
/// disturbance i must be of a kind that has it).
std::optional<Resolved> disturbance_family(const std::string& name) {
  const auto [index, field] = indexed_field(after(name, "scenario."), "disturbances");
  if (index < 0) return std::nullopt;
  std::optional<std::string> unit;
  if (field == disturbance_start_key().name) unit = disturbance_start_key().unit;
  for (const DisturbanceKind& kind : disturbance_kinds())
    for (const DisturbanceKey& k : kind.keys)
      if (!unit && k.name == field) unit = k.unit;
  if (!unit) return std::nullopt;
  return Resolved{[index = index, field = field](const ParameterTarget& t, double&) -> Slot {
                    auto& list = t.scenario.disturbances;
                    if (index >= static_cast<long>(list.size())) return {};
                    Disturbance& d = list[index];
                    if (field == disturbance_start_key().name)
                      return {&(d.*disturbance_start_key().member), nullptr};
                    for (const DisturbanceKey& k : disturbance_kind(d.kind).keys)
                      if (field == k.name) return {&(d.*k.member), nullptr};
                    return {};
                  },
                  *unit};
}

/// scenario.reference[i].<field> of the reference the controller follows.
std::optional<Resolved> reference_family(const std::string& name) {
  const auto [index, field] = indexed_field(after(name, "scenario."), "reference");
  if (index < 0) return std::nullopt;
  for (const ReferenceField& f : reference_fields())
    if (field == f.field)
      return Resolved{[index = index, slot = f.slot](const ParameterTarget& t, double&) -> Slot {
                        Reference& r = t.controller.options.reference;
                        return index < static_cast<long>(r.points.size()) ? slot(r, index) : Slot{};
                      },
                      f.unit};
  return std::nullopt;
}

/// controller.control_dt|saturation, controller.design_point.*, or a kind's parameter: the
/// declarations (resolve_controller_parameter) say which names exist and their units.
std::optional<Resolved> controller_family(const std::string& name) {
  const std::string key = after(name, "controller.");
  if (key.empty()) return std::nullopt;
  std::optional<ControllerParameter> p = resolve_controller_parameter(key);
  if (!p) return std::nullopt;
  return Resolved{[locate = std::move(p->locate)](const ParameterTarget& t, double& scratch) {
                    return Slot{locate(t.controller, scratch), nullptr};
                  },
                  p->unit, p->of_some_kinds};
}

/// Every family of parameter names: its form for messages and its resolver.
struct Family {
  const char* form;
  std::optional<Resolved> (*resolve)(const std::string& name);
};
const std::vector<Family>& families() {
  static const std::vector<Family> all{
      {"robot.<model-file key>", robot_family},
      {"payload.mass|height", payload_family},
      {"scenario.x0.<state>, scenario.measurement.noise.<state>", state_family},
      {"scenario.measurement.delay|duration|slope|voltage_offset.R|L", scenario_number_family},
      {"scenario.disturbances[i].<field of that disturbance>", disturbance_family},
      {"scenario.reference[i].t|s|v|heading|heading_rate|ramp", reference_family},
      {"controller.control_dt|saturation or a parameter of the controllers' kinds "
       "(boundary_layer, eta, Q[i], R[i], poles[i], balance_poles[i], heading_poles[i], ...), "
       "or controller.design_point.v|heading_rate|slope",
       controller_family}};
  return all;
}

}  // namespace

const std::string& parameter_help() {
  static const std::string help = [] {
    std::vector<std::string> forms;
    for (const Family& f : families()) forms.emplace_back(f.form);
    std::string text = "unknown parameter; expected ";
    for (size_t i = 0; i < forms.size(); ++i)
      text += (i == 0 ? "" : i + 1 == forms.size() ? ", or " : ", ") + forms[i];
    return text;
  }();
  return help;
}

Parameter::Parameter(const std::string& name, const std::string& source, const std::string& key)
    : name_(name), source_(source), key_(key) {
  for (const Family& family : families())
    if (std::optional<Resolved> r = family.resolve(name)) {
      locate_ = std::move(r->locate);
      unit_ = std::move(r->unit);
      kind_parameter_ = r->kind_parameter;
      return;
    }
  throw input_error(source, key, name, parameter_help());
}

void Parameter::apply(double value, const ParameterTarget& target) const {
  double scratch = 0.0;
  const Slot slot = locate_(target, scratch);
  if (!slot)
    throw input_error(source_, key_, name_,
                      "this run has no such element (an index past the list, or a key of "
                      "another disturbance type)");
  if (!std::isfinite(value)) throw input_error(source_, key_, format_number(value), "must be finite");
  if (slot.number) {
    *slot.number = value;
  } else {
    if (value != 0.0 && value != 1.0)
      throw input_error(source_, key_, format_number(value), "must be 0 (false) or 1 (true)");
    *slot.flag = value == 1.0;
  }
}

std::optional<double> Parameter::value_in(const ParameterTarget& target) const {
  double scratch = 0.0;
  const Slot slot = locate_(target, scratch);
  if (!slot) return std::nullopt;
  return slot.number ? *slot.number : (*slot.flag ? 1.0 : 0.0);
}

bool Parameter::reaches(const ParameterTarget& target) const {
  double scratch = 0.0;
  const Slot slot = locate_(target, scratch);
  return slot && slot.number != &scratch;
}

std::uint64_t mix_seed(std::uint64_t seed, std::uint64_t counter) {
  using noise_detail::splitmix64;  // the noise generator's bijective mixer
  return splitmix64(splitmix64(seed) ^ counter);
}

double uniform01(std::uint64_t seed, std::uint64_t counter) {
  return static_cast<double>(mix_seed(seed, counter) >> 11) * 0x1.0p-53;
}

ControllerSpec controller_of(const Experiment& e, int scenario, int controller) {
  ControllerSpec spec = e.controllers[controller];
  if (e.scenarios[scenario].reference) spec.options.reference = *e.scenarios[scenario].reference;
  return spec;
}

namespace {

/// The nominal setup of scenario `scenario` and controller `controller`, as a target.
struct Nominal {
  RobotParams robot;
  Payload payload;
  Scenario scenario;
  ControllerSpec controller;
  Nominal(const Experiment& e, int s, int c)
      : robot(e.robot), payload(e.payload), scenario(e.scenarios[s].scenario),
        controller(controller_of(e, s, c)) {}
  ParameterTarget target() { return {robot, payload, scenario, controller}; }
};

/// The first controller of `e` whose own kind has parameter `p` (a kind's), else an
/// InputError naming `key`: a sweep that would change no controller is refused.
int controller_with(const Parameter& p, const Experiment& e, const std::string& key) {
  std::vector<std::string> kinds;
  for (size_t c = 0; c < e.controllers.size(); ++c) {
    Nominal n(e, 0, static_cast<int>(c));
    if (p.reaches(n.target())) return static_cast<int>(c);
    kinds.push_back(n.controller.type);
  }
  throw input_error(e.source, key, p.name(),
                    "no controller of this experiment has it (their kinds: " + one_of(kinds) +
                        "); it is a parameter of another controller kind, or its index is out "
                        "of range");
}

}  // namespace

double parameter_value(const std::string& name, const Experiment& e, const std::string& key) {
  const Parameter p(name, e.source, key);
  const int controller = p.kind_parameter() ? controller_with(p, e, key) : 0;
  double value = 0.0;
  for (size_t i = e.scenarios.size(); i-- > 0;) {  // every scenario must have it
    Nominal n(e, static_cast<int>(i), controller);
    const std::optional<double> v = p.value_in(n.target());
    if (!v)
      throw input_error(e.source, key, name,
                        parameter_help() + (e.scenarios.size() > 1 ? " (scenario " +
                                                                         e.scenarios[i].name +
                                                                         " has no such parameter)"
                                                                   : ""));
    value = *v;
  }
  return value;
}

std::string parameter_unit(const std::string& name) {
  try {
    return Parameter(name, "", "").unit();
  } catch (const InputError&) {
    return "";
  }
}

std::string parameter_label(const std::string& name) {
  const std::string unit = parameter_unit(name);
  return unit.empty() ? name : name + " (" + unit + ")";
}

RobotParams with_payload(const RobotParams& robot, const Payload& payload) {
  if (payload.mass_kg == 0.0) return robot;
  RobotParams r = robot;
  const double M = robot.chassis_mass, m = payload.mass_kg;
  const double l = robot.com_height, h = payload.height_m;
  r.chassis_mass = M + m;
  r.com_height = (M * l + m * h) / (M + m);
  const double shift = M * (l - r.com_height) * (l - r.com_height) +
                       m * (h - r.com_height) * (h - r.com_height);
  r.chassis_pitch_inertia += shift;
  r.chassis_roll_inertia += shift;
  return r;
}

RunPlan::RunPlan(const Experiment& experiment) : experiment_(&experiment) {
  for (const SweepAxis& axis : experiment.sweeps)
    axes_.emplace_back(axis.param, experiment.source, axis.key_path + ".param");
  for (const Bisection& b : experiment.bisections)
    bisections_.emplace_back(b.param, experiment.source, "bisection.param");
  if (experiment.random_sampling) {
    point_count_ = experiment.random_count;
  } else {
    for (const SweepAxis& axis : experiment.sweeps)
      point_count_ *= static_cast<long>(axis.values.size());
  }
}

long RunPlan::group_count() const {
  return point_count_ * static_cast<long>(experiment_->scenarios.size()) *
         static_cast<long>(experiment_->controllers.size());
}

RunGroup RunPlan::group(long index) const {
  const long controllers = static_cast<long>(experiment_->controllers.size());
  const long scenarios = static_cast<long>(experiment_->scenarios.size());
  RunGroup g;
  g.index = index;
  g.controller = static_cast<int>(index % controllers);
  g.scenario = static_cast<int>((index / controllers) % scenarios);
  g.point = index / (controllers * scenarios);
  // Noise depends on (seed, point, scenario) only: every controller and model of a point and
  // scenario sees the same sensor noise (common random numbers make comparisons sharper).
  g.seed = mix_seed(experiment_->seed, static_cast<std::uint64_t>(g.point * scenarios + g.scenario));
  return g;
}

std::vector<double> RunPlan::point_values(long point) const {
  const auto& axes = experiment_->sweeps;
  std::vector<double> values(axes.size());
  if (experiment_->random_sampling) {
    // Stream 2^32 + axis keeps sampling draws apart from the noise seeds.
    for (size_t a = 0; a < axes.size(); ++a) {
      const auto [lo, hi] = std::minmax_element(axes[a].values.begin(), axes[a].values.end());
      const double u = uniform01(mix_seed(experiment_->seed, (1ULL << 32) + a),
                                 static_cast<std::uint64_t>(point));
      values[a] = *lo + (*hi - *lo) * u;
    }
    return values;
  }
  long rest = point;
  for (size_t a = axes.size(); a-- > 0;) {
    const long n = static_cast<long>(axes[a].values.size());
    values[a] = axes[a].values[rest % n];
    rest /= n;
  }
  return values;
}

const Parameter& RunPlan::bisection_parameter(const Bisection& b) const {
  const auto index = static_cast<size_t>(&b - experiment_->bisections.data());
  if (index >= bisections_.size())
    throw std::invalid_argument("bisection_parameter: not a bisection of this plan's experiment");
  return bisections_[index];
}

RunSetup RunPlan::setup(const RunGroup& group) const {
  const Experiment& e = *experiment_;
  RunSetup s;
  s.robot = e.robot;
  s.scenario = e.scenarios[group.scenario].scenario;
  s.controller = controller_of(e, group.scenario, group.controller);
  Payload payload = e.payload;
  const std::vector<double> values = point_values(group.point);
  const ParameterTarget target{s.robot, payload, s.scenario, s.controller};
  for (size_t a = 0; a < values.size(); ++a) axes_[a].apply(values[a], target);
  s.robot = with_payload(s.robot, payload);
  validate_robot_params(s.robot, "run robot");
  s.scenario.measurement.seed = group.seed;
  validate_scenario(s.scenario, "run scenario");
  validate_controller_options(s.controller, "run controller");
  validate_reference(s.controller.options.reference, "run controller", "reference");
  return s;
}

}  // namespace twip
