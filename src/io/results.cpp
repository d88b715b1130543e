#include "twip/io/results.hpp"

#include <cstdio>

#include "twip/io/atomic_file.hpp"

namespace twip {

std::string trajectory_csv_header(bool contact_columns) {
  std::string header;
  for (const auto& [name, unit] : trajectory_column_units(contact_columns))
    header += (header.empty() ? "" : ",") + name;
  return header;
}

namespace {

/// The contact cells after the existing ones, with their leading commas; friction_required is
/// -1 while a wheel is lifted (no demand is defined: the cell must stay a finite number).
std::string contact_cells(const ContactForces& f) {
  char cells[160];
  std::snprintf(cells, sizeof cells, ",%.9g,%.9g,%.9g,%.9g,%.9g,%.9g", f.normal_R_N,
                f.normal_L_N, f.long_R_N, f.long_L_N, f.lateral_N,
                friction_required(f).value_or(-1.0));
  return cells;
}

}  // namespace

void write_trajectory_csv(const Trajectory& trajectory, const std::string& path) {
  AtomicFile file(path);
  std::ostream& out = file.stream();
  // The contact columns only for a model that computes contact forces (full, exact).
  const bool contact = !trajectory.samples.empty() && trajectory.samples.front().contact;
  out << trajectory_csv_header(contact) << '\n';
  char line[512];
  for (const Observation& o : trajectory.samples) {
    // 12 significant digits: well below every tolerance the project states, and stable text.
    std::snprintf(line, sizeof line,
                  "%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,"
                  "%.12g,%.12g,%.6g,%.6g",
                  o.t_s, o.y[0], o.y[1], o.y[2], o.y[3], o.y[4], o.y[5], o.x_m, o.y_m,
                  o.voltages[kVR], o.voltages[kVL], o.wheel_angle_R_rad, o.wheel_angle_L_rad,
                  o.slip_speed_mps, o.constraint_error);
    out << line;
    if (contact) out << contact_cells(o.contact.value_or(ContactForces{}));
    out << '\n';
  }
  file.commit();
}

std::vector<std::pair<std::string, std::string>> trajectory_column_units(bool contact_columns) {
  std::vector<std::pair<std::string, std::string>> columns{
      {"t", "s"},           {"s", "m"},          {"v", "m/s"},       {"pitch", "rad"},
      {"pitch_rate", "rad/s"}, {"heading", "rad"}, {"heading_rate", "rad/s"}, {"x", "m"},
      {"y", "m"},           {"V_R", "V"},        {"V_L", "V"},       {"wheel_angle_R", "rad"},
      {"wheel_angle_L", "rad"}, {"slip_speed", "m/s"}, {"constraint_error", "m, m/s (largest rolling-constraint residual)"}};
  if (contact_columns)
    columns.insert(columns.end(), {{"normal_force_R_N", "N"},
                                   {"normal_force_L_N", "N"},
                                   {"long_force_R_N", "N"},
                                   {"long_force_L_N", "N"},
                                   {"lateral_force_N", "N (total of both wheels)"},
                                   {"friction_required", "1 (-1 while a wheel is lifted)"}});
  return columns;
}

std::string trajectory_sidecar_path(const std::string& csv_path) { return csv_path + ".json"; }

nlohmann::json trajectory_sidecar(const TrajectoryDescription& d, const Trajectory& trajectory) {
  nlohmann::json robot, units, columns = nlohmann::json::array();
  for (const ParamField& f : robot_param_fields()) {
    robot[f.key] = d.robot.*f.member;
    units[f.key] = f.unit;
  }
  const bool contact = !trajectory.samples.empty() && trajectory.samples.front().contact;
  for (const auto& [name, unit] : trajectory_column_units(contact))
    columns.push_back({{"name", name}, {"unit", unit}});
  return {{"format_version", kOutputFormatVersion},
          {"twip_version", TWIP_VERSION}, {"model", d.model},      {"robot", robot},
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
