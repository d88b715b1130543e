// The one loop analysis of a pairing for every front end (twip/analysis/pairing_margins.hpp).
#include "twip/analysis/pairing_margins.hpp"

#include <stdexcept>

#include "twip/errors.hpp"
#include "twip/types.hpp"

namespace twip {
namespace {

/// The linearization of `model` at rest or at its trim of `request.about` (kept in `trim`).
LinearModel linearization(const std::string& model, const PairingRequest& request,
                          std::optional<Trim>& trim, const std::string& model_key) {
  const auto plant = make_plant(model, request.robot, request.options, model_key);
  if (!request.about) return plant->linearize();
  TrimRequest t;
  t.point = *request.about;
  t.source = request.source;
  t.key = request.about_key;
  trim = find_trim(*plant, t);
  return linearize_at_trim(*plant, *trim);
}

nlohmann::json trim_summary(const Trim& trim) {
  return {{"pitch", trim.y[kPitch]}, {"V_R", trim.u[kVR]}, {"V_L", trim.u[kVL]},
          {"residual", trim.residual}};
}

}  // namespace

PairingAnalysis analyse_pairing(const PairingRequest& request, bool with_margins) {
  ControllerSpec spec = request.spec;
  if (spec.design_model.empty()) spec.design_model = request.model;
  std::optional<Trim> run_trim, design_trim;
  const LinearModel run = linearization(request.model, request, run_trim, "--model");
  const LinearModel design = spec.design_model == request.model
                                 ? run
                                 : linearization(spec.design_model, request, design_trim,
                                                 "--design-model");
  if (spec.design_model == request.model) design_trim = run_trim;
  const GainMatrix K = request.gain ? *request.gain : design_gain(spec, design, request.source);
  std::unique_ptr<Controller> controller = build_controller_with_gain(spec, K, design, request.source);
  if (design_trim) controller = about_trim(std::move(controller), *design_trim);
  PairingAnalysis out;
  try {
    // The sensor rows at the run model's trim (its lean, turn and slope), as its A, B.
    SensorOperatingPoint at;
    if (run_trim) at = {run_trim->y, run_trim->load.ground_slope_rad};
    out.loops = pairing_loops(*controller, run, request.robot, request.delay_s, at);
  } catch (const std::invalid_argument& e) {
    throw input_error(request.source, "controller", spec.label, e.what());
  }
  out.json = {{"model", request.model}, {"controller", spec.label},
              {"design_model", spec.design_model}};
  if (request.about) {
    out.json["operating_point"] = {{"v", request.about->v_mps},
                                   {"heading_rate", request.about->heading_rate_radps},
                                   {"slope", request.about->slope_rad}};
    out.json["trim"] = trim_summary(*run_trim);
    if (design_trim && spec.design_model != request.model)
      out.json["design_trim"] = trim_summary(*design_trim);
  }
  if (with_margins) out.json.update(pairing_margins_json(out.loops));
  return out;
}

}  // namespace twip
