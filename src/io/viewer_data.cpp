// Reading a trajectory CSV and its sidecar for the viewer page (twip/io/viewer_page.hpp):
// every field the page uses is checked here, so a bad file is an InputError naming the file
// and field, never a page that fails in the browser.
#include <charconv>
#include <cmath>
#include <set>

#include "twip/errors.hpp"
#include "twip/format.hpp"
#include "twip/input_file.hpp"
#include "twip/io/results.hpp"
#include "twip/io/table.hpp"
#include "twip/io/viewer_page.hpp"

namespace twip {

namespace {

using nlohmann::json;

constexpr InputFileKind kTrajectoryCsv{"trajectory CSV", std::size_t{1} << 31,
                                       "a trajectory has at most 1e6 samples"};
constexpr InputFileKind kSidecar{"trajectory sidecar", std::size_t{1} << 24,
                                 "a sidecar is a few kB of JSON"};

/// The robot parameters the page draws with (lengths in m): present, finite and > 0.
constexpr const char* kGeometry[] = {"wheel_radius", "wheel_track", "com_height"};

/// Member `key` of the sidecar's object `parent` (at key path `where`), of the JSON type
/// `is` checks; InputError "sidecar: where.key: ..." otherwise.
const json& member(const json& parent, const std::string& where, const std::string& key,
                   bool (json::*is)() const noexcept, const char* expected,
                   const std::string& path) {
  const std::string name = where.empty() ? key : where + "." + key;
  if (!parent.contains(key)) throw input_error(path, name, "", "missing");
  const json& value = parent.at(key);
  if (!(value.*is)())
    throw input_error(path, name, shorten_for_message(value.dump()),
                      std::string("expected ") + expected);
  return value;
}

json read_sidecar(const std::string& csv_path) {
  const std::string path = trajectory_sidecar_path(csv_path);
  json sidecar;
  try {
    sidecar = json::parse(read_input_file(path, kSidecar));
  } catch (const json::exception& e) {
    throw InputError(path + ": not JSON: " + e.what());
  }
  if (!sidecar.is_object()) throw input_error(path, "(top level)", "", "expected a JSON object");
  const int version =
      member(sidecar, "", "format_version", &json::is_number_integer, "an integer", path);
  if (version != kOutputFormatVersion)
    throw input_error(path, "format_version", std::to_string(version),
                      "this twip reads version " + std::to_string(kOutputFormatVersion) +
                          " (the sidecar is from another twip: simulate again)");
  for (const char* key : {"model", "status", "reason"})
    member(sidecar, "", key, &json::is_string, "a string", path);
  const json& robot = member(sidecar, "", "robot", &json::is_object, "an object", path);
  for (const char* key : kGeometry) {
    const json& v = member(robot, "robot", key, &json::is_number, "a number", path);
    if (!(std::isfinite(v.get<double>()) && v.get<double>() > 0.0))
      throw input_error(path, std::string("robot.") + key, v.dump(), "must be > 0");
  }
  member(sidecar, "", "robot_units", &json::is_object, "an object", path);
  member(member(sidecar, "", "controller", &json::is_object, "an object", path), "controller",
         "name", &json::is_string, "a string", path);
  member(sidecar, "", "scenario", &json::is_object, "an object", path);
  member(sidecar, "", "columns", &json::is_array, "an array", path);
  return sidecar;
}

/// The sidecar's column names and units, checked against trajectory_columns() and the CSV's
/// header (the same names in the same order: a sidecar of another CSV is refused).
json column_units(const json& sidecar, const std::vector<std::string>& header,
                  const std::string& csv_path) {
  const std::string path = trajectory_sidecar_path(csv_path);
  std::set<std::string> declared;
  for (const TrajectoryColumn& c : trajectory_columns()) declared.insert(c.name);
  const json& columns = sidecar.at("columns");
  json units = json::object();
  for (std::size_t i = 0; i < columns.size(); ++i) {
    const std::string where = "columns[" + std::to_string(i) + "]";
    if (!columns[i].is_object()) throw input_error(path, where, "", "expected {name, unit}");
    const std::string name = member(columns[i], where, "name", &json::is_string, "a string", path);
    member(columns[i], where, "unit", &json::is_string, "a string", path);
    if (!declared.count(name))
      throw input_error(path, where + ".name", shorten_for_message(name),
                        "not a trajectory column");
    units[name] = columns[i].at("unit");
  }
  std::vector<std::string> names;
  for (const json& c : columns) names.push_back(c.at("name"));
  if (names != header)
    throw input_error(csv_path, "header", shorten_for_message(csv_line(header)),
                      "is not the column list of its sidecar " + path + " (" +
                          shorten_for_message(csv_line(names)) + ")");
  for (const TrajectoryColumn* c : csv_columns(false))
    if (!units.contains(c->name)) throw input_error(csv_path, "header", c->name, "column missing");
  return units;
}

double cell_number(const std::string& text, const std::string& csv_path, std::size_t line,
                   const std::string& column) {
  double v = 0.0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (error != std::errc() || end != text.data() + text.size() || !std::isfinite(v))
    throw input_error(csv_path, "line " + std::to_string(line) + ": " + column,
                      shorten_for_message(text), "expected a finite number");
  return v;
}

json column_values(const Table& table, const std::string& csv_path) {
  if (table.rows.empty()) throw input_error(csv_path, "rows", "", "the trajectory has no sample");
  json columns = json::object();
  for (std::size_t c = 0; c < table.header.size(); ++c) {
    json values = json::array();
    for (std::size_t r = 0; r < table.rows.size(); ++r)
      values.push_back(cell_number(table.rows[r][c], csv_path, r + 2, table.header[c]));
    columns[table.header[c]] = std::move(values);
  }
  const json& t = columns.at("t");
  for (std::size_t r = 1; r < t.size(); ++r)
    if (!(t[r].get<double>() > t[r - 1].get<double>()))
      throw input_error(csv_path, "line " + std::to_string(r + 2) + ": t",
                        format_number(t[r].get<double>()), "times must increase");
  return columns;
}

}  // namespace

json viewer_trajectory(const std::string& csv_path) {
  const Table table = parse_csv(read_input_file(csv_path, kTrajectoryCsv), csv_path);
  const json sidecar = read_sidecar(csv_path);
  json units = column_units(sidecar, table.header, csv_path);
  const std::string model = sidecar.at("model"), controller = sidecar.at("controller").at("name");
  const std::size_t slash = csv_path.find_last_of('/');
  return {{"label", model + " / " + controller},
          {"file", slash == std::string::npos ? csv_path : csv_path.substr(slash + 1)},
          {"model", model},
          {"controller", sidecar.at("controller")},
          {"robot", sidecar.at("robot")},
          {"robot_units", sidecar.at("robot_units")},
          {"scenario", sidecar.at("scenario")},
          {"status", sidecar.at("status")},
          {"reason", sidecar.at("reason")},
          {"units", std::move(units)},
          {"columns", column_values(table, csv_path)}};
}

}  // namespace twip
