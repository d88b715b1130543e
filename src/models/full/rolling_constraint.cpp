// SimTK side: the rolling constraint in mobility space (see rolling_constraint.hpp).
#include "rolling_constraint.hpp"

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
    : Implementation(matter, 0, 2, 0), radius_(wheel_radius), half_track_(0.5 * wheel_track) {
  axle_ = addConstrainedMobilizer(axle);
  chassis_ = addConstrainedMobilizer(chassis);
  wheel_right_ = addConstrainedMobilizer(wheel_right);
  wheel_left_ = addConstrainedMobilizer(wheel_left);
}

void RollingConstraint::rows(const Array_<Real, ConstrainedUIndex>& w, Array_<Real>& out) const {
  const auto& i = layout_.constrained_u;  // heading', v, pitch', w_R, w_L
  out[0] = w[i[1]] + half_track_ * w[i[0]] - radius_ * (w[i[2]] + w[i[3]]);
  out[1] = w[i[1]] - half_track_ * w[i[0]] - radius_ * (w[i[2]] + w[i[4]]);
}

void RollingConstraint::calcVelocityErrors(
    const SimTK::State&, const Array_<SimTK::SpatialVec, SimTK::ConstrainedBodyIndex>&,
    const Array_<Real, ConstrainedUIndex>& u, Array_<Real>& verr) const {
  rows(u, verr);
}

void RollingConstraint::calcVelocityDotErrors(
    const SimTK::State&, const Array_<SimTK::SpatialVec, SimTK::ConstrainedBodyIndex>&,
    const Array_<Real, ConstrainedUIndex>& udot, Array_<Real>& vaerr) const {
  rows(udot, vaerr);  // constant coefficients: no rate-of-change term
}

void RollingConstraint::addInVelocityConstraintForces(
    const SimTK::State&, const Array_<Real>& multipliers,
    Array_<SimTK::SpatialVec, SimTK::ConstrainedBodyIndex>&,
    Array_<Real, ConstrainedUIndex>& mobility_forces) const {
  // Generalized forces: the transposed rows times the multipliers.
  const auto& i = layout_.constrained_u;
  const double right = multipliers[0], left = multipliers[1];
  mobility_forces[i[0]] += half_track_ * (right - left);
  mobility_forces[i[1]] += right + left;
  mobility_forces[i[2]] += -radius_ * (right + left);
  mobility_forces[i[3]] += -radius_ * right;
  mobility_forces[i[4]] += -radius_ * left;
}

}  // namespace twip::full
