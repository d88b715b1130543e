#pragma once
// The study report's "Designing at the operating point" section: every controller with and
// without a design_point side by side, per scenario and model (experiments/operating_points.yaml).
#include <string>

#include "report.hpp"

namespace twip::report {

/// One table: per (scenario, model, controller) the design point, the linear loop's slowest
/// pole there, the steady tracking errors and peak voltage at the first sweep point, and the
/// largest value of the first sweep axis the robot stays up at. "" when no controller has a
/// design point.
std::string design_point_section(const Inputs& inputs);

}  // namespace twip::report
