#include "twip/experiment/run_plan.hpp"

#include <cmath>

#include "twip/errors.hpp"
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

/// "disturbances[3].impulse" => (3, "impulse"); index -1 when the form does not match.
std::pair<long, std::string> indexed_field(const std::string& rest) {
  const std::string prefix = "disturbances[";
  if (rest.rfind(prefix, 0) != 0) return {-1, ""};
  const size_t close = rest.find("].", prefix.size());
  if (close == std::string::npos) return {-1, ""};
  const std::string digits = rest.substr(prefix.size(), close - prefix.size());
  if (digits.empty() || digits.find_first_not_of("0123456789") != std::string::npos ||
      digits.size() > 6)
    return {-1, ""};
  return {std::stol(digits), rest.substr(close + 2)};
}

/// The double a parameter name designates inside the setup, or nullptr if there is none.
/// `scratch` holds a controller kind's parameter on a controller of another kind.
double* parameter_slot(const std::string& name, RobotParams& robot, Payload& payload,
                       Scenario& scenario, ControllerSpec& controller, double& scratch) {
  auto after = [&name](const std::string& prefix) -> std::string {
    return name.rfind(prefix, 0) == 0 ? name.substr(prefix.size()) : std::string();
  };
  if (const std::string key = after("robot."); !key.empty()) {
    for (const ParamField& f : robot_param_fields())
      if (key == f.key) return &(robot.*f.member);
    return nullptr;
  }
  if (name == "payload.mass") return &payload.mass_kg;
  if (name == "payload.height") return &payload.height_m;
  if (const std::string key = after("controller."); !key.empty())
    return controller_parameter(controller, key, scratch);
  const std::string key = after("scenario.");
  if (key.empty()) return nullptr;
  if (const std::string s = after("scenario.x0."); !s.empty())
    return state_index(s) >= 0 ? &scenario.initial_state[state_index(s)] : nullptr;
  if (const std::string s = after("scenario.measurement.noise."); !s.empty())
    return state_index(s) >= 0 ? &scenario.measurement.noise_std[state_index(s)] : nullptr;
  if (key == "measurement.delay") return &scenario.measurement.delay_s;
  if (key == "duration") return &scenario.duration_s;
  if (key == "slope") return &scenario.ground_slope_rad;
  if (key == "voltage_offset.R") return &scenario.voltage_offset_V[kVR];
  if (key == "voltage_offset.L") return &scenario.voltage_offset_V[kVL];
  const auto [index, field] = indexed_field(key);
  if (index < 0 || index >= static_cast<long>(scenario.disturbances.size())) return nullptr;
  Disturbance& d = scenario.disturbances[index];
  if (field == disturbance_start_key().name) return &(d.*disturbance_start_key().member);
  for (const DisturbanceKey& k : disturbance_kind(d.kind).keys)
    if (field == k.name) return &(d.*k.member);
  return nullptr;
}

const char* kParameterHelp =
    "unknown parameter; expected robot.<model-file key>, payload.mass|height, "
    "scenario.x0.<state>, scenario.measurement.noise.<state>, scenario.measurement.delay, scenario.duration|slope|voltage_offset.R|L, "
    "scenario.disturbances[i].<field of that disturbance>, or "
    "controller.control_dt|saturation|boundary_layer";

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
  double* slot = parameter_slot(name, robot, payload, scenario, controller, scratch);
  if (!slot) throw input_error(source, key, name, kParameterHelp);
  if (!std::isfinite(value)) throw input_error(source, key, format_number(value), "must be finite");
  *slot = value;
}

double parameter_value(const std::string& name, const Experiment& e, const std::string& key) {
  double value = 0.0;
  for (size_t i = e.scenarios.size(); i-- > 0;) {  // every scenario must have it
    RobotParams robot = e.robot;
    Payload payload = e.payload;
    Scenario scenario = e.scenarios[i].scenario;
    ControllerSpec controller = e.controllers.front();
    double scratch = 0.0;
    const double* slot = parameter_slot(name, robot, payload, scenario, controller, scratch);
    if (!slot)
      throw input_error(e.source, key, name,
                        std::string(kParameterHelp) +
                            (e.scenarios.size() > 1 ? " (scenario " + e.scenarios[i].name +
                                                          " has no such parameter)"
                                                    : ""));
    value = *slot;
  }
  return value;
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
  s.controller = e.controllers[group.controller];
  if (e.scenarios[group.scenario].reference)
    s.controller.options.reference = *e.scenarios[group.scenario].reference;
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
  return s;
}

}  // namespace twip
