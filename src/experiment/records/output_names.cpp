// Output names: unique trajectory files and lengths within the file system's limits.
#include "output_names.hpp"

#include <unistd.h>

#include <climits>
#include <filesystem>
#include <algorithm>
#include <map>
#include <set>

#include "twip/errors.hpp"
#include "twip/format.hpp"
#include "twip/io/folder_lock.hpp"
#include "twip/io/results.hpp"

namespace twip {
namespace {

namespace fs = std::filesystem;

/// Room for the suffix AtomicFile and animate.py add while writing: ".tmp.<pid>.<n>" with a
/// 7-digit pid (Linux's pid_max is at most 4194304) and a counter of up to 10 digits.
constexpr long kTemporarySuffix = 23;

/// The limits of the file system that will hold `out_dir`: its nearest existing ancestor's.
std::pair<long, long> name_and_path_limits(const std::string& out_dir) {
  fs::path existing = fs::absolute(out_dir.empty() ? "." : out_dir);
  std::error_code ec;
  while (!fs::exists(existing, ec) && existing.has_parent_path() && existing != existing.parent_path())
    existing = existing.parent_path();
  const long name = ::pathconf(existing.c_str(), _PC_NAME_MAX);
  const long path = ::pathconf(existing.c_str(), _PC_PATH_MAX);
  return {name > 0 ? name : NAME_MAX, path > 0 ? path : PATH_MAX};
}

/// (where the name comes from, the name, the path it is part of) => refused if too long.
void check_length(const std::string& source, const std::string& key, const std::string& name,
                  const std::string& path, std::pair<long, long> limits) {
  const long name_room = limits.first - kTemporarySuffix;
  if (static_cast<long>(name.size()) > name_room)
    throw input_error(source, key, shorten_for_message(name),
                      "a file name of " + std::to_string(name.size()) + " characters; this file system allows " +
                          std::to_string(name_room) + " (NAME_MAX " + std::to_string(limits.first) +
                          " less the temporary file's suffix): use shorter names or another -o");
  if (static_cast<long>(path.size()) + kTemporarySuffix >= limits.second)
    throw input_error(source, key, shorten_for_message(path),
                      "longer than the file system allows (PATH_MAX " + std::to_string(limits.second) + ")");
}

std::string run_description(const RunContext& c, const RunGroup& g, int model) {
  const Experiment& e = *c.experiment;
  return "run " + std::to_string(c.plan->run_index(g, model)) + " (scenario " +
         e.scenarios[g.scenario].name + ", model " + e.models[model] + ", controller " +
         e.controllers[g.controller].label + ")";
}

/// Every trajectory name once; the first clash is refused naming both runs.
void check_trajectory_names(const RunContext& c, const std::string& out_dir, std::pair<long, long> limits) {
  std::map<std::string, std::pair<RunGroup, int>> owner;
  for (long k = 0; k < c.plan->group_count(); ++k) {
    const RunGroup g = c.plan->group(k);
    for (int m = 0; m < c.plan->models(); ++m) {
      const std::string name = trajectory_path(c, g, m);
      const auto [it, fresh] = owner.emplace(name, std::make_pair(g, m));
      if (!fresh)
        throw input_error(c.experiment->source, "trajectories", name,
                          run_description(c, it->second.first, it->second.second) + " and " +
                              run_description(c, g, m) +
                              " would write one file; rename a scenario or controller");
      check_length(c.experiment->source, "trajectories", fs::path(name).filename().string(),
                   out_dir + "/" + name, limits);
    }
  }
}

}  // namespace

void check_output_names(const RunContext& context, const std::string& out_dir) {
  const auto limits = name_and_path_limits(out_dir);
  for (const fs::path& component : fs::path(out_dir))
    check_length("command line", "-o", component.string(), out_dir + "/runs.csv", limits);
  for (const Animation& a : context.experiment->animations)
    check_length(context.experiment->source, "animations.file", fs::path(a.file).filename().string(),
                 out_dir + "/" + a.file, limits);
  if (context.save_trajectories) check_trajectory_names(context, out_dir, limits);
}

std::vector<std::string> trajectory_names(const RunContext& c) {
  std::vector<std::string> names;
  if (!c.save_trajectories) return names;
  for (long k = 0; k < c.plan->group_count(); ++k)
    for (int m = 0; m < c.plan->models(); ++m) names.push_back(trajectory_path(c, c.plan->group(k), m));
  return names;
}

std::vector<std::string> foreign_trajectories(const std::string& out_dir, const std::vector<std::string>& names) {
  std::set<std::string> own;
  for (const std::string& n : names) own.insert(n), own.insert(trajectory_sidecar_path(n));
  std::vector<std::string> foreign;
  std::error_code ec;
  const fs::path folder = fs::path(out_dir.empty() ? "." : out_dir) / "trajectories";
  for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = "trajectories/" + it->path().filename().string();
    const bool trajectory = name.size() > 4 && (name.compare(name.size() - 4, 4, ".csv") == 0 ||
                                                name.compare(name.size() - 9, 9, ".csv.json") == 0);
    if (trajectory && temporary_file_pid(it->path().filename().string()) < 0 && !own.count(name))
      foreign.push_back(name);
  }
  std::sort(foreign.begin(), foreign.end());
  return foreign;
}

void warn_foreign_trajectories(const std::vector<std::string>& foreign, const std::string& out_dir,
                               std::ostream& log) {
  if (foreign.empty()) return;
  log << "twip: warning: " << (out_dir.empty() ? "." : out_dir) << " holds " << foreign.size()
      << " trajectory file(s) this study does not write (another study's?), kept as they are: "
      << shorten_for_message(foreign.front()) << (foreign.size() > 1 ? ", ..." : "") << "\n";
}

}  // namespace twip
