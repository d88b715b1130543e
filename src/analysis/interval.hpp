#pragma once
// Interval arithmetic with outward rounding, for the certified bounds (robust_stability.cpp,
// roa_certificate.cpp). Each result is computed in round-to-nearest, then widened by one ulp
// each way (std::nextafter): the rounding error of one IEEE-754 operation is at most half an
// ulp, so the exact result of the operation on the exact end points lies inside.
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace twip::interval {

struct Interval {
  double lo = 0.0, hi = 0.0;
  Interval() = default;
  Interval(double v) : lo(v), hi(v) {}  // NOLINT: a point is an interval (exact constants only)
  Interval(double l, double h) : lo(l), hi(h) {}
  double mid() const { return 0.5 * (lo + hi); }
  double width() const { return hi - lo; }
  bool positive() const { return lo > 0.0; }
  bool negative() const { return hi < 0.0; }
  bool contains_zero() const { return lo <= 0.0 && hi >= 0.0; }
};

/// std::nextafter(v, +inf) and (v, -inf), bit for bit, inline: the IEEE-754 ordering of
/// finite doubles is their sign-magnitude bit pattern's, so the neighbour is one unit in the
/// magnitude's last place (0 steps to the smallest subnormal; +inf, -inf and NaN stay where
/// nextafter leaves them). The library call was half of a sampled robust proof's time.
inline double up(double v) {
  if (v != v || v == std::numeric_limits<double>::infinity()) return v;
  if (v == 0.0) return std::numeric_limits<double>::denorm_min();
  std::uint64_t bits = 0;
  std::memcpy(&bits, &v, sizeof bits);
  bits = v > 0.0 ? bits + 1 : bits - 1;
  std::memcpy(&v, &bits, sizeof bits);
  return v;
}
inline double down(double v) { return -up(-v); }
inline Interval widened(double lo, double hi) { return {down(lo), up(hi)}; }

/// A decimal constant (g, a parameter read from a file) is already the double it is; its
/// interval is the point itself.
inline Interval operator+(Interval a, Interval b) { return widened(a.lo + b.lo, a.hi + b.hi); }
inline Interval operator-(Interval a, Interval b) { return widened(a.lo - b.hi, a.hi - b.lo); }
inline Interval operator-(Interval a) { return {-a.hi, -a.lo}; }
inline Interval operator*(Interval a, Interval b) {
  const double p[4] = {a.lo * b.lo, a.lo * b.hi, a.hi * b.lo, a.hi * b.hi};
  return widened(*std::min_element(p, p + 4), *std::max_element(p, p + 4));
}
/// Division by an interval holding 0 is unbounded: the caller must exclude it (throws).
inline Interval operator/(Interval a, Interval b) {
  if (b.contains_zero()) throw std::domain_error("interval division by an interval holding 0");
  const double q[4] = {a.lo / b.lo, a.lo / b.hi, a.hi / b.lo, a.hi / b.hi};
  return widened(*std::min_element(q, q + 4), *std::max_element(q, q + 4));
}
inline Interval sqr(Interval a) {
  const double l = a.lo * a.lo, h = a.hi * a.hi;
  if (a.contains_zero()) return {0.0, up(std::max(l, h))};
  return widened(std::min(l, h), std::max(l, h));
}
inline Interval hull(Interval a, Interval b) {
  return {std::min(a.lo, b.lo), std::max(a.hi, b.hi)};
}
inline Interval& operator+=(Interval& a, Interval b) { return a = a + b; }
inline Interval& operator-=(Interval& a, Interval b) { return a = a - b; }

}  // namespace twip::interval

namespace twip::interval {

/// Widened by n ulps each way: for library functions (sin, cos) whose result is within 1 ulp
/// of the exact value (glibc documents <= 1 ulp for double sin and cos); 2 ulps leave margin.
inline Interval widened_by(double lo, double hi, int n) {
  for (int i = 0; i < n; ++i) lo = down(lo), hi = up(hi);
  return {lo, hi};
}
inline Interval clamp_unit(Interval a) { return {std::max(a.lo, -1.0), std::min(a.hi, 1.0)}; }
/// sin over [lo, hi]: monotone increasing on [-pi/2, pi/2] (the bound below is a double just
/// inside pi/2, so the end points are in that range); elsewhere the trivial [-1, 1].
inline Interval sin(Interval a) {
  constexpr double kInsideHalfPi = 1.5707963267948;
  if (a.lo < -kInsideHalfPi || a.hi > kInsideHalfPi) return {-1.0, 1.0};
  return clamp_unit(widened_by(std::sin(a.lo), std::sin(a.hi), 2));
}
/// cos over [lo, hi] within [-pi/2, pi/2]: increasing below 0, decreasing above, maximum 1
/// at 0; elsewhere [-1, 1].
inline Interval cos(Interval a) {
  constexpr double kInsideHalfPi = 1.5707963267948;
  if (a.lo < -kInsideHalfPi || a.hi > kInsideHalfPi) return {-1.0, 1.0};
  const double cl = std::cos(a.lo), ch = std::cos(a.hi);
  if (a.contains_zero()) return clamp_unit(widened_by(std::min(cl, ch), 1.0, 2));
  return clamp_unit(widened_by(std::min(cl, ch), std::max(cl, ch), 2));
}

}  // namespace twip::interval
