#pragma once
// SimTK side only. The ground's forces on the wheels of the full model (issue 15).
#include <Simbody.h>

#include <array>

#include "robot_bodies.hpp"

namespace twip::full {

/// [N_R, N_L, F_long,R, F_long,L, F_lat] in N (twip::ContactForces' meaning) at a state
/// realized to Stage::Acceleration:
///  - the longitudinal forces are the rolling constraint's multipliers: its rows are the
///    contact points' slip velocities along a1, so each multiplier is the force along a1 at
///    its contact (Simbody applies -G^T lambda, hence the sign);
///  - the lateral and normal forces come from the axle mobilizer's reaction on the axle frame
///    at O (calcMobilizerReactionForces): the mobilizer cannot move along a2, so its force
///    along a2 is F_lat; its vertical force is N_R + N_L, and its moment along a1
///    is (D/2)(N_L - N_R) + r F_lat, the moment of the real contact forces about O (the
///    model applies the lateral force at O, the ground at r below it; the longitudinal forces'
///    pitch moment goes to the other reaction component along a2).
/// Equal total wrenches suffice: the massless axle frame passes everything on, and the same
/// motion has the same momentum rate under either set of forces.
std::array<double, 5> ground_forces(const SimTK::SimbodyMatterSubsystem& matter,
                                    const RobotBodies& bodies, const SimTK::State& state);

}  // namespace twip::full
