#include "operating_flags.hpp"

#include <sstream>

#include "model_flags.hpp"
#include "twip/errors.hpp"
#include "twip/experiment/controller_kinds.hpp"
#include "twip/format.hpp"
#include "twip/models/robot_params.hpp"

namespace twip::cli {

OperatingPoint about_from(const Args& args) {
  OperatingPoint point;
  if (!args.has("--about")) return point;
  const auto values = parse_assignments(args.get("--about"), "--about", {"v", "heading_rate", "slope"});
  const auto value = [&](const char* key) { return values.count(key) ? values.at(key) : 0.0; };
  point.v_mps = value("v");
  point.heading_rate_radps = value("heading_rate");
  point.slope_rad = value("slope");
  return point;
}

Trim trim_from(const Plant& plant, const OperatingPoint& point, const std::string& flag,
               const std::string& text) {
  TrimRequest request;
  request.point = point;
  request.source = "command line";
  request.key = flag;
  request.value = text;
  return find_trim(plant, request);
}

nlohmann::json trim_json(const Trim& trim) {
  nlohmann::json out;
  for (int i = 0; i < 6; ++i) out["state"][state_names()[i]] = trim.y[i];
  for (int i = 0; i < 2; ++i) out["input"][input_names()[i]] = trim.u[i];
  out["residual"] = trim.residual;
  out["iterations"] = trim.iterations;
  out["operating_point"] = {{"v", trim.y[kV]},
                            {"heading_rate", trim.y[kHeadingRate]},
                            {"slope", trim.load.ground_slope_rad}};
  return out;
}

namespace {


void require_kind(const Args& args, const std::string& flag, const ControllerSpec& spec,
                  const std::vector<std::string>& kinds) {
  for (const std::string& kind : kinds)
    if (spec.type == kind) return;
  throw input_error("command line", flag, shorten_for_message(args.get(flag)),
                    "applies to --controller " + one_of(kinds) + ", not " + spec.type);
}

}  // namespace

void apply_weight_flags(const Args& args, ControllerSpec& spec) {
  if (args.has("--Q")) {
    require_kind(args, "--Q", spec, {"lqr"});
    spec.kind<LqrWeights>().Q = number_list(
        args, "--Q", 6, [](double v) { return v >= 0; }, "LQR state weights must be >= 0");
  }
  if (args.has("--R")) {
    require_kind(args, "--R", spec, {"lqr"});
    spec.kind<LqrWeights>().R = number_list(
        args, "--R", 2, [](double v) { return v > 0; }, "LQR input weights must be > 0");
  }
  if (!args.has("--poles")) return;
  require_kind(args, "--poles", spec, {"pp", "pismc"});
  const std::vector<double> poles = number_list(
      args, "--poles", 6, [](double v) { return v < 0; }, "poles must be negative (real)");
  PolePlacementOptions& o =
      spec.type == "pp" ? spec.kind<PolePlacementOptions>() : spec.kind<PismcOptions>().placement;
  o.poles = poles;
  o.balance_poles.assign(poles.begin(), poles.begin() + 4);
  o.heading_poles.assign(poles.begin() + 4, poles.end());
}

ControllerSpec controller_from(const Args& a, const std::string& model) {
  const CommandLineFlags flags{[&a](const std::string& flag) { return a.has(flag); },
                               [&a](const std::string& flag, double fallback) {
                                 return non_negative(a, flag, fallback);
                               }};
  ControllerSpec spec = controller_from_command_line(a.get("--controller", "none"), flags);
  spec.design_model = a.get("--design-model", model);
  spec.design_robot = robot_from(a);  // what --params/--set give: the estimators' geometry
  apply_weight_flags(a, spec);
  return spec;
}

std::vector<std::string> controller_flags() {
  std::vector<std::string> flags{"--controller", "--design-model", "--control-dt", "--saturation",
                                 "--Q", "--R", "--poles"};
  for (const std::string& flag : controller_kind_flags()) flags.push_back(flag);
  return flags;
}

}  // namespace twip::cli
