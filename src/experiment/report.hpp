#pragma once
// Reports are made from the files of an output folder only (experiment.json, runs.csv,
// bisection.csv, pole_splits.csv, linearizations.json), so one run and a merge of its shards
// write the same report.
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "twip/io/table.hpp"
#include "twip/sim/metrics.hpp"

namespace twip::report {

// exception-escape reports the implicit move constructor, noexcept because every member's is:
// its analysis reaches throwing code inside nlohmann::json's own noexcept move (third party).
struct Inputs {  // NOLINT(bugprone-exception-escape)
  nlohmann::json experiment;      ///< experiment.json (dump_experiment)
  nlohmann::json linearizations;  ///< linearizations.json: models, designs
  Table runs;
  std::optional<Table> bisection, splits;
  std::vector<std::string> figures;     ///< PNG files, relative to the folder
  std::vector<std::string> animations;  ///< GIF files written, relative to the folder
};

/// Reads the tables and JSON files of an output folder. Throws InputError naming the file.
Inputs read_inputs(const std::string& out_dir);

/// The metrics of row r of a runs or pole-split table.
RunMetrics metrics_of(const Table& table, size_t r);

/// Figures (plot script), animations, then report.md (paper or study report), atomically.
void write_report(const std::string& out_dir, std::ostream& log);

std::string paper_report_markdown(const Inputs& inputs);
std::string study_report_markdown(const Inputs& inputs);

/// Shared pieces.
std::string num(double v, int digits = 3);
std::string opt(const std::optional<double>& v, int digits = 3);
std::string linearizations_section(const Inputs& inputs);
std::string gains_section(const Inputs& inputs);
std::string figures_section(const Inputs& inputs);

}  // namespace twip::report
