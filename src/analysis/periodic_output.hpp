#pragma once
// The JSON of a periodic loop's margins (margins_output.cpp's sampled entry for N >= 2).
#include <nlohmann/json.hpp>

#include "twip/analysis/periodic_loop.hpp"

namespace twip::analysis_detail {

/// margins_json's fields (same names, so every front end reads them alike) with what a
/// periodic loop cannot give null and "periodic" saying what is computed and why the nulls.
nlohmann::json periodic_margins_json(const Loop& loop);

}  // namespace twip::analysis_detail
