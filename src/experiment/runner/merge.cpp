// twip merge: shard folders => one folder, identical to an unsharded run's.
#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <map>

#include <nlohmann/json.hpp>

#include "../records/output_names.hpp"
#include "../reports/report.hpp"
#include "analysis_phase.hpp"
#include "twip/errors.hpp"
#include "twip/format.hpp"
#include "twip/input_file.hpp"
#include "twip/experiment/experiment.hpp"
#include "twip/experiment/run_record.hpp"
#include "twip/io/atomic_file.hpp"
#include "twip/io/folder_lock.hpp"
#include "twip/io/results.hpp"
#include "twip/io/table.hpp"

namespace twip {
namespace {

namespace fs = std::filesystem;

std::string read_text(const std::string& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec))
    throw input_error(path, "file", path, "missing: not the output folder of twip run");
  return read_input_file(path, kOutputFile);
}

/// A table gathered from the shards, with where each row came from (for messages).
struct GatheredTable {
  Table table;
  std::vector<std::string> sources;  ///< the shard file of each row
  std::vector<size_t> rows;          ///< the row's index in that file

  /// Appends a shard's rows, refusing another header.
  void append(const Table& part, const std::string& path) {
    if (table.header.empty()) table.header = part.header;
    if (part.header != table.header)
      throw input_error(path, "header", part.header.empty() ? "" : part.header.front(),
                        "columns differ from the first shard's");
    table.rows.insert(table.rows.end(), part.rows.begin(), part.rows.end());
    for (size_t r = 0; r < part.rows.size(); ++r) sources.push_back(path), rows.push_back(r);
  }

  /// Row i as a record, validated (the message names the shard file and its row).
  template <class Record>
  Record record(const Columns<Record>& columns, size_t i) const {
    return read_record(columns, table.rows[i], sources[i], rows[i]);
  }
};

/// Everything merge reads from the shard folders.
struct Shards {
  std::string experiment, linearizations, splits;
  std::map<std::string, std::string> analyses;  ///< roa.json, robustness.json by name: text
  GatheredTable runs, bisection;
  bool any_bisection = false;
};

/// The twip version an experiment.json names ("" when none: written before versions were).
std::string twip_version_of(const std::string& experiment_json) {
  const nlohmann::json j = nlohmann::json::parse(experiment_json, nullptr, false);
  return j.is_object() && j.contains("twip_version") && j["twip_version"].is_string()
             ? j["twip_version"].get<std::string>()
             : std::string();
}

/// Shards written by different twip versions are refused (docs/cluster.md): the merged folder
/// would claim one version for results another computed, and the runs need not agree.
void check_same_twip_version(const std::string& dir, const std::string& text,
                             const std::string& first, const std::string& first_text) {
  const std::string mine = twip_version_of(text), theirs = twip_version_of(first_text);
  if (mine != theirs)
    throw input_error(dir + "/experiment.json", "twip_version", mine.empty() ? "<none>" : mine,
                      "written by another twip version than " + first + " (" +
                          (theirs.empty() ? "<none>" : theirs) +
                          "): rerun the shards with one twip, then merge");
}

void read_shard(const std::string& dir, const std::string& first, Shards& s) {
  const std::string experiment = read_text(dir + "/experiment.json");
  check_same_twip_version(dir, experiment, first, s.experiment);
  if (experiment != s.experiment)
    throw input_error(dir + "/experiment.json", "experiment", dir,
                      "a different experiment (or other options) than " + first);
  if (read_text(dir + "/linearizations.json") != s.linearizations)
    throw input_error(dir + "/linearizations.json", "designs", dir, "different designs than " + first);
  s.runs.append(read_csv_file(dir + "/runs.csv"), dir + "/runs.csv");
  std::error_code ec;
  if (fs::exists(dir + "/bisection.csv", ec)) {
    s.bisection.append(read_csv_file(dir + "/bisection.csv"), dir + "/bisection.csv");
    s.any_bisection = true;
  }
  if (fs::exists(dir + "/pole_splits.csv", ec)) s.splits = read_text(dir + "/pole_splits.csv");
  for (const char* name : {kRoaFile, kRobustnessFile}) {
    const std::string path = dir + "/" + name;
    if (!fs::exists(path, ec)) continue;
    std::string text = read_text(path);  // copied only once it is a complete JSON list
    const nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
    if (!j.is_array())
      throw input_error(path, name, dir, "not the complete JSON list twip run writes");
    s.analyses[name] = std::move(text);
  }
}

Shards read_shards(const std::vector<std::string>& dirs) {
  Shards s;
  s.experiment = read_text(dirs.front() + "/experiment.json");
  s.linearizations = read_text(dirs.front() + "/linearizations.json");
  for (const std::string& dir : dirs) read_shard(dir, dirs.front(), s);
  return s;
}

/// The shards agree on experiment.json; it must still be the file twip run wrote, in the
/// format version this twip reads (its report reads it), checked before anything is written.
nlohmann::json parse_experiment(const std::string& text, const std::string& path) {
  nlohmann::json e;
  try {
    e = nlohmann::json::parse(text);
    e.at("counts").at("runs").get<long>();
    e.at("models").get<std::vector<std::string>>();
  } catch (const std::exception& error) {
    throw input_error(path, "counts.runs", "",
                      std::string("not an experiment.json written by twip run: ") + error.what());
  }
  const nlohmann::json version = e.value("format_version", nlohmann::json(1));
  if (version != nlohmann::json(kOutputFormatVersion))
    throw input_error(path, "format_version", version.dump(),
                      "the shards were written in experiment.json format version " +
                          version.dump() + " and this twip merges format version " +
                          std::to_string(kOutputFormatVersion) +
                          ": merge them with the twip that wrote them, or run them again");
  return e;
}

/// The rows of `runs` in run order; every run 0..expected-1 exactly once.
std::vector<size_t> run_order(const GatheredTable& runs, long expected, const std::string& first) {
  const int run_column = runs.table.column("run");
  if (run_column < 0) throw input_error(first + "/runs.csv", "run", "", "no run column");
  std::vector<std::pair<long, size_t>> order;
  for (size_t r = 0; r < runs.table.rows.size(); ++r)
    order.emplace_back(whole_number_cell(runs.table.rows[r][run_column], runs.sources[r], "run"), r);
  std::sort(order.begin(), order.end());
  for (size_t i = 1; i < order.size(); ++i)
    if (order[i].first == order[i - 1].first)
      throw input_error(runs.sources[order[i].second], "run", std::to_string(order[i].first),
                        "appears in two shards (also in " + runs.sources[order[i - 1].second] +
                            "): merge each shard once");
  if (static_cast<long>(order.size()) != expected) {
    long missing = 0;
    for (size_t i = 0; i < order.size() && order[i].first == missing; ++i) ++missing;
    throw input_error("runs.csv", "run", std::to_string(missing),
                      "missing: the folders hold " + std::to_string(order.size()) + " of " +
                          std::to_string(expected) + " runs (is a shard missing?)");
  }
  std::vector<size_t> rows;
  for (const auto& [run, r] : order) rows.push_back(r);
  return rows;
}

/// A trajectory a merged row names: the shard's file and its name in the merged folder.
struct TrajectoryCopy {
  fs::path from, name;
};

/// A shard's trajectory CSV as twip run writes it: a header starting with t, then complete
/// rows of as many cells (the last one ended by its newline). InputError naming
/// the shard file and the line otherwise (a truncated or damaged file is not published).
void verify_trajectory_csv(const std::string& path) {
  const std::string text = read_input_file(path, kOutputFile);
  if (text.empty() || text.back() != '\n')
    throw input_error(path, "trajectory", "", "truncated: the last row is incomplete (no final newline)");
  const size_t header_end = text.find('\n');
  const std::string header = text.substr(0, header_end);
  if (header.rfind("t,", 0) != 0)
    throw input_error(path, "header", shorten_for_message(header), "not a trajectory written by twip run");
  const long cells = std::count(header.begin(), header.end(), ',');
  long line = 1;
  for (size_t at = header_end + 1; at < text.size(); ++line) {
    const size_t end = text.find('\n', at);
    const std::string row = text.substr(at, end - at);
    if (row.empty() || std::count(row.begin(), row.end(), ',') != cells)
      throw input_error(path, "line " + std::to_string(line + 1), shorten_for_message(row),
                        "not a complete row of " + std::to_string(cells + 1) + " cells");
    at = end + 1;
  }
}

/// A shard's sidecar: valid JSON, an object naming the run's model and scenario.
void verify_sidecar(const std::string& path, const RunRecord& run) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(read_input_file(path, kOutputFile));
  } catch (const nlohmann::json::exception& error) {
    throw input_error(path, "sidecar", "", std::string("not a sidecar written by twip run: ") + error.what());
  }
  const auto text = [&](const nlohmann::json& v) { return v.is_string() ? v.get<std::string>() : v.dump(); };
  if (!j.is_object() || !j.contains("model") || text(j["model"]) != run.model)
    throw input_error(path, "model", j.is_object() && j.contains("model") ? shorten_for_message(text(j["model"])) : "",
                      "the sidecar does not describe run " + std::to_string(run.run) + " (model " + run.model + ")");
  if (!j.contains("scenario") || !j["scenario"].is_object() || !j["scenario"].contains("name") ||
      text(j["scenario"]["name"]) != run.scenario)
    throw input_error(path, "scenario", "", "the sidecar does not describe run " + std::to_string(run.run) +
                                               " (scenario " + run.scenario + ")");
}

/// runs.csv in run order, every row read (validated) as a record and written back, and the
/// trajectory files those rows name (only those: a shard's stray or temporary files in
/// trajectories/ are not results).
std::pair<std::string, std::vector<TrajectoryCopy>> merged_runs(
    const GatheredTable& runs, const std::vector<size_t>& order) {
  const Columns<RunRecord> columns =
      run_columns(run_layout_of(runs.table.header, runs.sources.empty() ? "runs.csv" : runs.sources.front()));
  std::vector<RunRecord> records;
  std::vector<TrajectoryCopy> copies;
  for (size_t r : order) {
    records.push_back(runs.record(columns, r));
    const std::string& name = records.back().trajectory;
    if (name.empty()) continue;
    const fs::path from = fs::path(runs.sources[r]).parent_path() / name;
    std::error_code ec;
    if (!fs::exists(fs::symlink_status(from, ec)))  // anything else: the opener names it
      throw input_error(runs.sources[r], "trajectory", name,
                        "run " + std::to_string(records.back().run) +
                            " names this file but the shard has none (" + from.string() + ")");
    // Verified before anything is written: merge publishes only what twip run wrote whole.
    verify_trajectory_csv(from.string());
    copies.push_back({from, name});
    // Its sidecar (twip/io/results.hpp) travels with it; shards of older twips have none.
    const fs::path sidecar = trajectory_sidecar_path(from.string());
    if (fs::exists(fs::symlink_status(sidecar, ec))) {
      verify_sidecar(sidecar.string(), records.back());
      copies.push_back({sidecar, trajectory_sidecar_path(name)});
    }
  }
  return {records_csv(columns, records), copies};
}

/// bisection.csv in unsharded order: group, then the experiment's model order.
std::string merged_bisections(const GatheredTable& bisection, const std::vector<std::string>& models) {
  const Columns<BisectionRecord> columns = bisection_columns(
      bisection_layout_of(bisection.table.header, bisection.sources.empty() ? "bisection.csv" : bisection.sources.front()));
  std::vector<BisectionRecord> records;
  for (size_t r = 0; r < bisection.table.rows.size(); ++r) records.push_back(bisection.record(columns, r));
  auto key = [&](const BisectionRecord& b) {
    return std::make_pair(b.group, std::find(models.begin(), models.end(), b.model) - models.begin());
  };
  std::stable_sort(records.begin(), records.end(),
                   [&](const auto& a, const auto& b) { return key(a) < key(b); });
  return records_csv(columns, records);
}

/// Refuses a folder that cannot be created (a file in its place or on its path) without
/// creating anything: the first existing ancestor must be a directory.
void check_creatable_directory(const std::string& dir) {
  std::error_code ec;
  for (fs::path p = fs::path(dir); !p.empty(); p = p.parent_path()) {
    const fs::file_status status = fs::status(p, ec);
    if (fs::exists(status)) {
      if (!fs::is_directory(status))
        throw InputError(dir + ": cannot create directory: " + std::strerror(ENOTDIR));
      return;
    }
    if (p == p.parent_path()) return;
  }
}

/// Throws Interrupted once `stop` is set (SIGINT/SIGTERM to merge): the lock is released by
/// its destructor and every file written so far is complete; rerunning the merge finishes.
void check_stop(const std::atomic<bool>* stop) {
  if (stop && stop->load()) throw Interrupted("merge interrupted");
}

void copy_trajectories(const std::vector<TrajectoryCopy>& copies, const std::string& out_dir,
                       const std::atomic<bool>* stop) {
  for (const TrajectoryCopy& copy : copies) {
    check_stop(stop);
    const fs::path to = fs::path(out_dir) / copy.name;
    ensure_directory(to.parent_path().string());
    std::error_code same;
    if (fs::equivalent(copy.from, to, same)) continue;  // merging into a shard's own folder
    write_file_atomically(to.string(), read_text(copy.from.string()));
  }
}

}  // namespace

void merge_shards(const std::vector<std::string>& dirs, const std::string& out_dir,
                  std::ostream& log, const std::atomic<bool>* stop) {
  check_output_folder(out_dir, "command line", "-o");
  if (dirs.empty()) throw input_error("command line", "DIR", "", "give the shard folders to merge");
  const Shards s = read_shards(dirs);
  const nlohmann::json e = parse_experiment(s.experiment, dirs.front() + "/experiment.json");
  const std::vector<size_t> order = run_order(s.runs, e["counts"]["runs"].get<long>(), dirs.front());
  for (const auto& [section, name] : {std::pair{"roa", kRoaFile}, {"robustness", kRobustnessFile}})
    if (e.contains(section) && !e[section].is_null() && !s.analyses.count(name))
      throw input_error(dirs.front(), name, "",
                        std::string("the experiment has `") + section +
                            ":` but no shard holds " + name + " (the first shard, --shard 1/N, "
                            "writes it): rerun that shard");
  // Read (and so validated, trajectories and sidecars too) before anything is written, the
  // folder included: a damaged row or file leaves no merged folder. A folder that cannot be
  // made is refused first.
  check_creatable_directory(out_dir);
  const auto [runs, trajectories] = merged_runs(s.runs, order);
  const FolderLock lock(out_dir);  // creates the folder; one writer at a time
  if (const int removed = remove_stale_temporaries(out_dir))  // said, never silent
    log << "twip: removed " << removed << " temporary file(s) of writers that no longer run from "
        << out_dir << "\n";
  {
    std::vector<std::string> names;
    for (const TrajectoryCopy& copy : trajectories) names.push_back(copy.name.string());
    warn_foreign_trajectories(foreign_trajectories(out_dir, names), out_dir, log);
  }
  const std::string bisection =
      s.any_bisection ? merged_bisections(s.bisection, e["models"].get<std::vector<std::string>>()) : "";
  write_file_atomically(out_dir + "/experiment.json", s.experiment);
  write_file_atomically(out_dir + "/linearizations.json", s.linearizations);
  copy_trajectories(trajectories, out_dir, stop);
  check_stop(stop);
  write_file_atomically(out_dir + "/runs.csv", runs);
  if (s.any_bisection) write_file_atomically(out_dir + "/bisection.csv", bisection);
  if (!s.splits.empty()) write_file_atomically(out_dir + "/pole_splits.csv", s.splits);
  for (const auto& [name, text] : s.analyses) write_file_atomically(out_dir + "/" + name, text);
  log << "twip: merged " << dirs.size() << " shard(s), " << order.size() << " runs\n";
  check_stop(stop);
  report::write_report(out_dir, log, stop);
}

}  // namespace twip
