#pragma once
/// @file A CSV table of text cells: the run tables (runs.csv, bisection.csv, pole_splits.csv).
///
/// RFC 4180 quoting: a cell with a comma, quote or newline is quoted, quotes doubled. Numbers
/// are written in the shortest form that reads back to the same double, so a table written,
/// read and written again is byte-identical (what `twip merge` relies on).
#include <optional>
#include <string>
#include <vector>

#include "twip/format.hpp"

namespace twip {

struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;

  /// Index of a column; -1 if absent.
  int column(const std::string& name) const;
  /// Cell text of row r in column `name`; "" if the column is absent.
  const std::string& cell(size_t r, const std::string& name) const;
  /// The cell as a number; nullopt for an empty cell or absent column.
  std::optional<double> number(size_t r, const std::string& name) const;
};

/// "" for nullopt, else format_number (twip/format.hpp).
std::string format_number(const std::optional<double>& v);

/// A cell holding a whole number (run, group): InputError "source: column: text: expected a
/// whole number" otherwise (a damaged output folder given to merge or --resume).
long whole_number_cell(const std::string& text, const std::string& source, const std::string& column);

/// One CSV line (no newline) with the needed quoting.
std::string csv_line(const std::vector<std::string>& cells);
/// The whole table as CSV text, header first, "\n" line ends.
std::string to_csv(const Table& table);
/// Parses CSV text. Throws InputError naming `source` and the line for ragged rows or an
/// unterminated quote, the text's first line numbered `first_line` (a file whose leading
/// comment lines the caller took off).
Table parse_csv(const std::string& text, const std::string& source, long first_line = 1);
/// Reads and parses a file. Throws InputError naming the path.
Table read_csv_file(const std::string& path);

}  // namespace twip
