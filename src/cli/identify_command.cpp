// `twip identify`: grey-box estimation of robot-file keys from logs (docs/identification.md).
#include <iomanip>
#include <iostream>
#include <sstream>

#include "command_flags.hpp"
#include "commands.hpp"
#include "model_flags.hpp"
#include "twip/cpu_count.hpp"
#include "twip/errors.hpp"
#include "twip/format.hpp"
#include "twip/identification/identify.hpp"
#include "twip/io/atomic_file.hpp"

namespace twip::cli {
namespace {

std::vector<IdentificationLog> read_logs(const std::vector<std::string>& paths, std::ostream& info) {
  std::vector<IdentificationLog> logs;
  for (const std::string& path : paths) {
    logs.push_back(read_identification_log(path));
    for (const std::string& note : logs.back().notes) info << "twip identify: note: " << note << "\n";
  }
  return logs;
}

std::vector<std::string> split_keys(const std::string& text) {
  std::vector<std::string> keys;
  std::stringstream in(text);
  for (std::string key; std::getline(in, key, ',');) keys.push_back(key);
  return keys;
}

/// The human-readable report: estimates ± SE, correlation, verdict, NRMSE.
void print_report(const IdentificationResult& r, std::ostream& out) {
  // Columns wide enough for a shortest round-trip double (up to 24 characters) and a space.
  out << std::left << std::setw(26) << "key" << std::setw(25) << "nominal" << std::setw(25) << "estimate"
      << std::setw(25) << "std. error" << "unit\n";
  for (size_t i = 0; i < r.keys.size(); ++i) {
    const auto e = static_cast<Eigen::Index>(i);
    out << std::setw(26) << r.keys[i] << std::setw(25) << format_number(r.nominal[e]) << std::setw(25)
        << format_number(r.estimate[e]) << std::setw(25)
        << (std::isfinite(r.standard_error[e]) ? format_number(r.standard_error[e]) : "undetermined")
        << r.units[i] << "\n";
  }
  out << "correlation:\n";
  for (Eigen::Index i = 0; i < r.correlation.rows(); ++i) {
    out << "  ";
    for (Eigen::Index j = 0; j < r.correlation.cols(); ++j)
      out << std::right << std::setw(8) << std::fixed << std::setprecision(3) << r.correlation(i, j);
    out << std::defaultfloat << std::setprecision(6) << "\n";
  }
  out << (r.identifiable ? "identifiable: every fitted key is determined by these logs\n"
                         : "NOT identifiable from these logs:\n");
  for (const Unidentifiable& u : r.unidentifiable) out << "  " << u.combination << "\n";
  const auto print_fits = [&](const std::vector<PredictionFit>& fits, const char* what) {
    for (const PredictionFit& f : fits) {
      out << what << " " << f.log << " (one-step NRMSE):";
      for (size_t c = 0; c < f.channels.size(); ++c) out << " " << f.channels[c] << " " << format_number(f.nrmse[c]);
      out << "\n";
    }
  };
  print_fits(r.fit, "fit");
  print_fits(r.validation, "validation");
}

}  // namespace

int identify_command(int argc, char** argv, std::ostream& info) {
  const Args a = parse_command(argc, argv, "identify");
  require_no_positional(a);
  if (!a.has("--log")) throw input_error("command line", "--log", "", "required: at least one log CSV");
  if (!a.has("--fit")) throw input_error("command line", "--fit", "", "required: the keys to fit, key,key,...");
  IdentificationProblem problem;
  problem.model = require_model(a);
  problem.nominal = robot_from(a);
  problem.options = model_options_from(a, {problem.model});
  problem.fit_keys = split_keys(a.get("--fit"));
  problem.threads = usable_cpus();
  if (a.has("--predictor")) problem.predictor = a.get("--predictor");
  problem.imu_height_m = imu_height_from(a);
  std::vector<std::pair<std::string, std::string>> inputs{{"--params", a.get("--params")}};
  for (const std::string& log : a.all("--log")) inputs.emplace_back("--log", log);
  for (const std::string& log : a.all("--validate")) inputs.emplace_back("--validate", log);
  if (a.has("-o")) require_distinct_output(a.get("-o"), inputs);
  const std::vector<IdentificationLog> logs = read_logs(a.all("--log"), info);
  const std::vector<IdentificationLog> validation = read_logs(a.all("--validate"), info);
  const IdentificationResult result = identify(problem, logs, validation);
  if (a.has("-o"))
    write_file_atomically(a.get("-o"), robot_file_text(result.fitted, "fitted by twip identify (" +
                                                                      problem.model + " model; keys " +
                                                                      a.get("--fit") + ")"));
  if (a.has("--json")) std::cout << to_json(result).dump() << "\n";
  else print_report(result, std::cout);
  if (a.has("-o")) info << "twip identify: wrote " << a.get("-o") << "\n";
  return 0;
}

}  // namespace twip::cli
