// The sampled loop's certificate (roa_sampled.hpp; docs/robustness.md, "The sampled loop").
//
// F(x) = phi_T(x, sat(-K x)) with F(0) = 0 is Lipschitz, so along the segment [0, x] split into
// shells j of width h_j (Clarke's mean-value theorem on each piece),
//   F(x) = M x,  M = sum_j (h_j / rho) D_j,  D_j in [D_j] = [Y_x] + [Y_u] sigma (-K),
// Y = d z(T) / d z0 the sensitivity over the shell's box and sigma the saturation's slope
// hull. For rho in shell k, M is a convex combination of the h-weighted mean of D_1 .. D_{k-1}
// and D_k,
// so with x = rho T w and d = (M - Mc) T w (Mc = Phi - Gamma K, the linear loop's step),
//   (V(F(x)) - V(x)) / rho^2 = w^T Nc w + 2 (P Mc T w)^T d + d^T P d,
//   Nc = T^T (Mc^T P Mc - P) T <= -mu I (proven),  d in hull(mean_{j<k} [d_j], [d_k]),
// and V decreases on the level set when that is < 0 for every shell k. The deviation
// d_j = ([Phi] - [Gamma] K - Mc + E_x) T w + (sigma ([Gamma] + E_u) - [Gamma]) (-K T w) vanishes
// at the origin; the saturation enters through the scalar -K T w, as in the continuous proof.
#include "roa_sampled.hpp"

#include <algorithm>
#include <cmath>

#include "twip/analysis/roa_certificate.hpp"

namespace twip::roa_sampled {
namespace {

using roa_boxes::Vec;

/// exp(x) rounded up (glibc's exp is within 1 ulp; 2 ulps leave margin), x >= 0.
double exp_upper(double x) { return interval::widened_by(std::exp(x), std::exp(x), 2).hi; }

/// The Jacobian of z' = (v, v', pitch_rate, pitch'', 0) from the accelerations' duals.
template <int N>
M5 augmented_jacobian(const std::array<planar::Dual<Interval, N>, 2>& acc) {
  M5 J = M5::Constant(Interval(0.0));
  J(0, 1) = J(2, 3) = Interval(1.0);
  for (int j = 0; j < 5; ++j) J(1, j) = acc[0].d[j], J(3, j) = acc[1].d[j];
  return J;
}

/// Holds Y(theta) for theta in [0, h] where Y' = J(theta) Y, Y(0) = I, J(theta) in [J]:
/// Gronwall gives |Y - I| <= e^{L h} - 1 (L >= ||J||_inf) entrywise, and then
/// Y(theta) - I = int_0^theta J Y in [0, h] [J] (I + that bound). For small L h only.
M5 short_sweep(const M5& J, double h) {
  const double L = interval::inf_norm_upper(Eigen::MatrixX<Interval>(J));
  const double g = interval::up(exp_upper(interval::up(L * h)) - 1.0);
  const M5 I = M5::Identity();
  const M5 Y0 = I + M5::Constant(Interval(-g, g));
  return I + Interval(0.0, h) * (J * Y0);
}

/// Holds exp(A theta) for every theta in [0, T]: the hull over pieces [t_i, t_i+1] of
/// exp(A t_i) short_sweep(A, h), pieces short enough that ||A|| h <= 1/16.
M5 sweep_of(const M5& A, double T) {
  const double norm = interval::inf_norm_upper(Eigen::MatrixX<Interval>(A));
  const int pieces = std::max(1, static_cast<int>(std::ceil(16.0 * norm * T)));
  const auto start = [&](int i) { return i == pieces ? T : T * static_cast<double>(i) / pieces; };
  double h = 0.0;  // every piece [start(i), start(i + 1)] within [start(i), start(i) + h]
  for (int i = 0; i < pieces; ++i) h = std::max(h, interval::up(start(i + 1) - start(i)));
  const M5 within = short_sweep(A, h);
  M5 sweep = within;
  for (int i = 1; i < pieces; ++i) {
    const Eigen::MatrixX<Interval> At = A * Interval(start(i));
    const M5 piece = M5(interval::exp_enclosure(At)) * within;
    for (int k = 0; k < 25; ++k) sweep(k) = interval::hull(sweep(k), piece(k));
  }
  return sweep;
}

/// f(x, u) = (v, v', pitch_rate, pitch'') over a box.
Vec field(const planar::Coefficients<Interval>& c, const Vec& x, Interval u) {
  using D0 = planar::Dual<Interval, 1>;
  const auto acc = planar::accelerations(c, D0(x[1]), D0(x[2]), D0(x[3]), D0(u));
  return {x[1], acc[0].v, x[3], acc[1].v};
}

bool inside(const Vec& a, const Vec& b) {
  for (int i = 0; i < 4; ++i)
    if (a[i].lo < b[i].lo || a[i].hi > b[i].hi) return false;
  return true;
}

/// A box holding x(theta) for theta in [0, T], every x0 in X and u held (Picard-Lindelöf:
/// when X + [0, T] f(B) lies inside B, every solution stays in it), or nullopt.
std::optional<Vec> tube(const Flow& flow, const Vec& X, Interval u) {
  const Interval span(0.0, flow.period_s);
  Vec B = X;
  for (int iteration = 0; iteration < 12; ++iteration) {
    const Vec f = field(flow.coefficients, B, u);
    Vec next;
    for (int i = 0; i < 4; ++i) next[i] = X[i] + span * f[i];
    if (inside(next, B)) return next;
    for (int i = 0; i < 4; ++i) {  // grow past the new candidate
      const Interval h = interval::hull(B[i], next[i]);
      const double pad = 0.1 * h.width() + 1e-300;
      B[i] = Interval(h.lo - pad, h.hi + pad);
    }
  }
  return std::nullopt;
}

}  // namespace

Flow::Flow(const RobotParams& robot, double T) : coefficients(robot), period_s(T) {
  A = augmented_jacobian<5>(planar::jacobian_accelerations(coefficients, Vec{}, Interval(0.0)));
  const Eigen::MatrixX<Interval> AT = A * Interval(T);
  hold = interval::exp_enclosure(AT);
  sweep = sweep_of(A, T);
}

std::optional<M5> one_period(const Flow& flow, const Vec& X, Interval u) {
  const std::optional<Vec> B = tube(flow, X, u);
  if (!B) return std::nullopt;
  // E' = A E + (J(z) - A) Y, E(0) = 0, so E(T) = int_0^T e^{A (T - r)} (J - A) Y dr, each
  // factor inside its hull over [0, T] (the integral of an entry lies in T times its range).
  // Y = exp(A theta) + E(theta) for theta in [0, T]: with g >= ||exp(A theta)|| and
  // delta >= ||J - A|| Gronwall gives ||E|| <= g (e^{g delta T} - 1), then one refinement.
  const M5 J = augmented_jacobian<5>(planar::jacobian_accelerations(flow.coefficients, *B, u));
  const M5 deviation = J - flow.A;
  const double T = flow.period_s, g = interval::inf_norm_upper(Eigen::MatrixX<Interval>(flow.sweep));
  const double delta = interval::inf_norm_upper(Eigen::MatrixX<Interval>(deviation));
  const double bound = interval::up(g * interval::up(exp_upper(interval::up(interval::up(g * delta) * T)) - 1.0));
  const M5 Y0 = flow.sweep + M5::Constant(Interval(-bound, bound));
  const M5 Y1 = flow.sweep + Interval(0.0, T) * (flow.sweep * deviation * Y0);
  return M5(Interval(T) * (flow.sweep * deviation * Y1));
}

Eigen::Vector4d flow_point(const planar::Coefficients<double>& c, const Eigen::Vector4d& x0,
                           double u, double period_s) {
  using P1 = planar::Dual<double, 1>;
  const auto f = [&](const Eigen::Vector4d& x) {
    const auto acc = planar::accelerations(c, P1(x[1]), P1(x[2]), P1(x[3]), P1(u));
    return Eigen::Vector4d(x[1], acc[0].v, x[3], acc[1].v);
  };
  constexpr int kSteps = 40;
  const double h = period_s / kSteps;
  Eigen::Vector4d x = x0;
  for (int i = 0; i < kSteps; ++i) {
    const Eigen::Vector4d k1 = f(x), k2 = f(x + 0.5 * h * k1), k3 = f(x + 0.5 * h * k2),
                          k4 = f(x + h * k3);
    x += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  return x;
}

}  // namespace twip::roa_sampled

namespace twip {
namespace {

using namespace roa_boxes;  // NOLINT: Vec, Mat and the shared proofs
using roa_sampled::Flow;

/// Everything fixed for one (loop, P, c).
struct SampledProblem {
  Flow flow;
  planar::Coefficients<double> point_coefficients;
  double U;
  Eigen::RowVector4d K4;
  Eigen::Matrix4d P, T;
  Vec Gamma;     ///< [Gamma]: the hold's input column
  Mat R;         ///< [Phi] - [Gamma] K - Mc (Mc in doubles, so R is rounding only)
  Mat T_i, P_i, G_i, Nc_i, PMcT_i;  ///< T, P, T^T P T, T^T (Mc^T P Mc - P) T, P Mc T
  Vec minus_KT;  ///< -K T
  double c;
  int shells;
  double mu = 0.0;  ///< proven: w^T Nc w <= -mu |w|^2
};

SampledProblem make_sampled_problem(const CertificateLoop& loop, const Eigen::Matrix4d& P,
                                    double c, int shells) {
  SampledProblem p{Flow(loop.robot, loop.sample_period_s), planar::Coefficients<double>(loop.robot),
                   loop.saturation_V, loop.K4, P, unit_coordinates(P), {}, {}, {}, {}, {}, {},
                   {}, {}, c, shells};
  Eigen::Matrix4d Mc;
  for (int i = 0; i < 4; ++i) {
    p.Gamma[i] = p.flow.hold(i, 4);
    for (int j = 0; j < 4; ++j) {
      Mc(i, j) = p.flow.hold(i, j).mid() - p.Gamma[i].mid() * loop.K4[j];
      p.R[i][j] = p.flow.hold(i, j) - p.Gamma[i] * Interval(loop.K4[j]) - Interval(Mc(i, j));
    }
  }
  const Mat Mc_i = point_matrix(Mc);
  p.T_i = point_matrix(p.T), p.P_i = point_matrix(P);
  const Mat Tt_i = point_matrix(p.T.transpose());
  p.G_i = product(Tt_i, product(p.P_i, p.T_i));
  Mat step = product(product(point_matrix(Mc.transpose()), p.P_i), Mc_i);  // Mc^T P Mc - P
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) step[i][j] -= p.P_i[i][j];
  p.Nc_i = product(Tt_i, product(step, p.T_i));
  p.PMcT_i = product(p.P_i, product(Mc_i, p.T_i));
  p.minus_KT = minus_gain_times(loop.K4, p.T_i);
  p.mu = proven_decay(p.Nc_i);
  return p;
}

/// [d_j] over the shell tau: the step's deviation from Mc, applied to T w (b = T W,
/// kw = -K T W); nullopt when the shell's flow was not enclosed.
std::optional<Vec> shell_deviation(const SampledProblem& p, Interval tau, const Vec& b, Interval kw) {
  const Interval arg = tau * kw;  // -K x on the shell
  const auto [u, sigma] = p.U > 0.0 ? planar::saturation(arg, p.U)
                                    : std::array<Interval, 2>{arg, Interval(1.0)};
  Vec X;
  for (int i = 0; i < 4; ++i) X[i] = tau * b[i];
  const std::optional<roa_sampled::M5> E = roa_sampled::one_period(p.flow, X, u);
  if (!E) return std::nullopt;
  Vec d;
  for (int i = 0; i < 4; ++i) {
    Interval s = (sigma * (p.Gamma[i] + (*E)(i, 4)) - p.Gamma[i]) * kw;
    for (int j = 0; j < 4; ++j) s += (p.R[i][j] + (*E)(i, j)) * b[j];
    d[i] = s;
  }
  return d;
}

/// True when V(F(x)) < V(x) is proven on {rho T w : w in W, 0 < rho, V <= c}.
bool proven_sampled_on(const SampledProblem& p, const Vec& W) {
  const Interval q = quadratic_form(p.G_i, W);
  if (!(q.lo > 0.0)) return false;
  const double rho_hi = radius_bound(p.c, q);
  const Vec b = apply(p.T_i, W), a = apply(p.PMcT_i, W);
  const Interval kw = dot(p.minus_KT, W);
  const double centre_hi = definite_bound(p.Nc_i, p.mu, W);  // w^T Nc w
  Vec sum;
  sum.fill(Interval(0.0));
  double below = 0.0;
  for (int k = 1; k <= p.shells; ++k) {
    const double above = k == p.shells ? rho_hi : rho_hi * k / p.shells;
    const std::optional<Vec> dk = shell_deviation(p, Interval(below, above), b, kw);
    if (!dk) return false;
    Vec d = *dk;  // the shells below weigh by their widths: sum h_j d_j / rho_{k-1}
    for (int i = 0; k > 1 && i < 4; ++i) d[i] = interval::hull(sum[i] / Interval(below), d[i]);
    const Interval change = Interval(centre_hi) + Interval(2.0) * dot(a, d) + quadratic_form(p.P_i, d);
    if (!change.negative()) return false;
    const Interval width = Interval(above) - Interval(below);  // h_k, its rounding enclosed
    for (int i = 0; i < 4; ++i) sum[i] += width * (*dk)[i];
    below = above;
  }
  return true;
}

/// A state of the level set where V(F(x)) >= V(x) (in doubles) along the box's centre.
std::optional<Eigen::Vector4d> sampled_counterexample(const SampledProblem& p, const Vec& W) {
  for (const Eigen::Vector4d& x : centre_states(p.T, p.P, p.c, p.shells, W)) {
    const double u = planar::saturation(-p.K4.dot(x), p.U > 0.0 ? p.U : INFINITY)[0];
    const Eigen::Vector4d next = roa_sampled::flow_point(p.point_coefficients, x, u, p.flow.period_s);
    if (next.dot(p.P * next) >= x.dot(p.P * x)) return x;
  }
  return std::nullopt;
}

}  // namespace

LevelTest test_sampled_level(const CertificateLoop& loop, const Eigen::Matrix4d& P, double c,
                             const BranchAndBound& bb) {
  const SampledProblem p = make_sampled_problem(loop, P, c, bb.shells);
  return branch_and_bound([&](const Vec& W) { return proven_sampled_on(p, W); },
                          [&](const Vec& W) { return sampled_counterexample(p, W); }, bb.max_boxes);
}

}  // namespace twip
