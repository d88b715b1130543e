#pragma once
// Interval matrices (Eigen over interval::Interval) for the sampled loop's certified bound
// (robust_sampled.cpp): the zero-order hold enclosed by a Taylor series with a rigorous
// remainder, and the Stein test proving every matrix of an enclosure Schur stable.
// Eigen's products call Interval's operators, each outward rounded (interval.hpp), so a
// product of enclosures encloses every product of their members.
#include <cmath>

#include <Eigen/Core>

#include "interval.hpp"

namespace twip::interval {
/// Identical end points. Only for Eigen's kernels, which compare a scalar with a constant
/// (alpha == 0) to pick a code path; not a test of the enclosed values.
inline bool operator==(Interval a, Interval b) { return a.lo == b.lo && a.hi == b.hi; }
inline bool operator!=(Interval a, Interval b) { return !(a == b); }
}  // namespace twip::interval

namespace twip::interval {
/// Eigen's traits of an interval-valued scalar S (Interval, interval_dual.hpp's Dual): real,
/// signed, not an integer; the costs steer Eigen's blocking only.
template <class S, int AddCostOf, int MulCostOf>
struct ScalarTraits : Eigen::NumTraits<double> {
  using Real = S;
  using NonInteger = S;
  using Nested = S;
  using Literal = S;
  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 1,
    ReadCost = 2,
    AddCost = AddCostOf,
    MulCost = MulCostOf
  };
};
}  // namespace twip::interval

template <>
struct Eigen::NumTraits<twip::interval::Interval>
    : twip::interval::ScalarTraits<twip::interval::Interval, 4, 8> {};

namespace twip::interval {

using IMatrix = Eigen::Matrix<Interval, Eigen::Dynamic, Eigen::Dynamic>;

inline double magnitude(Interval a) { return std::max(std::abs(a.lo), std::abs(a.hi)); }

/// An upper bound of ||M||_inf over the enclosure (row sums of magnitudes, rounded up).
inline double inf_norm_upper(const IMatrix& m) {
  double norm = 0.0;
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    double row = 0.0;
    for (Eigen::Index j = 0; j < m.cols(); ++j) row = up(row + magnitude(m(i, j)));
    norm = std::max(norm, row);
  }
  return norm;
}

template <class Scalar>
using Mat = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;

/// ||value||_inf's upper bound (the Dual overload: interval_dual.hpp).
inline double value_norm_upper(const IMatrix& m) { return inf_norm_upper(m); }

/// The Taylor remainder sum_{k > degree} Y^k / k! for ||Y||_inf <= y <= 1/2, bounded entrywise
/// by its norm y^(degree+1) / (degree+1)! / (1 - y / (degree + 2)), added to E.
inline Interval taylor_tail(double y, int degree) {
  const Interval yi(0.0, y);
  Interval bound = Interval(1.0) / (Interval(1.0) - yi / Interval(degree + 2.0));
  for (int k = 1; k <= degree + 1; ++k) bound = bound * yi / Interval(k);
  return {-bound.hi, bound.hi};
}
inline void add_taylor_remainder(IMatrix& E, const IMatrix& Y, int degree) {
  const Interval tail = taylor_tail(inf_norm_upper(Y), degree);
  for (Eigen::Index i = 0; i < E.rows(); ++i)
    for (Eigen::Index j = 0; j < E.cols(); ++j) E(i, j) += tail;
}

/// exp(X) for every X in the enclosure: scaling by 2^-s to ||Y||_inf <= 1/2, the Taylor
/// polynomial of degree 18 plus the enclosed remainder (add_taylor_remainder), then s
/// squarings. Scalar: Interval, or Dual for the derivatives too.
template <class Scalar>
Mat<Scalar> exp_enclosure(const Mat<Scalar>& X) {
  constexpr int kDegree = 18;
  const double norm = value_norm_upper(X);
  int s = 0;
  while (std::ldexp(norm, -s) > 0.5) ++s;
  const Mat<Scalar> Y = X * Scalar(Interval(std::ldexp(1.0, -s)));
  const Eigen::Index n = X.rows();
  Mat<Scalar> E = Mat<Scalar>::Identity(n, n), term = Mat<Scalar>::Identity(n, n);
  for (int k = 1; k <= kDegree; ++k) {
    term = Mat<Scalar>(term * Y);
    const Scalar factor(Interval(1.0) / Interval(k));
    term = term * factor;
    E += term;
  }
  add_taylor_remainder(E, Y, kDegree);
  for (int i = 0; i < s; ++i) E = Mat<Scalar>(E * E);
  return E;
}

/// The zero-order hold over T (s) of x' = A x + B u for every (A, B) in the enclosures:
/// exp([A B; 0 0] T) = [Phi Gamma; 0 I], as discretize_zoh computes it for a point.
template <class Scalar>
struct IntervalDiscretization {
  Mat<Scalar> Phi;    ///< n x n
  Mat<Scalar> Gamma;  ///< n x m
};
template <class Scalar>
IntervalDiscretization<Scalar> zoh_enclosure(const Mat<Scalar>& A, const Mat<Scalar>& B, double T) {
  const Eigen::Index n = A.rows(), m = B.cols();
  Mat<Scalar> M = Mat<Scalar>::Zero(n + m, n + m);
  M.topLeftCorner(n, n) = A * Scalar(Interval(T));
  M.topRightCorner(n, m) = B * Scalar(Interval(T));
  const Mat<Scalar> E = exp_enclosure(M);
  return {E.topLeftCorner(n, n), E.topRightCorner(n, m)};
}

inline Interval sqrt(Interval a) {
  if (a.lo < 0.0) throw std::domain_error("interval sqrt of an interval reaching below 0");
  return {std::max(0.0, down(std::sqrt(a.lo))), up(std::sqrt(a.hi))};  // sqrt: correctly rounded
}

/// Every symmetric matrix of the enclosure S is positive definite, proven: with C the
/// midpoint of S_ij ∩ S_ji (a symmetric member has its (i, j) entry in both) and sigma the
/// largest row sum of the radii, every symmetric member is C + Delta with ||Delta||_2 <=
/// ||Delta||_inf <= sigma, so C - sigma I > 0 suffices; that is checked by a Cholesky
/// factorization in interval arithmetic (each pivot encloses the exact one, all > 0).
inline bool positive_definite_proven(const IMatrix& S) {
  const Eigen::Index n = S.rows();
  IMatrix C(n, n);
  double sigma = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    double radii = 0.0;
    for (Eigen::Index j = 0; j < n; ++j) {
      const double lo = std::max(S(i, j).lo, S(j, i).lo), hi = std::min(S(i, j).hi, S(j, i).hi);
      if (lo > hi) return false;  // no symmetric member: not this function's question
      const double mid = 0.5 * (lo + hi);
      C(i, j) = Interval(mid);
      radii = up(radii + up(std::max(hi - mid, mid - lo)));
    }
    sigma = std::max(sigma, radii);
  }
  for (Eigen::Index i = 0; i < n; ++i) C(i, i) = C(i, i) - Interval(sigma);
  IMatrix L = IMatrix::Zero(n, n);
  for (Eigen::Index j = 0; j < n; ++j) {
    Interval pivot = C(j, j);
    for (Eigen::Index k = 0; k < j; ++k) pivot -= sqr(L(j, k));
    if (!pivot.positive()) return false;
    L(j, j) = sqrt(pivot);
    for (Eigen::Index i = j + 1; i < n; ++i) {
      Interval v = C(i, j);
      for (Eigen::Index k = 0; k < j; ++k) v -= L(i, k) * L(j, k);
      L(i, j) = v / L(j, j);
    }
  }
  return true;
}

/// The midpoint matrix of an enclosure.
inline Eigen::MatrixXd midpoint(const IMatrix& m) {
  return m.unaryExpr([](const Interval& a) { return a.mid(); });
}

}  // namespace twip::interval
