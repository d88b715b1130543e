#pragma once
// The pole-split study of an experiment: pp with every 4 + 2 split of its six split poles, on
// every model (nominal robot) => pole_splits.csv records.
#include <ostream>
#include <vector>

#include "run_worker.hpp"

namespace twip {

/// Simulations the pole-split phase runs: one per split of e.split_poles per model (15 per
/// model for six distinct real poles); interrupted.json's runs_total for the phase.
long pole_split_run_count(const Experiment& e);

/// One record per (model, split), models in experiment order. Throws Interrupted when the
/// context's stop flag is set during a simulation.
std::vector<PoleSplitRecord> pole_split_records(const Experiment& e, const RunContext& context,
                                                std::ostream& log);

}  // namespace twip
