// `twip compare LOG.csv`: the controller run on the model from the log's initial state,
// measured vs simulated per channel (docs/identification.md, "Comparing").
#include <iostream>

#include "command_flags.hpp"
#include "commands.hpp"
#include "model_flags.hpp"
#include "operating_flags.hpp"
#include "plot_figure.hpp"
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

nlohmann::json comparison_json(const Comparison& c, const std::string& log, const std::string& model) {
  nlohmann::json nrmse;
  for (size_t j = 0; j < c.channels.size(); ++j)
    nrmse[c.channels[j]] = std::isfinite(c.nrmse[j]) ? nlohmann::json(c.nrmse[j]) : nlohmann::json(nullptr);
  const Trajectory& t = c.run.run.trajectory;
  return {{"log", log}, {"model", model}, {"controller", c.run.controller.label},
          {"status", to_string(t.status)}, {"reason", t.reason},
          {"samples", c.t_s.size()}, {"reference", c.reference_columns}, {"nrmse", nrmse}};
}

/// The figure's data: the command's JSON plus the series, channel by channel.
nlohmann::json comparison_series(const Comparison& c, nlohmann::json out) {
  const auto column = [](const Eigen::MatrixXd& m, Eigen::Index j) {
    return std::vector<double>(m.col(j).data(), m.col(j).data() + m.rows());
  };
  nlohmann::json measured = nlohmann::json::array(), simulated = nlohmann::json::array();
  for (Eigen::Index j = 0; j < c.measured.cols(); ++j) {
    measured.push_back(column(c.measured, j));
    simulated.push_back(column(c.simulated, j));
  }
  out["comparison"] = {{"channels", c.channels},
                       {"t", std::vector<double>(c.t_s.data(), c.t_s.data() + c.t_s.size())},
                       {"measured", std::move(measured)},
                       {"simulated", std::move(simulated)}};
  return out;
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
  if (a.has("--excitation")) {  // the log's own; validated with the run's scenario
    run.scenario.scenario.excitation = excitation_from(a.get("--excitation"));
    validate_scenario(run.scenario.scenario, "command line", as_flag);
  }
  for (const char* flag : {"-o", "--plot"})
    if (a.has(flag)) require_distinct_output(a.get(flag), {{"LOG.csv", log_path}, {"--params", a.get("--params")}});
  const IdentificationLog log = read_identification_log(log_path);
  for (const std::string& note : log.notes) info << "twip compare: note: " << note << "\n";
  const Comparison c = compare_with_log(log, run, imu_height_from(a));
  if (a.has("-o")) write_file_atomically(a.get("-o"), comparison_csv(c));
  const nlohmann::json out = comparison_json(c, log_path, run.model);
  if (a.has("--plot")) plot_figure(a.get("--plot"), comparison_series(c, out), info);
  if (a.has("--json")) {
    std::cout << out.dump() << "\n";
  } else {
    std::cout << "twip compare: " << run.model << " / " << c.run.controller.label << " on " << log_path
              << ": run " << out["status"].get<std::string>() << ", " << c.t_s.size() << " samples, "
              << (c.reference_columns.empty() ? "the controller's reference" : "the log's reference") << "\n";
    for (size_t j = 0; j < c.channels.size(); ++j)
      std::cout << "  NRMSE " << c.channels[j] << " " << format_number(c.nrmse[j]) << "\n";
  }
  if (a.has("-o")) info << "twip compare: wrote " << a.get("-o") << "\n";
  return 0;
}

}  // namespace twip::cli
