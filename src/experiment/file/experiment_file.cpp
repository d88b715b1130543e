// Parsing and validation of experiment files (format: twip/experiment/experiment.hpp).
#include <algorithm>
#include <filesystem>
#include <map>
#include <set>

#include "twip/errors.hpp"
#include "twip/io/table.hpp"
#include "twip/experiment/experiment.hpp"
#include "twip/experiment/run_plan.hpp"
#include "../controller_kinds/kind.hpp"
#include "entries.hpp"
#include "experiment_schema.hpp"
#include "key_assignments.hpp"
#include "twip/io/file_names.hpp"
#include "twip/io/robot_file.hpp"
#include "twip/io/strict_yaml.hpp"

namespace twip {
namespace {

using yaml::Field;

/// Runs are streamed to runs.csv in bounded memory, but the report and twip merge read the
/// table whole (~1 KB per run in memory): the limit keeps that under about a gigabyte.
constexpr double kMaxRuns = 1e6;
constexpr const char* kTooManyRuns =
    "more than 1e6 runs (the limit: the report reads runs.csv whole, ~1 KB per run); split the "
    "study into several files";

using experiment_schema::controller_keys;


/// Every key some controller takes (a typo is named against all of them).
std::set<std::string> every_controller_key() {
  std::set<std::string> keys = schema::names(controller_keys());
  for (const ControllerKind& kind : controller_kinds()) keys.insert(kind.keys.begin(), kind.keys.end());
  return keys;
}

/// Refuses a key of another kind: `{type: pp, eta: 5}` would silently do nothing.
void only_keys_of_kind(const Field& f, const ControllerKind& kind) {
  std::set<std::string> own = schema::names(controller_keys());
  own.insert(kind.keys.begin(), kind.keys.end());
  for (const auto& entry : f.node)
    if (!own.count(entry.first.Scalar()))
      f.child(entry.first.Scalar())
          .fail("not a key of " + kind.name + " controllers; theirs: " +
                one_of(std::vector<std::string>(own.begin(), own.end())));
}

}  // namespace

NamedScenario read_scenario(const Field& f, const std::string& default_name) {
  NamedScenario named;
  named.name = default_name;
  if (!f.node.IsDefined()) return named;
  f.only_keys(schema::names(experiment_schema::scenario_keys()));
  schema::read(f, experiment_schema::scenario_keys(), named);
  validate_scenario(named.scenario, f.file, f.path.empty() ? "" : f.path + ".");
  return named;
}

// Outside the anonymous namespace: twip.Controller reads its keyword arguments with it
// (entries.hpp), so Python gets the experiment file's checks and messages.
ControllerSpec read_controller(const Field& f) {
  f.only_keys(every_controller_key());
  ControllerSpec c;
  c.type = f.child("type").string();
  c.label = f.string_or("name", c.type);
  const ControllerKind* kind = find_controller_kind(c.type);
  if (!kind) f.child("type").fail("unknown controller; expected " + one_of(controller_kind_names()));
  only_keys_of_kind(f, *kind);
  c.key_path = f.path;
  kind->read(f, c.kind_options());
  schema::read(f, controller_keys(), c);
  return c;
}

namespace {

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
  for (size_t si = 0; si < e.scenarios.size(); ++si) {
    const NamedScenario& named = e.scenarios[si];
    for (size_t ci = 0; ci < e.controllers.size(); ++ci) {
      RobotParams robot = e.robot;
      Payload payload = e.payload;
      Scenario scenario = named.scenario;
      ControllerSpec controller = controller_of(e, static_cast<int>(si), static_cast<int>(ci));
      try {
        Parameter(param, e.source, where.path).apply(value, {robot, payload, scenario, controller});
        if (payload.mass_kg < 0)
          throw InputError("payload.mass must be >= 0 kg");
        validate_robot_params(with_payload(robot, payload), "robot");
        validate_scenario(scenario, "scenario " + named.name);
        validate_controller_options(controller, "controller");
        validate_reference(controller.options.reference, "scenario " + named.name, "reference");
        if (param.rfind("controller.", 0) == 0)
          validate_controller_parameter(controller, param.substr(11), value, "controller");
        // Only when this parameter makes the pairing unsampled under noise; a pairing that
        // already is (no control_dt) is refused after the sweeps, naming the controller.
        const auto unsampled = [](const Scenario& s, const ControllerSpec& c) {
          return s.measurement.active() && !(c.options.sample_period_s > 0);
        };
        if (unsampled(scenario, controller) &&
            (param == "controller.control_dt" ||
             !unsampled(named.scenario, controller_of(e, static_cast<int>(si), static_cast<int>(ci)))))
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
    a.only_keys(schema::names(experiment_schema::sweep_axis_keys()));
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
  f.only_keys(schema::names(experiment_schema::bisection_keys()));
  Bisection b;
  schema::read(f, experiment_schema::bisection_keys(), b);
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

/// `bisection:` a mapping (one search) or a sequence of them. Each scenario is bisected by at
/// most one search: a search without `scenarios` takes every scenario, so it must be the only one.
std::vector<Bisection> read_bisections(const Field& f, const Experiment& e) {
  if (!f.node.IsSequence()) return {read_bisection(f, e)};
  if (f.node.size() == 0) f.fail("needs at least one search");
  std::vector<Bisection> out;
  std::map<std::string, size_t> bisected_by;  // scenario => index of its search
  for (size_t i = 0; i < f.node.size(); ++i) {
    const Field item = f.item(i);
    out.push_back(read_bisection(item, e));
    std::vector<std::string> names = out.back().scenarios;
    if (names.empty())
      for (const NamedScenario& s : e.scenarios) names.push_back(s.name);
    for (const std::string& name : names) {
      const auto [at, fresh] = bisected_by.emplace(name, i);
      if (!fresh)
        (item.has("scenarios") ? item.child("scenarios") : item)
            .fail("scenario " + name + " is already bisected by " + f.path + "[" +
                  std::to_string(at->second) +
                  "]; give each search its own scenarios (a search without scenarios takes all)");
    }
  }
  return out;
}

std::vector<Animation> read_animations(const Field& f, const Experiment& e) {
  f.require_sequence();
  std::vector<Animation> out;
  for (size_t i = 0; i < f.node.size(); ++i) {
    const Field a = f.item(i);
    a.only_keys(schema::names(experiment_schema::animation_keys()));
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
        !file_name_problem(anim.file).empty())
      a.child("file").fail(std::string("expected a file name ending in .gif (written in the output "
                                       "folder; characters ") + kFileNameCharacters + ")");
    out.push_back(anim);
  }
  return out;
}

/// robot, set, --set overrides and payload: the nominal robot the controllers are designed on.
void read_robot(const Field& root, const std::string& path, const std::vector<std::string>& overrides,
                Experiment& e) {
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
    p.only_keys(schema::names(experiment_schema::payload_keys()));
    schema::read(p, experiment_schema::payload_keys(), e.payload);
    if (!(e.payload.mass_kg >= 0)) p.child("mass").fail("must be >= 0 kg");
    try {
      validate_robot_params(with_payload(e.robot, e.payload), "robot with the payload");
    } catch (const InputError& error) {
      p.fail(std::string("impossible payload: ") + error.what());
    }
  }
}

void read_models(const Field& root, const std::string& path, Experiment& e) {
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
    o.only_keys(schema::names(experiment_schema::model_options_keys()));
    schema::read(o, experiment_schema::model_options_keys(), e.model_options);
    for (const std::string& model : e.models)
      validate_model_options(e.model_options, path + ": model_options", model);
  }
}

void read_scenarios(const Field& root, Experiment& e) {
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
}

void read_controllers(const Field& root, Experiment& e) {
  const Field controllers = root.child("controllers");
  controllers.require_sequence();
  if (controllers.node.size() == 0) controllers.fail("needs at least one controller");
  for (size_t i = 0; i < controllers.node.size(); ++i) {
    e.controllers.push_back(read_controller(controllers.item(i)));
    const std::string& label = e.controllers[i].label;
    if (const std::string problem = file_name_problem(label); !problem.empty())
      controllers.item(i).child("name").fail(problem);
    for (size_t j = 0; j < i; ++j)
      if (e.controllers[j].label == label)
        controllers.item(i).child("name").fail("duplicate controller name");
  }
}

/// sampling; read before the sweeps, which refuse an oversized grid before checking its values.
void read_sampling(const Field& root, Experiment& e) {
  if (root.has("sampling")) {
    const Field s = root.child("sampling");
    s.only_keys(schema::names(experiment_schema::sampling_keys()));
    const std::string mode = s.child("mode").string();
    if (mode != "grid" && mode != "random") s.child("mode").fail("expected grid or random");
    e.random_sampling = mode == "random";
    if (e.random_sampling) e.random_count = s.child("count").integer(1, 10000000);
    else if (s.has("count")) s.child("count").fail("count belongs to mode: random");
  }
}

void check_measurements_have_sampled_controllers(const Field& root, const Experiment& e) {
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
            .fail("sensor noise and delay need a sampled controller, but " + c.key_path +
                  " (" + c.label + (c.label == c.type ? "" : ", type " + c.type) +
                  ") has no control_dt (continuous): give " +
                  c.key_path + " a control_dt > 0 (e.g. 0.005 s) or drop the measurement");
  }
}

/// trajectories, animations, the split study and the report.
void read_outputs(const Field& root, Experiment& e) {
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
}

/// The experiment of the parsed file `root`, `overrides` (robot keys) applied to its robot.
Experiment read_experiment(const Field& root, const std::string& path,
                           const std::vector<std::string>& overrides) {
  std::set<std::string> top_level;
  for (const experiment_schema::TopLevelKey& k : experiment_schema::top_level_keys())
    top_level.insert(k.name);
  root.only_keys(top_level);
  Experiment e;
  e.source = path;
  e.name = root.child("name").string();
  e.description = root.string_or("description", "");
  e.notes = root.string_or("notes", "");
  read_robot(root, path, overrides, e);
  read_models(root, path, e);
  read_scenarios(root, e);
  read_controllers(root, e);
  if (root.has("seed")) e.seed = static_cast<std::uint64_t>(root.child("seed").integer(0, 1L << 53));
  read_sampling(root, e);
  if (root.has("sweeps")) e.sweeps = read_sweeps(root.child("sweeps"), e, e.random_sampling);
  if (e.random_sampling && e.sweeps.empty())
    root.child("sampling").fail("random sampling needs sweeps to draw from");
  check_measurements_have_sampled_controllers(root, e);
  const RunPlan plan(e);
  if (static_cast<double>(plan.point_count()) * e.scenarios.size() * e.controllers.size() *
          e.models.size() > kMaxRuns)
    (root.has("sampling") ? root.child("sampling") : root.child("sweeps")).fail(kTooManyRuns);
  if (root.has("bisection")) e.bisections = read_bisections(root.child("bisection"), e);
  if (root.has("roa")) e.roa = experiment_schema::read_roa(root.child("roa"), e);
  if (root.has("robustness"))
    e.robustness = experiment_schema::read_robustness(root.child("robustness"), e);
  read_outputs(root, e);
  return e;
}

}  // namespace

Experiment load_experiment(const std::string& path, const std::vector<std::string>& overrides) {
  std::vector<std::string> robot_sets;
  std::vector<KeyAssignment> file_sets;
  for (const std::string& set : overrides) {
    if (const std::optional<std::string> robot = robot_override(set)) robot_sets.push_back(*robot);
    else file_sets.push_back(key_assignment(set));
  }
  const Field root = yaml::load_file(path);
  apply_key_assignments(root, file_sets);
  try {
    return read_experiment(root, path, robot_sets);
  } catch (const InputError& error) {
    if (file_sets.empty()) throw;
    throw InputError(with_assignment_named(error.what(), path, file_sets));
  }
}

const Bisection* bisection_of(const Experiment& experiment, const std::string& scenario_name) {
  for (const Bisection& b : experiment.bisections)
    if (b.scenarios.empty() ||
        std::find(b.scenarios.begin(), b.scenarios.end(), scenario_name) != b.scenarios.end())
      return &b;
  return nullptr;
}

}  // namespace twip
