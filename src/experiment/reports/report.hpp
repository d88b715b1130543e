#pragma once
// Reports are made from the files of an output folder only (experiment.json, runs.csv,
// bisection.csv, pole_splits.csv, linearizations.json), so one run and a merge of its shards
// write the same report.
#include <atomic>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "../records/experiment_record.hpp"
#include "twip/experiment/run_record.hpp"

namespace twip::report {

/// The reports read the folder's JSON files only through the typed records.
struct Inputs {
  ExperimentRecord record;                    ///< experiment.json (dump_experiment), typed
  LinearizationsRecord linearization_record;  ///< linearizations.json, typed
  RecordLayout layout;  ///< runs.csv's sweep and diff columns
  std::vector<RunRecord> runs;
  std::optional<std::vector<BisectionRecord>> bisection;
  std::optional<std::vector<PoleSplitRecord>> splits;
  std::optional<std::vector<RoaEntry>> roa;                ///< roa.json
  std::optional<std::vector<RobustnessEntry>> robustness;  ///< robustness.json
  std::vector<std::string> figures;     ///< PNG files, relative to the folder
  std::vector<std::string> animations;  ///< GIF files written, relative to the folder
  /// Figures the plot script chose not to draw: "file: reason" (figures/figures.json "skipped").
  std::vector<std::string> skipped_figures;
};

/// Reads the tables (as records) and JSON files of an output folder. Throws InputError naming
/// the file (and the row and column of a bad cell).
Inputs read_inputs(const std::string& out_dir);

/// The metrics a report shows for a run: an error run's are zero and "never".
RunMetrics shown_metrics(const RunRecord& run);

/// Runs a helper script (a shell command); its output goes to `log_file`. Plots are optional
/// output: a failure warns on `log` and returns false. Throws Interrupted when the script was
/// stopped by SIGINT/SIGTERM or `stop` is set.
bool run_script(const std::string& command, const std::string& log_file, std::ostream& log,
                const std::atomic<bool>* stop);

/// run_script of `/usr/bin/python3 SCRIPT ARGS...`, SCRIPT = script_path(name), each argument
/// quoted for the shell.
bool run_python_script(const std::string& name, const std::vector<std::string>& args,
                       const std::string& log_file, std::ostream& log,
                       const std::atomic<bool>* stop);

/// Figures (plot script), animations, then report.md (paper or study report), atomically.
/// Throws Interrupted (report.md not written) when a script was killed by SIGINT/SIGTERM or
/// `stop` is set (a SIGTERM to this process while a script ran).
void write_report(const std::string& out_dir, std::ostream& log,
                  const std::atomic<bool>* stop = nullptr);

std::string paper_report_markdown(const Inputs& inputs);
std::string study_report_markdown(const Inputs& inputs);

/// Study report sections, from the records alone. Outcomes: per (controller, model) the runs,
/// recovered, each status and the linearly stable ones; failures: the runs not ok, the first
/// 25 listed ("" when every run is ok).
std::string outcome_section(const Inputs& inputs, const std::vector<std::string>& controllers,
                            const std::vector<std::string>& models);
std::string failures_section(const Inputs& inputs);
/// The `roa:` and `robustness:` sections (analysis_report.cpp): ray limits with the certified
/// extents, volumes; robust margins with the destabilising points. "" without the file.
std::string roa_section(const Inputs& inputs);
std::string robustness_section(const Inputs& inputs);
/// The contact check (issue 15): per (controller, model) with contact forces, the recoveries
/// that lifted a wheel or needed mu_req > 0.5, and the extremes; "" when no run has contact
/// forces (contact_report.cpp).
std::string contact_section(const Inputs& inputs, const std::vector<std::string>& controllers,
                            const std::vector<std::string>& models);
/// The supply a report checks a run against when its robot gives no motor_supply_voltage, V:
/// twice the paper robot's 12 V, so only demands no small robot's battery gives are flagged.
inline constexpr double kDefaultSupply_V = 24.0;
/// A run's demand over its supply: runs.csv supply_demand_ratio where the robot gives a
/// supply, else peak_abs_voltage_V / kDefaultSupply_V (the peak applied |V| at the output
/// samples, a lower bound of the unsaturated demand). Empty for a run without metrics.
std::optional<double> supply_load(const RunRecord& run);
/// supply_load > 1: the run needed more than the supply (flagged, never re-classified).
bool over_supply(const RunRecord& run);
/// The supply check: the runs whose demand exceeded the robot's motor_supply_voltage
/// (supply_demand_ratio > 1) or, without one, kDefaultSupply_V; the first 25 listed.
std::string supply_section(const Inputs& inputs);

/// Shared pieces.
/// "payload.mass = 0.5 kg, scenario.x0.pitch = 0.2 rad": a run's sweep point with units.
std::string sweep_label(const RecordLayout& layout, const std::vector<double>& values);
std::string num(double v, int digits = 3);
/// `text` for a Markdown table cell: each | escaped (a run's reason may hold "|v|"), as a
/// bare | would end the cell.
std::string table_cell(const std::string& text);
std::string opt(const std::optional<double>& v, int digits = 3);
std::string linearizations_section(const Inputs& inputs);
std::string gains_section(const Inputs& inputs);
std::string figures_section(const Inputs& inputs);
/// The runs' 3-D viewers (views_report.cpp, docs/viewer.md): writes views/twip_viewer.js and
/// one views/<scenario>_<controller>[_p<point>].html per run group with saved trajectories;
/// returns the section linking each run to its view ("" when no trajectory was saved).
std::string write_views(const Inputs& inputs, const std::string& out_dir, std::ostream& log);

}  // namespace twip::report
