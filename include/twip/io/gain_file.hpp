#pragma once
/// @file Gain files: a state-feedback gain K (2 x 6, volts per state unit) as one JSON object.
#include <string>

#include "twip/types.hpp"

namespace twip {

/// Reads {"K": [[6 numbers], [6 numbers]]} (rows: inputs [V_R, V_L]; columns: the state
/// order of docs/conventions.md). Throws InputError naming file, key and value for a key
/// given twice, an unknown key, a wrong shape or a non-finite entry.
GainMatrix read_gain_file(const std::string& path);

}  // namespace twip
