// The resolved experiment as JSON (`twip run --dump`, experiment.json): every default filled in.
// Each part's keys come from its declaration (experiment_schema.hpp); a controller lists the
// shared keys and its own kind's only, so adding a kind changes no other controller's entry.
// Both experiment.json and the trajectory sidecars carry kOutputFormatVersion.
#include <nlohmann/json.hpp>

#include "../controller_kinds/kind.hpp"
#include "experiment_schema.hpp"
#include "twip/experiment/experiment.hpp"
#include "twip/experiment/run_plan.hpp"
#include "twip/version.hpp"

namespace twip {
namespace {

using nlohmann::json;
namespace keys = experiment_schema;

json controller_json(const ControllerSpec& c) {
  json j = schema::to_json(keys::controller_keys(), c);
  find_controller_kind(c.type)->write(c.kind_options(), j);
  return j;
}

json sampling_json(const Experiment& e) {
  json j = {{"mode", e.random_sampling ? "random" : "grid"}};
  if (e.random_sampling) j["count"] = e.random_count;
  return j;
}

/// The parts of an experiment that come out of their declarations.
void write_parts(const Experiment& e, json& j) {
  j["payload"] = schema::to_json(keys::payload_keys(), e.payload);
  j["model_options"] = schema::to_json(keys::model_options_keys(), e.model_options);
  for (const NamedScenario& s : e.scenarios)
    j["scenarios"].push_back(schema::to_json(keys::scenario_keys(), s));
  for (const ControllerSpec& c : e.controllers) j["controllers"].push_back(controller_json(c));
  j["bisections"] = json::array();
  for (const Bisection& b : e.bisections) j["bisections"].push_back(schema::to_json(keys::bisection_keys(), b));
}

}  // namespace

TrajectoryDescription describe_trajectory(const std::string& model, const RobotParams& robot,
                                          const ControllerSpec& controller, const GainMatrix& K,
                                          const NamedScenario& scenario) {
  json c = controller_json(controller);
  c["K"] = to_json(Eigen::MatrixXd(K));
  return {model, robot, c, schema::to_json(keys::scenario_keys(), scenario)};
}

std::string dump_experiment(const Experiment& e) {
  json robot;
  for (const ParamField& f : robot_param_fields()) robot[f.key] = e.robot.*f.member;
  json j = {{"format_version", kOutputFormatVersion}, {"twip_version", version()},
            {"name", e.name},     {"description", e.description}, {"notes", e.notes},
            {"source", e.source}, {"robot", robot},                {"models", e.models}};
  write_parts(e, j);
  j["sweeps"] = json::array();
  for (const SweepAxis& a : e.sweeps)
    j["sweeps"].push_back(schema::to_json(experiment_schema::sweep_axis_keys(), a));
  j["sampling"] = sampling_json(e);
  j["seed"] = e.seed;
  j["trajectories"] = e.save_trajectories ? "all" : "none";
  j["animations"] = json::array();
  for (const Animation& a : e.animations)
    j["animations"].push_back(schema::to_json(experiment_schema::animation_keys(), a));
  j["pole_split_study"] = e.pole_split_study;
  j["split_poles"] = e.split_poles;
  j["report"] = e.report;
  j["roa"] = e.roa ? schema::to_json(experiment_schema::roa_keys(), *e.roa) : json();
  j["robustness"] =
      e.robustness ? schema::to_json(experiment_schema::robustness_keys(), *e.robustness) : json();
  const RunPlan plan(e);
  j["counts"] = {{"points", plan.point_count()}, {"groups", plan.group_count()},
                 {"runs", plan.run_count()}};
  return j.dump(2) + "\n";
}

}  // namespace twip
