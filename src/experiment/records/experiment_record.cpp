// The typed reader of experiment.json for the reports (experiment_record.hpp).
#include "experiment_record.hpp"

#include <algorithm>

#include "twip/errors.hpp"
#include "twip/format.hpp"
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

/// {"pitch": 1, "pitch_rate": -3} => "pitch=1,pitch_rate=-3" (canonical order).
std::string state_text(const Node& n) {
  std::string out;
  for (const std::string& name : state_names())
    if (n.j.is_object() && n.j.contains(name))
      out += (out.empty() ? "" : ",") + name + "=" + format_number(n.get<double>(name));
  return out;
}

std::optional<double> optional_number(const Node& n, const std::string& key) {
  if (!n.j.contains(key) || n.at(key).is_null()) return std::nullopt;
  return n.get<double>(key);
}

RoaEntry roa_entry(const Node& n) {
  RoaEntry e;
  e.controller = n.get<std::string>("controller");
  e.model = n.get<std::string>("model");
  for (const Node& r : n.items("rays")) {
    RoaRayEntry ray;
    ray.direction = state_text(r.child("direction"));
    ray.limit = r.get<double>("largest_recovered");
    ray.bounded = !r.at("smallest_failed").is_null();
    ray.failure = r.get<std::string>("failure");
    e.rays.push_back(ray);
  }
  if (n.j.contains("certificate")) {
    const Node c = n.child("certificate");
    e.certified_level = c.get<double>("level");
    const std::vector<Node> rays = c.items("rays");
    if (rays.size() != e.rays.size()) c.fail("rays", "has another length than the entry's rays");
    for (size_t i = 0; i < rays.size(); ++i) {
      e.rays[i].certified_extent = optional_number(rays[i], "certified_extent");
      e.rays[i].conservatism = optional_number(rays[i], "conservatism");
    }
  }
  if (n.j.contains("certificate_note")) e.certificate_note = n.get<std::string>("certificate_note");
  if (n.j.contains("volume")) {
    const Node v = n.child("volume");
    RoaVolumeEntry out;
    out.samples = v.get<long>("samples");
    out.recovered = v.get<long>("recovered");
    out.fraction = v.get<double>("fraction");
    const auto interval = v.get<std::vector<double>>("fraction_interval");
    if (interval.size() != 2) v.fail("fraction_interval", "needs two numbers");
    out.fraction_low = interval[0], out.fraction_high = interval[1];
    out.confidence = v.get<double>("confidence");
    out.volume = v.get<double>("volume");
    out.box_volume = v.get<double>("box_volume");
    e.volume = out;
  }
  if (n.j.contains("slices")) e.slices = static_cast<int>(n.items("slices").size());
  return e;
}

RobustLoopEntry robust_loop_entry(const Node& n, const std::string& loop) {
  RobustLoopEntry l;
  l.loop = loop;
  l.upper = n.get<double>("upper");
  l.no_point = n.get<bool>("no_destabilising_point_below_limit");
  l.lower = optional_number(n, "lower");
  l.gap = optional_number(n, "relative_gap");
  if (n.j.contains("destabilising_point")) {
    const Node p = n.child("destabilising_point");
    for (auto it = p.j.begin(); it != p.j.end(); ++it)
      l.point.emplace_back(it.key(), p.get<double>(it.key()));
  }
  if (n.j.contains("lower_note")) l.lower_note = n.get<std::string>("lower_note");
  return l;
}

RobustnessEntry robustness_entry(const Node& n) {
  RobustnessEntry e;
  e.controller = n.get<std::string>("controller");
  if (n.j.contains("note")) e.note = n.get<std::string>("note");
  for (const char* loop : {"continuous", "sampled"}) {
    if (!n.j.contains(loop)) continue;
    const Node l = n.child(loop);
    e.loops.push_back(robust_loop_entry(l, loop));
    if (!e.box.empty()) continue;
    const Node ranges = l.child("ranges"), nominal = l.child("nominal");
    for (auto it = ranges.j.begin(); it != ranges.j.end(); ++it) {
      const Node r = ranges.child(it.key());
      e.box += (e.box.empty() ? "" : ", ") + it.key() + " " + format_number(nominal.get<double>(it.key())) +
               " −" + format_number(r.get<double>("minus")) + " +" + format_number(r.get<double>("plus"));
    }
  }
  return e;
}

/// A JSON list of entries, each read by `entry` (its node named "[i]").
template <class Entry>
std::vector<Entry> entries_of(const json& list, const std::string& path, Entry (*entry)(const Node&)) {
  const Node top{list, "", path};
  if (!list.is_array()) top.fail("entries", "is not a list");
  std::vector<Entry> out;
  for (size_t i = 0; i < list.size(); ++i) out.push_back(entry({list[i], "[" + std::to_string(i) + "]", path}));
  return out;
}

}  // namespace

std::vector<RoaEntry> read_roa_record(const json& roa, const std::string& path) {
  return entries_of(roa, path, roa_entry);
}

std::vector<RobustnessEntry> read_robustness_record(const json& robustness, const std::string& path) {
  return entries_of(robustness, path, robustness_entry);
}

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
