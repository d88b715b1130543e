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

nlohmann::json to_json(const RunMetrics& m) {
  auto opt = [](const std::optional<double>& v) -> nlohmann::json {
    return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
  };
  return {{"pitch_first_zero_crossing_s", opt(m.pitch_first_zero_crossing_s)},
          {"pitch_overshoot_rad", m.pitch_overshoot_rad},
          {"pitch_settling_0.01rad_s", opt(m.pitch_settling_001rad_s)},
          {"pitch_settling_2pct_s", opt(m.pitch_settling_2pct_s)},
          {"peak_abs_s_m", m.peak_abs_s_m},
          {"s_within_1cm_s", opt(m.s_settling_1cm_s)},
          {"s_within_1mm_s", opt(m.s_settling_1mm_s)},
          {"peak_abs_voltage_V", m.peak_abs_voltage_V},
          {"chattering_amplitude_V", m.chattering_amplitude_V},
          {"max_slip_mps", m.max_slip_mps},
          {"max_constraint_error", m.max_constraint_error},
          {"fell", m.fell},
          {"diverged", m.diverged},
          {"final_time_s", m.final_time_s}};
}

}  // namespace twip
