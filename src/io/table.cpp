#include "twip/io/table.hpp"

#include <charconv>
#include <cmath>

#include "twip/errors.hpp"
#include "twip/input_file.hpp"

namespace twip {

int Table::column(const std::string& name) const {
  for (size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return static_cast<int>(i);
  return -1;
}

const std::string& Table::cell(size_t r, const std::string& name) const {
  static const std::string empty;
  const int c = column(name);
  return c < 0 ? empty : rows.at(r).at(static_cast<size_t>(c));
}

std::optional<double> Table::number(size_t r, const std::string& name) const {
  const std::string& text = cell(r, name);
  if (text.empty()) return std::nullopt;
  if (text == "nan") return NAN;
  if (text == "inf") return INFINITY;
  if (text == "-inf") return -INFINITY;
  double v = 0.0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (error != std::errc() || end != text.data() + text.size()) return std::nullopt;
  return v;
}

std::string format_number(const std::optional<double>& v) {
  return v ? format_number(*v) : std::string();
}

long whole_number_cell(const std::string& text, const std::string& source, const std::string& column) {
  long v = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (text.empty() || error != std::errc() || end != text.data() + text.size())
    throw input_error(source, column, text, "expected a whole number");
  return v;
}

std::string csv_line(const std::vector<std::string>& cells) {
  std::string line;
  for (size_t i = 0; i < cells.size(); ++i) {
    if (i) line += ',';
    const std::string& c = cells[i];
    if (c.find_first_of(",\"\n\r") == std::string::npos) {
      line += c;
      continue;
    }
    line += '"';
    for (char ch : c) {
      if (ch == '"') line += '"';
      line += ch;
    }
    line += '"';
  }
  return line;
}

std::string to_csv(const Table& table) {
  std::string out = csv_line(table.header) + "\n";
  for (const auto& row : table.rows) out += csv_line(row) + "\n";
  return out;
}

Table parse_csv(const std::string& text, const std::string& source, long first_line) {
  std::vector<std::vector<std::string>> records;
  std::vector<std::string> record;
  std::string cell;
  bool quoted = false, any = false;
  long line = first_line, quote_line = first_line;  // quote_line: where the open quoted cell began
  for (size_t i = 0; i < text.size(); ++i) {
    const char ch = text[i];
    if (quoted) {
      if (ch == '"' && i + 1 < text.size() && text[i + 1] == '"') cell += '"', ++i;
      else if (ch == '"') quoted = false;
      else cell += ch, line += ch == '\n';
      continue;
    }
    if (ch == '"') quoted = true, any = true, quote_line = line;
    else if (ch == ',') record.push_back(cell), cell.clear(), any = true;
    else if (ch == '\r') continue;
    else if (ch == '\n') {
      record.push_back(cell);
      records.push_back(record);
      record.clear(), cell.clear(), any = false, ++line;
    } else cell += ch, any = true;
  }
  if (quoted)
    throw input_error(source, "line " + std::to_string(quote_line), "\"",
                      "unterminated quoted cell (opened on this line, still open at the end)");
  if (any || !record.empty()) record.push_back(cell), records.push_back(record);
  Table t;
  if (records.empty()) throw input_error(source, "header", "", "empty table");
  t.header = records.front();
  for (size_t r = 1; r < records.size(); ++r) {
    if (records[r].size() != t.header.size())
      throw input_error(source, "line " + std::to_string(static_cast<long>(r) + first_line),
                        std::to_string(records[r].size()) + " cells",
                        "expected " + std::to_string(t.header.size()) + " like the header");
    t.rows.push_back(std::move(records[r]));
  }
  return t;
}

Table read_csv_file(const std::string& path) { return parse_csv(read_input_file(path, kOutputFile), path); }

}  // namespace twip
