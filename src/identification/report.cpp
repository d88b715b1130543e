/// @file What identification prints and writes: JSON and the fitted robot file.
#include <cmath>

#include "twip/format.hpp"
#include "twip/identification/identify.hpp"
#include "twip/io/results.hpp"

namespace twip {
namespace {

/// A number, or null where it is not defined (a standard error of an undetermined key).
nlohmann::json number_or_null(double value) {
  return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
}

nlohmann::json fits_json(const std::vector<PredictionFit>& fits) {
  nlohmann::json out = nlohmann::json::array();
  for (const PredictionFit& f : fits) {
    nlohmann::json nrmse;
    for (size_t i = 0; i < f.channels.size(); ++i) nrmse[f.channels[i]] = f.nrmse[i];
    out.push_back({{"log", f.log}, {"intervals", f.intervals}, {"nrmse", nrmse}});
  }
  return out;
}

}  // namespace

nlohmann::json to_json(const IdentificationResult& r) {
  nlohmann::json keys = nlohmann::json::array(), correlation = nlohmann::json::array();
  for (size_t i = 0; i < r.keys.size(); ++i) {
    const auto e = static_cast<Eigen::Index>(i);
    keys.push_back({{"key", r.keys[i]}, {"unit", r.units[i]}, {"nominal", r.nominal[e]},
                    {"estimate", r.estimate[e]}, {"standard_error", number_or_null(r.standard_error[e])}});
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index j = 0; j < r.correlation.cols(); ++j) row.push_back(number_or_null(r.correlation(e, j)));
    correlation.push_back(row);
  }
  nlohmann::json unidentifiable = nlohmann::json::array(), weights;
  for (const Unidentifiable& u : r.unidentifiable)
    unidentifiable.push_back({{"keys", u.keys},
                              {"combination", u.combination},
                              {"direction", std::vector<double>(u.direction.data(), u.direction.data() + u.direction.size())},
                              {"singular_value_ratio", u.singular_value_ratio}});
  for (size_t c = 0; c < r.channels.size(); ++c) weights[r.channels[c]] = r.channel_weights[c];
  return {{"method", r.method + " prediction error (docs/identification.md)"},
          {"keys", keys},
          {"correlation", correlation},
          {"singular_values", std::vector<double>(r.singular_values.data(),
                                                  r.singular_values.data() + r.singular_values.size())},
          {"identifiable", r.identifiable},
          {"unidentifiable", unidentifiable},
          {"channel_weights", weights},
          {"noise_variance", r.noise_variance},
          {"residuals", r.residuals},
          {"iterations", r.iterations},
          {"termination", r.termination},
          {"fit", fits_json(r.fit)},
          {"validation", fits_json(r.validation)}};
}

std::string robot_file_text(const RobotParams& robot, const std::string& header) {
  std::string text = "# " + header + "\n";
  for (const ParamField& f : robot_param_fields()) {
    const double value = robot.*f.member;
    // An optional key not given (at its default: 0, or 1 for the gear) stays not given.
    if (!f.required && value == RobotParams{}.*f.member) continue;
    std::string line = std::string(f.key) + ": " + format_number(value);
    line += std::string(line.size() < 36 ? 36 - line.size() : 1, ' ');
    text += line + "# " + f.unit + "\n";
  }
  return text;
}

}  // namespace twip
