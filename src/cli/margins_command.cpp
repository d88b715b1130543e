// `twip margins`: loop analysis of one controller on one model, at upright rest or at the
// trims of --about: margins per motor input and MIMO, continuous and (for a sampled
// controller) the sampled loop, through the one pairing analysis (analyse_pairing).
#include <iostream>
#include <stdexcept>

#include "command_flags.hpp"
#include "commands.hpp"
#include "loop_flags.hpp"
#include "model_flags.hpp"
#include "operating_flags.hpp"
#include "twip/analysis/pairing_margins.hpp"
#include "twip/errors.hpp"
#include "twip/experiment/controller_kinds.hpp"
#include "twip/format.hpp"
#include "twip/io/atomic_file.hpp"

namespace twip::cli {

int margins_command(int argc, char** argv, std::ostream&) {
  const Args a = parse_command(argc, argv, "margins");
  require_no_positional(a);
  PairingRequest request;
  request.model = require_model(a);
  request.robot = robot_from(a);
  request.options = model_options_from(a, {request.model, a.get("--design-model", request.model)});
  request.spec = required_controller_from(a, request.model);
  request.delay_s = measurement_delay_from(a, request.spec.options.sample_period_s);
  if (a.has("--about")) request.about = about_from(a);
  if (a.has("--bode"))
    require_distinct_output(a.get("--bode"),
                            {{"--params", a.get("--params")},
                             {"--controller gains:", request.spec.type == "gains"
                                                         ? request.spec.kind<GainFileOptions>().file
                                                         : ""}});
  const PairingAnalysis analysis = analyse_pairing(request);
  if (a.has("--bode")) {
    std::string csv;
    try {  // a periodic loop has none: refused with the reason, before any output
      csv = frequency_response_csv(analysis.loops);
    } catch (const std::invalid_argument& e) {
      throw input_error("command line", "--bode", a.get("--bode"), e.what());
    }
    write_file_atomically(a.get("--bode"), csv);
  }
  std::cout << analysis.json.dump(a.has("--json") ? -1 : 2) << "\n";
  return 0;
}

}  // namespace twip::cli
