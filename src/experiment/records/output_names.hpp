#pragma once
// The names an experiment will write, checked before anything is written.
#include <ostream>
#include <string>
#include <vector>

#include "../runner/run_worker.hpp"

namespace twip {

/// Refuses (InputError, exit 2), before any output exists:
/// - two runs whose trajectory files would have one name (trajectory_path joins names with
///   "_", so scenario `a_reduced` with controller `c` and scenario `a` with controller
///   `reduced_c` meet); the message names both runs. Today's names are kept (runs.csv's
///   trajectory column is part of the results), so a collision is refused, not renamed.
/// - a component of `out_dir`, a trajectory or animation file name longer than the file
///   system's limit (pathconf _PC_NAME_MAX) less the room of the temporary file's suffix
///   (".tmp.<pid>.<n>"), and a whole path over _PC_PATH_MAX.
void check_output_names(const RunContext& context, const std::string& out_dir);

/// The trajectory files (and sidecars) in out_dir/trajectories that `names` (paths relative
/// to out_dir, as runs.csv spells them) do not include: another study's, left in a reused
/// folder. Sorted; empty when the folder holds none.
std::vector<std::string> foreign_trajectories(const std::string& out_dir, const std::vector<std::string>& names);

/// The trajectory paths this run writes (every group and model), as runs.csv spells them.
std::vector<std::string> trajectory_names(const RunContext& context);

/// "twip: warning: ..." on `log` naming the first of `foreign` and their count; nothing for none.
void warn_foreign_trajectories(const std::vector<std::string>& foreign, const std::string& out_dir,
                               std::ostream& log);

}  // namespace twip
