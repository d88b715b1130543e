#pragma once
// The study report's loop analysis: margins of every (controller, model) pairing of
// linearizations.json (the nominal run model's A, B and the designed K; PISMC's linear part
// from experiment.json), continuous and, for a sampled controller, the sampled loop without
// measurement delay; frequency responses for plot_margins.py.
#include <string>

#include "report.hpp"

namespace twip::report {

/// Writes OUT/margins/index.json ([{file, figure, controller, model}]) and one frequency-response
/// CSV per pairing (frequency_response_csv) for src/io/plot_margins.py, which draws
/// OUT/figures/margins_<i>.png (Bode and Nyquist). Nothing for a paper report. Like the
/// figures, optional output: a file that cannot be written (full disk) is a warning on `log`.
void write_margin_data(const Inputs& inputs, const std::string& out_dir, std::ostream& log);

/// "## Loop analysis (margins)": one table row per pairing and loop, links to its figures.
std::string margins_section(const Inputs& inputs);

}  // namespace twip::report
