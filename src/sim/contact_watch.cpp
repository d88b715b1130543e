// The contact stage of the simulation loop: lift-off and friction demand at every event.
#include <algorithm>

#include "twip/format.hpp"
#include "twip/sim/simulate_stages.hpp"

namespace twip {

void ContactWatch::check(const Observation& o) {
  if (!o.contact) return;
  const ContactForces& f = *o.contact;
  const double lowest = std::min(f.normal_R_N, f.normal_L_N);
  summary_.min_normal_force_N = std::min(summary_.min_normal_force_N.value_or(lowest), lowest);
  if (lowest <= 0.0 && summary_.lift_off.empty()) {
    const bool right = f.normal_R_N <= f.normal_L_N;
    summary_.lift_off = std::string(right ? "right" : "left") + " wheel lifted at t = " +
                        format_number(o.t_s) + " s (normal force " + format_number(lowest) +
                        " N); the rolling model is not valid from then on";
  }
  const std::optional<double> mu = friction_required(f);
  if (!mu) return;
  summary_.max_friction_required = std::max(summary_.max_friction_required.value_or(*mu), *mu);
  if (wheel_friction_ > 0.0 && *mu > wheel_friction_ && summary_.slip.empty())
    summary_.slip = "friction demand " + format_number(*mu) + " exceeded wheel_friction " +
                    format_number(wheel_friction_) + " at t = " + format_number(o.t_s) +
                    " s: the wheels slide from then on";
}

void judge_contact(const ContactSummary& contact, RunStatus& status, std::string& reason) {
  if (status != RunStatus::ok) return;
  if (!contact.lift_off.empty()) {
    status = RunStatus::lifted;
    reason = contact.lift_off;
  } else if (!contact.slip.empty()) {
    status = RunStatus::slipped;
    reason = contact.slip;
  }
}

}  // namespace twip
