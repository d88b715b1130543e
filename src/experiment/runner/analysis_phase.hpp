#pragma once
// The study's analysis sections, after its runs (main thread, first shard): `roa:` =>
// roa.json, `robustness:` => robustness.json. Each entry is what `twip roa` or
// `twip robustness` prints for it (twip/analysis/roa_analysis.hpp), on the nominal robot.
#include <atomic>
#include <ostream>

#include <nlohmann/json.hpp>

#include "../records/experiment_record.hpp"  // kRoaFile, kRobustnessFile
#include "twip/experiment/experiment.hpp"

namespace twip {

using report::kRoaFile;         // the files these phases write
using report::kRobustnessFile;

/// `e.roa`'s entries, controllers (experiment order) x roa.models: analyse_roa on
/// `jobs` threads. Throws Interrupted once `stop` is set.
nlohmann::json roa_entries(const Experiment& e, int jobs, std::ostream& log,
                           const std::atomic<bool>* stop);

/// `e.robustness`'s entries, one per controller: analyse_robustness; a controller whose loop
/// cannot be analysed (none, or unstable at the nominal robot) gets {"controller", "note"}.
/// Throws Interrupted once `stop` is set (checked between controllers).
nlohmann::json robustness_entries(const Experiment& e, std::ostream& log,
                                  const std::atomic<bool>* stop);

}  // namespace twip
