// One measured run (twip/experiment/run_pipeline.hpp): the stages every front end shares.
#include "twip/experiment/run_pipeline.hpp"

namespace twip {

DesignedController linearized_design(const std::string& design_model, const RobotParams& robot,
                                     const ModelOptions& options,
                                     const std::optional<OperatingPoint>& point,
                                     const std::string& source, const std::string& key) {
  DesignedController d;
  d.design_model = design_model;
  d.robot = robot;
  const auto plant = make_plant(design_model, robot, options, source);
  if (!point) {
    d.design = plant->linearize();
    return d;
  }
  TrimRequest request;
  request.point = *point;
  request.source = source;
  request.key = key;
  d.point = *point;
  d.trim = find_trim(*plant, request);
  d.design = linearize_at_trim(*plant, *d.trim);
  return d;
}

DesignedController design_controller(const ControllerSpec& spec, const std::string& run_model,
                                     const RobotParams& robot, const ModelOptions& options,
                                     double slope_rad, const std::optional<GainMatrix>& given_K,
                                     const DesignSite& site) {
  std::optional<OperatingPoint> point;
  if (spec.design_point) point = resolve_design_point(spec, slope_rad, site.source);
  const std::string& model = spec.design_model.empty() ? run_model : spec.design_model;
  DesignedController d = linearized_design(model, robot, options, point, site.source, site.key);
  d.K = given_K ? *given_K : design_gain(spec, d.design, site.source);
  return d;
}

std::unique_ptr<Controller> build_run_controller(const ControllerSpec& spec,
                                                 const DesignedController& d,
                                                 ControllerSpec& as_run,
                                                 const std::string& source) {
  as_run = spec;
  as_run.design_robot = d.robot;
  if (!d.trim) return build_controller_with_gain(as_run, d.K, d.design, source);
  follow_steady_motion(as_run, d.point);
  return about_trim(build_controller_with_gain(as_run, d.K, d.design, source), *d.trim);
}

MeasuredRun run_measured(Plant& plant, const Controller& controller, const Scenario& scenario,
                         const Reference& reference, double supply_V, const std::string& source,
                         const std::atomic<bool>* stop) {
  // The recorder only watches the law: the runs.csv supply_demand_ratio metric.
  const DemandRecorder recorder(controller, scenario);
  MeasuredRun out;
  out.trajectory = simulate(plant, recorder, scenario, source, stop);
  out.metrics = compute_metrics(out.trajectory, reference);
  out.metrics.supply_demand_ratio = supply_demand_ratio(recorder.peak_demand_V(), supply_V);
  return out;
}

namespace {

/// The controller as run: the scenario's reference, when set, replaces the controller's (as an
/// experiment file's scenario.reference does, run_plan.cpp).
ControllerSpec controller_of(const RunSpecification& s) {
  ControllerSpec spec = s.controller;
  if (s.scenario.reference) spec.options.reference = *s.scenario.reference;
  return spec;
}

}  // namespace

DesignedRun run_designed(const RunSpecification& s, const DesignedController& designed,
                         std::mutex* build_lock, const std::atomic<bool>* stop) {
  DesignedRun out;
  std::unique_ptr<Controller> controller;
  {
    std::unique_lock<std::mutex> lock;
    if (build_lock) lock = std::unique_lock<std::mutex>(*build_lock);
    controller = build_run_controller(controller_of(s), designed, out.controller, s.site.source);
  }
  const auto plant = make_plant(s.model, s.robot, s.options, s.site.source);
  out.run = run_measured(*plant, *controller, s.scenario.scenario, out.controller.options.reference,
                         s.robot.motor_supply_voltage, s.site.source, stop);
  return out;
}

PipelineRun run_pipeline(const RunSpecification& s, const std::atomic<bool>* stop) {
  PipelineRun out;
  out.designed = design_controller(controller_of(s), s.model, s.robot, s.options,
                                   s.scenario.scenario.ground_slope_rad, s.given_K, s.site);
  DesignedRun done = run_designed(s, out.designed, nullptr, stop);
  out.controller = std::move(done.controller);
  out.run = std::move(done.run);
  out.description = describe_trajectory(s.model, s.robot, s.controller, out.designed.K, s.scenario);
  return out;
}

}  // namespace twip
