#pragma once
// SimTK side only. The axle frame's mobilizer with the lateral no-slip condition embedded:
// a nonholonomic MobilizedBody::Custom with nq = 3 coordinates and nu = 2 speeds.
#include <Simbody.h>

namespace twip::full {

/// Ground -> axle frame: q = [heading, x, y] (rad, m; the frame's origin O in the ground's xy
/// plane, its x axis a1 at angle heading), u = [heading rate omega (rad/s), forward speed v
/// (m/s)]. The frame can only move along a1 and turn about the vertical:
///   V_FM = H u = [omega z ; v a1],   q' = N u = [omega, v cos(heading), v sin(heading)],
/// so the wheels' common lateral slip -sin(heading) x' + cos(heading) y' is zero by
/// construction and needs no constraint row. Simbody allows nu < nq for a Custom mobilizer
/// (MobilizedBody.cpp, Custom::Implementation constructor: assert(nu <= nq)); N is 3x2, its
/// left inverse NInv = [1 0 0; 0 cos sin] maps q' back to u. The lateral ground force becomes
/// part of this mobilizer's reaction (contact_forces.hpp).
class AxleMobilizer : public SimTK::MobilizedBody::Custom::Implementation {
 public:
  explicit AxleMobilizer(SimTK::SimbodyMatterSubsystem& matter)
      : Implementation(matter, 2, 3, 1) {}
  Implementation* clone() const override { return new AxleMobilizer(*this); }

  /// Where heading sits in the State's q and omega in its u (fixed by the topology; set once
  /// after realizeTopology, as RollingConstraint's layout).
  void set_indices(SimTK::QIndex heading_q, SimTK::UIndex omega_u) {
    heading_q_ = heading_q;
    omega_u_ = omega_u;
  }

  SimTK::Transform calcMobilizerTransformFromQ(const SimTK::State& s, int nq,
                                               const SimTK::Real* q) const override;
  SimTK::SpatialVec multiplyByHMatrix(const SimTK::State& s, int nu,
                                      const SimTK::Real* u) const override;
  void multiplyByHTranspose(const SimTK::State& s, const SimTK::SpatialVec& F, int nu,
                            SimTK::Real* f) const override;
  SimTK::SpatialVec multiplyByHDotMatrix(const SimTK::State& s, int nu,
                                         const SimTK::Real* u) const override;
  void multiplyByHDotTranspose(const SimTK::State& s, const SimTK::SpatialVec& F, int nu,
                               SimTK::Real* f) const override;
  void multiplyByN(const SimTK::State& s, bool transposeMatrix, int nIn, const SimTK::Real* in,
                   int nOut, SimTK::Real* out) const override;
  void multiplyByNInv(const SimTK::State& s, bool transposeMatrix, int nIn,
                      const SimTK::Real* in, int nOut, SimTK::Real* out) const override;
  void multiplyByNDot(const SimTK::State& s, bool transposeMatrix, int nIn,
                      const SimTK::Real* in, int nOut, SimTK::Real* out) const override;
  void setQToFitTransform(const SimTK::State& s, const SimTK::Transform& X_FM, int nq,
                          SimTK::Real* q) const override;
  void setUToFitVelocity(const SimTK::State& s, const SimTK::SpatialVec& V_FM, int nu,
                         SimTK::Real* u) const override;

 private:
  /// (cos, sin) of the heading in `s`.
  SimTK::Vec2 heading_direction(const SimTK::State& s) const;

  SimTK::QIndex heading_q_;
  SimTK::UIndex omega_u_;
};

}  // namespace twip::full
