#pragma once
// experiment.json and linearizations.json as the reports read them: every key a report
// needs, typed, read in one place (experiment_record.cpp) from the layout dump_experiment and
// the design phase write (format version kOutputFormatVersion). The reports use these members instead of string lookups into the
// raw JSON, so a renamed or retyped key fails here, once, with the file and key named.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "twip/analysis/margins_output.hpp"

namespace twip::report {

struct ScenarioEntry {
  std::string name;
  std::array<double, 6> x0{};  ///< initial state, canonical order
  double duration_s = 0.0;
};

struct ControllerEntry {
  std::string name, type;
  double control_dt_s = 0.0;
  bool design_point = false;  ///< the entry has a design_point (not null)
};

struct BisectionEntry {
  std::string param;
  double low = 0.0, high = 0.0, tolerance = 0.0;
  std::vector<std::string> scenarios;  ///< empty = every scenario
  /// True when this search bisects scenario `name`.
  bool bisects(const std::string& name) const;
};

struct AnimationEntry {
  std::string scenario, controller, file;
  std::vector<std::string> models;
};

struct ExperimentRecord {
  int format_version = 0;
  std::string name, description, notes, source;
  std::string report;  ///< "paper" or "study"
  std::uint64_t seed = 0;
  long points = 0;  ///< counts.points
  std::vector<std::string> models;
  std::vector<ScenarioEntry> scenarios;
  std::vector<ControllerEntry> controllers;
  std::vector<std::string> sweep_params;  ///< one per sweep axis, in order
  bool random_sampling = false;
  std::vector<BisectionEntry> bisections;
  std::vector<AnimationEntry> animations;

  std::vector<std::string> scenario_names() const;
  std::vector<std::string> controller_names() const;
};

/// linearizations.json's entries as the reports read them (experiment_run.cpp writes them).
using Matrix = std::vector<std::vector<double>>;

struct ModelLinearization {
  std::string model;
  Matrix A, B;  ///< upright rest, nominal robot
};

struct DesignPointEntry {
  std::string scenario;
  double v = 0.0, heading_rate = 0.0, slope = 0.0, trim_pitch = 0.0;
  Matrix A, B;  ///< the run model linearized at its own trim there
};

/// One controller x run-model pairing.
struct DesignEntry {
  std::string controller, model, design_model;
  Matrix K;                                              ///< 2 x 6
  std::vector<std::array<double, 2>> closed_loop_poles;  ///< (re, im) of eig(A - B K)
  double control_dt_s = 0.0;
  std::optional<double> closed_loop_max_real_1ps;  ///< empty where JSON has null (not finite)
  std::optional<DesignPointEntry> design_point;    ///< a design at a scenario's steady motion
  /// The pairing's loops for the report's margins; empty where the file has null (a loop
  /// the analysis does not cover; "loops_note" says why).
  std::optional<PairingLoops> loops;
};

struct LinearizationsRecord {
  std::vector<ModelLinearization> models;  ///< in the file's (sorted) order
  std::vector<DesignEntry> designs;
};

/// One ray of an roa.json entry (analyse_roa's "rays" and, with a certificate, its "rays").
struct RoaRayEntry {
  std::string direction;  ///< "pitch=1,pitch_rate=-3"
  double limit = 0.0;     ///< largest_recovered, the ray's scale a
  bool bounded = true;    ///< smallest_failed is not null (a failed run was found)
  std::string failure;
  std::optional<double> certified_extent, conservatism;  ///< with a certificate, in the subspace
};

struct RoaVolumeEntry {
  long samples = 0, recovered = 0;
  double fraction = 0.0, fraction_low = 0.0, fraction_high = 0.0, confidence = 0.0;
  double volume = 0.0, box_volume = 0.0;
};

/// One (controller, model) entry of roa.json.
struct RoaEntry {
  std::string controller, model;
  std::vector<RoaRayEntry> rays;
  std::optional<double> certified_level;  ///< the certificate's level (0: none proven)
  std::string certificate_note;           ///< why the loop has no certificate ("" if asked and covered)
  std::optional<RoaVolumeEntry> volume;
  int slices = 0;
};

/// One loop (continuous or sampled) of a robustness.json entry.
struct RobustLoopEntry {
  std::string loop;
  double upper = 0.0;
  bool no_point = false;  ///< no destabilising point up to the scale limit
  std::optional<double> lower, gap;
  std::vector<std::pair<std::string, double>> point;  ///< (key, value); empty with no_point
  std::string lower_note;
};

/// One controller's entry of robustness.json.
struct RobustnessEntry {
  std::string controller;
  std::string box;  ///< "chassis_mass: 2.13 -1 +1" (nominal, minus, plus per key)
  std::vector<RobustLoopEntry> loops;
  std::string note;  ///< the loop could not be analysed (no loops then)
};

/// The files of a study's `roa:` and `robustness:` sections in its output folder
/// (runner/analysis_phase.hpp writes them; merge copies them from the shard that has them).
inline constexpr const char* kRoaFile = "roa.json";
inline constexpr const char* kRobustnessFile = "robustness.json";

/// roa.json and robustness.json as the reports read them.
std::vector<RoaEntry> read_roa_record(const nlohmann::json& roa, const std::string& path);
std::vector<RobustnessEntry> read_robustness_record(const nlohmann::json& robustness,
                                                    const std::string& path);

/// Reads the record from experiment.json's parsed JSON. Throws InputError naming `path` and
/// the key path (`controllers[1].control_dt`) for a missing or mistyped key.
ExperimentRecord read_experiment_record(const nlohmann::json& experiment, const std::string& path);
/// The same for linearizations.json.
LinearizationsRecord read_linearizations_record(const nlohmann::json& linearizations,
                                                const std::string& path);

}  // namespace twip::report
