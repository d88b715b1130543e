#pragma once
/// @file Writers for results: trajectory CSV (CONVENTIONS columns), metrics and models as JSON.
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "twip/models/robot_params.hpp"
#include "twip/sim/metrics.hpp"
#include "twip/sim/simulate.hpp"
#include "twip/types.hpp"

namespace twip {

/// The column groups of the one trajectory-column declaration.
enum class ColumnGroup {
  core,          ///< every trajectory CSV
  contact,       ///< the CSV of a model with contact forces (full, exact)
  soft_contact,  ///< not in the CSV (docs/conventions.md fixes its columns): Python only
};

/// One trajectory column: its name, unit ("1" for a pure number), group, the significant digits
/// of its CSV cells and its value in an Observation.
struct TrajectoryColumn {
  std::string name;
  std::string unit;
  ColumnGroup group = ColumnGroup::core;
  int digits = 12;
  double (*value)(const Observation&) = nullptr;
};

/// Every trajectory column, declared once, in CSV order: the CSV header and cells, the
/// sidecar's units and Python's SimulationResult columns are derived from it.
const std::vector<TrajectoryColumn>& trajectory_columns();
/// The columns a trajectory's CSV has: core, then contact when `contact_columns`.
std::vector<const TrajectoryColumn*> csv_columns(bool contact_columns);
/// True when the trajectory's CSV has the contact columns (its model computes contact forces).
bool has_contact_columns(const Trajectory& trajectory);

/// CONVENTIONS columns t,s,v,pitch,pitch_rate,heading,heading_rate,x,y,V_R,V_L, then the
/// extras wheel_angle_R,wheel_angle_L,slip_speed,constraint_error, then with contact_columns
/// (a model with contact forces: full, exact) normal_force_R_N,normal_force_L_N,
/// long_force_R_N,long_force_L_N,lateral_force_N,friction_required (docs/conventions.md).
std::string trajectory_csv_header(bool contact_columns = false);
/// Writes the CSV atomically (temporary file, then rename). Throws InputError naming the path.
void write_trajectory_csv(const Trajectory& trajectory, const std::string& path);

/// The layout version of experiment.json and the trajectory sidecars (their "format_version").
/// Raise it whenever their keys change meaning or place: `twip run --resume` refuses a folder
/// written with another version (files without the key are version 1, before the key existed;
/// version 2: each controller carries only its own kind's keys).
inline constexpr int kOutputFormatVersion = 2;

/// What a trajectory CSV holds, for its JSON sidecar: the run's model, robot (after any
/// sweep), controller settings with the gain it ran ("K", 2 x 6, V per state unit in
/// docs/conventions.md order) and scenario, as experiment.json spells them.
struct TrajectoryDescription {
  std::string model;
  RobotParams robot;
  nlohmann::json controller;
  nlohmann::json scenario;
};

/// Every CSV column (trajectory_csv_header order) with its unit ("1" for a pure number); with
/// `contact_columns` the six contact-force columns of the full and exact models too.
std::vector<std::pair<std::string, std::string>> trajectory_column_units(bool contact_columns = false);

/// "<csv_path>.json": where a trajectory's sidecar is.
std::string trajectory_sidecar_path(const std::string& csv_path);

/// The sidecar: {"format_version", "twip_version", "model", "robot" (key: value), "robot_units", "controller",
/// "scenario", "columns" [{"name", "unit"}], "status", "reason"}. No time stamp or path: the
/// same run gives the same bytes (studies stay byte-identical under jobs, shards, resume).
nlohmann::json trajectory_sidecar(const TrajectoryDescription& description, const Trajectory& trajectory);

/// Writes trajectory_sidecar beside `csv_path` atomically. Throws InputError naming the path.
void write_trajectory_sidecar(const TrajectoryDescription& description, const Trajectory& trajectory,
                              const std::string& csv_path);

nlohmann::json to_json(const LinearModel& model);  ///< {"states","inputs","A","B"}
nlohmann::json to_json(const Eigen::MatrixXd& matrix);  ///< rows of numbers
/// [[re, im], ...] by ascending real part (then imaginary), so the output is reproducible.
nlohmann::json eigenvalues_json(const Eigen::VectorXcd& values);

}  // namespace twip
