/// @file Reading identification logs (twip/identification/log.hpp).
#include "twip/identification/log.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <optional>
#include <sstream>

#include "twip/errors.hpp"
#include "twip/format.hpp"
#include "twip/input_file.hpp"
#include "twip/io/results.hpp"
#include "twip/io/table.hpp"
#include "twip/models/robot_params.hpp"

namespace twip {
namespace {

// A log of a 1e6-row run is ~200 MB; beyond 2 GiB it is not a log.
constexpr InputFileKind kLogFile{"log CSV", std::size_t{1} << 31,
                                 "a log is one header line and one row per sample"};

/// Where a log column goes: t, a voltage, a state channel, a reference channel, or nowhere.
struct ColumnRole {
  enum Kind { ignored, time, voltage, state, reference, reading, load } kind = ignored;
  int index = 0;
};

/// A column the reader knows: a trajectory column's or a reference column's name and unit.
struct KnownColumn {
  std::string name, unit;
  ColumnRole role;
};

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

/// "pitch [rad]" => ("pitch", "rad"); "pitch" => ("pitch", nullopt).
std::pair<std::string, std::optional<std::string>> split_unit(const std::string& cell) {
  const auto open = cell.find('[');
  if (open == std::string::npos || cell.back() != ']') return {cell, std::nullopt};
  std::string name = cell.substr(0, open);
  while (!name.empty() && name.back() == ' ') name.pop_back();
  return {name, cell.substr(open + 1, cell.size() - open - 2)};
}

/// A name that is a known column's in another case or with a unit word appended ("Pitch",
/// "pitch_deg", "t_ms", "V_REF"): the user meant that column in other units or spelling, and
/// ignoring it would silently drop a channel.
const KnownColumn* misspelled_column(const std::string& name, const std::vector<KnownColumn>& columns) {
  static const char* const kUnitWords[] = {"deg", "degps", "dps", "rad", "rads", "radps", "m",
                                           "mm", "cm", "mps", "s", "ms", "us", "v", "mv", "rpm"};
  const std::string low = lower(name);
  for (const KnownColumn& c : columns) {
    const std::string known = lower(c.name);
    if (low == known) return &c;
    for (const char* unit : kUnitWords)
      if (low == known + "_" + unit) return &c;
  }
  return nullptr;
}

ColumnRole role_of(const TrajectoryColumn& c) {
  if (c.name == "t") return {ColumnRole::time, 0};
  for (int i = 0; i < 2; ++i)
    if (c.name == input_names()[i]) return {ColumnRole::voltage, i};
  for (int i = 0; i < 6; ++i)
    if (c.name == state_names()[i]) return {ColumnRole::state, i};
  return {};
}

/// The trajectory columns, then the reference and the reading columns.
const std::vector<KnownColumn>& known_columns() {
  static const std::vector<KnownColumn> columns = [] {
    std::vector<KnownColumn> out;
    for (const TrajectoryColumn& c : trajectory_columns()) out.push_back({c.name, c.unit, role_of(c)});
    for (const LogReferenceColumn& c : log_reference_columns())
      out.push_back({c.name, c.unit, {ColumnRole::reference, c.state_index}});
    for (const LogReadingColumn& c : log_reading_columns())
      out.push_back({c.name, c.unit, {ColumnRole::reading, c.reading_index}});
    for (size_t i = 0; i < log_load_columns().size(); ++i)
      out.push_back({log_load_columns()[i].name, log_load_columns()[i].unit, {ColumnRole::load, static_cast<int>(i)}});
    return out;
  }();
  return columns;
}

/// The role of each header cell; notes for ignored ones. Throws for wrong names and units.
std::vector<ColumnRole> header_roles(const std::vector<std::string>& header, const std::string& source,
                                     const std::string& header_line, std::vector<std::string>& notes) {
  std::vector<ColumnRole> roles;
  std::string unused;  // twip columns identification does not use: one note for all
  for (const std::string& cell : header) {
    const auto [name, unit] = split_unit(cell);
    const std::string& column = name;  // a structured binding cannot be captured (clang 14)
    const std::vector<KnownColumn>& columns = known_columns();
    const auto known = std::find_if(columns.begin(), columns.end(),
                                    [&](const KnownColumn& c) { return c.name == column; });
    if (known == columns.end()) {
      if (const KnownColumn* meant = misspelled_column(name, columns))
        throw input_error(header_line, "column", shorten_for_message(cell),
                          "not a log column name; did you mean " + meant->name + " (" +
                              meant->unit + ")? Columns use twip's names and units");
      notes.push_back(source + ": column " + shorten_for_message(cell) + " ignored (not a twip column)");
      roles.push_back({});
      continue;
    }
    if (unit && *unit != known->unit)
      throw input_error(header_line, known->name, shorten_for_message(*unit),
                        "wrong unit: the log's " + known->name + " is in " + known->unit);
    roles.push_back(known->role);
    if (roles.back().kind == ColumnRole::ignored) unused += (unused.empty() ? "" : ", ") + known->name;
  }
  if (!unused.empty()) notes.push_back(source + ": columns " + unused + " ignored (not used for identification)");
  return roles;
}

void require_columns(const std::vector<ColumnRole>& roles, const std::string& header_line) {
  const auto has = [&](ColumnRole::Kind kind, int index) {
    return std::any_of(roles.begin(), roles.end(),
                       [&](const ColumnRole& r) { return r.kind == kind && r.index == index; });
  };
  const auto require = [&](bool ok, const std::string& name) {
    if (!ok) throw input_error(header_line, "column " + name, "<missing>",
                               "a log needs t, V_R, V_L (docs/identification.md)");
  };
  require(has(ColumnRole::time, 0), "t");
  require(has(ColumnRole::voltage, 0), "V_R");
  require(has(ColumnRole::voltage, 1), "V_L");
  for (size_t a = 0; a < roles.size(); ++a)
      for (size_t b = a + 1; b < roles.size(); ++b)
        if (roles[a].kind != ColumnRole::ignored && roles[a].kind == roles[b].kind &&
            roles[a].index == roles[b].index)
          throw input_error(header_line, "column " + std::to_string(b + 1), "<repeated>",
                            "a column given twice");
}

/// Fills row `r` of the table into the log; `line` names it in messages.
void read_row(const std::vector<std::string>& cells, const std::vector<std::string>& header,
              const std::vector<ColumnRole>& roles, const std::string& at, IdentificationLog& log) {
  State y = State::Zero(), reference = State::Zero();
  Readings readings = Readings::Zero();
  ExternalLoad load;
  Input u = Input::Zero();
  double t = 0.0;
  for (size_t c = 0; c < cells.size(); ++c) {
    if (roles[c].kind == ColumnRole::ignored) continue;
    const double value = parse_number(cells[c], at, header[c]);
    if (roles[c].kind == ColumnRole::time) t = value;
    else if (roles[c].kind == ColumnRole::voltage) u[roles[c].index] = value;
    else if (roles[c].kind == ColumnRole::reference) reference[roles[c].index] = value;
    else if (roles[c].kind == ColumnRole::reading) readings[roles[c].index] = value;
    else if (roles[c].kind == ColumnRole::load) load.*log_load_columns()[static_cast<size_t>(roles[c].index)].member = value;
    else y[roles[c].index] = value;
  }
  if (!log.t_s.empty() && !(t > log.t_s.back()))
    throw input_error(at, "t", format_number(t),
                      "t must increase strictly (previous row: " + format_number(log.t_s.back()) + ")");
  log.t_s.push_back(t);
  log.voltages.push_back(u);
  log.y.push_back(y);
  if (std::find(log.reference_logged.begin(), log.reference_logged.end(), true) != log.reference_logged.end())
    log.reference.push_back(reference);
  if (std::find(log.reading_logged.begin(), log.reading_logged.end(), true) != log.reading_logged.end())
    log.readings.push_back(readings);
  if (std::any_of(roles.begin(), roles.end(), [](const ColumnRole& r) { return r.kind == ColumnRole::load; }))
    log.loads.push_back(load);
}

std::string trimmed(const std::string& s) {
  const auto a = s.find_first_not_of(" \t"), b = s.find_last_not_of(" \t\r");
  return a == std::string::npos ? "" : s.substr(a, b - a + 1);
}

/// The leading comment lines: `# twip: key=value, ...` settings into the log, other `#` lines
/// ignored. Returns where the CSV starts.
size_t read_settings(const std::string& text, const std::string& source, IdentificationLog& log) {
  size_t at = 0;
  for (long line = 1; at < text.size() && text[at] == '#'; ++line) {
    const size_t end = std::min(text.find('\n', at), text.size());
    const std::string comment = trimmed(text.substr(at + 1, end - at - 1));
    at = std::min(end + 1, text.size());
    if (comment.rfind("twip:", 0) != 0) continue;
    std::stringstream items(comment.substr(5));
    for (std::string item; std::getline(items, item, ',');) {
      const auto eq = item.find('=');
      const std::string key = trimmed(item.substr(0, eq)), value = eq == std::string::npos ? "" : trimmed(item.substr(eq + 1));
      const std::string where = source + ": line " + std::to_string(line);
      if (key != "voltage_hold")
        throw input_error(where, key.empty() ? "setting" : key, shorten_for_message(trimmed(item)),
                          "not a log setting (known: voltage_hold=zero_order|linear)");
      if (value == "zero_order") log.voltage_hold = VoltageHold::zero_order;
      else if (value == "linear") log.voltage_hold = VoltageHold::linear;
      else throw input_error(where, "voltage_hold", shorten_for_message(value), "expected zero_order or linear");
    }
  }
  return at;
}

/// Marks the intervals longer than kGapFactor median intervals as gaps, with a note each.
void mark_gaps(IdentificationLog& log) {
  std::vector<double> dt;
  for (size_t k = 0; k + 1 < log.t_s.size(); ++k) dt.push_back(log.t_s[k + 1] - log.t_s[k]);
  std::vector<double> sorted = dt;
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  const double median = sorted[sorted.size() / 2];
  for (size_t k = 0; k < dt.size(); ++k) {
    log.gap_after.push_back(dt[k] > kGapFactor * median);
    if (log.gap_after.back())
      log.notes.push_back(log.source + ": gap of " + format_number(dt[k]) + " s after t = " +
                          format_number(log.t_s[k]) + " s: not predicted across");
  }
}

}  // namespace

const std::array<LogReferenceColumn, 4>& log_reference_columns() {
  static const std::array<LogReferenceColumn, 4> columns{{{"s_ref", "m", kS},
                                                          {"v_ref", "m/s", kV},
                                                          {"heading_ref", "rad", kHeading},
                                                          {"heading_rate_ref", "rad/s", kHeadingRate}}};
  return columns;
}

const std::array<LogReadingColumn, kReadingCount>& log_reading_columns() {
  static const std::array<LogReadingColumn, kReadingCount> columns{{{"gyro_pitch", "rad/s", kGyroPitch},
                                                                    {"gyro_yaw", "rad/s", kGyroYaw},
                                                                    {"accel_x", "m/s^2", kAccelX},
                                                                    {"accel_y", "m/s^2", kAccelY},
                                                                    {"accel_z", "m/s^2", kAccelZ},
                                                                    {"encoder_R", "rad", kEncoderR},
                                                                    {"encoder_L", "rad", kEncoderL}}};
  return columns;
}

double checked_imu_height(double height_m, const std::string& source, const std::string& key) {
  if (!(height_m > 0) || !std::isfinite(height_m))
    throw input_error(source, key, format_number(height_m), "must be > 0 (m above the axle)");
  return height_m;
}

void require_imu_height(const IdentificationLog& log, double imu_height_m) {
  if (std::isfinite(imu_height_m)) return;
  for (int c = kAccelX; c <= kAccelZ; ++c)
    if (log.reading_logged[static_cast<size_t>(c)])
      throw input_error(header_location(log), log_reading_columns()[static_cast<size_t>(c)].name, "<logged>",
                        "the accelerometer's prediction needs the IMU's height above the axle: "
                        "give --log-imu-height M (Python: log_imu_height=M), or drop the column");
}

const std::array<LogLoadColumn, 3>& log_load_columns() {
  static const std::array<LogLoadColumn, 3> columns{{{"load_force_N", "N", &ExternalLoad::force_N},
                                                     {"load_force_height_m", "m", &ExternalLoad::force_height_m},
                                                     {"load_pitch_torque_Nm", "N m", &ExternalLoad::pitch_torque_Nm}}};
  return columns;
}

bool has_prediction_channels(const IdentificationLog& log) {
  return log.measured[1] && log.measured[2] && log.measured[3] && log.measured[5];
}

IdentificationLog parse_identification_log(const std::string& text, const std::string& source) {
  IdentificationLog log;
  log.source = source;
  const size_t body = read_settings(text, source, log);
  const long first_line = std::count(text.begin(), text.begin() + static_cast<long>(body), '\n') + 1;
  const Table table = parse_csv(text.substr(body), source, first_line);
  log.header_line = first_line;
  const std::string header_line = header_location(log);
  const std::vector<ColumnRole> roles = header_roles(table.header, source, header_line, log.notes);
  require_columns(roles, header_line);
  for (const ColumnRole& r : roles)
    if (r.kind == ColumnRole::state) log.measured[static_cast<size_t>(r.index)] = true;
    else if (r.kind == ColumnRole::reference) log.reference_logged[static_cast<size_t>(r.index)] = true;
    else if (r.kind == ColumnRole::reading) log.reading_logged[static_cast<size_t>(r.index)] = true;
  for (size_t r = 0; r < table.rows.size(); ++r)
    read_row(table.rows[r], table.header, roles, source + ": line " + std::to_string(static_cast<long>(r) + first_line + 1), log);
  if (log.t_s.size() < 3)
    throw input_error(source, "rows", std::to_string(log.t_s.size()),
                      "a log needs at least 3 rows (2 intervals)");
  const auto any = [](const auto& flags) { return std::find(flags.begin(), flags.end(), true) != flags.end(); };
  if (!any(log.measured) && !any(log.reading_logged))
    throw input_error(header_line, "columns", "<missing>",
                      "a log needs state columns (v, pitch, pitch_rate, heading_rate, s, heading) "
                      "or sensor columns (gyro_pitch, gyro_yaw, accel_x, accel_y, accel_z, "
                      "encoder_R, encoder_L)");
  mark_gaps(log);
  return log;
}

IdentificationLog read_identification_log(const std::string& path) {
  return parse_identification_log(read_input_file(path, kLogFile), path);
}

}  // namespace twip
