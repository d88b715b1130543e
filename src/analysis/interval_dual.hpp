#pragma once
// A value and its partial derivatives by up to 12 parameters, each an interval: forward-mode
// differentiation in outward-rounded interval arithmetic. Evaluated over a box of parameters it
// encloses the derivatives' ranges there, for the mean-value form f(p) in f(c) + sum_i
// (p_i - c_i) [df/dp_i] of the sampled loop's enclosure (robust_sampled.cpp).
#include <array>
#include <vector>

#include <Eigen/Core>

#include "interval.hpp"
#include "interval_matrix.hpp"

namespace twip::interval {

struct Dual {
  static constexpr int kMaxParameters = 12;
  Interval v;
  std::array<Interval, kMaxParameters> d{};
  int n = 0;  ///< derivatives in use (the rest are 0)
  Dual() = default;
  Dual(double x) : v(x) {}    // NOLINT: a constant
  Dual(Interval x) : v(x) {}  // NOLINT: a constant
  /// Parameter i of `count` over the enclosure x.
  static Dual parameter(Interval x, int i, int count) {
    Dual p(x);
    p.n = count;
    p.d[i] = Interval(1.0);
    return p;
  }
};

inline Dual operator+(const Dual& a, const Dual& b) {
  Dual r(a.v + b.v);
  r.n = std::max(a.n, b.n);
  for (int i = 0; i < r.n; ++i) r.d[i] = a.d[i] + b.d[i];
  return r;
}
inline Dual operator-(const Dual& a, const Dual& b) {
  Dual r(a.v - b.v);
  r.n = std::max(a.n, b.n);
  for (int i = 0; i < r.n; ++i) r.d[i] = a.d[i] - b.d[i];
  return r;
}
inline Dual operator-(const Dual& a) {
  Dual r(-a.v);
  r.n = a.n;
  for (int i = 0; i < r.n; ++i) r.d[i] = -a.d[i];
  return r;
}
inline Dual operator*(const Dual& a, const Dual& b) {
  Dual r(a.v * b.v);
  r.n = std::max(a.n, b.n);
  for (int i = 0; i < r.n; ++i) r.d[i] = a.d[i] * b.v + a.v * b.d[i];
  return r;
}
/// (a / b)' = (a' - (a / b) b') / b; throws std::domain_error where b's interval holds 0.
inline Dual operator/(const Dual& a, const Dual& b) {
  Dual r(a.v / b.v);
  r.n = std::max(a.n, b.n);
  for (int i = 0; i < r.n; ++i) r.d[i] = (a.d[i] - r.v * b.d[i]) / b.v;
  return r;
}
inline Dual sqr(const Dual& a) { return a * a; }
inline Dual& operator+=(Dual& a, const Dual& b) { return a = a + b; }
inline Dual& operator-=(Dual& a, const Dual& b) { return a = a - b; }
/// Identical components: only for Eigen's kernels (alpha == 0), as Interval's.
inline bool operator==(const Dual& a, const Dual& b) {
  if (!(a.v.lo == b.v.lo && a.v.hi == b.v.hi) || a.n != b.n) return false;
  for (int i = 0; i < a.n; ++i)
    if (!(a.d[i].lo == b.d[i].lo && a.d[i].hi == b.d[i].hi)) return false;
  return true;
}
inline bool operator!=(const Dual& a, const Dual& b) { return !(a == b); }

}  // namespace twip::interval

template <>
struct Eigen::NumTraits<twip::interval::Dual>
    : twip::interval::ScalarTraits<twip::interval::Dual, 16, 32> {};

namespace twip::interval {

/// The two evaluations of a mean-value form over a box of parameters (robust_search.cpp,
/// robust_sampled.cpp): at its midpoint (points) and over the box with the derivatives seeded.
struct MeanValuePoints {
  std::vector<Interval> centre;
  std::vector<Dual> over_box;
};
inline MeanValuePoints mean_value_points(const std::vector<Interval>& box) {
  const auto count = static_cast<int>(box.size());
  MeanValuePoints m;
  for (int i = 0; i < count; ++i) {
    m.centre.emplace_back(box[i].mid());
    m.over_box.push_back(Dual::parameter(box[i], i, count));
  }
  return m;
}

inline double value_norm_upper(const Mat<Dual>& m) {
  return inf_norm_upper(m.unaryExpr([](const Dual& a) { return a.v; }));
}

/// The remainder R = sum_{k > N} Y^k / k! and its derivatives: d(Y^k) = sum_j Y^j Y' Y^(k-1-j)
/// has norm <= k y^(k-1) y', so ||R'|| <= y' sum_{k >= N} y^k / k! (taylor_tail of degree
/// N - 1), y' the bound of ||dY/dp_i||_inf over the box.
inline void add_taylor_remainder(Mat<Dual>& E, const Mat<Dual>& Y, int degree) {
  const Interval tail = taylor_tail(value_norm_upper(Y), degree);
  const Interval tail_below = taylor_tail(value_norm_upper(Y), degree - 1);
  int n = 0;
  for (Eigen::Index i = 0; i < Y.size(); ++i) n = std::max(n, Y(i).n);
  std::array<Interval, Dual::kMaxParameters> derivative_tail{};
  for (int p = 0; p < n; ++p) {
    const double slope = inf_norm_upper(Y.unaryExpr([p](const Dual& a) { return a.d[p]; }));
    derivative_tail[p] = Interval(slope) * tail_below;
  }
  for (Eigen::Index i = 0; i < E.size(); ++i) {
    E(i).v += tail;
    E(i).n = std::max(E(i).n, n);
    for (int p = 0; p < n; ++p) E(i).d[p] += derivative_tail[p];
  }
}

}  // namespace twip::interval
