#pragma once
/// @file The typed rows of the run tables (runs.csv, bisection.csv, pole_splits.csv) and the
/// one column table per file that writes and reads them.
///
/// Every program part that touches these files (the runner's writer, `--resume`, `twip merge`,
/// the reports) goes through these tables; plot_results.py reads the names from
/// src/io/run_columns.json, which a unit test checks against them. Reading validates each
/// cell (numbers parse and are finite, or empty where the column allows it; a status from the
/// known set) and refuses a bad one with InputError "file: row N, column: text: problem".
#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "twip/io/table.hpp"
#include "twip/sim/metrics.hpp"
#include "twip/sim/simulate.hpp"

namespace twip {

/// A run's outcome: the simulation's RunStatus, or error when the run could not be set up or
/// simulated (bad robot for a sweep point, singular design, an exception).
enum class RecordStatus { ok, fell, diverged, saturated, lifted, slipped, error };
RecordStatus record_status(RunStatus status);
const char* to_string(RecordStatus status);

/// One row of runs.csv.
struct RunRecord {
  long run = 0, group = 0, point = 0;
  std::uint64_t seed = 0;  ///< sensor-noise seed of the group
  std::string model, controller, design_model, scenario;
  std::vector<double> sweep_values;  ///< one per sweep axis, in axis order
  RecordStatus status = RecordStatus::ok;
  std::string reason;  ///< one line; empty for a run that finished
  bool recovered = false;
  /// Slowest linear closed-loop rate (1/s); empty for an error run.
  std::optional<double> closed_loop_max_real_1ps;
  std::optional<RunMetrics> metrics;  ///< empty for an error run (fell/diverged from status)
  /// RMS and max |state - state of full| per state (state order); empty for full itself, a
  /// run without samples, or a table without the diff columns.
  std::optional<std::array<double, 6>> rms_diff_vs_full, max_diff_vs_full;
  long steps = 0, failed_steps = 0, rhs_evaluations = 0;
  std::string trajectory;  ///< relative to the output folder; empty when not saved
};

enum class BisectionOutcome { converged, max_iterations, fails_at_low, recovers_at_high, error };
const char* to_string(BisectionOutcome outcome);

/// One row of bisection.csv: the largest recovered value of `param` for (group, model).
struct BisectionRecord {
  long group = 0, point = 0;
  std::uint64_t seed = 0;
  std::string model, controller, design_model, scenario;
  std::vector<double> sweep_values;
  std::string param;
  std::optional<double> largest_recovered, smallest_failed;  ///< empty when not bracketed
  long iterations = 0;  ///< simulations run
  BisectionOutcome outcome = BisectionOutcome::converged;
  std::string failure_at_smallest_failed;  ///< why the smallest failed value failed
};

/// One row of pole_splits.csv: pole placement with one 4 + 2 split of the six poles.
struct PoleSplitRecord {
  std::string model;
  std::vector<double> heading_poles, balance_poles;  ///< 1/s, real
  RecordStatus status = RecordStatus::ok;
  std::string reason;
  RunMetrics metrics;
};

/// "-100 -150": the poles cells of pole_splits.csv (format_number, one space apart).
std::string space_separated(const std::vector<double>& values);

/// Where a cell being read sits, for messages: "path: row 3, status: exploded: ...".
struct CellSite {
  const std::string& source;  ///< file path
  size_t row;                 ///< data row, 1-based
  const std::string& column;
  const std::string& text;
  /// InputError naming the file, row and column.
  [[noreturn]] void refuse(const std::string& problem) const;
};

/// A column: its name, how to write the cell from the record and how to read it back.
template <class Record>
struct Column {
  std::string name;
  std::function<std::string(const Record&)> write;
  std::function<void(Record&, const CellSite&)> read;
};
template <class Record>
using Columns = std::vector<Column<Record>>;

/// The variable part of the runs.csv and bisection.csv columns.
struct RecordLayout {
  std::vector<std::string> sweep_params;  ///< sweep columns, after the identity columns
  bool diffs_vs_full = false;             ///< runs.csv: the rms/max_diff_vs_full_* columns
};

Columns<RunRecord> run_columns(const RecordLayout& layout);
Columns<BisectionRecord> bisection_columns(const RecordLayout& layout);
const Columns<PoleSplitRecord>& pole_split_columns();

/// The layout a runs.csv or bisection.csv header was written with (sweep columns between
/// `scenario` and the first column after them; diff columns if present). Throws InputError
/// naming `source` when the header is not one the columns write.
RecordLayout run_layout_of(const std::vector<std::string>& header, const std::string& source);
RecordLayout bisection_layout_of(const std::vector<std::string>& header, const std::string& source);

template <class Record>
std::vector<std::string> column_names(const Columns<Record>& columns) {
  std::vector<std::string> names;
  for (const Column<Record>& c : columns) names.push_back(c.name);
  return names;
}

template <class Record>
std::vector<std::string> record_cells(const Columns<Record>& columns, const Record& record) {
  std::vector<std::string> cells;
  for (const Column<Record>& c : columns) cells.push_back(c.write(record));
  return cells;
}

/// Row `row` (0-based) of a table whose header are the columns' names.
template <class Record>
Record read_record(const Columns<Record>& columns, const std::vector<std::string>& cells,
                   const std::string& source, size_t row) {
  Record record;
  for (size_t i = 0; i < columns.size(); ++i)
    columns[i].read(record, CellSite{source, row + 1, columns[i].name, cells.at(i)});
  return record;
}

/// Every row of `table`, read with `columns` (the header must be their names).
template <class Record>
std::vector<Record> read_records(const Columns<Record>& columns, const Table& table,
                                 const std::string& source) {
  std::vector<Record> records;
  records.reserve(table.rows.size());
  for (size_t r = 0; r < table.rows.size(); ++r)
    records.push_back(read_record(columns, table.rows[r], source, r));
  return records;
}

/// The whole table as CSV text, header first (to_csv of the cells).
template <class Record>
std::string records_csv(const Columns<Record>& columns, const std::vector<Record>& records) {
  Table table{column_names(columns), {}};
  for (const Record& record : records) table.rows.push_back(record_cells(columns, record));
  return to_csv(table);
}

/// A runs.csv, bisection.csv or pole_splits.csv file read into records (layout from its
/// header). Throws InputError naming the file (and row and column for a bad cell).
std::vector<RunRecord> read_run_records(const std::string& path, RecordLayout* layout = nullptr);
std::vector<BisectionRecord> read_bisection_records(const std::string& path);
std::vector<PoleSplitRecord> read_pole_split_records(const std::string& path);

}  // namespace twip
