#pragma once
// SimTK side only. Rolling without slip of both wheels as one Constraint::Custom in mobility
// space: two nonholonomic equations, linear in the generalized speeds with constant
// coefficients (the lateral condition is embedded in the axle mobilizer, axle_mobilizer.hpp).
#include <Simbody.h>

#include <array>

namespace twip::full {

/// With the tree of RobotBodies (axle frame u = [heading', v], chassis pitch pin, wheel pins
/// with rates w_i = phi_i' - pitch'), the velocity errors are the slip velocities along a1 of
/// the wheels' material contact points (m/s):
///   right wheel:   v + (D/2) heading' - r (pitch' + w_R)
///   left wheel:    v - (D/2) heading' - r (pitch' + w_L)
/// Their coefficients are constant, so their time derivatives are the same rows applied to
/// the accelerations, and the constraint forces are the transposed rows applied as mobility
/// forces. Each multiplier is (minus) the longitudinal ground force at its wheel.
///
/// History: the axle frame was a Planar mobilizer (u = heading', x', y') with a third,
/// lateral row -sin(heading) x' + cos(heading) y'; embedding that row in the mobilizer
/// removes one speed and one multiplier (docs/performance.md, "Constraint formulation").
/// NoSlip1D constraints with contact points fixed in the axle frame give the same equations;
/// this form needs no body kinematics and reads its speeds through indices cached once.
class RollingConstraint : public SimTK::Constraint::Custom::Implementation {
 public:
  RollingConstraint(SimTK::SimbodyMatterSubsystem& matter, const SimTK::MobilizedBody& axle,
                    const SimTK::MobilizedBody& chassis, const SimTK::MobilizedBody& wheel_right,
                    const SimTK::MobilizedBody& wheel_left, double wheel_radius,
                    double wheel_track);

  Implementation* clone() const override { return new RollingConstraint(*this); }

  /// Where the five constrained speeds (heading', v, pitch', w_R, w_L) sit in Simbody's
  /// constrained-u arrays. Fixed by the topology; RobotSystem sets them once from the
  /// Constraint handle after realizeInstance.
  struct Layout {
    std::array<SimTK::ConstrainedUIndex, 5> constrained_u;
  };
  void set_layout(const Layout& layout) { layout_ = layout; }
  /// Constrained mobilizers in the order the five speeds come (axle x2, chassis, wheels).
  std::array<SimTK::ConstrainedMobilizerIndex, 4> mobilizers() const {
    return {axle_, chassis_, wheel_right_, wheel_left_};
  }

  void calcVelocityErrors(const SimTK::State& state,
                          const SimTK::Array_<SimTK::SpatialVec, SimTK::ConstrainedBodyIndex>& V_AB,
                          const SimTK::Array_<SimTK::Real, SimTK::ConstrainedUIndex>& u,
                          SimTK::Array_<SimTK::Real>& verr) const override;
  void calcVelocityDotErrors(
      const SimTK::State& state,
      const SimTK::Array_<SimTK::SpatialVec, SimTK::ConstrainedBodyIndex>& A_AB,
      const SimTK::Array_<SimTK::Real, SimTK::ConstrainedUIndex>& udot,
      SimTK::Array_<SimTK::Real>& vaerr) const override;
  void addInVelocityConstraintForces(
      const SimTK::State& state, const SimTK::Array_<SimTK::Real>& multipliers,
      SimTK::Array_<SimTK::SpatialVec, SimTK::ConstrainedBodyIndex>& body_forces,
      SimTK::Array_<SimTK::Real, SimTK::ConstrainedUIndex>& mobility_forces) const override;

 private:
  /// The two rows applied to speeds or accelerations `w` (constrained-u order).
  void rows(const SimTK::Array_<SimTK::Real, SimTK::ConstrainedUIndex>& w,
            SimTK::Array_<SimTK::Real>& out) const;

  SimTK::ConstrainedMobilizerIndex axle_, chassis_, wheel_right_, wheel_left_;
  double radius_, half_track_;
  Layout layout_;
};

}  // namespace twip::full
