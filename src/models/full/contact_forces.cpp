// SimTK side: contact forces of the full model (see contact_forces.hpp).
#include "contact_forces.hpp"

namespace twip::full {

std::array<double, 5> ground_forces(const SimTK::SimbodyMatterSubsystem& matter,
                                    const RobotBodies& bodies, const SimTK::State& state) {
  const SimTK::Vector multipliers = bodies.rolling.getMultipliersAsVector(state);
  const double right = -multipliers[0], left = -multipliers[1];
  SimTK::Vector_<SimTK::SpatialVec> reactions;
  matter.calcMobilizerReactionForces(state, reactions);
  const SimTK::SpatialVec& on_axle = reactions[bodies.axle.getMobilizedBodyIndex()];
  const double vertical = on_axle[1][2];
  const double lateral = SimTK::dot(on_axle[1], bodies.axle_direction(state));
  const double roll_moment = SimTK::dot(on_axle[0], bodies.forward_direction(state));
  const double left_minus_right =
      (roll_moment - bodies.wheel_radius * lateral) / (0.5 * bodies.wheel_track);
  return {0.5 * (vertical - left_minus_right), 0.5 * (vertical + left_minus_right), right, left,
          lateral};
}

}  // namespace twip::full
