// The study report's contact section (issue 15): which runs the rolling contact can carry.
#include <algorithm>
#include <sstream>

#include "report.hpp"

namespace twip::report {
namespace {

/// The friction coefficient the section counts demands against: a conservative value for
/// rubber on a dry floor (mu ~ 0.6 .. 1); a robot file's wheel_friction judges runs itself.
constexpr double kCountedFriction = 0.5;

/// Per (controller, model): runs with contact forces, recoveries (settled within 0.01 rad,
/// whatever the contact status), of them lifting a wheel or needing mu > 0.5, extremes.
struct ContactTally {
  long judged = 0, recoveries = 0, recoveries_lifting = 0, recoveries_over_mu = 0;
  std::optional<double> lowest_normal_N, highest_mu;
  void add(const RunRecord& r) {
    if (!r.metrics || !r.metrics->min_normal_force_N) return;
    const RunMetrics& m = *r.metrics;
    ++judged;
    lowest_normal_N = std::min(lowest_normal_N.value_or(*m.min_normal_force_N), *m.min_normal_force_N);
    if (m.max_friction_required)
      highest_mu = std::max(highest_mu.value_or(*m.max_friction_required), *m.max_friction_required);
    const bool finished = r.status == RecordStatus::ok || r.status == RecordStatus::lifted ||
                          r.status == RecordStatus::slipped;
    if (!finished || !m.pitch_settling_001rad_s) return;
    ++recoveries;
    recoveries_lifting += *m.min_normal_force_N <= 0.0;
    recoveries_over_mu += m.max_friction_required.value_or(0.0) > kCountedFriction;
  }
};

}  // namespace

std::string contact_section(const Inputs& in, const std::vector<std::string>& controllers,
                            const std::vector<std::string>& models) {
  std::ostringstream rows;
  long judged = 0;
  for (const auto& c : controllers)
    for (const auto& m : models) {
      ContactTally t;
      for (const RunRecord& r : in.runs)
        if (r.controller == c && r.model == m) t.add(r);
      if (t.judged == 0) continue;
      judged += t.judged;
      rows << "| " << c << " | " << m << " | " << t.judged << " | " << t.recoveries << " | "
           << t.recoveries_lifting << " | " << t.recoveries_over_mu << " | "
           << opt(t.lowest_normal_N) << " | " << opt(t.highest_mu) << " |\n";
    }
  if (judged == 0) return "";
  return "## Contact validity\n\nThe rolling models enforce contact bilaterally; these runs "
         "report the ground forces that took (models full and exact; docs/models.md, \"Contact "
         "forces\"). *Recoveries* settled within 0.01 rad (status ok, lifted or slipped); of "
         "them, how many lifted a wheel (normal force <= 0 at some output or control instant) "
         "and how many needed a friction coefficient mu_req above " +
         num(kCountedFriction) +
         " (a robot file's `wheel_friction` marks such runs `slipped`). Runs that stay valid "
         "are the others.\n\n| controller | model | runs | recoveries | of them lifting a wheel "
         "| of them needing mu > 0.5 | lowest normal force (N) | highest mu_req |\n"
         "|---|---|---|---|---|---|---|---|\n" +
         rows.str() + "\n";
}

}  // namespace twip::report
