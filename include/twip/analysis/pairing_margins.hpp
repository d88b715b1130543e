#pragma once
/// @file The front ends' one loop analysis of a controller x model pairing: `twip margins`,
/// the Python `twip.margins` / `twip.bode` and (through the loops it stores in
/// linearizations.json) the study report all call analyse_pairing.
///
/// input:  a controller spec (its design model and design robot set), the run model, robot
///         and model options, optionally an operating point (design and analysis at its trims)
///         and an extra measurement delay
/// output: the designed controller's loops (continuous and, sampled, at its control_dt) on the
///         run model's linearization (at rest, or at the run model's own trim), broken at the
///         motor inputs; their margins as JSON (margins_output.hpp)
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "twip/analysis/margins_output.hpp"
#include "twip/design/trim.hpp"
#include "twip/experiment/controller_spec.hpp"
#include "twip/models/models.hpp"

namespace twip {

struct PairingRequest {
  ControllerSpec spec;   ///< design_model set (empty = the run model); design_robot set
  std::string model;     ///< the run model
  RobotParams robot;
  ModelOptions options;
  /// Design and analyse at this steady motion's trims (design model's for the design, run
  /// model's for the plant); unset = upright rest.
  std::optional<OperatingPoint> about;
  double delay_s = 0.0;  ///< extra measurement delay of the sampled loop, s (>= 0)
  /// Where the request came from, for InputError messages ("command line", "twip.margins").
  std::string source = "command line";
  /// The flag or key naming `about` in messages.
  std::string about_key = "--about";
  /// A gain given instead of design_gain's (Python's twip.Gains(K)).
  std::optional<GainMatrix> gain;
};

struct PairingAnalysis {
  PairingLoops loops;
  /// {"model", "controller", "design_model", ["operating_point", "trim"], "continuous",
  ///  "sampled"}: what `twip margins --json` prints.
  nlohmann::json json;
};

/// Designs the controller (at the trim when `about`), builds its loops and analyses them.
/// Throws InputError (naming request.source) for an impossible design, a controller with no
/// linear part, or a loop that cannot be analysed (the reason in the message).
/// `with_margins = false` only builds the loops (json without margins).
PairingAnalysis analyse_pairing(const PairingRequest& request, bool with_margins = true);

}  // namespace twip
