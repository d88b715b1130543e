#pragma once
/// @file Writers for results: trajectory CSV (CONVENTIONS columns), metrics and models as JSON.
#include <string>

#include <nlohmann/json.hpp>

#include "twip/sim/metrics.hpp"
#include "twip/sim/simulate.hpp"
#include "twip/types.hpp"

namespace twip {

/// CONVENTIONS columns t,s,v,pitch,pitch_rate,heading,heading_rate,x,y,V_R,V_L, then the
/// extras wheel_angle_R,wheel_angle_L,slip_speed,constraint_error, then with contact_columns
/// (a model with contact forces: full, exact) normal_force_R_N,normal_force_L_N,
/// long_force_R_N,long_force_L_N,lateral_force_N,friction_required (docs/conventions.md).
std::string trajectory_csv_header(bool contact_columns = false);
/// Writes the CSV atomically (temporary file, then rename). Throws InputError naming the path.
void write_trajectory_csv(const Trajectory& trajectory, const std::string& path);

nlohmann::json to_json(const LinearModel& model);  ///< {"states","inputs","A","B"}
nlohmann::json to_json(const Eigen::MatrixXd& matrix);  ///< rows of numbers

}  // namespace twip
