// twip merge: shard folders => one folder, identical to an unsharded run's.
#include <algorithm>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "report.hpp"
#include "twip/errors.hpp"
#include "twip/input_file.hpp"
#include "twip/experiment/experiment.hpp"
#include "twip/io/atomic_file.hpp"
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

/// Appends `part`'s rows to `all`, refusing another header.
void append(Table& all, const Table& part, const std::string& path) {
  if (all.header.empty()) all.header = part.header;
  if (part.header != all.header)
    throw input_error(path, "header", part.header.empty() ? "" : part.header.front(),
                      "columns differ from the first shard's");
  all.rows.insert(all.rows.end(), part.rows.begin(), part.rows.end());
}

}  // namespace

void merge_shards(const std::vector<std::string>& dirs, const std::string& out_dir,
                  std::ostream& log) {
  if (dirs.empty()) throw input_error("command line", "DIR", "", "give the shard folders to merge");
  const std::string experiment = read_text(dirs.front() + "/experiment.json");
  const std::string linearizations = read_text(dirs.front() + "/linearizations.json");
  Table runs, bisection;
  std::vector<std::string> row_dirs;  // the shard folder of each row of `runs`
  std::string splits;
  bool any_bisection = false;
  std::vector<std::pair<fs::path, fs::path>> trajectories;  // (from, relative name)
  for (const std::string& dir : dirs) {
    if (read_text(dir + "/experiment.json") != experiment)
      throw input_error(dir + "/experiment.json", "experiment", dir,
                        "a different experiment (or other options) than " + dirs.front());
    if (read_text(dir + "/linearizations.json") != linearizations)
      throw input_error(dir + "/linearizations.json", "designs", dir,
                        "different designs than " + dirs.front());
    append(runs, read_csv_file(dir + "/runs.csv"), dir + "/runs.csv");
    row_dirs.resize(runs.rows.size(), dir);
    std::error_code ec;
    if (fs::exists(dir + "/bisection.csv", ec)) {
      append(bisection, read_csv_file(dir + "/bisection.csv"), dir + "/bisection.csv");
      any_bisection = true;
    }
    if (fs::exists(dir + "/pole_splits.csv", ec)) splits = read_text(dir + "/pole_splits.csv");
    if (fs::is_directory(dir + "/trajectories", ec))
      for (const auto& f : fs::directory_iterator(dir + "/trajectories"))
        trajectories.emplace_back(f.path(), fs::path("trajectories") / f.path().filename());
  }
  // The shards agree on experiment.json; it must still be the file twip run wrote.
  nlohmann::json e;
  long expected = 0;
  const std::string experiment_path = dirs.front() + "/experiment.json";
  try {
    e = nlohmann::json::parse(experiment);
    expected = e.at("counts").at("runs").get<long>();
    e.at("models").get<std::vector<std::string>>();
  } catch (const std::exception& error) {
    throw input_error(experiment_path, "counts.runs", "",
                      std::string("not an experiment.json written by twip run: ") + error.what());
  }
  const int run_column = runs.column("run");
  if (run_column < 0) throw input_error(dirs.front() + "/runs.csv", "run", "", "no run column");
  std::vector<std::pair<long, size_t>> order;
  for (size_t r = 0; r < runs.rows.size(); ++r)
    order.emplace_back(whole_number_cell(runs.rows[r][run_column], row_dirs[r] + "/runs.csv", "run"), r);
  std::sort(order.begin(), order.end());
  for (size_t i = 0; i < order.size(); ++i) {
    if (i > 0 && order[i].first == order[i - 1].first)
      throw input_error(row_dirs[order[i].second] + "/runs.csv", "run",
                        std::to_string(order[i].first),
                        "appears in two shards (also in " + row_dirs[order[i - 1].second] +
                            "/runs.csv): merge each shard once");
  }
  if (static_cast<long>(order.size()) != expected) {
    long missing = 0;
    for (size_t i = 0; i < order.size() && order[i].first == missing; ++i) ++missing;
    throw input_error("runs.csv", "run", std::to_string(missing),
                      "missing: the folders hold " + std::to_string(order.size()) + " of " +
                          std::to_string(expected) + " runs (is a shard missing?)");
  }
  Table merged;
  merged.header = runs.header;
  for (const auto& [index, r] : order) merged.rows.push_back(std::move(runs.rows[r]));

  ensure_directory(out_dir);
  write_file_atomically(out_dir + "/experiment.json", experiment);
  write_file_atomically(out_dir + "/linearizations.json", linearizations);
  if (!trajectories.empty()) ensure_directory(out_dir + "/trajectories");
  for (const auto& [from, name] : trajectories) {
    const fs::path to = fs::path(out_dir) / name;
    std::error_code same;
    if (fs::equivalent(from.parent_path(), to.parent_path(), same)) continue;
    write_file_atomically(to.string(), read_text(from.string()));
  }
  write_file_atomically(out_dir + "/runs.csv", to_csv(merged));
  if (any_bisection) {
    // Unsharded order: group, then the experiment's model order.
    std::vector<std::string> models = e["models"].get<std::vector<std::string>>();
    const int group_column = bisection.column("group"), model_column = bisection.column("model");
    if (group_column < 0 || model_column < 0)
      throw input_error(dirs.front() + "/bisection.csv", "header", csv_line(bisection.header),
                        "needs the group and model columns");
    auto key = [&](const std::vector<std::string>& row) {
      const long g = whole_number_cell(row[group_column], "bisection.csv", "group");
      const long m = std::find(models.begin(), models.end(), row[model_column]) - models.begin();
      return std::make_pair(g, m);
    };
    std::stable_sort(bisection.rows.begin(), bisection.rows.end(),
                     [&](const auto& a, const auto& b) { return key(a) < key(b); });
    write_file_atomically(out_dir + "/bisection.csv", to_csv(bisection));
  }
  if (!splits.empty()) write_file_atomically(out_dir + "/pole_splits.csv", splits);
  log << "twip: merged " << dirs.size() << " shard(s), " << merged.rows.size() << " runs\n";
  report::write_report(out_dir, log);
}

}  // namespace twip
