// SimTK side: the rolling constraint in mobility space (see rolling_constraint.hpp).
#include "rolling_constraint.hpp"

#include <cmath>

namespace twip::full {

using SimTK::Array_;
using SimTK::ConstrainedUIndex;
using SimTK::Real;

RollingConstraint::RollingConstraint(SimTK::SimbodyMatterSubsystem& matter,
                                     const SimTK::MobilizedBody& axle,
                                     const SimTK::MobilizedBody& chassis,
                                     const SimTK::MobilizedBody& wheel_right,
                                     const SimTK::MobilizedBody& wheel_left, double wheel_radius,
                                     double wheel_track)
    : Implementation(matter, 0, 3, 0), radius_(wheel_radius), half_track_(0.5 * wheel_track) {
  axle_ = addConstrainedMobilizer(axle);
  chassis_ = addConstrainedMobilizer(chassis);
  wheel_right_ = addConstrainedMobilizer(wheel_right);
  wheel_left_ = addConstrainedMobilizer(wheel_left);
}

void RollingConstraint::rows(double heading, const Array_<Real, ConstrainedUIndex>& w,
                             Array_<Real>& out) const {
  const auto& i = layout_.constrained_u;  // heading', x', y', pitch', w_R, w_L
  const double c = std::cos(heading), s = std::sin(heading);
  const double forward = c * w[i[1]] + s * w[i[2]];
  out[0] = -s * w[i[1]] + c * w[i[2]];
  out[1] = forward + half_track_ * w[i[0]] - radius_ * (w[i[3]] + w[i[4]]);
  out[2] = forward - half_track_ * w[i[0]] - radius_ * (w[i[3]] + w[i[5]]);
}

void RollingConstraint::calcVelocityErrors(
    const SimTK::State& state, const Array_<SimTK::SpatialVec, SimTK::ConstrainedBodyIndex>&,
    const Array_<Real, ConstrainedUIndex>& u, Array_<Real>& verr) const {
  rows(state.getQ()[layout_.heading_q], u, verr);
}

void RollingConstraint::calcVelocityDotErrors(
    const SimTK::State& state, const Array_<SimTK::SpatialVec, SimTK::ConstrainedBodyIndex>&,
    const Array_<Real, ConstrainedUIndex>& udot, Array_<Real>& vaerr) const {
  // d/dt of the errors: the same rows applied to the accelerations, plus the rows' own rate
  // of change (heading' times the derivative of the rotation) applied to the speeds.
  const double heading = state.getQ()[layout_.heading_q];
  rows(heading, udot, vaerr);
  const SimTK::Vector& u = state.getU();
  const double heading_rate = u[layout_.heading_u];
  const double xdot = u[layout_.heading_u + 1], ydot = u[layout_.heading_u + 2];
  const double c = std::cos(heading), s = std::sin(heading);
  const double forward = c * xdot + s * ydot, lateral = -s * xdot + c * ydot;
  vaerr[0] -= heading_rate * forward;
  vaerr[1] += heading_rate * lateral;
  vaerr[2] += heading_rate * lateral;
}

void RollingConstraint::addInVelocityConstraintForces(
    const SimTK::State& state, const Array_<Real>& multipliers,
    Array_<SimTK::SpatialVec, SimTK::ConstrainedBodyIndex>&,
    Array_<Real, ConstrainedUIndex>& mobility_forces) const {
  // Generalized forces: the transposed rows times the multipliers.
  const auto& i = layout_.constrained_u;
  const double heading = state.getQ()[layout_.heading_q];
  const double c = std::cos(heading), s = std::sin(heading);
  const double lateral = multipliers[0], right = multipliers[1], left = multipliers[2];
  mobility_forces[i[0]] += half_track_ * (right - left);
  mobility_forces[i[1]] += -s * lateral + c * (right + left);
  mobility_forces[i[2]] += c * lateral + s * (right + left);
  mobility_forces[i[3]] += -radius_ * (right + left);
  mobility_forces[i[4]] += -radius_ * right;
  mobility_forces[i[5]] += -radius_ * left;
}

}  // namespace twip::full
