#pragma once
// SimTK side only. Rolling without slip of both wheels as one Constraint::Custom in mobility
// space: three nonholonomic equations, linear in the generalized speeds.
#include <Simbody.h>

#include <array>

namespace twip::full {

/// With the tree of RobotBodies (Planar axle frame u = [heading', x', y'], chassis pitch pin,
/// wheel pins with rates w_i = phi_i' - pitch'), c = cos(heading), s = sin(heading) and
/// v = c x' + s y', the velocity errors are the slip velocities of the wheels' material contact
/// points (m/s):
///   lateral (both wheels alike, the wheels only spin about a2):  -s x' + c y'
///   right wheel, along a1:   v + (D/2) heading' - r (pitch' + w_R)
///   left wheel,  along a1:   v - (D/2) heading' - r (pitch' + w_L)
/// Their time derivatives are written out exactly, and the constraint forces are the
/// transposed rows applied as mobility forces.
///
/// These are the equations three Constraint::NoSlip1D give when their contact points and
/// directions are fixed in the axle frame (as case body; a Ground-fixed point would not follow
/// the robot, and a lateral NoSlip1D on a wheel doubles the centripetal term, Simbody issue
/// #135). Both were validated against Kane's equations (NoSlip1D 2e-14, this 2e-13 relative)
/// and energy conservation (5e-13 over 5 s); this one is used because it needs no body
/// kinematics and reads its speeds through indices cached once (set_layout): a 1 kHz
/// closed-loop run takes 1.5x fewer instructions (callgrind).
class RollingConstraint : public SimTK::Constraint::Custom::Implementation {
 public:
  RollingConstraint(SimTK::SimbodyMatterSubsystem& matter, const SimTK::MobilizedBody& axle,
                    const SimTK::MobilizedBody& chassis, const SimTK::MobilizedBody& wheel_right,
                    const SimTK::MobilizedBody& wheel_left, double wheel_radius,
                    double wheel_track);

  Implementation* clone() const override { return new RollingConstraint(*this); }

  /// Where the six constrained speeds (heading', x', y', pitch', w_R, w_L) sit in Simbody's
  /// constrained-u arrays, and the heading's index in the State's q and u. Fixed by the
  /// topology; RobotSystem sets them once from the Constraint handle after realizeInstance.
  struct Layout {
    std::array<SimTK::ConstrainedUIndex, 6> constrained_u;
    SimTK::QIndex heading_q;
    SimTK::UIndex heading_u;  ///< followed by x', y'
  };
  void set_layout(const Layout& layout) { layout_ = layout; }
  /// Constrained mobilizers in the order the six speeds come (axle x3, chassis, wheels).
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
  /// The three rows applied to speeds or accelerations `w` (constrained-u order) at heading.
  void rows(double heading, const SimTK::Array_<SimTK::Real, SimTK::ConstrainedUIndex>& w,
            SimTK::Array_<SimTK::Real>& out) const;

  SimTK::ConstrainedMobilizerIndex axle_, chassis_, wheel_right_, wheel_left_;
  double radius_, half_track_;
  Layout layout_;
};

}  // namespace twip::full
