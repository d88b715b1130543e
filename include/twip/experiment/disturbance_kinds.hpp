#pragma once
/// @file The disturbance kinds of experiment files: one table (name, Disturbance::Kind, keys
/// with their members, defaults and units) used by the reader, the experiment.json writer,
/// sweep parameters (scenario.disturbances[i].<key>) and docs/experiment_files.md.
#include <string>
#include <vector>

#include "twip/sim/simulate.hpp"

namespace twip {

/// One key of a disturbance entry and the member it sets.
struct DisturbanceKey {
  std::string name;
  double Disturbance::*member;
  bool required;
  std::string unit;
  std::string doc;
};

struct DisturbanceKind {
  std::string name;  ///< equals to_string(kind)
  Disturbance::Kind kind;
  std::string doc;
  std::vector<DisturbanceKey> keys;  ///< besides `type` and `t`, in reading order
};

/// Every kind, in the order messages list them.
const std::vector<DisturbanceKind>& disturbance_kinds();

/// `t`, the start every kind has (required).
const DisturbanceKey& disturbance_start_key();

/// The members experiment.json writes for every disturbance, named by key (an impulse's
/// width is its duration).
const std::vector<DisturbanceKey>& disturbance_members();

/// The row of `kind`.
const DisturbanceKind& disturbance_kind(Disturbance::Kind kind);

}  // namespace twip
