// The column tables of runs.csv, bisection.csv and pole_splits.csv: write a cell from a
// record, read it back with validation.
#include "twip/experiment/run_record.hpp"

#include <charconv>
#include <cmath>

#include "twip/errors.hpp"
#include "twip/format.hpp"
#include "twip/types.hpp"

namespace twip {
namespace {

constexpr RecordStatus kStatuses[] = {RecordStatus::ok,        RecordStatus::fell,
                                      RecordStatus::diverged,  RecordStatus::saturated,
                                      RecordStatus::lifted,    RecordStatus::slipped,
                                      RecordStatus::error};
constexpr BisectionOutcome kOutcomes[] = {BisectionOutcome::converged, BisectionOutcome::max_iterations,
                                          BisectionOutcome::fails_at_low,
                                          BisectionOutcome::recovers_at_high, BisectionOutcome::error};

/// The text as a double: nan and +-inf as format_number writes them; nullopt if unparseable.
std::optional<double> parse_double(const std::string& text) {
  if (text == "nan") return NAN;
  if (text == "inf") return INFINITY;
  if (text == "-inf") return -INFINITY;
  double v = 0.0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (text.empty() || error != std::errc() || end != text.data() + text.size()) return std::nullopt;
  return v;
}

double finite_number(const CellSite& site) {
  const auto v = parse_double(site.text);
  if (!v) site.refuse("expected a number");
  if (!std::isfinite(*v)) site.refuse("expected a finite number");
  return *v;
}

std::optional<double> finite_or_empty(const CellSite& site) {
  if (site.text.empty()) return std::nullopt;
  return finite_number(site);
}

long whole_number(const CellSite& site) {
  long v = 0;
  const std::string& t = site.text;
  const auto [end, error] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (t.empty() || error != std::errc() || end != t.data() + t.size() || v < 0)
    site.refuse("expected a whole number");
  return v;
}

/// One of `values` by its to_string name.
template <class Enum, size_t N>
Enum named(const Enum (&values)[N], const CellSite& site) {
  for (Enum v : values)
    if (site.text == to_string(v)) return v;
  std::vector<std::string> names;
  for (Enum v : values) names.emplace_back(to_string(v));
  site.refuse("expected " + one_of(names));
}

std::vector<double> split_numbers(const CellSite& site) {
  std::vector<double> values;
  size_t begin = 0;
  while (begin <= site.text.size()) {
    const size_t end = std::min(site.text.find(' ', begin), site.text.size());
    const std::string word = site.text.substr(begin, end - begin);
    const auto v = parse_double(word);
    if (!v || !std::isfinite(*v)) site.refuse("expected finite numbers separated by spaces");
    values.push_back(*v);
    begin = end + 1;
  }
  return values;
}

template <class R>
Column<R> text_column(const char* name, std::string R::*member) {
  return {name, [member](const R& r) { return r.*member; },
          [member](R& r, const CellSite& site) { r.*member = site.text; }};
}

template <class R>
Column<R> whole_column(const char* name, long R::*member) {
  return {name, [member](const R& r) { return std::to_string(r.*member); },
          [member](R& r, const CellSite& site) { r.*member = whole_number(site); }};
}

template <class R>
Column<R> seed_column() {
  return {"seed", [](const R& r) { return std::to_string(r.seed); },
          [](R& r, const CellSite& site) {
            const std::string& t = site.text;
            const auto [end, error] = std::from_chars(t.data(), t.data() + t.size(), r.seed);
            if (t.empty() || error != std::errc() || end != t.data() + t.size())
              site.refuse("expected a whole number");
          }};
}

template <class R>
Column<R> optional_number_column(const char* name, std::optional<double> R::*member) {
  return {name, [member](const R& r) { return format_number(r.*member); },
          [member](R& r, const CellSite& site) { r.*member = finite_or_empty(site); }};
}

/// The identity columns (group, point, seed, names) and the sweep columns.
template <class R>
void add_identity(Columns<R>& columns, const RecordLayout& layout) {
  columns.push_back(whole_column("group", &R::group));
  columns.push_back(whole_column("point", &R::point));
  columns.push_back(seed_column<R>());
  columns.push_back(text_column("model", &R::model));
  columns.push_back(text_column("controller", &R::controller));
  columns.push_back(text_column("design_model", &R::design_model));
  columns.push_back(text_column("scenario", &R::scenario));
  for (size_t i = 0; i < layout.sweep_params.size(); ++i)
    columns.push_back({layout.sweep_params[i],
                       [i](const R& r) { return format_number(r.sweep_values.at(i)); },
                       [i](R& r, const CellSite& site) {
                         r.sweep_values.resize(i + 1);
                         r.sweep_values[i] = finite_number(site);
                       }});
}

std::string metric_cell(const RunMetrics& m, const MetricColumn& c) {
  return c.value ? format_number(m.*c.value) : format_number(m.*c.maybe);
}

/// A metric cell into `m`: a value column needs a finite number, a "never" one may be empty.
void read_metric(RunMetrics& m, const MetricColumn& c, const CellSite& site) {
  if (c.value) m.*c.value = finite_number(site);
  else m.*c.maybe = finite_or_empty(site);
}

void set_status_flags(RunMetrics& m, RecordStatus status) {
  m.fell = status == RecordStatus::fell;
  m.diverged = status == RecordStatus::diverged;
}

/// Metric columns of runs.csv: empty cells for an error run, values for every other.
void add_run_metrics(Columns<RunRecord>& columns) {
  for (const MetricColumn& c : metric_columns())
    columns.push_back({c.name,
                       [c](const RunRecord& r) { return r.metrics ? metric_cell(*r.metrics, c) : ""; },
                       [c](RunRecord& r, const CellSite& site) {
                         if (r.status == RecordStatus::error) {
                           if (!site.text.empty()) site.refuse("an error run has no metrics");
                           return;
                         }
                         if (!r.metrics) set_status_flags(r.metrics.emplace(), r.status);
                         read_metric(*r.metrics, c, site);
                       }});
}

/// The six `prefix<state>` columns of one diff: all empty or all numbers.
void add_diffs(Columns<RunRecord>& columns, const std::string& prefix,
               std::optional<std::array<double, 6>> RunRecord::*diff) {
  for (int i = 0; i < 6; ++i)
    columns.push_back({prefix + state_names()[i],
                       [diff, i](const RunRecord& r) {
                         return r.*diff ? format_number((*(r.*diff))[i]) : std::string();
                       },
                       [diff, i, prefix](RunRecord& r, const CellSite& site) {
                         if (i == 0 && !site.text.empty()) (r.*diff).emplace();
                         if (site.text.empty() != !(r.*diff))
                           site.refuse("the six " + prefix + "* cells must all be numbers or all be empty");
                         if (r.*diff) (*(r.*diff))[i] = finite_number(site);
                       }});
}

void add_run_outcome(Columns<RunRecord>& columns) {
  columns.push_back({"status", [](const RunRecord& r) { return std::string(to_string(r.status)); },
                     [](RunRecord& r, const CellSite& site) { r.status = named(kStatuses, site); }});
  columns.push_back(text_column("reason", &RunRecord::reason));
  columns.push_back({"recovered", [](const RunRecord& r) { return std::string(r.recovered ? "1" : "0"); },
                     [](RunRecord& r, const CellSite& site) {
                       if (site.text != "0" && site.text != "1") site.refuse("expected 0 or 1");
                       r.recovered = site.text == "1";
                     }});
  // Any number: a sampled deadbeat loop has rate -inf (log 0).
  columns.push_back({"closed_loop_max_real_1ps",
                     [](const RunRecord& r) { return format_number(r.closed_loop_max_real_1ps); },
                     [](RunRecord& r, const CellSite& site) {
                       if (site.text.empty()) return r.closed_loop_max_real_1ps.reset();
                       r.closed_loop_max_real_1ps = parse_double(site.text);
                       if (!r.closed_loop_max_real_1ps) site.refuse("expected a number");
                     }});
}

void add_run_tail(Columns<RunRecord>& columns) {
  columns.push_back(whole_column("steps", &RunRecord::steps));
  columns.push_back(whole_column("failed_steps", &RunRecord::failed_steps));
  columns.push_back(whole_column("rhs_evaluations", &RunRecord::rhs_evaluations));
  // Validated so a file cut inside its last cell is refused, not read as another name.
  columns.push_back({"trajectory", [](const RunRecord& r) { return r.trajectory; },
                     [](RunRecord& r, const CellSite& site) {
                       const std::string& t = site.text;
                       const std::string folder = "trajectories/", extension = ".csv";
                       if (!t.empty() && (t.rfind(folder, 0) != 0 || t.size() <= folder.size() + extension.size() ||
                                          t.compare(t.size() - extension.size(), extension.size(), extension) != 0))
                         site.refuse("expected empty or trajectories/<name>.csv");
                       r.trajectory = t;
                     }});
}

/// header[first, first + n) == names.
bool has_names_at(const std::vector<std::string>& header, size_t first, const std::vector<std::string>& names) {
  return header.size() >= first + names.size() &&
         std::equal(names.begin(), names.end(), header.begin() + static_cast<long>(first));
}

/// The sweep columns of a header: after `identity`, up to the column named `after`.
template <class R>
RecordLayout layout_of(const std::vector<std::string>& header, const std::string& source,
                       const std::string& file, const std::string& after,
                       const std::function<Columns<R>(const RecordLayout&)>& columns_of) {
  RecordLayout layout;
  const std::vector<std::string> identity = column_names(columns_of(layout));
  const size_t sweeps_begin = static_cast<size_t>(
      std::find(identity.begin(), identity.end(), after) - identity.begin());
  const auto sweeps_end = std::find(header.begin(), header.end(), after);
  if (has_names_at(header, 0, {identity.begin(), identity.begin() + static_cast<long>(sweeps_begin)}) &&
      sweeps_end != header.end())
    layout.sweep_params.assign(header.begin() + static_cast<long>(sweeps_begin), sweeps_end);
  layout.diffs_vs_full = std::find(header.begin(), header.end(), "rms_diff_vs_full_s") != header.end();
  if (column_names(columns_of(layout)) != header)
    throw input_error(source, "header", header.empty() ? "" : shorten_for_message(csv_line(header)),
                      "not the columns of a " + file + " written by twip run");
  return layout;
}

}  // namespace

std::string space_separated(const std::vector<double>& values) {
  std::string s;
  for (size_t i = 0; i < values.size(); ++i) s += (i ? " " : "") + format_number(values[i]);
  return s;
}

void CellSite::refuse(const std::string& problem) const {
  throw input_error(source, "row " + std::to_string(row) + ", " + column, shorten_for_message(text),
                    problem);
}

RecordStatus record_status(RunStatus status) {
  switch (status) {
    case RunStatus::ok: return RecordStatus::ok;
    case RunStatus::fell: return RecordStatus::fell;
    case RunStatus::diverged: return RecordStatus::diverged;
    case RunStatus::saturated: return RecordStatus::saturated;
    case RunStatus::lifted: return RecordStatus::lifted;
    case RunStatus::slipped: return RecordStatus::slipped;
  }
  return RecordStatus::error;
}

const char* to_string(RecordStatus status) {
  switch (status) {
    case RecordStatus::ok: return "ok";
    case RecordStatus::fell: return "fell";
    case RecordStatus::diverged: return "diverged";
    case RecordStatus::saturated: return "saturated";
    case RecordStatus::lifted: return "lifted";
    case RecordStatus::slipped: return "slipped";
    case RecordStatus::error: return "error";
  }
  return "?";
}

const char* to_string(BisectionOutcome outcome) {
  switch (outcome) {
    case BisectionOutcome::converged: return "converged";
    case BisectionOutcome::max_iterations: return "max_iterations";
    case BisectionOutcome::fails_at_low: return "fails_at_low";
    case BisectionOutcome::recovers_at_high: return "recovers_at_high";
    case BisectionOutcome::error: return "error";
  }
  return "?";
}

Columns<RunRecord> run_columns(const RecordLayout& layout) {
  Columns<RunRecord> columns{whole_column("run", &RunRecord::run)};
  add_identity(columns, layout);
  add_run_outcome(columns);
  add_run_metrics(columns);
  if (layout.diffs_vs_full) {
    add_diffs(columns, "rms_diff_vs_full_", &RunRecord::rms_diff_vs_full);
    add_diffs(columns, "max_diff_vs_full_", &RunRecord::max_diff_vs_full);
  }
  add_run_tail(columns);
  return columns;
}

Columns<BisectionRecord> bisection_columns(const RecordLayout& layout) {
  using B = BisectionRecord;
  Columns<B> columns;
  add_identity(columns, layout);
  columns.push_back(text_column("param", &B::param));
  columns.push_back(optional_number_column("largest_recovered", &B::largest_recovered));
  columns.push_back(optional_number_column("smallest_failed", &B::smallest_failed));
  columns.push_back(whole_column("iterations", &B::iterations));
  columns.push_back({"outcome", [](const B& b) { return std::string(to_string(b.outcome)); },
                     [](B& b, const CellSite& site) { b.outcome = named(kOutcomes, site); }});
  columns.push_back(text_column("failure_at_smallest_failed", &B::failure_at_smallest_failed));
  return columns;
}

const Columns<PoleSplitRecord>& pole_split_columns() {
  using P = PoleSplitRecord;
  static const Columns<P> columns = [] {
    Columns<P> c{text_column("model", &P::model)};
    auto poles = [&c](const char* name, std::vector<double> P::*member) {
      c.push_back({name, [member](const P& p) { return space_separated(p.*member); },
                   [member](P& p, const CellSite& site) { p.*member = split_numbers(site); }});
    };
    poles("heading_poles", &P::heading_poles);
    poles("balance_poles", &P::balance_poles);
    c.push_back({"status", [](const P& p) { return std::string(to_string(p.status)); },
                 [](P& p, const CellSite& site) {
                   p.status = named(kStatuses, site);
                   set_status_flags(p.metrics, p.status);
                 }});
    c.push_back(text_column("reason", &P::reason));
    for (const MetricColumn& m : metric_columns())
      c.push_back({m.name, [m](const P& p) { return metric_cell(p.metrics, m); },
                   [m](P& p, const CellSite& site) { read_metric(p.metrics, m, site); }});
    return c;
  }();
  return columns;
}

RecordLayout run_layout_of(const std::vector<std::string>& header, const std::string& source) {
  return layout_of<RunRecord>(header, source, "runs.csv", "status", run_columns);
}

RecordLayout bisection_layout_of(const std::vector<std::string>& header, const std::string& source) {
  return layout_of<BisectionRecord>(header, source, "bisection.csv", "param", bisection_columns);
}

std::vector<RunRecord> read_run_records(const std::string& path, RecordLayout* layout) {
  const Table table = read_csv_file(path);
  const RecordLayout found = run_layout_of(table.header, path);
  if (layout) *layout = found;
  return read_records(run_columns(found), table, path);
}

std::vector<BisectionRecord> read_bisection_records(const std::string& path) {
  const Table table = read_csv_file(path);
  return read_records(bisection_columns(bisection_layout_of(table.header, path)), table, path);
}

std::vector<PoleSplitRecord> read_pole_split_records(const std::string& path) {
  const Table table = read_csv_file(path);
  if (table.header != column_names(pole_split_columns()))
    throw input_error(path, "header", shorten_for_message(csv_line(table.header)),
                      "not the columns of a pole_splits.csv written by twip run");
  return read_records(pole_split_columns(), table, path);
}

}  // namespace twip
