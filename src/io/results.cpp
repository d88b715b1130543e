#include "twip/io/results.hpp"

#include <algorithm>
#include <charconv>
#include <complex>
#include <cstdio>

#include "twip/io/atomic_file.hpp"
#include "twip/models/contact.hpp"
#include "twip/version.hpp"

namespace twip {

namespace {

/// The contact forces of a row; a row without them (none occurs in a model that has them)
/// reads as zero forces, so every cell stays a finite number.
ContactForces contact_of(const Observation& o) { return o.contact.value_or(ContactForces{}); }

std::vector<TrajectoryColumn> make_trajectory_columns() {
  using G = ColumnGroup;
  // 12 significant digits: well below every tolerance the project states, and stable text;
  // the two diagnostics (slip, constraint residual) need fewer, the forces 9.
  std::vector<TrajectoryColumn> c{{"t", "s", G::core, 12, [](const Observation& o) { return o.t_s; }}};
  const char* units[] = {"m", "m/s", "rad", "rad/s", "rad", "rad/s"};
  static double (*const state[])(const Observation&) = {
      [](const Observation& o) { return o.y[0]; }, [](const Observation& o) { return o.y[1]; },
      [](const Observation& o) { return o.y[2]; }, [](const Observation& o) { return o.y[3]; },
      [](const Observation& o) { return o.y[4]; }, [](const Observation& o) { return o.y[5]; }};
  for (int i = 0; i < 6; ++i) c.push_back({state_names()[i], units[i], G::core, 12, state[i]});
  const std::vector<TrajectoryColumn> rest{
      {"x", "m", G::core, 12, [](const Observation& o) { return o.x_m; }},
      {"y", "m", G::core, 12, [](const Observation& o) { return o.y_m; }},
      {"V_R", "V", G::core, 12, [](const Observation& o) { return o.voltages[kVR]; }},
      {"V_L", "V", G::core, 12, [](const Observation& o) { return o.voltages[kVL]; }},
      {"wheel_angle_R", "rad", G::core, 12, [](const Observation& o) { return o.wheel_angle_R_rad; }},
      {"wheel_angle_L", "rad", G::core, 12, [](const Observation& o) { return o.wheel_angle_L_rad; }},
      {"slip_speed", "m/s", G::core, 6, [](const Observation& o) { return o.slip_speed_mps; }},
      {"constraint_error", "m, m/s (largest rolling-constraint residual)", G::core, 6,
       [](const Observation& o) { return o.constraint_error; }},
      {"normal_force_R_N", "N", G::contact, 9, [](const Observation& o) { return contact_of(o).normal_R_N; }},
      {"normal_force_L_N", "N", G::contact, 9, [](const Observation& o) { return contact_of(o).normal_L_N; }},
      {"long_force_R_N", "N", G::contact, 9, [](const Observation& o) { return contact_of(o).long_R_N; }},
      {"long_force_L_N", "N", G::contact, 9, [](const Observation& o) { return contact_of(o).long_L_N; }},
      {"lateral_force_N", "N (total of both wheels)", G::contact, 9,
       [](const Observation& o) { return contact_of(o).lateral_N; }},
      // -1 while a wheel is lifted: no demand is defined, and the cell must stay a number.
      {"friction_required", "1 (-1 while a wheel is lifted)", G::contact, 9,
       [](const Observation& o) { return friction_required(contact_of(o)).value_or(-1.0); }},
      {"penetration", "m (deepest wheel-ground penetration; soft contact: mujoco)",
       G::soft_contact, 12, [](const Observation& o) { return o.penetration_m; }}};
  c.insert(c.end(), rest.begin(), rest.end());
  return c;
}

}  // namespace

const std::vector<TrajectoryColumn>& trajectory_columns() {
  static const std::vector<TrajectoryColumn> columns = make_trajectory_columns();
  return columns;
}

std::vector<const TrajectoryColumn*> csv_columns(bool contact_columns) {
  std::vector<const TrajectoryColumn*> out;
  for (const TrajectoryColumn& c : trajectory_columns())
    if (c.group == ColumnGroup::core || (contact_columns && c.group == ColumnGroup::contact))
      out.push_back(&c);
  return out;
}

bool has_contact_columns(const Trajectory& trajectory) {
  return !trajectory.samples.empty() && trajectory.samples.front().contact.has_value();
}

std::string trajectory_csv_header(bool contact_columns) {
  std::string header;
  for (const TrajectoryColumn* c : csv_columns(contact_columns))
    header += (header.empty() ? "" : ",") + c->name;
  return header;
}

void write_trajectory_csv(const Trajectory& trajectory, const std::string& path) {
  AtomicFile file(path);
  std::ostream& out = file.stream();
  const std::vector<const TrajectoryColumn*> columns = csv_columns(has_contact_columns(trajectory));
  out << trajectory_csv_header(has_contact_columns(trajectory)) << '\n';
  // std::to_chars with a precision prints as printf's %.*g does (the same bytes), without
  // printf's format parsing: it was 40 % of a long `exact` run's CPU time.
  std::string line;
  for (const Observation& o : trajectory.samples) {
    line.clear();
    for (size_t i = 0; i < columns.size(); ++i) {
      char cell[40];
      char* end = cell;
      if (i > 0) *end++ = ',';
      end = std::to_chars(end, cell + sizeof cell, columns[i]->value(o), std::chars_format::general,
                          columns[i]->digits).ptr;
      line.append(cell, end);
    }
    line += '\n';
    out.write(line.data(), static_cast<std::streamsize>(line.size()));
  }
  file.commit();
}

std::vector<std::pair<std::string, std::string>> trajectory_column_units(bool contact_columns) {
  std::vector<std::pair<std::string, std::string>> out;
  for (const TrajectoryColumn* c : csv_columns(contact_columns)) out.emplace_back(c->name, c->unit);
  return out;
}

std::string trajectory_sidecar_path(const std::string& csv_path) { return csv_path + ".json"; }

nlohmann::json trajectory_sidecar(const TrajectoryDescription& d, const Trajectory& trajectory) {
  nlohmann::json robot, units, columns = nlohmann::json::array();
  for (const ParamField& f : robot_param_fields()) {
    robot[f.key] = d.robot.*f.member;
    units[f.key] = f.unit;
  }
  for (const auto& [name, unit] : trajectory_column_units(has_contact_columns(trajectory)))
    columns.push_back({{"name", name}, {"unit", unit}});
  return {{"format_version", kOutputFormatVersion},
          {"twip_version", version()}, {"model", d.model},      {"robot", robot},
          {"robot_units", units},         {"controller", d.controller}, {"scenario", d.scenario},
          {"columns", columns},           {"status", to_string(trajectory.status)},
          {"reason", trajectory.reason}};
}

void write_trajectory_sidecar(const TrajectoryDescription& description, const Trajectory& trajectory,
                              const std::string& csv_path) {
  write_file_atomically(trajectory_sidecar_path(csv_path),
                        trajectory_sidecar(description, trajectory).dump(1) + "\n");
}

nlohmann::json eigenvalues_json(const Eigen::VectorXcd& values) {
  std::vector<std::complex<double>> sorted(values.data(), values.data() + values.size());
  std::sort(sorted.begin(), sorted.end(), [](auto a, auto b) {
    return a.real() != b.real() ? a.real() < b.real() : a.imag() < b.imag();
  });
  nlohmann::json out = nlohmann::json::array();
  for (const auto& z : sorted) out.push_back({z.real(), z.imag()});
  return out;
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
