// The branch and bound of one level (twip/analysis/roa_certificate.hpp; the method:
// docs/robustness.md, "The inner estimate").
//
// Every x != 0 is x = rho T w with w on the surface of the cube |w|_inf = 1 and rho > 0, where
// T ~ L^-T (P = L L^T) makes V(T w) ~ |w|^2. Since f(0) = 0 and rho -> f(rho T w) is Lipschitz,
// f(x) = (1/rho) int_0^rho J(tau T w) dtau x, J the closed loop's Jacobian (where the
// saturation is at its kink the segment has measure zero; an enclosure over a set straddling
// the kink uses the slope hull [0, 1]). Splitting [0, rho_hi] into shells j of width h,
//   V'(x) = 2 x^T P f(x) <= rho h sum_{shells j below rho} phi_j   (the last one partially),
//   phi_j = max over w in W and J in [J_j] of 2 (P T w)^T J (T w),
// [J_j] the interval Jacobian over the shell's box {tau T w}. The bracket is linear in rho
// within a shell, so V' < 0 on the whole segment iff every partial sum phi_1 + ... + phi_k < 0.
// phi_j is bounded as w^T M_c w + 2 (P T w)^T (J_j - J_c) (T w) with J_c the closed-loop
// matrix at the origin and M_c = 2 T^T P J_c T ~ -T^T Q T: the part that is negative
// definite is evaluated in the centered form (no cancellation of large terms), only the
// deviation J_j - J_c (small near the origin, the mean-value form's point) is wrapped.
#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "exact_planar.hpp"
#include "twip/analysis/roa_certificate.hpp"

namespace twip {
namespace {

using interval::Interval;
using Vec = std::array<Interval, 4>;
using Mat = std::array<std::array<Interval, 4>, 4>;

Mat point_matrix(const Eigen::Matrix4d& a) {
  Mat m;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) m[i][j] = Interval(a(i, j));
  return m;
}
/// The product of two interval matrices, every rounding enclosed.
Mat product(const Mat& a, const Mat& b) {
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
Vec apply(const Mat& m, const Vec& w) {
  Vec r;
  for (int i = 0; i < 4; ++i) {
    Interval s(0.0);
    for (int k = 0; k < 4; ++k) s += m[i][k] * w[k];
    r[i] = s;
  }
  return r;
}

/// w^T M w over the box W in the centered form w = w0 + delta.
Interval quadratic_form(const Mat& m, const Vec& w) {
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

using P1 = planar::Dual<double, 1>;

/// Everything fixed for one (loop, P, c).
struct Problem {
  planar::Coefficients<Interval> coefficients;
  planar::Coefficients<double> point_coefficients;
  double U;
  Eigen::RowVector4d K4;
  Eigen::Matrix4d P, T, Jc;  ///< T ~ L^-T; Jc the closed loop's Jacobian at the origin
  Eigen::Matrix<double, 2, 4> A;  ///< rows v', pitch'' of the open loop's Jacobian at the origin
  Eigen::Vector2d B;              ///< the same by u
  std::array<std::array<Interval, 4>, 2> R;  ///< A - B K4 - Jc enclosed (rounding only)
  Mat T_i, PT_i, G_i, Mc_i;  ///< T, P T, T^T P T, 2 T^T P Jc T enclosed
  std::array<Interval, 4> minus_KT;  ///< -K4 T
  double c;
  int shells;
  double mu = 0.0;  ///< proven: w^T Mc w <= -mu |w|^2 for every w (Mc's enclosure included)
};

/// True when every symmetric matrix in the enclosure S is positive definite: the interval
/// LDL^T factorization without pivoting has positive pivots (each point matrix's exact pivots
/// lie inside the computed ones).
bool positive_definite(const Mat& S) {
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

/// The largest mu (within 0.1 %) proven by positive_definite(-(Mc + Mc^T)/2 - mu I); 0 when
/// none is (then Jc is not stable in this V and nothing is proven).
double proven_decay(const Mat& Mc) {
  Mat S;
  Eigen::Matrix4d mid;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      S[i][j] = Interval(-0.5) * (Mc[i][j] + Mc[j][i]);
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

/// The open loop's Jacobian at upright rest in doubles: rows v', pitch'' of A by the state and
/// of B by the common voltage u.
void origin_jacobian(const planar::Coefficients<double>& c, Eigen::Matrix<double, 2, 4>& A,
                     Eigen::Vector2d& B) {
  using D5 = planar::Dual<double, 5>;
  D5 x[5];
  for (int i = 0; i < 5; ++i) x[i] = D5(0.0), x[i].d[i] = 1.0;
  const auto acc = planar::accelerations(c, x[1], x[2], x[3], x[4]);
  for (int r = 0; r < 2; ++r) {
    for (int j = 0; j < 4; ++j) A(r, j) = acc[r].d[j];
    B[r] = acc[r].d[4];
  }
}

/// V'(x) = 2 x^T P f(x) in doubles.
double point_vdot(const Problem& p, const Eigen::Vector4d& x) {
  const double u = planar::saturation(-p.K4.dot(x), p.U > 0.0 ? p.U : INFINITY)[0];
  const auto acc = planar::accelerations(p.point_coefficients, P1(x[1]), P1(x[2]), P1(x[3]), P1(u));
  const Eigen::Vector4d f(x[1], acc[0].v, x[3], acc[1].v);
  return 2.0 * x.dot(p.P * f);
}

Problem make_problem(const CertificateLoop& loop, const Eigen::Matrix4d& P, double c, int shells) {
  Problem p{planar::Coefficients<Interval>(loop.robot), planar::Coefficients<double>(loop.robot),
            loop.saturation_V, loop.K4, P, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, c, shells};
  const Eigen::LLT<Eigen::Matrix4d> llt(P);
  if (llt.info() != Eigen::Success) throw std::invalid_argument("P is not positive definite");
  const Eigen::Matrix4d L = llt.matrixL();
  // T is any invertible matrix near L^-T: the enclosures below use T as it is, so its own
  // rounding only makes G = T^T P T slightly different from I, which G_i encloses.
  p.T = L.transpose().triangularView<Eigen::Upper>().solve(Eigen::Matrix4d::Identity());
  origin_jacobian(p.point_coefficients, p.A, p.B);
  // Jc = A - B K4 (closed loop at the origin) in doubles; R encloses its rounding residual.
  p.Jc = Eigen::Matrix4d::Zero();
  p.Jc(0, 1) = p.Jc(2, 3) = 1.0;
  for (int r = 0; r < 2; ++r)
    for (int j = 0; j < 4; ++j) {
      p.Jc(2 * r + 1, j) = p.A(r, j) - p.B[r] * loop.K4[j];
      p.R[r][j] = Interval(p.A(r, j)) - Interval(p.B[r]) * Interval(loop.K4[j]) - Interval(p.Jc(2 * r + 1, j));
    }
  const Mat P_i = point_matrix(P), Tt_i = point_matrix(p.T.transpose());
  p.T_i = point_matrix(p.T);
  p.PT_i = product(P_i, p.T_i);
  p.G_i = product(Tt_i, p.PT_i);
  p.Mc_i = product(Tt_i, product(product(P_i, point_matrix(p.Jc)), p.T_i));
  for (auto& row : p.Mc_i)
    for (Interval& e : row) e = Interval(2.0) * e;
  for (int j = 0; j < 4; ++j) {
    Interval s(0.0);
    for (int k = 0; k < 4; ++k) s += Interval(-loop.K4[k]) * p.T_i[k][j];
    p.minus_KT[j] = s;
  }
  p.mu = proven_decay(p.Mc_i);
  return p;
}

/// 2 (P T w)^T (J - Jc) (T w) over the shell tau of the box. The closed loop's Jacobian is
/// J = J_x + J_u sigma (-K4), J_x, J_u the open loop's by the state and by u, sigma the
/// saturation's slope; with Jc = A - B K4 + rounding:
///   J - Jc = (J_x - A) + (sigma J_u - B) (-K4) + R,
/// so the saturation enters through the scalars -K4 T w (kw, tight) and (P T w)^T J_u, not
/// through every entry. J_x, J_u: dual numbers (seeds s, v, pitch, pitch_rate, u) over the
/// shell's box; only the rows v', pitch'' deviate (s' = v, pitch' = pitch_rate are exact).
/// a = P T W, b = T W.
Interval deviation_term(const Problem& p, Interval tau, const Vec& a, const Vec& b, Interval kw) {
  using D5 = planar::Dual<Interval, 5>;
  const Interval arg = tau * kw;  // -K4 x on the shell, without the wrapping of -K4 x's box
  const auto [u, sigma] = p.U > 0.0 ? planar::saturation(arg, p.U)
                                    : std::array<Interval, 2>{arg, Interval(1.0)};
  D5 x[5];
  for (int i = 0; i < 4; ++i) x[i] = D5(tau * b[i]);
  x[4] = D5(u);
  for (int i = 0; i < 5; ++i) x[i].d[i] = Interval(1.0);
  const auto acc = planar::accelerations(p.coefficients, x[1], x[2], x[3], x[4]);
  Interval state_part(0.0), input_part(0.0);
  for (int r = 0; r < 2; ++r) {
    const Interval& ar = a[2 * r + 1];
    for (int j = 0; j < 4; ++j)
      state_part += ar * b[j] * (acc[r].d[j] - Interval(p.A(r, j)) + p.R[r][j]);
    input_part += ar * (sigma * acc[r].d[4] - Interval(p.B[r]));  // small inside the limits
  }
  return Interval(2.0) * (state_part + kw * input_part);
}

/// A state of the level set where V' >= 0 along the box's centre direction, if the shells'
/// radii find one.
std::optional<Eigen::Vector4d> counterexample(const Problem& p, const Vec& W) {
  Eigen::Vector4d w0;
  for (int i = 0; i < 4; ++i) w0[i] = W[i].mid();
  const Eigen::Vector4d direction = p.T * w0;
  const double rho_max = std::sqrt(p.c / direction.dot(p.P * direction));
  for (int k = 1; k <= p.shells; ++k) {
    const Eigen::Vector4d x = rho_max * (static_cast<double>(k) / p.shells) * direction;
    if (x.dot(p.P * x) <= p.c && point_vdot(p, x) >= 0.0) return x;
  }
  return std::nullopt;
}

/// True when V' < 0 is proven on {rho T w : w in W, 0 < rho, V <= c}.
bool proven_on(const Problem& p, const Vec& W) {
  const Interval q = quadratic_form(p.G_i, W);  // V(T w) = w^T G w
  if (!(q.lo > 0.0)) return false;
  const double rho_hi = interval::up(std::sqrt((Interval(p.c) / Interval(q.lo)).hi));
  const Vec b = apply(p.T_i, W), a = apply(p.PT_i, W);
  Interval kw(0.0);
  for (int j = 0; j < 4; ++j) kw += p.minus_KT[j] * W[j];
  // w^T Mc w: the centered form, or -mu |w|^2 (|w|^2 >= the sum of the smallest squares).
  Interval norm2(0.0);
  for (const Interval& wi : W) norm2 += interval::sqr(wi);
  const double centre_hi =
      std::min(quadratic_form(p.Mc_i, W).hi, (Interval(-p.mu) * Interval(norm2.lo)).hi);
  const Interval centre(-INFINITY, centre_hi);
  Interval partial(0.0);
  double below = 0.0;
  for (int j = 1; j <= p.shells; ++j) {
    const double above = j == p.shells ? rho_hi : rho_hi * j / p.shells;
    partial += centre + deviation_term(p, Interval(below, above), a, b, kw);
    if (!partial.negative()) return false;
    below = above;
  }
  return true;
}

}  // namespace

LevelTest test_level(const CertificateLoop& loop, const Eigen::Matrix4d& P, double c,
                     const BranchAndBound& bb) {
  const Problem p = make_problem(loop, P, c, bb.shells);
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
    if (t.boxes >= bb.max_boxes) return t;  // undecided
    const Vec W = stack.back();
    stack.pop_back();
    ++t.boxes;
    if (proven_on(p, W)) continue;
    if (const auto x = counterexample(p, W)) {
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

const char* to_string(LevelVerdict v) {
  switch (v) {
    case LevelVerdict::proven: return "proven";
    case LevelVerdict::refuted: return "refuted";
    case LevelVerdict::undecided: return "undecided";
  }
  return "undecided";
}

}  // namespace twip
