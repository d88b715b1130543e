// Parsing and validation of experiment files (format: twip/experiment/experiment.hpp).
#include <algorithm>
#include <filesystem>
#include <map>
#include <set>

#include "twip/errors.hpp"
#include "twip/io/table.hpp"
#include "twip/experiment/experiment.hpp"
#include "twip/experiment/run_plan.hpp"
#include "twip/io/robot_file.hpp"
#include "twip/io/strict_yaml.hpp"

namespace twip {
namespace {

namespace yaml_fields = twip::yaml;  // the reader moved to io/ (twip/io/strict_yaml.hpp)
using yaml_fields::Field;

/// Runs are streamed to runs.csv in bounded memory, but the report and twip merge read the
/// table whole (~1 KB per run in memory): the limit keeps that under about a gigabyte.
constexpr double kMaxRuns = 1e6;
constexpr const char* kTooManyRuns =
    "more than 1e6 runs (the limit: the report reads runs.csv whole, ~1 KB per run); split the "
    "study into several files";

State read_state(const Field& f) {
  std::set<std::string> keys(state_names().begin(), state_names().end());
  f.only_keys(keys);
  State y = State::Zero();
  for (int i = 0; i < 6; ++i) y[i] = f.number_or(state_names()[i], 0.0);
  return y;
}

Disturbance read_disturbance(const Field& f) {
  f.require_map();
  using Kind = Disturbance::Kind;
  static const std::map<std::string, Kind> kinds{{"force_pulse", Kind::force_pulse},
                                                 {"impulse", Kind::impulse},
                                                 {"torque_step", Kind::torque_step},
                                                 {"torque_pulse", Kind::torque_pulse}};
  const Field type = f.child("type");
  const auto kind = kinds.find(type.string());
  if (kind == kinds.end())
    type.fail("unknown disturbance; expected force_pulse, impulse, torque_step or torque_pulse");
  Disturbance d;
  d.kind = kind->second;
  d.t_s = f.child("t").number();
  switch (d.kind) {
    case Kind::force_pulse:
      f.only_keys({"type", "t", "duration", "force", "height"});
      d.duration_s = f.child("duration").number();
      d.force_N = f.child("force").number();
      d.height_m = f.number_or("height", 0.0);
      break;
    case Kind::impulse:
      f.only_keys({"type", "t", "impulse", "height", "width"});
      d.impulse_Ns = f.child("impulse").number();
      d.height_m = f.number_or("height", 0.0);
      d.duration_s = f.number_or("width", 1e-3);
      break;
    case Kind::torque_step:
      f.only_keys({"type", "t", "torque"});
      d.torque_Nm = f.child("torque").number();
      break;
    case Kind::torque_pulse:
      f.only_keys({"type", "t", "duration", "torque"});
      d.duration_s = f.child("duration").number();
      d.torque_Nm = f.child("torque").number();
      break;
  }
  return d;
}

Reference read_reference(const Field& f) {
  f.require_sequence();
  if (f.node.size() == 0) f.fail("needs at least one point");
  Reference ref;
  for (size_t i = 0; i < f.node.size(); ++i) {
    const Field p = f.item(i);
    p.only_keys({"t", "s", "v", "heading", "heading_rate"});
    ReferencePoint r;
    r.t_s = p.number_or("t", 0.0);
    r.s_m = p.number_or("s", 0.0);
    r.v_mps = p.number_or("v", 0.0);
    r.heading_rad = p.number_or("heading", 0.0);
    r.heading_rate_radps = p.number_or("heading_rate", 0.0);
    if (!(r.t_s >= 0.0)) p.child("t").fail("must be >= 0 s");
    if (i > 0 && !(r.t_s > ref.points.back().t_s))
      p.child("t").fail("reference times must increase");
    ref.points.push_back(r);
  }
  return ref;
}

Measurement read_measurement(const Field& f) {
  f.only_keys({"noise", "delay"});
  Measurement m;
  if (f.has("noise")) {
    const Field n = f.child("noise");
    n.only_keys(std::set<std::string>(state_names().begin(), state_names().end()));
    for (int i = 0; i < 6; ++i) m.noise_std[i] = n.number_or(state_names()[i], 0.0);
  }
  m.delay_s = f.number_or("delay", 0.0);
  return m;
}

NamedScenario read_scenario(const Field& f, const std::string& default_name) {
  NamedScenario named;
  named.name = default_name;
  Scenario& s = named.scenario;
  if (!f.node.IsDefined()) return named;
  f.only_keys({"name", "x0", "duration", "sample_dt", "stop_pitch", "max_saturated",
               "voltage_offset", "slope", "disturbances", "reference", "measurement"});
  named.name = f.string_or("name", default_name);
  if (named.name.empty() || named.name.find_first_of("/\\ ,\"") != std::string::npos)
    f.child("name").fail("needs a name without spaces, commas, quotes or slashes");
  if (f.has("x0")) s.initial_state = read_state(f.child("x0"));
  s.duration_s = f.number_or("duration", s.duration_s);
  s.output_period_s = f.number_or("sample_dt", s.output_period_s);
  s.stop_pitch_rad = f.number_or("stop_pitch", s.stop_pitch_rad);
  s.max_saturated_s = f.number_or("max_saturated", s.max_saturated_s);
  if (f.has("voltage_offset")) {
    const Field o = f.child("voltage_offset");
    o.only_keys({"R", "L", "from"});
    s.voltage_offset_V = Input(o.number_or("R", 0.0), o.number_or("L", 0.0));
    s.voltage_offset_from_s = o.number_or("from", 0.0);
  }
  s.ground_slope_rad = f.number_or("slope", 0.0);
  if (f.has("disturbances")) {
    const Field list = f.child("disturbances");
    list.require_sequence();
    for (size_t i = 0; i < list.node.size(); ++i)
      s.disturbances.push_back(read_disturbance(list.item(i)));
  }
  if (f.has("reference")) named.reference = read_reference(f.child("reference"));
  if (f.has("measurement")) s.measurement = read_measurement(f.child("measurement"));
  validate_scenario(s, f.file, f.path + ".");
  return named;
}

Eigen::Matrix<double, 2, 6> read_matrix_2x6(const Field& f) {
  f.require_sequence();
  if (f.node.size() != 2) f.fail("expected 2 rows of 6 numbers");
  Eigen::Matrix<double, 2, 6> m;
  for (size_t i = 0; i < 2; ++i) {
    const std::vector<double> row = f.item(i).numbers();
    if (row.size() != 6) f.item(i).fail("expected 6 numbers");
    for (int j = 0; j < 6; ++j) m(i, j) = row[j];
  }
  return m;
}

ControllerSpec read_controller(const Field& f) {
  f.only_keys({"name", "type", "design_model", "placement", "balance_poles", "heading_poles",
               "poles", "Q", "R", "eta", "C", "gains", "control_dt", "saturation",
               "boundary_layer", "reference"});
  ControllerSpec c;
  c.type = f.child("type").string();
  c.label = f.string_or("name", c.type);
  static const std::set<std::string> types{"none", "pp", "pismc", "lqr", "gains"};
  if (!types.count(c.type)) f.child("type").fail("unknown controller; expected none, pp, pismc, lqr or gains");
  c.design_model = f.string_or("design_model", "");
  if (!c.design_model.empty() &&
      std::find(model_names().begin(), model_names().end(), c.design_model) == model_names().end())
    f.child("design_model").fail("unknown model; expected " + one_of(model_names()));
  c.placement = f.string_or("placement", c.placement);
  if (c.placement != "decoupled" && c.placement != "slicot")
    f.child("placement").fail("expected decoupled or slicot");
  auto read_list = [&f](const std::string& key, size_t count, std::vector<double>& out) {
    if (!f.has(key)) return;
    out = f.child(key).numbers();
    if (out.size() != count) f.child(key).fail("needs " + std::to_string(count) + " numbers");
  };
  read_list("balance_poles", 4, c.balance_poles);
  read_list("heading_poles", 2, c.heading_poles);
  read_list("poles", 6, c.poles);
  read_list("Q", 6, c.lqr_q);
  read_list("R", 2, c.lqr_r);
  for (size_t i = 0; f.has("Q") && i < c.lqr_q.size(); ++i)
    if (!(c.lqr_q[i] >= 0)) f.child("Q").item(i).fail("LQR state weights must be >= 0");
  for (size_t i = 0; f.has("R") && i < c.lqr_r.size(); ++i)
    if (!(c.lqr_r[i] > 0)) f.child("R").item(i).fail("LQR input weights must be > 0");
  c.key_path = f.path;
  c.eta = f.number_or("eta", c.eta);
  if (f.has("C")) c.sliding_surface = read_matrix_2x6(f.child("C"));
  if (c.type == "gains") {
    const std::string gains = f.child("gains").string();
    c.gains_file = (std::filesystem::path(f.file).parent_path() / gains).string();
    try {
      read_gain_file(c.gains_file);
    } catch (const InputError& error) {
      f.child("gains").fail(std::string("cannot use the gain file: ") + error.what());
    }
  }
  c.options.sample_period_s = f.number_or("control_dt", 0.0);
  c.options.saturation_V = f.number_or("saturation", 0.0);
  c.options.boundary_layer = f.number_or("boundary_layer", 0.0);
  if (c.options.sample_period_s < 0) f.child("control_dt").fail("must be >= 0 s (0 = continuous)");
  if (c.options.saturation_V < 0) f.child("saturation").fail("must be >= 0 V (0 = none)");
  if (c.options.boundary_layer < 0) f.child("boundary_layer").fail("must be >= 0");
  if (!(c.eta > 0)) f.child("eta").fail("must be > 0");
  if (f.has("reference")) {
    const Field r = f.child("reference");
    r.only_keys({"s", "heading"});
    ReferencePoint p;
    p.s_m = r.number_or("s", 0.0);
    p.heading_rad = r.number_or("heading", 0.0);
    c.options.reference.points = {p};
  }
  return c;
}

/// The values of a sweep axis: exactly one of values, scale (times the nominal) or range+count.
std::vector<double> read_axis_values(const Field& f, const Experiment& e, const std::string& param) {
  const int forms = f.has("values") + f.has("scale") + f.has("range");
  if (forms != 1) f.fail("needs exactly one of values, scale or range (with count)");
  std::vector<double> values;
  if (f.has("values")) values = f.child("values").numbers();
  if (f.has("scale")) {
    const double nominal = parameter_value(param, e, f.path + ".param");
    for (double k : f.child("scale").numbers()) values.push_back(k * nominal);
  }
  if (f.has("range")) {
    const std::vector<double> r = f.child("range").numbers();
    if (r.size() != 2) f.child("range").fail("needs [low, high]");
    const long n = f.child("count").integer(2, 1000000);
    for (long k = 0; k < n; ++k) values.push_back(r[0] + (r[1] - r[0]) * k / (n - 1));
  } else if (f.has("count")) {
    f.child("count").fail("count belongs to range");
  }
  const std::string key = f.path + "." + (f.has("values") ? "values" : f.has("scale") ? "scale" : "range");
  if (values.empty()) f.child(key.substr(f.path.size() + 1)).fail("needs at least one value");
  return values;
}

/// Refuses a value that makes the nominal setup impossible, naming the key and the value.
void check_parameter_value(const Experiment& e, const std::string& param, double value,
                           const Field& where) {
  for (const NamedScenario& named : e.scenarios) {
    for (const ControllerSpec& nominal : e.controllers) {
      RobotParams robot = e.robot;
      Payload payload = e.payload;
      Scenario scenario = named.scenario;
      ControllerSpec controller = nominal;
      try {
        apply_parameter(param, value, robot, payload, scenario, controller.options, e.source,
                        where.path);
        if (payload.mass_kg < 0)
          throw InputError("payload.mass must be >= 0 kg");
        validate_robot_params(with_payload(robot, payload), "robot");
        validate_scenario(scenario, "scenario " + named.name);
        validate_controller_options(controller, "controller");
        if (scenario.measurement.active() && !(controller.options.sample_period_s > 0))
          throw InputError("scenario " + named.name + " with controller " + controller.label +
                           ": sensor noise and delay need a sampled controller (control_dt > 0)");
      } catch (const InputError& error) {
        throw input_error(e.source, where.path, format_number(value),
                          std::string("impossible value for ") + param + ": " + error.what());
      }
    }
  }
}

std::vector<SweepAxis> read_sweeps(const Field& f, const Experiment& e, bool random_sampling) {
  f.require_sequence();
  std::vector<SweepAxis> axes;
  for (size_t i = 0; i < f.node.size(); ++i) {
    const Field a = f.item(i);
    a.only_keys({"param", "values", "scale", "range", "count"});
    SweepAxis axis;
    axis.key_path = a.path;
    axis.param = a.child("param").string();
    parameter_value(axis.param, e, a.path + ".param");  // known name?
    for (const SweepAxis& other : axes)
      if (other.param == axis.param) a.child("param").fail("swept twice");
    axis.values = read_axis_values(a, e, axis.param);
    axes.push_back(axis);
  }
  // An oversized grid is refused before each of its values is checked (a million checks take
  // seconds); load_experiment repeats the check once sampling is known.
  double runs = static_cast<double>(e.scenarios.size() * e.controllers.size() * e.models.size());
  for (const SweepAxis& axis : axes) runs *= static_cast<double>(axis.values.size());
  if (!random_sampling && runs > kMaxRuns) f.fail(kTooManyRuns);
  for (size_t i = 0; i < axes.size(); ++i) {
    const Field a = f.item(i);
    const std::string form = a.has("values") ? "values" : a.has("scale") ? "scale" : "range";
    for (double v : axes[i].values) check_parameter_value(e, axes[i].param, v, a.child(form));
  }
  return axes;
}

Bisection read_bisection(const Field& f, const Experiment& e) {
  f.only_keys({"param", "low", "high", "tolerance", "max_iterations", "scenarios"});
  Bisection b;
  b.param = f.child("param").string();
  if (b.param.rfind("scenario.", 0) != 0 && b.param.rfind("controller.", 0) != 0)
    f.child("param").fail("bisection searches a scenario.* or controller.* parameter (sweep the robot)");
  b.low = f.child("low").number();
  b.high = f.child("high").number();
  if (!(b.high > b.low)) f.child("high").fail("must be > low");
  b.relative_tolerance = f.number_or("tolerance", b.relative_tolerance);
  if (!(b.relative_tolerance > 0 && b.relative_tolerance < 1))
    f.child("tolerance").fail("must be in (0, 1): relative width of the final bracket");
  if (f.has("max_iterations")) b.max_iterations = static_cast<int>(f.child("max_iterations").integer(1, 200));
  if (f.has("scenarios")) {
    const Field list = f.child("scenarios");
    list.require_sequence();
    for (size_t i = 0; i < list.node.size(); ++i) {
      const std::string name = list.item(i).string();
      if (std::none_of(e.scenarios.begin(), e.scenarios.end(),
                       [&](const NamedScenario& s) { return s.name == name; }))
        list.item(i).fail("no scenario of that name");
      b.scenarios.push_back(name);
    }
  }
  Experiment only = e;  // the bracket ends must be possible in every bisected scenario
  if (!b.scenarios.empty())
    only.scenarios.erase(std::remove_if(only.scenarios.begin(), only.scenarios.end(),
                                        [&](const NamedScenario& s) {
                                          return std::find(b.scenarios.begin(), b.scenarios.end(),
                                                           s.name) == b.scenarios.end();
                                        }),
                         only.scenarios.end());
  parameter_value(b.param, only, f.path + ".param");
  check_parameter_value(only, b.param, b.low, f.child("low"));
  check_parameter_value(only, b.param, b.high, f.child("high"));
  return b;
}

std::vector<Animation> read_animations(const Field& f, const Experiment& e) {
  f.require_sequence();
  std::vector<Animation> out;
  for (size_t i = 0; i < f.node.size(); ++i) {
    const Field a = f.item(i);
    a.only_keys({"scenario", "controller", "models", "file"});
    Animation anim;
    anim.scenario = a.string_or("scenario", e.scenarios.front().name);
    if (std::none_of(e.scenarios.begin(), e.scenarios.end(),
                     [&](const NamedScenario& s) { return s.name == anim.scenario; }))
      a.child("scenario").fail("no scenario of that name");
    anim.controller = a.child("controller").string();
    if (std::none_of(e.controllers.begin(), e.controllers.end(),
                     [&](const ControllerSpec& c) { return c.label == anim.controller; }))
      a.child("controller").fail("no controller of that name");
    const Field models = a.child("models");
    models.require_sequence();
    if (models.node.size() < 1 || models.node.size() > 2) models.fail("needs one or two models");
    for (size_t m = 0; m < models.node.size(); ++m) {
      const std::string name = models.item(m).string();
      if (std::find(e.models.begin(), e.models.end(), name) == e.models.end())
        models.item(m).fail("not one of the experiment's models");
      anim.models.push_back(name);
    }
    anim.file = a.child("file").string();
    if (anim.file.size() < 5 || anim.file.substr(anim.file.size() - 4) != ".gif" ||
        anim.file.find('/') != std::string::npos)
      a.child("file").fail("expected a file name ending in .gif (written in the output folder)");
    out.push_back(anim);
  }
  return out;
}

}  // namespace

Experiment load_experiment(const std::string& path, const std::vector<std::string>& overrides) {
  const Field root = yaml_fields::load_file(path);
  root.only_keys({"name", "description", "notes", "robot", "set", "payload", "models",
                  "model_options", "scenario", "scenarios", "controllers", "sweeps", "sampling",
                  "seed", "bisection", "trajectories", "animations", "pole_split_study",
                  "split_poles", "report"});
  Experiment e;
  e.source = path;
  e.name = root.child("name").string();
  e.description = root.string_or("description", "");
  e.notes = root.string_or("notes", "");
  const std::string robot = root.child("robot").string();
  const std::string robot_path = (std::filesystem::path(path).parent_path() / robot).string();
  try {
    e.robot = load_robot_params(robot_path);
  } catch (const InputError& error) {
    root.child("robot").fail(std::string("cannot use the robot file: ") + error.what());
  }
  std::vector<std::string> sets;
  if (root.has("set")) {
    const Field s = root.child("set");
    s.require_map();
    for (const auto& kv : s.node) {
      // load_file has refused non-scalar keys already.
      const std::string key = kv.first.Scalar();
      if (!kv.second.IsScalar()) s.child(key).fail("expected a number");
      if (kv.second.Tag() != "?")
        s.child(key).fail("expected a plain number (quoted or tagged values are strings)");
      sets.push_back(key + "=" + kv.second.Scalar());
    }
    e.robot = apply_param_overrides(e.robot, sets, path + ": set");
  }
  e.robot = apply_param_overrides(e.robot, overrides, "--set");
  if (root.has("payload")) {
    const Field p = root.child("payload");
    p.only_keys({"mass", "height"});
    e.payload.mass_kg = p.number_or("mass", 0.0);
    e.payload.height_m = p.number_or("height", 0.0);
    if (!(e.payload.mass_kg >= 0)) p.child("mass").fail("must be >= 0 kg");
    try {
      validate_robot_params(with_payload(e.robot, e.payload), "robot with the payload");
    } catch (const InputError& error) {
      p.fail(std::string("impossible payload: ") + error.what());
    }
  }

  const Field models = root.child("models");
  models.require_sequence();
  if (models.node.size() == 0) models.fail("needs at least one model");
  for (size_t i = 0; i < models.node.size(); ++i) {
    const std::string m = models.item(i).string();
    if (std::find(model_names().begin(), model_names().end(), m) == model_names().end())
      models.item(i).fail("unknown model; expected " + one_of(model_names()));
    if (std::find(e.models.begin(), e.models.end(), m) != e.models.end())
      models.item(i).fail("listed twice");
    e.models.push_back(m);
  }
  if (root.has("model_options")) {
    const Field o = root.child("model_options");
    o.only_keys({"accuracy", "constraint_tolerance", "max_step", "integrator"});
    e.model_options.accuracy = o.number_or("accuracy", e.model_options.accuracy);
    e.model_options.constraint_tolerance =
        o.number_or("constraint_tolerance", e.model_options.constraint_tolerance);
    e.model_options.max_step_s = o.number_or("max_step", e.model_options.max_step_s);
    e.model_options.integrator = o.string_or("integrator", e.model_options.integrator);
    for (const std::string& model : e.models)
      validate_model_options(e.model_options, path + ": model_options", model);
  }
  if (root.has("scenario") && root.has("scenarios"))
    root.child("scenarios").fail("give either scenario or scenarios, not both");
  if (root.has("scenarios")) {
    const Field list = root.child("scenarios");
    list.require_sequence();
    if (list.node.size() == 0) list.fail("needs at least one scenario");
    for (size_t i = 0; i < list.node.size(); ++i) {
      const Field item = list.item(i);
      item.require_map();
      if (!item.has("name")) item.child("name").fail("every scenario of a list needs a name");
      e.scenarios.push_back(read_scenario(item, ""));
      for (size_t j = 0; j < i; ++j)
        if (e.scenarios[j].name == e.scenarios[i].name) item.child("name").fail("duplicate scenario name");
    }
  } else {
    e.scenarios.push_back(read_scenario(root.child("scenario"), "default"));
  }
  const Field controllers = root.child("controllers");
  controllers.require_sequence();
  if (controllers.node.size() == 0) controllers.fail("needs at least one controller");
  for (size_t i = 0; i < controllers.node.size(); ++i) {
    e.controllers.push_back(read_controller(controllers.item(i)));
    const std::string& label = e.controllers[i].label;
    if (label.find_first_of("/\\ ,\"") != std::string::npos)
      controllers.item(i).child("name").fail("needs a name without spaces, commas, quotes or slashes");
    for (size_t j = 0; j < i; ++j)
      if (e.controllers[j].label == label)
        controllers.item(i).child("name").fail("duplicate controller name");
  }
  if (root.has("seed")) e.seed = static_cast<std::uint64_t>(root.child("seed").integer(0, 1L << 53));
  // Sampling first: read_sweeps refuses an oversized grid before checking its values.
  if (root.has("sampling")) {
    const Field s = root.child("sampling");
    s.only_keys({"mode", "count"});
    const std::string mode = s.child("mode").string();
    if (mode != "grid" && mode != "random") s.child("mode").fail("expected grid or random");
    e.random_sampling = mode == "random";
    if (e.random_sampling) e.random_count = s.child("count").integer(1, 10000000);
    else if (s.has("count")) s.child("count").fail("count belongs to mode: random");
  }
  if (root.has("sweeps")) e.sweeps = read_sweeps(root.child("sweeps"), e, e.random_sampling);
  if (e.random_sampling && e.sweeps.empty())
    root.child("sampling").fail("random sampling needs sweeps to draw from");
  // Sensor noise and delay need a sampled controller: refuse the pairing now instead of
  // recording each of its runs as an error (a control_dt sweep is checked value by value).
  const bool dt_swept = std::any_of(e.sweeps.begin(), e.sweeps.end(), [](const SweepAxis& a) {
    return a.param == "controller.control_dt";
  });
  for (size_t i = 0; i < e.scenarios.size() && !dt_swept; ++i) {
    if (!e.scenarios[i].scenario.measurement.active()) continue;
    for (const ControllerSpec& c : e.controllers)
      if (!(c.options.sample_period_s > 0))
        (root.has("scenarios") ? root.child("scenarios").item(i) : root.child("scenario"))
            .child("measurement")
            .fail("sensor noise and delay need a sampled controller (control_dt > 0); " +
                  c.key_path + " (" + c.label + ") is continuous");
  }
  const RunPlan plan(e);
  if (static_cast<double>(plan.point_count()) * e.scenarios.size() * e.controllers.size() *
          e.models.size() > kMaxRuns)
    (root.has("sampling") ? root.child("sampling") : root.child("sweeps")).fail(kTooManyRuns);
  if (root.has("bisection")) e.bisection = read_bisection(root.child("bisection"), e);
  e.save_trajectories = e.sweeps.empty();
  if (root.has("trajectories")) {
    const std::string t = root.child("trajectories").string();
    if (t != "all" && t != "none") root.child("trajectories").fail("expected all or none");
    e.save_trajectories = t == "all";
  }
  if (root.has("animations")) {
    e.animations = read_animations(root.child("animations"), e);
    if (!e.save_trajectories && !e.animations.empty())
      root.child("animations").fail("animations need trajectories: all");
  }
  if (root.has("pole_split_study")) {
    e.pole_split_study = root.child("pole_split_study").boolean();
    // Checked here, not after every run: the split study simulates continuous pp.
    if (e.pole_split_study && e.scenarios.front().scenario.measurement.active())
      root.child("pole_split_study")
          .fail("the split study runs continuous pp on the first scenario, whose measurement "
                "(noise, delay) needs a sampled controller");
  }
  if (root.has("split_poles")) {
    e.split_poles = root.child("split_poles").numbers();
    if (e.split_poles.size() != 6) root.child("split_poles").fail("needs 6 poles");
  }
  e.report = root.string_or("report", "study");
  if (e.report != "paper" && e.report != "study") root.child("report").fail("expected paper or study");
  if (e.report == "paper" && (e.scenarios.size() != 1 || !e.sweeps.empty()))
    root.child("report").fail("the paper report needs one scenario and no sweeps");
  return e;
}

}  // namespace twip
