// The resolved experiment as JSON (`twip run --dump`, experiment.json): every default filled in.
#include <nlohmann/json.hpp>

#include "twip/experiment/run_plan.hpp"
#include "twip/experiment/experiment.hpp"
#include "twip/io/results.hpp"

namespace twip {
namespace {

using nlohmann::json;

json state_json(const State& y) {
  json j;
  for (int i = 0; i < 6; ++i) j[state_names()[i]] = y[i];
  return j;
}

json reference_json(const Reference& r) {
  json points = json::array();
  for (const ReferencePoint& p : r.points)
    points.push_back({{"t", p.t_s}, {"s", p.s_m}, {"v", p.v_mps}, {"heading", p.heading_rad},
                      {"heading_rate", p.heading_rate_radps}});
  return points;
}

json scenario_json(const NamedScenario& n) {
  const Scenario& s = n.scenario;
  json d = json::array();
  for (const Disturbance& x : s.disturbances)
    d.push_back({{"type", to_string(x.kind)}, {"t", x.t_s}, {"duration", x.duration_s},
                 {"force", x.force_N}, {"impulse", x.impulse_Ns}, {"height", x.height_m},
                 {"torque", x.torque_Nm}});
  json j = {{"name", n.name},
            {"x0", state_json(s.initial_state)},
            {"duration", s.duration_s},
            {"sample_dt", s.output_period_s},
            {"stop_pitch", s.stop_pitch_rad},
            {"max_saturated", s.max_saturated_s},
            {"voltage_offset",
             {{"R", s.voltage_offset_V[kVR]}, {"L", s.voltage_offset_V[kVL]},
              {"from", s.voltage_offset_from_s}}},
            {"slope", s.ground_slope_rad},
            {"disturbances", d},
            {"measurement", {{"noise", state_json(s.measurement.noise_std)},
                             {"delay", s.measurement.delay_s}}}};
  j["reference"] = n.reference ? reference_json(*n.reference) : json(nullptr);
  return j;
}

json controller_json(const ControllerSpec& c) {
  return {{"name", c.label},
          {"type", c.type},
          {"design_model", c.design_model.empty() ? json("(run model)") : json(c.design_model)},
          {"placement", c.placement},
          {"balance_poles", c.balance_poles},
          {"heading_poles", c.heading_poles},
          {"poles", c.poles},
          {"Q", c.lqr_q},
          {"R", c.lqr_r},
          {"eta", c.eta},
          {"C", to_json(Eigen::MatrixXd(c.sliding_surface))},
          {"gains", c.gains_file},
          {"control_dt", c.options.sample_period_s},
          {"saturation", c.options.saturation_V},
          {"boundary_layer", c.options.boundary_layer},
          {"reference", reference_json(c.options.reference)}};
}

}  // namespace

std::string dump_experiment(const Experiment& e) {
  json robot;
  for (const ParamField& f : robot_param_fields()) robot[f.key] = e.robot.*f.member;
  json j = {{"name", e.name},
            {"description", e.description},
            {"notes", e.notes},
            {"source", e.source},
            {"robot", robot},
            {"payload", {{"mass", e.payload.mass_kg}, {"height", e.payload.height_m}}},
            {"models", e.models},
            {"model_options",
             {{"accuracy", e.model_options.accuracy},
              {"constraint_tolerance", e.model_options.constraint_tolerance},
              {"max_step", e.model_options.max_step_s},
              {"integrator", e.model_options.integrator}}}};
  for (const NamedScenario& s : e.scenarios) j["scenarios"].push_back(scenario_json(s));
  for (const ControllerSpec& c : e.controllers) j["controllers"].push_back(controller_json(c));
  j["sweeps"] = json::array();
  for (const SweepAxis& a : e.sweeps) j["sweeps"].push_back({{"param", a.param}, {"values", a.values}});
  j["sampling"] = {{"mode", e.random_sampling ? "random" : "grid"}};
  if (e.random_sampling) j["sampling"]["count"] = e.random_count;
  j["seed"] = e.seed;
  j["bisection"] = nullptr;
  if (e.bisection)
    j["bisection"] = {{"param", e.bisection->param}, {"low", e.bisection->low},
                      {"high", e.bisection->high}, {"tolerance", e.bisection->relative_tolerance},
                      {"max_iterations", e.bisection->max_iterations},
                      {"scenarios", e.bisection->scenarios}};
  j["trajectories"] = e.save_trajectories ? "all" : "none";
  j["animations"] = json::array();
  for (const Animation& a : e.animations)
    j["animations"].push_back({{"scenario", a.scenario}, {"controller", a.controller},
                               {"models", a.models}, {"file", a.file}});
  j["pole_split_study"] = e.pole_split_study;
  j["split_poles"] = e.split_poles;
  j["report"] = e.report;
  const RunPlan plan(e);
  j["counts"] = {{"points", plan.point_count()}, {"groups", plan.group_count()},
                 {"runs", plan.run_count()}};
  return j.dump(2) + "\n";
}

}  // namespace twip
