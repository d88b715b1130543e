#include "generalized_loads.hpp"

#include <cmath>

namespace twip::ode {

GeneralizedLoad generalized_load(const RobotParams& p, const State& y, const ExternalLoad& load) {
  const double pitch = y[kPitch];
  const double heading = y[kHeading];
  GeneralizedLoad q;
  // Horizontal force F a1 at the chassis point O + h b3 (b3 = sin(pitch) a1 + cos(pitch) a3):
  // its point moves by ds a1 + h cos(pitch) dpitch a1 + h sin(pitch) dheading a2.
  q.forward_N += load.force_N;
  q.pitch_Nm += load.force_N * load.force_height_m * std::cos(pitch);
  // A pure torque about a2 on the chassis does virtual work only through dpitch.
  q.pitch_Nm += load.pitch_torque_Nm;
  // Slope: gravity g(-sin(a) X - cos(a) Z) instead of g(-Z); the surplus over nominal gravity,
  // evaluated on the chassis COM O + l b3 and the wheel centres (which move with O).
  if (load.ground_slope_rad != 0.0) {
    const double sa = std::sin(load.ground_slope_rad);
    const double ca = std::cos(load.ground_slope_rad);
    const double total_mass = p.chassis_mass + 2.0 * p.wheel_mass;
    const double along_a1 = -p.gravity * sa * std::cos(heading);  // gravity . a1
    const double along_a2 = p.gravity * sa * std::sin(heading);   // gravity . a2
    q.forward_N += total_mass * along_a1;
    // d(COM)/d(pitch) = l (cos(pitch) a1 - sin(pitch) a3); gravity . a3 = -g cos(a).
    q.pitch_Nm += p.chassis_mass * p.com_height *
                  (along_a1 * std::cos(pitch) + p.gravity * (ca - 1.0) * std::sin(pitch));
    // d(COM)/d(heading) = l sin(pitch) a2.
    q.heading_Nm += p.chassis_mass * p.com_height * std::sin(pitch) * along_a2;
  }
  return q;
}

}  // namespace twip::ode
