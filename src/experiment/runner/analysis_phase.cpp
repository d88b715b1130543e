// `roa:` and `robustness:` of a study (analysis_phase.hpp): (experiment) => entries, as the
// commands print them.
#include "analysis_phase.hpp"

#include <algorithm>

#include "twip/analysis/roa_analysis.hpp"
#include "twip/errors.hpp"

namespace twip {
namespace {

void check_stop(const std::atomic<bool>* stop, const std::string& what) {
  if (stop && stop->load()) throw Interrupted("interrupted before the " + what);
}

}  // namespace

nlohmann::json roa_entries(const Experiment& e, int jobs, std::ostream& log,
                           const std::atomic<bool>* stop) {
  const RoaStudy& r = *e.roa;
  const NamedScenario& scenario = *std::find_if(
      e.scenarios.begin(), e.scenarios.end(), [&](const NamedScenario& s) { return s.name == r.scenario; });
  RoaAnalysis analysis;
  analysis.rays = r.rays;
  analysis.search.relative_tolerance = r.tolerance;
  analysis.certify = r.certify ? Certify::where_covered : Certify::no;
  analysis.slices = r.slices;
  analysis.volume = r.volume;
  nlohmann::json entries = nlohmann::json::array();
  for (const ControllerSpec& controller : e.controllers)
    for (const std::string& model : r.models) {
      check_stop(stop, "region of attraction of " + controller.label + " on " + model);
      log << "twip: region of attraction: " << controller.label << " / " << model << "\n";
      RunSpecification spec;
      spec.model = model;
      spec.robot = e.robot;
      spec.options = e.model_options;
      spec.controller = controller;
      spec.scenario = scenario;
      spec.site = {e.source, "roa"};
      const bool maps =
          std::find(r.map_models.begin(), r.map_models.end(), model) != r.map_models.end();
      RoaAnalysis for_model = analysis;
      if (!maps) for_model.slices.clear(), for_model.volume.reset();
      entries.push_back(analyse_roa(RecoverySimulator(spec, r.criterion, stop), for_model, jobs));
    }
  return entries;
}

nlohmann::json robustness_entries(const Experiment& e, std::ostream& log,
                                  const std::atomic<bool>* stop) {
  const RobustnessStudy& r = *e.robustness;
  RobustRequest request;
  request.nominal = e.robot;
  request.ranges = parse_parameter_ranges(r.vary, e.robot, e.source, "robustness.vary");
  request.max_boxes = r.max_boxes;
  const bool rate_maps = request.ranges.size() <= 2;  // the figure shows one or two parameters
  nlohmann::json entries = nlohmann::json::array();
  for (size_t i = 0; i < e.controllers.size(); ++i) {
    const ControllerSpec& c = e.controllers[i];
    check_stop(stop, "robust stability margin of " + c.label);
    log << "twip: robust stability margin: " << c.label << "\n";
    try {
      entries.push_back(analyse_robustness(request, c, e.model_options, {e.source, "robustness"},
                                           "controllers[" + std::to_string(i) + "]", rate_maps));
    } catch (const InputError& why) {  // no loop, or unstable at the nominal robot: said
      entries.push_back({{"model", "exact"}, {"controller", c.label}, {"note", why.what()}});
    }
  }
  return entries;
}

}  // namespace twip
