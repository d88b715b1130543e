// The branch and bound of one level (twip/analysis/roa_certificate.hpp; the method:
// docs/robustness.md, "The inner estimate").
//
// Every x != 0 is x = rho T w with w on the surface of the cube |w|_inf = 1 and rho > 0, where
// T ~ L^-T (P = L L^T) makes V(T w) ~ |w|^2. Since f(0) = 0 and rho -> f(rho T w) is Lipschitz,
// f(x) = (1/rho) int_0^rho J(tau T w) dtau x, J the closed loop's Jacobian (where the
// saturation is at its kink the segment has measure zero; an enclosure over a set straddling
// the kink uses the slope hull [0, 1]). Splitting [0, rho_hi] into shells j of width h,
//   V'(x) = 2 x^T P f(x) <= rho sum_{shells j below rho} h_j phi_j   (the last one partially),
//   phi_j = max over w in W and J in [J_j] of 2 (P T w)^T J (T w),
// [J_j] the interval Jacobian over the shell's box {tau T w}. The bracket is linear in rho
// within a shell, so V' < 0 on the whole segment iff every partial sum h_1 phi_1 + ... +
// h_k phi_k < 0.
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
#include "roa_boxes.hpp"
#include "roa_sampled.hpp"
#include "twip/analysis/roa_certificate.hpp"

namespace twip {
namespace {

using interval::Interval;
using namespace roa_boxes;  // Vec, Mat and the shared proofs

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

/// The open loop's Jacobian at upright rest in doubles: rows v', pitch'' of A by the state and
/// of B by the common voltage u.
void origin_jacobian(const planar::Coefficients<double>& c, Eigen::Matrix<double, 2, 4>& A,
                     Eigen::Vector2d& B) {
  const auto acc = planar::jacobian_accelerations(c, std::array<double, 4>{}, 0.0);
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
  p.T = unit_coordinates(P);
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
  p.minus_KT = minus_gain_times(loop.K4, p.T_i);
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
  const Interval arg = tau * kw;  // -K4 x on the shell, without the wrapping of -K4 x's box
  const auto [u, sigma] = p.U > 0.0 ? planar::saturation(arg, p.U)
                                    : std::array<Interval, 2>{arg, Interval(1.0)};
  Vec x;  // the shell's box
  for (int i = 0; i < 4; ++i) x[i] = tau * b[i];
  const auto acc = planar::jacobian_accelerations(p.coefficients, x, u);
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
  for (const Eigen::Vector4d& x : centre_states(p.T, p.P, p.c, p.shells, W))
    if (point_vdot(p, x) >= 0.0) return x;
  return std::nullopt;
}

/// True when V' < 0 is proven on {rho T w : w in W, 0 < rho, V <= c}.
bool proven_on(const Problem& p, const Vec& W) {
  const Interval q = quadratic_form(p.G_i, W);  // V(T w) = w^T G w
  if (!(q.lo > 0.0)) return false;
  const double rho_hi = radius_bound(p.c, q);
  const Vec b = apply(p.T_i, W), a = apply(p.PT_i, W);
  const Interval kw = dot(p.minus_KT, W);
  const double centre_hi = definite_bound(p.Mc_i, p.mu, W);  // w^T Mc w
  const Interval centre(-INFINITY, centre_hi);
  Interval partial(0.0);
  double below = 0.0;
  for (int j = 1; j <= p.shells; ++j) {
    const double above = j == p.shells ? rho_hi : rho_hi * j / p.shells;
    // h_j phi_j, h_j = the shell's width with its rounding enclosed (the shells' double
    // bounds are not exactly equal-width; the sum is over widths, not a count)
    partial += (Interval(above) - Interval(below)) *
               (centre + deviation_term(p, Interval(below, above), a, b, kw));
    if (!partial.negative()) return false;
    below = above;
  }
  return true;
}

}  // namespace

LevelTest test_level(const CertificateLoop& loop, const Eigen::Matrix4d& P, double c,
                     const BranchAndBound& bb) {
  if (loop.sample_period_s > 0.0) return test_sampled_level(loop, P, c, bb);
  const Problem p = make_problem(loop, P, c, bb.shells);
  return branch_and_bound([&](const Vec& W) { return proven_on(p, W); },
                          [&](const Vec& W) { return counterexample(p, W); }, bb.max_boxes);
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
