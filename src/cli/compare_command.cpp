// `twip compare LOG.csv`: the controller run on the model from the log's initial state,
// measured vs simulated per channel (docs/identification.md, "Comparing").
#include <iostream>

#include "command_flags.hpp"
#include "commands.hpp"
#include "model_flags.hpp"
#include "operating_flags.hpp"
#include "twip/errors.hpp"
#include "twip/format.hpp"
#include "twip/identification/compare.hpp"
#include "twip/io/atomic_file.hpp"

namespace twip::cli {
namespace {

/// t, then <channel>_measured, <channel>_simulated per channel, in the log's units.
std::string comparison_csv(const Comparison& c) {
  std::string text = "t";
  for (const std::string& ch : c.channels) text += "," + ch + "_measured," + ch + "_simulated";
  text += "\n";
  for (Eigen::Index r = 0; r < c.t_s.size(); ++r) {
    text += format_number(c.t_s[r]);
    for (Eigen::Index j = 0; j < c.measured.cols(); ++j)
      text += "," + format_number(c.measured(r, j)) + "," + format_number(c.simulated(r, j));
    text += "\n";
  }
  return text;
}

nlohmann::json comparison_json(const Comparison& c, const std::string& log) {
  nlohmann::json nrmse;
  for (size_t j = 0; j < c.channels.size(); ++j)
    nrmse[c.channels[j]] = std::isfinite(c.nrmse[j]) ? nlohmann::json(c.nrmse[j]) : nlohmann::json(nullptr);
  const Trajectory& t = c.run.run.trajectory;
  return {{"log", log}, {"status", to_string(t.status)}, {"reason", t.reason},
          {"samples", c.t_s.size()}, {"nrmse", nrmse}};
}

}  // namespace

int compare_command(int argc, char** argv, std::ostream& info) {
  const Args a = parse_command(argc, argv, "compare");
  if (a.positional.size() != 1)
    throw input_error("command line", "LOG.csv", std::to_string(a.positional.size()) + " given",
                      "give exactly one log CSV");
  const std::string log_path = a.positional.front();
  RunSpecification run;
  run.model = require_model(a);
  run.robot = robot_from(a);
  run.options = model_options_from(a, {run.model, a.get("--design-model", run.model)});
  run.controller = controller_from(a, run.model);
  run.scenario.name = "log " + log_path;
  if (a.has("-o")) require_distinct_output(a.get("-o"), {{"LOG.csv", log_path}, {"--params", a.get("--params")}});
  const IdentificationLog log = read_identification_log(log_path);
  for (const std::string& note : log.notes) info << "twip compare: note: " << note << "\n";
  const Comparison c = compare_with_log(log, run);
  if (a.has("-o")) write_file_atomically(a.get("-o"), comparison_csv(c));
  const nlohmann::json out = comparison_json(c, log_path);
  if (a.has("--json")) {
    std::cout << out.dump() << "\n";
  } else {
    std::cout << "twip compare: " << run.model << " / " << c.run.controller.label << " on " << log_path
              << ": run " << out["status"].get<std::string>() << ", " << c.t_s.size() << " samples\n";
    for (size_t j = 0; j < c.channels.size(); ++j)
      std::cout << "  NRMSE " << c.channels[j] << " " << format_number(c.nrmse[j]) << "\n";
  }
  if (a.has("-o")) info << "twip compare: wrote " << a.get("-o") << "\n";
  return 0;
}

}  // namespace twip::cli
