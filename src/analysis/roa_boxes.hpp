#pragma once
// What the two certificates of the region of attraction share (roa_certificate.cpp: the
// continuous loop; roa_sampled.cpp: the sampled loop with its hold): 4 x 4 interval matrices
// and vectors on the subspace (s, v, pitch, pitch_rate), the proofs of definiteness, the
// coordinates x = rho T w, and the branch and bound over the faces of the cube |w|_inf = 1.
#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Eigenvalues>

#include "interval.hpp"
#include "twip/analysis/roa_certificate.hpp"

namespace twip::roa_boxes {

using interval::Interval;
using Vec = std::array<Interval, 4>;
using Mat = std::array<std::array<Interval, 4>, 4>;

inline Mat point_matrix(const Eigen::Matrix4d& a) {
  Mat m;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) m[i][j] = Interval(a(i, j));
  return m;
}
/// The product of two interval matrices, every rounding enclosed.
inline Mat product(const Mat& a, const Mat& b) {
  Mat m;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      Interval s(0.0);
      for (int k = 0; k < 4; ++k) s += a[i][k] * b[k][j];
      m[i][j] = s;
    }
  return m;
}
/// M w for an interval matrix M and an interval vector w.
inline Vec apply(const Mat& m, const Vec& w) {
  Vec r;
  for (int i = 0; i < 4; ++i) {
    Interval s(0.0);
    for (int k = 0; k < 4; ++k) s += m[i][k] * w[k];
    r[i] = s;
  }
  return r;
}
/// a^T b.
inline Interval dot(const Vec& a, const Vec& b) {
  Interval s(0.0);
  for (int i = 0; i < 4; ++i) s += a[i] * b[i];
  return s;
}

/// -K T (a row), every rounding enclosed: -K x = rho (-K T) w on the coordinates x = rho T w.
inline Vec minus_gain_times(const Eigen::RowVector4d& K, const Mat& T) {
  Vec r;
  for (int j = 0; j < 4; ++j) {
    Interval s(0.0);
    for (int k = 0; k < 4; ++k) s += Interval(-K[k]) * T[k][j];
    r[j] = s;
  }
  return r;
}

/// w^T M w over the box W in the centered form w = w0 + delta.
inline Interval quadratic_form(const Mat& m, const Vec& w) {
  std::array<double, 4> w0;
  Vec delta;
  for (int i = 0; i < 4; ++i) w0[i] = w[i].mid(), delta[i] = w[i] - Interval(w0[i]);
  Interval at_centre(0.0), linear(0.0), square(0.0);
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      at_centre += m[i][j] * (Interval(w0[i]) * Interval(w0[j]));
      linear += (m[i][j] + m[j][i]) * (Interval(w0[i]) * delta[j]);
      square += m[i][j] * (i == j ? interval::sqr(delta[i]) : delta[i] * delta[j]);
    }
  return at_centre + linear + square;
}

/// True when every symmetric matrix in the enclosure S is positive definite: the interval
/// LDL^T factorization without pivoting has positive pivots (each point matrix's exact pivots
/// lie inside the computed ones).
inline bool positive_definite(const Mat& S) {
  Mat l{};
  std::array<Interval, 4> d;
  for (int k = 0; k < 4; ++k) {
    Interval pivot = S[k][k];
    for (int j = 0; j < k; ++j) pivot -= interval::sqr(l[k][j]) * d[j];
    if (!pivot.positive()) return false;
    d[k] = pivot;
    for (int i = k + 1; i < 4; ++i) {
      Interval e = S[i][k];
      for (int j = 0; j < k; ++j) e -= l[i][j] * l[k][j] * d[j];
      l[i][k] = e / pivot;
    }
  }
  return true;
}

/// The largest mu (within 0.1 %) proven by positive_definite(-(N + N^T)/2 - mu I), so that
/// w^T N w <= -mu |w|^2 for every N of the enclosure; 0 when none is (then nothing is proven).
inline double proven_decay(const Mat& N) {
  Mat S;
  Eigen::Matrix4d mid;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      S[i][j] = Interval(-0.5) * (N[i][j] + N[j][i]);
      mid(i, j) = S[i][j].mid();
    }
  double mu = 0.999 * Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d>(mid).eigenvalues()[0];
  for (int attempt = 0; attempt < 60 && mu > 0.0; ++attempt, mu *= 0.9) {
    Mat shifted = S;
    for (int i = 0; i < 4; ++i) shifted[i][i] -= Interval(mu);
    if (positive_definite(shifted)) return mu;
  }
  return 0.0;
}

/// An upper bound of w^T N w over the box W: the centered form, or -mu |w|^2 (mu from
/// proven_decay(N); |w|^2 >= the sum of the smallest squares), whichever is lower.
inline double definite_bound(const Mat& N, double mu, const Vec& W) {
  Interval norm2(0.0);
  for (const Interval& wi : W) norm2 += interval::sqr(wi);
  return std::min(quadratic_form(N, W).hi, (Interval(-mu) * Interval(norm2.lo)).hi);
}

/// The coordinates x = rho T w: T is any invertible matrix near L^-T (P = L L^T), so that
/// V(T w) = w^T (T^T P T) w ~ |w|^2; the enclosures use T as it is (its rounding only makes
/// T^T P T slightly different from I, which they enclose).
inline Eigen::Matrix4d unit_coordinates(const Eigen::Matrix4d& P) {
  const Eigen::LLT<Eigen::Matrix4d> llt(P);
  if (llt.info() != Eigen::Success) throw std::invalid_argument("P is not positive definite");
  const Eigen::Matrix4d L = llt.matrixL();
  return L.transpose().triangularView<Eigen::Upper>().solve(Eigen::Matrix4d::Identity());
}

/// The largest rho with V(rho T w) <= c for every w of the box (q = w^T G w enclosed, > 0).
inline double radius_bound(double c, const Interval& q) {
  return interval::up(std::sqrt((Interval(c) / Interval(q.lo)).hi));
}

/// The states rho_k T w0 at the shells' radii along the box's centre direction w0 (inside
/// V <= c), nearest first: where a counterexample is looked for.
inline std::vector<Eigen::Vector4d> centre_states(const Eigen::Matrix4d& T, const Eigen::Matrix4d& P,
                                                  double c, int shells, const Vec& W) {
  Eigen::Vector4d w0;
  for (int i = 0; i < 4; ++i) w0[i] = W[i].mid();
  const Eigen::Vector4d direction = T * w0;
  const double rho_max = std::sqrt(c / direction.dot(P * direction));
  std::vector<Eigen::Vector4d> states;
  for (int k = 1; k <= shells; ++k) {
    const Eigen::Vector4d x = rho_max * (static_cast<double>(k) / shells) * direction;
    if (x.dot(P * x) <= c) states.push_back(x);
  }
  return states;
}

/// The branch and bound of one level over the 8 faces of the cube: a box is proven
/// (`proven(W)`), refutes the level (`counterexample(W)`: a state where V does not decrease)
/// or is split at its widest side; undecided when max_boxes run out.
template <class Proven, class Counterexample>
LevelTest branch_and_bound(const Proven& proven, const Counterexample& counterexample,
                           long max_boxes) {
  std::vector<Vec> stack;
  for (int k = 0; k < 4; ++k)
    for (const double side : {-1.0, 1.0}) {
      Vec W;
      W.fill(Interval(-1.0, 1.0));
      W[k] = Interval(side);
      stack.push_back(W);
    }
  LevelTest t;
  while (!stack.empty()) {
    if (t.boxes >= max_boxes) return t;  // undecided
    const Vec W = stack.back();
    stack.pop_back();
    ++t.boxes;
    if (proven(W)) continue;
    if (const std::optional<Eigen::Vector4d> x = counterexample(W)) {
      t.verdict = LevelVerdict::refuted;
      t.counterexample = *x;
      return t;
    }
    int widest = 0;
    for (int i = 1; i < 4; ++i)
      if (W[i].width() > W[widest].width()) widest = i;
    const double mid = W[widest].mid();
    Vec lower = W, upper = W;
    lower[widest].hi = mid;
    upper[widest].lo = mid;
    stack.push_back(lower);
    stack.push_back(upper);
  }
  t.verdict = LevelVerdict::proven;
  return t;
}

}  // namespace twip::roa_boxes
