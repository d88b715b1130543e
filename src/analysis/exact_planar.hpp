#pragma once
// exact's dynamics on the straight-motion subspace (heading = heading_rate = 0, V_R = V_L = u),
// written once over the scalar type, and forward-mode dual numbers over it: double for the
// test against the model, interval::Interval for the enclosures of the certified region of
// attraction (roa_certificate.cpp). With heading_rate = 0 and equal voltages exact's heading
// equation has zero right-hand side (tau_R = tau_L, every other term carries heading_rate), so
// the subspace is invariant; the planar rows are (exact_dynamics.cpp)
//   m v' + M_p l cos(pitch) pitch'' = M_p l sin(pitch) pitch'^2 + (tau_R + tau_L)/r
//   M_p l cos(pitch) v' + A1 pitch'' = M_p g l sin(pitch) - (tau_R + tau_L)
// with tau_R + tau_L = 2 b u - 2 k w - 2 c tanh(w / w_s), w = v/r - pitch' the wheels' rate
// relative to the chassis: the actuator law (wheel_torque, docs/actuator.md) with the gear and
// the friction, b = eta N k_m/R, k = eta N^2 k_m k_e/R + eta N^2 m_v + b_v (back-EMF and
// viscous friction), c = eta N c_m + c_b (smooth Coulomb); the plain motor's b = k_m/R,
// k = k_m k_e/R, c = 0. The driver's limits and the gear's play are not written (the callers
// refuse them). The 2 x 2 mass matrix is inverted by Cramer's rule (det = m A1 - (M_p l cos)^2
// >= m A1 - (M_p l)^2 > 0).
#include <array>
#include <cmath>

#include "interval.hpp"
#include "twip/models/actuator.hpp"
#include "twip/models/robot_params.hpp"

namespace twip::planar {

/// Forward-mode dual number: value and its partial derivatives by N seed variables.
template <class T, int N>
struct Dual {
  T v{};
  std::array<T, N> d{};
  Dual() = default;
  Dual(T value) : v(value) { d.fill(T(0.0)); }  // NOLINT: a constant
};

template <class T, int N>
Dual<T, N> operator+(const Dual<T, N>& a, const Dual<T, N>& b) {
  Dual<T, N> r(a.v + b.v);
  for (int i = 0; i < N; ++i) r.d[i] = a.d[i] + b.d[i];
  return r;
}
template <class T, int N>
Dual<T, N> operator-(const Dual<T, N>& a, const Dual<T, N>& b) {
  Dual<T, N> r(a.v - b.v);
  for (int i = 0; i < N; ++i) r.d[i] = a.d[i] - b.d[i];
  return r;
}
template <class T, int N>
Dual<T, N> operator*(const Dual<T, N>& a, const Dual<T, N>& b) {
  Dual<T, N> r(a.v * b.v);
  for (int i = 0; i < N; ++i) r.d[i] = a.d[i] * b.v + a.v * b.d[i];
  return r;
}
/// A constant factor (a coefficient): no product rule needed.
template <class T, int N>
Dual<T, N> operator*(const T& c, const Dual<T, N>& a) {
  Dual<T, N> r(c * a.v);
  for (int i = 0; i < N; ++i) r.d[i] = c * a.d[i];
  return r;
}
/// (a/b)' = (a' - (a/b) b')/b; the caller's b excludes 0 (interval division throws otherwise).
template <class T, int N>
Dual<T, N> operator/(const Dual<T, N>& a, const Dual<T, N>& b) {
  Dual<T, N> r(a.v / b.v);
  for (int i = 0; i < N; ++i) r.d[i] = (a.d[i] - r.v * b.d[i]) / b.v;
  return r;
}

inline double sin_of(double x) { return std::sin(x); }
inline double cos_of(double x) { return std::cos(x); }
inline double tanh_of(double x) { return std::tanh(x); }
inline interval::Interval sin_of(const interval::Interval& x) { return interval::sin(x); }
inline interval::Interval cos_of(const interval::Interval& x) { return interval::cos(x); }
/// tanh is increasing: its ends, widened by 4 ulps (glibc documents <= 2 ulps for tanh).
inline interval::Interval tanh_of(const interval::Interval& x) {
  const interval::Interval t = interval::widened_by(std::tanh(x.lo), std::tanh(x.hi), 4);
  return {std::max(t.lo, -1.0), std::min(t.hi, 1.0)};
}

/// tanh of a dual: tanh' = 1 - tanh^2.
template <class T, int N>
Dual<T, N> tanh_dual(const Dual<T, N>& a) {
  Dual<T, N> t(tanh_of(a.v));
  const T slope = T(1.0) - t.v * t.v;
  for (int i = 0; i < N; ++i) t.d[i] = slope * a.d[i];
  return t;
}

/// sin and cos of one dual together (each is the other's derivative).
template <class T, int N>
std::array<Dual<T, N>, 2> sin_cos(const Dual<T, N>& a) {
  Dual<T, N> s(sin_of(a.v)), c(cos_of(a.v));
  for (int i = 0; i < N; ++i) s.d[i] = c.v * a.d[i], c.d[i] = T(0.0) - s.v * a.d[i];
  return {s, c};
}

/// The saturation's value and its generalized derivative (Clarke): 1 strictly inside
/// (-U, U), 0 outside, the hull [0, 1] where the interval argument straddles a limit.
inline std::array<double, 2> saturation(double x, double U) {
  if (x > U) return {U, 0.0};
  if (x < -U) return {-U, 0.0};
  return {x, 1.0};
}
inline std::array<interval::Interval, 2> saturation(const interval::Interval& x, double U) {
  using interval::Interval;
  if (x.lo > -U && x.hi < U) return {x, Interval(1.0)};
  if (x.lo > U) return {Interval(U), Interval(0.0)};
  if (x.hi < -U) return {Interval(-U), Interval(0.0)};
  return {Interval(std::max(x.lo, -U), std::min(x.hi, U)), Interval(0.0, 1.0)};
}
template <class T, int N>
Dual<T, N> saturate(const Dual<T, N>& a, double U) {
  if (!(U > 0.0)) return a;  // no saturation
  const auto [value, slope] = saturation(a.v, U);
  Dual<T, N> r(value);
  for (int i = 0; i < N; ++i) r.d[i] = slope * a.d[i];
  return r;
}

/// The constant coefficients, SI units, each computed in T from the parameters (intervals:
/// every rounding enclosed).
template <class T>
struct Coefficients {
  T m, A1, Mpl, r, b, k, g;
  T c{}, ws{1.0};  ///< smooth Coulomb friction (N m) and its speed (rad/s); c = 0: none
  bool coulomb = false;
  explicit Coefficients(const RobotParams& p) {
    const T Mp(p.chassis_mass), l(p.com_height), two(2.0);
    r = T(p.wheel_radius);
    m = Mp + two * T(p.wheel_mass) + two * T(p.wheel_inertia) / (r * r);
    A1 = T(p.chassis_pitch_inertia) + Mp * l * l;
    Mpl = Mp * l;
    b = T(p.motor_torque_constant) / T(p.motor_resistance);
    k = b * T(p.motor_back_emf_constant);
    g = T(p.gravity);
    if (is_plain_motor(p)) return;  // the plain motor's terms exactly, as before the law
    const T gear = T(p.gear_efficiency) * T(p.gear_ratio), N(p.gear_ratio);
    k = gear * k * N + gear * T(p.motor_viscous_friction) * N + T(p.bearing_viscous_friction);
    b = gear * b;
    c = gear * T(p.motor_coulomb_friction) + T(p.bearing_coulomb_friction);
    ws = T(p.friction_smoothing_speed);
    coulomb = p.motor_coulomb_friction != 0.0 || p.bearing_coulomb_friction != 0.0;
  }
};

/// (v', pitch'') at (v, pitch, pitch_rate) with u volts on both motors.
template <class T, int N>
std::array<Dual<T, N>, 2> accelerations(const Coefficients<T>& c, const Dual<T, N>& v,
                                        const Dual<T, N>& pitch, const Dual<T, N>& pitch_rate,
                                        const Dual<T, N>& u) {
  const T two(2.0);
  const auto [sn, cs] = sin_cos(pitch);
  const Dual<T, N> w = v / Dual<T, N>(c.r) - pitch_rate;  // the wheels' rate on the chassis
  Dual<T, N> torque_sum = (two * c.b) * u - (two * c.k) * w;  // tau_R + tau_L
  if (c.coulomb) torque_sum = torque_sum - (two * c.c) * tanh_dual(w / Dual<T, N>(c.ws));
  const Dual<T, N> F0 = c.Mpl * (sn * pitch_rate * pitch_rate) + torque_sum / Dual<T, N>(c.r);
  const Dual<T, N> F1 = (c.Mpl * c.g) * sn - torque_sum;
  const Dual<T, N> coupling = c.Mpl * cs;  // M_p l cos(pitch)
  const Dual<T, N> det = Dual<T, N>(c.m * c.A1) - coupling * coupling;
  return {(c.A1 * F0 - coupling * F1) / det, (c.m * F1 - coupling * F0) / det};
}

/// The accelerations and their Jacobian by (s, v, pitch, pitch_rate, u): the five seeds at
/// the state x (points or a box) with u volts on both motors.
template <class T>
std::array<Dual<T, 5>, 2> jacobian_accelerations(const Coefficients<T>& c,
                                                 const std::array<T, 4>& x, const T& u) {
  Dual<T, 5> z[5];
  for (int i = 0; i < 4; ++i) z[i] = Dual<T, 5>(x[i]);
  z[4] = Dual<T, 5>(u);
  for (int i = 0; i < 5; ++i) z[i].d[i] = T(1.0);
  return accelerations(c, z[1], z[2], z[3], z[4]);
}

}  // namespace twip::planar
