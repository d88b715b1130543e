// Parsing and validation of experiment files (format: twip/experiment/experiment.hpp).
#include <algorithm>
#include <filesystem>
#include <map>
#include <set>

#include "twip/errors.hpp"
#include "twip/experiment/experiment.hpp"
#include "yaml_fields.hpp"

namespace twip {
namespace {

using yaml_fields::Field;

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

Scenario read_scenario(const Field& f) {
  Scenario s;
  if (!f.node.IsDefined()) return s;
  f.only_keys({"x0", "duration", "sample_dt", "stop_pitch", "voltage_offset", "slope",
               "disturbances"});
  if (f.has("x0")) s.initial_state = read_state(f.child("x0"));
  s.duration_s = f.number_or("duration", s.duration_s);
  s.output_period_s = f.number_or("sample_dt", s.output_period_s);
  s.stop_pitch_rad = f.number_or("stop_pitch", s.stop_pitch_rad);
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
  validate_scenario(s, f.file, f.path + ".");
  return s;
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
    f.child("design_model").fail("unknown model; expected paper, reduced or full");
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

}  // namespace

Experiment load_experiment(const std::string& path, const std::vector<std::string>& overrides) {
  const Field root = yaml_fields::load_file(path);
  root.only_keys({"name", "description", "robot", "set", "models", "model_options", "scenario",
                  "controllers", "pole_split_study", "split_poles", "report"});
  Experiment e;
  e.source = path;
  e.name = root.child("name").string();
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
      // as<std::string>() would throw YAML::BadConversion for a list or mapping.
      if (!kv.first.IsScalar())
        Field{kv.first, s.path, s.file}.fail("expected parameter names as keys");
      const Field value{kv.second, s.path + "." + kv.first.Scalar(), s.file};
      if (!kv.second.IsScalar()) value.fail("expected a number");
      sets.push_back(kv.first.Scalar() + "=" + kv.second.Scalar());
    }
    e.robot = apply_param_overrides(e.robot, sets, path + ": set");
  }
  e.robot = apply_param_overrides(e.robot, overrides, "--set");

  const Field models = root.child("models");
  models.require_sequence();
  if (models.node.size() == 0) models.fail("needs at least one model");
  for (size_t i = 0; i < models.node.size(); ++i) {
    const std::string m = models.item(i).string();
    if (std::find(model_names().begin(), model_names().end(), m) == model_names().end())
      models.item(i).fail("unknown model; expected paper, reduced or full");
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
    validate_model_options(e.model_options, path + ": model_options");
  }
  e.scenario = read_scenario(root.child("scenario"));
  const Field controllers = root.child("controllers");
  controllers.require_sequence();
  if (controllers.node.size() == 0) controllers.fail("needs at least one controller");
  for (size_t i = 0; i < controllers.node.size(); ++i) {
    e.controllers.push_back(read_controller(controllers.item(i)));
    for (size_t j = 0; j < i; ++j)
      if (e.controllers[j].label == e.controllers[i].label)
        controllers.item(i).child("name").fail("duplicate controller name");
  }
  if (root.has("pole_split_study")) e.pole_split_study = root.child("pole_split_study").boolean();
  if (root.has("split_poles")) {
    e.split_poles = root.child("split_poles").numbers();
    if (e.split_poles.size() != 6) root.child("split_poles").fail("needs 6 poles");
  }
  e.report = root.string_or("report", "");
  if (!e.report.empty() && e.report != "paper") root.child("report").fail("expected paper");
  return e;
}

}  // namespace twip
