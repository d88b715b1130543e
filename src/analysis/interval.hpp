#pragma once
// Interval arithmetic with outward rounding, for the certified bounds (robust_stability.cpp,
// roa_certificate.cpp). Each result is computed in round-to-nearest, then widened by one ulp
// each way (std::nextafter): the rounding error of one IEEE-754 operation is at most half an
// ulp, so the exact result of the operation on the exact end points lies inside.
#include <algorithm>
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

inline double down(double v) { return std::nextafter(v, -std::numeric_limits<double>::infinity()); }
inline double up(double v) { return std::nextafter(v, std::numeric_limits<double>::infinity()); }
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
