#pragma once
// The figure of `twip roa --plot FILE`, `twip robustness --plot FILE` (docs/robustness.md,
// "Figures") and `twip compare --plot FILE` (docs/identification.md): src/io/plot_figure.py.
#include <ostream>
#include <string>

#include <nlohmann/json.hpp>

namespace twip::cli {

/// Writes the command's JSON `out` to FILE.json (atomically) and runs plot_figure.py on
/// it, which writes FILE (PNG, atomically). InputError for a bad path; std::runtime_error
/// (exit 1) when the script fails (its output is kept in FILE.log).
void plot_figure(const std::string& file, const nlohmann::json& out, std::ostream& info);

}  // namespace twip::cli
