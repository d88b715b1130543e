#pragma once
// Flags that name an operating point (--about, or trim's --v/--heading-rate/--slope) and a
// controller (--controller and its keys' flags), shared by trim, linearize, design, simulate
// and margins.
#include <string>

#include <nlohmann/json.hpp>

#include "args.hpp"
#include "twip/design/trim.hpp"
#include "twip/experiment/controller_spec.hpp"
#include "twip/sim/excitation.hpp"

namespace twip::cli {

/// --about v=..,heading_rate=..,slope=.. (each key optional, default 0).
OperatingPoint about_from(const Args& args);
/// The trim of `plant` at `point`, refusals naming `flag` and its text as given.
Trim trim_from(const Plant& plant, const OperatingPoint& point, const std::string& flag,
               const std::string& text);
/// {"state": {s, v, pitch, ...}, "input": {V_R, V_L}, "residual", "iterations",
///  "operating_point": {v, heading_rate, slope}}, every value by its canonical name.
nlohmann::json trim_json(const Trim& trim);

/// --controller KIND and a flag per controller key (controller_key_flags(): --design-model,
/// default `model`; --control-dt, --saturation; every kind's keys, --integral-weight 1000,
/// --Q 400,4,100,1,100,1), read as the experiment file reads them => a spec.
ControllerSpec controller_from(const Args& args, const std::string& model);
/// controller_from for a command that needs a controller: --controller missing is refused
/// naming the kinds.
ControllerSpec required_controller_from(const Args& args, const std::string& model);
/// --excitation TYPE:key=value,... (`twip simulate`, and `twip compare` replaying a log's) =>
/// the scenario's excitation, read through the file's `scenario.excitation` keys
/// (experiment_schema::excitation_keys(): the same names, units, checks and messages).
Excitation excitation_from(const std::string& text);

/// The flags controller_from() reads, for parse_args.
std::vector<std::string> controller_flags();

}  // namespace twip::cli
