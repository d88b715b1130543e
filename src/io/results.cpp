#include "twip/io/results.hpp"

#include <cstdio>

#include "twip/io/atomic_file.hpp"

namespace twip {

std::string trajectory_csv_header() {
  return "t,s,v,pitch,pitch_rate,heading,heading_rate,x,y,V_R,V_L,"
         "wheel_angle_R,wheel_angle_L,slip_speed,constraint_error";
}

void write_trajectory_csv(const Trajectory& trajectory, const std::string& path) {
  AtomicFile file(path);
  std::ostream& out = file.stream();
  out << trajectory_csv_header() << '\n';
  char line[512];
  for (const Observation& o : trajectory.samples) {
    // 12 significant digits: well below every tolerance the project states, and stable text.
    std::snprintf(line, sizeof line,
                  "%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,"
                  "%.12g,%.12g,%.6g,%.6g\n",
                  o.t_s, o.y[0], o.y[1], o.y[2], o.y[3], o.y[4], o.y[5], o.x_m, o.y_m,
                  o.voltages[kVR], o.voltages[kVL], o.wheel_angle_R_rad, o.wheel_angle_L_rad,
                  o.slip_speed_mps, o.constraint_error);
    out << line;
  }
  file.commit();
}

const std::vector<std::pair<std::string, std::string>>& trajectory_column_units() {
  static const std::vector<std::pair<std::string, std::string>> columns{
      {"t", "s"},           {"s", "m"},          {"v", "m/s"},       {"pitch", "rad"},
      {"pitch_rate", "rad/s"}, {"heading", "rad"}, {"heading_rate", "rad/s"}, {"x", "m"},
      {"y", "m"},           {"V_R", "V"},        {"V_L", "V"},       {"wheel_angle_R", "rad"},
      {"wheel_angle_L", "rad"}, {"slip_speed", "m/s"}, {"constraint_error", "m, m/s (largest rolling-constraint residual)"}};
  return columns;
}

std::string trajectory_sidecar_path(const std::string& csv_path) { return csv_path + ".json"; }

nlohmann::json trajectory_sidecar(const TrajectoryDescription& d, const Trajectory& trajectory) {
  nlohmann::json robot, units, columns = nlohmann::json::array();
  for (const ParamField& f : robot_param_fields()) {
    robot[f.key] = d.robot.*f.member;
    units[f.key] = f.unit;
  }
  for (const auto& [name, unit] : trajectory_column_units()) columns.push_back({{"name", name}, {"unit", unit}});
  return {{"twip_version", TWIP_VERSION}, {"model", d.model},      {"robot", robot},
          {"robot_units", units},         {"controller", d.controller}, {"scenario", d.scenario},
          {"columns", columns},           {"status", to_string(trajectory.status)},
          {"reason", trajectory.reason}};
}

void write_trajectory_sidecar(const TrajectoryDescription& description, const Trajectory& trajectory,
                              const std::string& csv_path) {
  write_file_atomically(trajectory_sidecar_path(csv_path),
                        trajectory_sidecar(description, trajectory).dump(1) + "\n");
}

nlohmann::json to_json(const Eigen::MatrixXd& matrix) {
  nlohmann::json rows = nlohmann::json::array();
  for (int i = 0; i < matrix.rows(); ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (int j = 0; j < matrix.cols(); ++j) row.push_back(matrix(i, j));
    rows.push_back(row);
  }
  return rows;
}

nlohmann::json to_json(const LinearModel& model) {
  nlohmann::json j;
  j["states"] = state_names();
  j["inputs"] = input_names();
  j["A"] = to_json(Eigen::MatrixXd(model.A));
  j["B"] = to_json(Eigen::MatrixXd(model.B));
  return j;
}

}  // namespace twip
