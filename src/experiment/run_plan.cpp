#include "twip/experiment/run_plan.hpp"

#include <cmath>
#include <map>

#include "twip/errors.hpp"
#include "twip/format.hpp"
#include "twip/experiment/disturbance_kinds.hpp"
#include "twip/io/table.hpp"
#include "twip/sim/noise.hpp"

namespace twip {
namespace {

int state_index(const std::string& name) {
  for (int i = 0; i < 6; ++i)
    if (state_names()[i] == name) return i;
  return -1;
}

/// "disturbances[3].impulse" => (3, "impulse") for list "disturbances"; index -1 when the
/// form does not match.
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

/// Where a parameter's value lives: a number, or a flag (0 or 1) such as a reference's ramp.
struct Slot {
  double* number = nullptr;
  bool* flag = nullptr;
  explicit operator bool() const { return number || flag; }
};

/// `reference[i].<field>` of the reference the controller follows. An unset s or heading is
/// first set to its continuation, so its nominal value is the one the reference had there.
Slot reference_slot(const std::string& key, Reference& reference) {
  const auto [index, field] = indexed_field(key, "reference");
  if (index < 0 || index >= static_cast<long>(reference.points.size())) return {};
  ReferencePoint& p = reference.points[index];
  const auto [s, heading] = reference.position_at_point(index);
  if (field == "t") return {&p.t_s, nullptr};
  if (field == "v") return {&p.v_mps, nullptr};
  if (field == "heading_rate") return {&p.heading_rate_radps, nullptr};
  if (field == "ramp") return {nullptr, &p.ramp};
  if (field == "s") return {&(p.s_m ? *p.s_m : p.s_m.emplace(s)), nullptr};
  if (field == "heading") return {&(p.heading_rad ? *p.heading_rad : p.heading_rad.emplace(heading)), nullptr};
  return {};
}

/// `disturbances[i].<field>` of the scenario.
double* disturbance_slot(const std::string& key, Scenario& scenario) {
  const auto [index, field] = indexed_field(key, "disturbances");
  if (index < 0 || index >= static_cast<long>(scenario.disturbances.size())) return nullptr;
  Disturbance& d = scenario.disturbances[index];
  if (field == disturbance_start_key().name) return &(d.*disturbance_start_key().member);
  for (const DisturbanceKey& k : disturbance_kind(d.kind).keys)
    if (field == k.name) return &(d.*k.member);
  return nullptr;
}

/// The double a parameter name designates inside the setup, or nullptr if there is none.
double* scenario_slot(const std::string& key, Scenario& scenario) {
  auto after = [&key](const std::string& prefix) -> std::string {
    return key.rfind(prefix, 0) == 0 ? key.substr(prefix.size()) : std::string();
  };
  if (const std::string s = after("x0."); !s.empty())
    return state_index(s) >= 0 ? &scenario.initial_state[state_index(s)] : nullptr;
  if (const std::string s = after("measurement.noise."); !s.empty())
    return state_index(s) >= 0 ? &scenario.measurement.noise_std[state_index(s)] : nullptr;
  if (key == "measurement.delay") return &scenario.measurement.delay_s;
  if (key == "duration") return &scenario.duration_s;
  if (key == "slope") return &scenario.ground_slope_rad;
  if (key == "voltage_offset.R") return &scenario.voltage_offset_V[kVR];
  if (key == "voltage_offset.L") return &scenario.voltage_offset_V[kVL];
  return disturbance_slot(key, scenario);
}

/// The value a parameter name designates inside the setup, or none.
/// `scratch` holds a controller kind's parameter on a controller of another kind.
Slot parameter_slot(const std::string& name, RobotParams& robot, Payload& payload,
                    Scenario& scenario, ControllerSpec& controller, double& scratch) {
  auto after = [&name](const std::string& prefix) -> std::string {
    return name.rfind(prefix, 0) == 0 ? name.substr(prefix.size()) : std::string();
  };
  if (const std::string key = after("robot."); !key.empty()) {
    for (const ParamField& f : robot_param_fields())
      if (key == f.key) return {&(robot.*f.member), nullptr};
    return {};
  }
  if (name == "payload.mass") return {&payload.mass_kg, nullptr};
  if (name == "payload.height") return {&payload.height_m, nullptr};
  if (const std::string key = after("controller."); !key.empty())
    return {controller_parameter(controller, key, scratch), nullptr};
  const std::string key = after("scenario.");
  if (key.empty()) return {};
  if (key.rfind("reference[", 0) == 0) return reference_slot(key, controller.options.reference);
  return {scenario_slot(key, scenario), nullptr};
}

const char* kParameterHelp =
    "unknown parameter; expected robot.<model-file key>, payload.mass|height, "
    "scenario.x0.<state>, scenario.measurement.noise.<state>, scenario.measurement.delay, scenario.duration|slope|voltage_offset.R|L, "
    "scenario.disturbances[i].<field of that disturbance>, "
    "scenario.reference[i].t|s|v|heading|heading_rate|ramp, or controller.control_dt|saturation "
    "or a parameter of the controllers' kinds (boundary_layer, eta, Q[i], R[i], poles[i], "
    "balance_poles[i], heading_poles[i]), or controller.design_point.v|heading_rate|slope";

}  // namespace

std::uint64_t mix_seed(std::uint64_t seed, std::uint64_t counter) {
  using noise_detail::splitmix64;  // the noise generator's bijective mixer
  return splitmix64(splitmix64(seed) ^ counter);
}

double uniform01(std::uint64_t seed, std::uint64_t counter) {
  return static_cast<double>(mix_seed(seed, counter) >> 11) * 0x1.0p-53;
}

void apply_parameter(const std::string& name, double value, RobotParams& robot, Payload& payload,
                     Scenario& scenario, ControllerSpec& controller, const std::string& source,
                     const std::string& key) {
  double scratch = 0.0;
  const Slot slot = parameter_slot(name, robot, payload, scenario, controller, scratch);
  if (!slot) throw input_error(source, key, name, kParameterHelp);
  if (!std::isfinite(value)) throw input_error(source, key, format_number(value), "must be finite");
  if (slot.number) {
    *slot.number = value;
  } else {
    if (value != 0.0 && value != 1.0)
      throw input_error(source, key, format_number(value), "must be 0 (false) or 1 (true)");
    *slot.flag = value == 1.0;
  }
}

ControllerSpec controller_of(const Experiment& e, int scenario, int controller) {
  ControllerSpec spec = e.controllers[controller];
  if (e.scenarios[scenario].reference) spec.options.reference = *e.scenarios[scenario].reference;
  return spec;
}

namespace {

/// The first controller of `e` whose own kind has parameter `name` (a controller.* name of a
/// kind), else an InputError naming `key`: a sweep that would change no controller is refused.
int controller_with(const std::string& name, const Experiment& e, const std::string& key) {
  std::vector<std::string> kinds;
  for (size_t c = 0; c < e.controllers.size(); ++c) {
    ControllerSpec spec = e.controllers[c];
    double scratch = 0.0;
    const double* slot = controller_parameter(spec, name.substr(11), scratch);
    if (!slot) return 0;  // unknown everywhere: parameter_value reports it
    if (slot != &scratch) return static_cast<int>(c);
    kinds.push_back(spec.type);
  }
  throw input_error(e.source, key, name,
                    "no controller of this experiment has it (their kinds: " + one_of(kinds) +
                        "); it is a parameter of another controller kind, or its index is out "
                        "of range");
}

}  // namespace

double parameter_value(const std::string& name, const Experiment& e, const std::string& key) {
  const bool kind_parameter = name.rfind("controller.", 0) == 0 &&
                              name != "controller.control_dt" && name != "controller.saturation";
  const int controller = kind_parameter ? controller_with(name, e, key) : 0;
  double value = 0.0;
  for (size_t i = e.scenarios.size(); i-- > 0;) {  // every scenario must have it
    RobotParams robot = e.robot;
    Payload payload = e.payload;
    Scenario scenario = e.scenarios[i].scenario;
    ControllerSpec spec = controller_of(e, static_cast<int>(i), controller);
    double scratch = 0.0;
    const Slot slot = parameter_slot(name, robot, payload, scenario, spec, scratch);
    if (!slot)
      throw input_error(e.source, key, name,
                        std::string(kParameterHelp) +
                            (e.scenarios.size() > 1 ? " (scenario " + e.scenarios[i].name +
                                                          " has no such parameter)"
                                                    : ""));
    value = slot.number ? *slot.number : (*slot.flag ? 1.0 : 0.0);
  }
  return value;
}

std::string parameter_unit(const std::string& name) {
  static const char* const state_units[6] = {"m", "m/s", "rad", "rad/s", "rad", "rad/s"};
  auto after = [&name](const std::string& prefix) -> std::string {
    return name.rfind(prefix, 0) == 0 ? name.substr(prefix.size()) : std::string();
  };
  auto field_of = [](const std::string& key) { return key.substr(key.find("].") + 2); };
  if (const std::string key = after("robot."); !key.empty()) {
    const ParamField* f = find_robot_param(key);
    return f ? f->unit : "";
  }
  if (name == "payload.mass") return "kg";
  if (name == "payload.height") return "m";
  for (const char* prefix : {"scenario.x0.", "scenario.measurement.noise."})
    if (const std::string s = after(prefix); !s.empty())
      return state_index(s) >= 0 ? state_units[state_index(s)] : "";
  const std::map<std::string, std::string> units{
      {"scenario.measurement.delay", "s"}, {"scenario.duration", "s"}, {"scenario.slope", "rad"},
      {"scenario.voltage_offset.R", "V"}, {"scenario.voltage_offset.L", "V"},
      {"controller.control_dt", "s"}, {"controller.saturation", "V"}, {"controller.eta", "1/s"},
      {"controller.design_point.v", "m/s"}, {"controller.design_point.heading_rate", "rad/s"},
      {"controller.design_point.slope", "rad"}};
  if (const auto it = units.find(name); it != units.end()) return it->second;
  if (after("scenario.reference[").size()) {
    const std::map<std::string, std::string> reference{
        {"t", "s"}, {"s", "m"}, {"v", "m/s"}, {"heading", "rad"}, {"heading_rate", "rad/s"}};
    const auto it = reference.find(field_of(name));
    return it != reference.end() ? it->second : "";
  }
  if (after("scenario.disturbances[").size()) {
    const std::string field = field_of(name);
    if (field == disturbance_start_key().name) return disturbance_start_key().unit;
    for (const DisturbanceKind& kind : disturbance_kinds())
      for (const DisturbanceKey& k : kind.keys)
        if (k.name == field) return k.unit;
  }
  if (name.find("poles[") != std::string::npos) return "1/s";
  return "";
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

RunSetup RunPlan::setup(const RunGroup& group) const {
  const Experiment& e = *experiment_;
  RunSetup s;
  s.robot = e.robot;
  s.scenario = e.scenarios[group.scenario].scenario;
  s.controller = controller_of(e, group.scenario, group.controller);
  Payload payload = e.payload;
  const std::vector<double> values = point_values(group.point);
  for (size_t a = 0; a < values.size(); ++a)
    apply_parameter(e.sweeps[a].param, values[a], s.robot, payload, s.scenario, s.controller,
                    e.source, e.sweeps[a].key_path + ".param");
  s.robot = with_payload(s.robot, payload);
  validate_robot_params(s.robot, "run robot");
  s.scenario.measurement.seed = group.seed;
  validate_scenario(s.scenario, "run scenario");
  validate_controller_options(s.controller, "run controller");
  validate_reference(s.controller.options.reference, "run controller", "reference");
  return s;
}

}  // namespace twip
