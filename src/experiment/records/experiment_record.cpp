// The typed reader of experiment.json for the reports (experiment_record.hpp).
#include "experiment_record.hpp"

#include <algorithm>

#include "twip/errors.hpp"
#include "twip/io/results.hpp"
#include "twip/types.hpp"

namespace twip::report {
namespace {

using nlohmann::json;

/// One object of experiment.json and its key path, for messages.
struct Node {
  const json& j;
  std::string path;  ///< "" at the top, "controllers[1]" inside
  const std::string& file;

  std::string key_path(const std::string& key) const { return path.empty() ? key : path + "." + key; }
  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw input_error(file, key_path(key), "",
                      what + " (not as twip run writes it in format version " +
                          std::to_string(kOutputFormatVersion) + ")");
  }
  const json& at(const std::string& key) const {
    if (!j.is_object() || !j.contains(key)) fail(key, "missing");
    return j.at(key);
  }
  template <class T>
  T get(const std::string& key) const {
    try {
      return at(key).get<T>();
    } catch (const json::exception&) {
      fail(key, "has the wrong type");
    }
  }
  /// The items of list `key`, each as a Node.
  std::vector<Node> items(const std::string& key) const {
    const json& list = at(key);
    if (!list.is_array()) fail(key, "is not a list");
    std::vector<Node> out;
    for (size_t i = 0; i < list.size(); ++i)
      out.push_back({list[i], key_path(key) + "[" + std::to_string(i) + "]", file});
    return out;
  }
  Node child(const std::string& key) const { return {at(key), key_path(key), file}; }
};

ScenarioEntry scenario_entry(const Node& n) {
  ScenarioEntry s;
  s.name = n.get<std::string>("name");
  const Node x0 = n.child("x0");
  for (int i = 0; i < 6; ++i) s.x0[i] = x0.get<double>(state_names()[i]);
  s.duration_s = n.get<double>("duration");
  return s;
}

ControllerEntry controller_entry(const Node& n) {
  return {n.get<std::string>("name"), n.get<std::string>("type"), n.get<double>("control_dt"),
          !n.at("design_point").is_null()};
}

BisectionEntry bisection_entry(const Node& n) {
  return {n.get<std::string>("param"), n.get<double>("low"), n.get<double>("high"),
          n.get<double>("tolerance"), n.get<std::vector<std::string>>("scenarios")};
}

AnimationEntry animation_entry(const Node& n) {
  return {n.get<std::string>("scenario"), n.get<std::string>("controller"),
          n.get<std::string>("file"), n.get<std::vector<std::string>>("models")};
}

/// The lists of entries: scenarios, controllers, sweeps, bisections, animations.
void read_lists(const Node& top, ExperimentRecord& r) {
  for (const Node& s : top.items("scenarios")) r.scenarios.push_back(scenario_entry(s));
  for (const Node& c : top.items("controllers")) r.controllers.push_back(controller_entry(c));
  for (const Node& a : top.items("sweeps")) r.sweep_params.push_back(a.get<std::string>("param"));
  for (const Node& b : top.items("bisections")) r.bisections.push_back(bisection_entry(b));
  for (const Node& a : top.items("animations")) r.animations.push_back(animation_entry(a));
}

DesignEntry design_entry(const Node& n) {
  DesignEntry d;
  d.controller = n.get<std::string>("controller");
  d.model = n.get<std::string>("model");
  d.design_model = n.get<std::string>("design_model");
  d.K = n.get<Matrix>("K");
  d.closed_loop_poles = n.get<std::vector<std::array<double, 2>>>("closed_loop_poles");
  d.control_dt_s = n.get<double>("control_dt_s");
  if (!n.at("closed_loop_max_real_1ps").is_null())
    d.closed_loop_max_real_1ps = n.get<double>("closed_loop_max_real_1ps");
  if (n.j.contains("design_point")) {
    const Node p = n.child("design_point");
    d.design_point = DesignPointEntry{n.get<std::string>("scenario"), p.get<double>("v"),
                                      p.get<double>("heading_rate"), p.get<double>("slope"),
                                      n.child("trim").get<double>("pitch"),
                                      n.get<Matrix>("A"), n.get<Matrix>("B")};
  }
  if (n.j.contains("loops") && !n.j.at("loops").is_null()) try {
      d.loops = loops_from_json(n.j.at("loops"));
    } catch (const std::exception&) {
      n.fail("loops", "has the wrong layout");
    }
  return d;
}

}  // namespace

LinearizationsRecord read_linearizations_record(const json& linearizations, const std::string& path) {
  const Node top{linearizations, "", path};
  LinearizationsRecord r;
  const Node models = top.child("models");
  if (!models.j.is_object()) top.fail("models", "is not an object");
  for (const auto& [name, lin] : models.j.items()) {
    const Node m{lin, models.key_path(name), path};
    r.models.push_back({name, m.get<Matrix>("A"), m.get<Matrix>("B")});
  }
  for (const Node& d : top.items("designs")) r.designs.push_back(design_entry(d));
  return r;
}

bool BisectionEntry::bisects(const std::string& name) const {
  return scenarios.empty() || std::find(scenarios.begin(), scenarios.end(), name) != scenarios.end();
}

std::vector<std::string> ExperimentRecord::scenario_names() const {
  std::vector<std::string> names;
  for (const ScenarioEntry& s : scenarios) names.push_back(s.name);
  return names;
}

std::vector<std::string> ExperimentRecord::controller_names() const {
  std::vector<std::string> names;
  for (const ControllerEntry& c : controllers) names.push_back(c.name);
  return names;
}

ExperimentRecord read_experiment_record(const json& experiment, const std::string& path) {
  const Node top{experiment, "", path};
  ExperimentRecord r;
  r.format_version = top.get<int>("format_version");
  if (r.format_version != kOutputFormatVersion)
    top.fail("format_version", "is " + std::to_string(r.format_version));
  r.name = top.get<std::string>("name");
  r.description = top.get<std::string>("description");
  r.notes = top.get<std::string>("notes");
  r.source = top.get<std::string>("source");
  r.report = top.get<std::string>("report");
  r.seed = top.get<std::uint64_t>("seed");
  r.points = top.child("counts").get<long>("points");
  r.models = top.get<std::vector<std::string>>("models");
  r.random_sampling = top.child("sampling").get<std::string>("mode") == "random";
  read_lists(top, r);
  return r;
}

}  // namespace twip::report
