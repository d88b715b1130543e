// SimTK side: the nonholonomic axle mobilizer (see axle_mobilizer.hpp).
#include "axle_mobilizer.hpp"

#include <cmath>

namespace twip::full {

using SimTK::Real;
using SimTK::SpatialVec;
using SimTK::State;
using SimTK::Vec3;

SimTK::Vec2 AxleMobilizer::heading_direction(const State& s) const {
  const double heading = s.getQ()[heading_q_];
  return {std::cos(heading), std::sin(heading)};
}

SimTK::Transform AxleMobilizer::calcMobilizerTransformFromQ(const State&, int,
                                                            const Real* q) const {
  return SimTK::Transform(SimTK::Rotation(q[0], SimTK::ZAxis), Vec3(q[1], q[2], 0));
}

SpatialVec AxleMobilizer::multiplyByHMatrix(const State& s, int, const Real* u) const {
  const SimTK::Vec2 a1 = heading_direction(s);
  return {Vec3(0, 0, u[0]), Vec3(u[1] * a1[0], u[1] * a1[1], 0)};
}

void AxleMobilizer::multiplyByHTranspose(const State& s, const SpatialVec& F, int,
                                         Real* f) const {
  const SimTK::Vec2 a1 = heading_direction(s);
  f[0] = F[0][2];
  f[1] = a1[0] * F[1][0] + a1[1] * F[1][1];
}

// HDot u: only the v column turns, at omega: d(a1)/dt = omega a2 = omega (-sin, cos, 0).
SpatialVec AxleMobilizer::multiplyByHDotMatrix(const State& s, int, const Real* u) const {
  const SimTK::Vec2 a1 = heading_direction(s);
  const double omega = s.getU()[omega_u_];
  return {Vec3(0), Vec3(-omega * u[1] * a1[1], omega * u[1] * a1[0], 0)};
}

void AxleMobilizer::multiplyByHDotTranspose(const State& s, const SpatialVec& F, int,
                                            Real* f) const {
  const SimTK::Vec2 a1 = heading_direction(s);
  const double omega = s.getU()[omega_u_];
  f[0] = 0;
  f[1] = omega * (-a1[1] * F[1][0] + a1[0] * F[1][1]);
}

// N = [1 0; 0 c; 0 s]; transposed: u-like out = ~N q-like in.
void AxleMobilizer::multiplyByN(const State& s, bool transposed, int, const Real* in, int,
                                Real* out) const {
  const SimTK::Vec2 a1 = heading_direction(s);
  if (transposed) {
    out[0] = in[0];
    out[1] = a1[0] * in[1] + a1[1] * in[2];
  } else {
    out[0] = in[0];
    out[1] = a1[0] * in[1];
    out[2] = a1[1] * in[1];
  }
}

// NInv = [1 0 0; 0 c s], the left inverse of N (NInv N = I; exact on q' = N u).
void AxleMobilizer::multiplyByNInv(const State& s, bool transposed, int, const Real* in, int,
                                   Real* out) const {
  const SimTK::Vec2 a1 = heading_direction(s);
  if (transposed) {
    out[0] = in[0];
    out[1] = a1[0] * in[1];
    out[2] = a1[1] * in[1];
  } else {
    out[0] = in[0];
    out[1] = a1[0] * in[1] + a1[1] * in[2];
  }
}

// NDot = omega [0 0; 0 -s; 0 c].
void AxleMobilizer::multiplyByNDot(const State& s, bool transposed, int, const Real* in, int,
                                   Real* out) const {
  const SimTK::Vec2 a1 = heading_direction(s);
  const double omega = s.getU()[omega_u_];
  if (transposed) {
    out[0] = 0;
    out[1] = omega * (-a1[1] * in[1] + a1[0] * in[2]);
  } else {
    out[0] = 0;
    out[1] = -omega * a1[1] * in[1];
    out[2] = omega * a1[0] * in[1];
  }
}

void AxleMobilizer::setQToFitTransform(const State&, const SimTK::Transform& X_FM, int,
                                       Real* q) const {
  const SimTK::Rotation& R = X_FM.R();
  q[0] = std::atan2(R.x()[1], R.x()[0]);
  q[1] = X_FM.p()[0];
  q[2] = X_FM.p()[1];
}

void AxleMobilizer::setUToFitVelocity(const State& s, const SpatialVec& V_FM, int,
                                      Real* u) const {
  const SimTK::Vec2 a1 = heading_direction(s);
  u[0] = V_FM[0][2];
  u[1] = a1[0] * V_FM[1][0] + a1[1] * V_FM[1][1];
}

}  // namespace twip::full
