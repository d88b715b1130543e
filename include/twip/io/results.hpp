#pragma once
/// @file Writers for results: trajectory CSV (CONVENTIONS columns), metrics and models as JSON.
#include <string>

#include <nlohmann/json.hpp>

#include "twip/sim/metrics.hpp"
#include "twip/sim/simulate.hpp"
#include "twip/types.hpp"

namespace twip {

/// CONVENTIONS columns t,s,v,pitch,pitch_rate,heading,heading_rate,x,y,V_R,V_L, then the
/// extras wheel_angle_R,wheel_angle_L,slip_speed,constraint_error.
std::string trajectory_csv_header();
/// Writes the CSV atomically (temporary file, then rename). Throws InputError naming the path.
void write_trajectory_csv(const Trajectory& trajectory, const std::string& path);

nlohmann::json to_json(const LinearModel& model);  ///< {"states","inputs","A","B"}
nlohmann::json to_json(const Eigen::MatrixXd& matrix);  ///< rows of numbers

}  // namespace twip
