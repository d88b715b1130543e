#pragma once
/// @file A robot's log for identification (docs/identification.md, "The log format"): a CSV
/// with `t`, the applied voltages `V_R, V_L` (held from each row to the next: the zero-order
/// hold of a digital controller) and any of the state columns, in the names and units of the
/// trajectory columns (twip/io/results.hpp trajectory_columns()), so a trajectory written by
/// `twip simulate` is a log as it stands.
#include <array>
#include <string>
#include <vector>

#include "twip/estimation/sensors.hpp"
#include "twip/models/plant.hpp"
#include "twip/types.hpp"

namespace twip {

/// A column of the reference the robot's controller followed, which a log may carry beside the
/// trajectory columns (docs/identification.md, "The log format"): s_ref, v_ref, heading_ref,
/// heading_rate_ref, the reference of canonical state `state_index`, in that state's unit.
struct LogReferenceColumn {
  const char* name;
  const char* unit;
  int state_index;
};
/// The four reference columns, declared once (the reader and the docs use this list).
const std::array<LogReferenceColumn, 4>& log_reference_columns();

/// A sensor channel a log may carry instead of (or beside) the states: one of twip's sensor
/// readings (twip/estimation/sensors.hpp, ReadingIndex `reading_index`), in its unit.
struct LogReadingColumn {
  const char* name;
  const char* unit;
  int reading_index;
};
/// gyro_pitch, gyro_yaw (rad/s), accel_x, accel_y, accel_z (m/s^2), encoder_R, encoder_L
/// (rad): every Readings channel, in ReadingIndex order, declared once (the reader, the
/// predictor's channel names and the docs use this list).
const std::array<LogReadingColumn, kReadingCount>& log_reading_columns();

/// A column of a known external load on the robot (a test rig's push, a pendulum's torque),
/// which a log may carry: an ExternalLoad field, held from each row to the next as the
/// voltages are.
struct LogLoadColumn {
  const char* name;
  const char* unit;
  double ExternalLoad::*member;
};
/// load_force_N (N, along a1 on the chassis), load_force_height_m (m, its point on the chassis
/// axis above the axle), load_pitch_torque_Nm (N m, about +a2): declared once.
const std::array<LogLoadColumn, 3>& log_load_columns();

/// How the logged voltages act between rows: held (a digital controller's zero-order hold,
/// the default) or linear from each row's value to the next's (a driver that slews, an analog
/// controller logged at samples). A log says which in a leading `# twip: voltage_hold=linear`.
enum class VoltageHold { zero_order, linear };

/// A log as read: rows in time order, the measured state channels, and what was ignored.
struct IdentificationLog {
  std::string source;          ///< the file (messages and reports name it)
  std::vector<double> t_s;     ///< strictly increasing
  std::vector<Input> voltages; ///< [V_R, V_L] applied from t_s[k] until t_s[k + 1], V
  std::vector<State> y;        ///< canonical state; an unmeasured channel holds 0
  std::array<bool, 6> measured{};  ///< which state channels the log has (state_names() order)
  /// The logged reference per row, held from t_s[k] to t_s[k + 1] as the voltages are: canonical
  /// [s, v, 0, 0, heading, heading_rate]; an unlogged channel holds 0. Empty without any
  /// reference column.
  std::vector<State> reference;
  std::array<bool, 6> reference_logged{};  ///< which reference channels the log has
  /// The logged sensor readings per row (an unlogged channel holds 0); empty without any
  /// reading column. The accelerometer's row k was sampled under the voltages of row k - 1.
  std::vector<Readings> readings;
  std::array<bool, kReadingCount> reading_logged{};  ///< which reading channels the log has
  /// The known external load per row, held from t_s[k] to t_s[k + 1]; empty without any load
  /// column (the prediction then has none: an unlogged disturbance is noise to the fit).
  std::vector<ExternalLoad> loads;
  /// Interval k (from row k to k + 1) is a gap: longer than kGapFactor times the median
  /// interval, so the hold is not trusted across it and nothing is predicted over it.
  std::vector<bool> gap_after;
  std::vector<std::string> notes;  ///< ignored columns, gaps: one line each
  VoltageHold voltage_hold = VoltageHold::zero_order;
  long header_line = 1;  ///< the header's line in the file (after any leading comments)
};

/// "source: line N" of the log's header: where messages about its columns point.
inline std::string header_location(const IdentificationLog& log) {
  return log.source + ": line " + std::to_string(log.header_line);
}

/// The voltages at the end of interval k (just before row k + 1): row k's when held, row
/// k + 1's when linear. What the accelerometer of row k + 1 was sampled under.
inline const Input& interval_end_voltages(const IdentificationLog& log, size_t k) {
  return log.voltage_hold == VoltageHold::linear ? log.voltages[k + 1] : log.voltages[k];
}

/// An interval longer than this many median intervals is a gap in the log (a dropped
/// stretch of samples): a digital controller's jitter stays far below it.
inline constexpr double kGapFactor = 5.0;

/// Reads a log CSV through the input opener (twip/input_file.hpp). Leading lines starting
/// with `#` are comments; one starting `# twip:` holds settings `key=value, ...` (voltage_hold
/// = zero_order | linear), any other key refused. A header cell is a
/// trajectory column's name, optionally with its unit in brackets (`pitch [rad]`), which must
/// then be that column's unit. Columns twip does not use for identification (x, y, wheel
/// angles, diagnostics, contact forces) and unknown names are ignored with a note; a known
/// name in another case or with a unit suffix (`Pitch`, `pitch_deg`) is refused. Throws
/// InputError "path: line N: column: text: problem" for a missing t/V_R/V_L, a wrong unit,
/// a cell that is not a finite number, a ragged row, t not strictly increasing, fewer than 3
/// rows, or a log with neither a state nor a reading channel. Whether the logged channels
/// determine the state is the predictor's check (it needs the model).
IdentificationLog read_identification_log(const std::string& path);

/// Parses log text (as read_identification_log, `source` naming it in messages).
IdentificationLog parse_identification_log(const std::string& text, const std::string& source);

/// The load held over interval k (from row k): the logged one, or none.
inline ExternalLoad load_of_row(const IdentificationLog& log, size_t k) {
  return log.loads.empty() ? ExternalLoad{} : log.loads[k];
}

/// A given IMU height above the axle (m) for a log's accelerometer columns: `height_m` when
/// > 0, else InputError(source, key, value, "must be > 0"). One rule for every front end.
double checked_imu_height(double height_m, const std::string& source, const std::string& key);

/// Throws InputError naming the log and its first accelerometer column when the log has one
/// and `imu_height_m` is not finite: the specific force depends on the IMU's height.
void require_imu_height(const IdentificationLog& log, double imu_height_m);

/// The channels a one-step prediction starts from: the dynamics of every model depend on these
/// and on no other state (s and heading only integrate them on flat ground). A log without
/// them is predicted by the Kalman predictor (docs/identification.md).
bool has_prediction_channels(const IdentificationLog& log);

}  // namespace twip
