#pragma once
// Flags that name an operating point (--about, or trim's --v/--heading-rate/--slope) and
// controller weights (--Q, --R, --poles), shared by trim, linearize, design and simulate.
#include <string>

#include <nlohmann/json.hpp>

#include "args.hpp"
#include "twip/design/trim.hpp"
#include "twip/experiment/controller_spec.hpp"

namespace twip::cli {

/// --about v=..,heading_rate=..,slope=.. (each key optional, default 0).
OperatingPoint about_from(const Args& args);
/// The trim of `plant` at `point`, refusals naming `flag` and its text as given.
Trim trim_from(const Plant& plant, const OperatingPoint& point, const std::string& flag,
               const std::string& text);
/// {"state": {s, v, pitch, ...}, "input": {V_R, V_L}, "residual", "iterations",
///  "operating_point": {v, heading_rate, slope}}, every value by its canonical name.
nlohmann::json trim_json(const Trim& trim);

/// --controller and the kinds' flags (controller_kind_flags()), --design-model (default
/// `model`), --Q, --R, --poles => a spec.
ControllerSpec controller_from(const Args& args, const std::string& model);
/// The flags controller_from() reads, for parse_args.
std::vector<std::string> controller_flags();

/// --Q and --R (lqr: 6 and 2 comma-separated diagonal weights) and --poles (pp and pismc:
/// six negative poles, the first four balance, the last two heading with the decoupled
/// placement) into `spec`; refused on another kind, naming the flag.
void apply_weight_flags(const Args& args, ControllerSpec& spec);

}  // namespace twip::cli
