// The sampled loop's certified robust bound (src/analysis/robust_sampled.hpp): the interval
// zero-order hold and its mean-value form against the point discretization, the Stein test on
// enclosures with and without an unstable member, and the margins of sampled loops against a
// bisection and a brute-force grid of the spectral radius computed here from the model's own
// linearization (discretize_zoh, not the interval code).
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Dense>
#include <Eigen/Eigenvalues>

#include "../src/analysis/interval_dual.hpp"
#include "../src/analysis/interval_matrix.hpp"
#include "../src/analysis/robust_polynomial.hpp"
#include "../src/analysis/robust_sampled.hpp"
#include "robust_grid.hpp"
#include "twip/analysis/robust_stability.hpp"
#include "twip/design/control_design.hpp"
#include "twip/experiment/bisect.hpp"
#include "twip/experiment/run_pipeline.hpp"
#include "twip/models/models.hpp"

namespace twip {
namespace {

using interval::Dual;
using interval::IMatrix;
using interval::Interval;

bool inside(double x, Interval a) { return a.lo <= x && x <= a.hi; }

/// Every entry of the point matrix inside the enclosure's.
void expect_inside(const Eigen::MatrixXd& point, const IMatrix& box, const char* what) {
  for (Eigen::Index i = 0; i < point.rows(); ++i)
    for (Eigen::Index j = 0; j < point.cols(); ++j)
      EXPECT_TRUE(inside(point(i, j), box(i, j)))
          << what << " (" << i << ", " << j << "): " << point(i, j) << " not in ["
          << box(i, j).lo << ", " << box(i, j).hi << "]";
}

Eigen::MatrixXd discretized_Phi(const RobotParams& p, double T) {
  const LinearModel lin = make_plant("exact", p)->linearize();
  return discretize_zoh(lin.A, lin.B, T).Phi;
}

/// The enclosure of Phi over chassis masses [lo, hi], in mean-value form about the midpoint.
IMatrix mean_value_Phi(double lo, double hi, double T) {
  auto params = [](auto mass) {
    using Scalar = decltype(mass);
    robust::UprightParams<Scalar> p = robust::upright_params<Scalar>(paper_robot_params());
    p.Mp = mass;
    return p;
  };
  auto Phi = [&](auto mass) {
    using Scalar = decltype(mass);
    const auto ss = robust::upright_state_space(robust::upright_equations(params(mass)));
    return interval::zoh_enclosure(interval::Mat<Scalar>(ss.A), interval::Mat<Scalar>(ss.B), T).Phi;
  };
  const Interval box(lo, hi), centre(box.mid());
  const interval::Mat<Dual> over_box = Phi(Dual::parameter(box, 0, 1));
  const IMatrix slope = over_box.unaryExpr([](const Dual& a) { return a.d[0]; });
  return Phi(centre) + slope * (box - centre);
}

// The inline outward steps are std::nextafter's, bit for bit, at the edge cases and on a
// million random bit patterns (every sign, exponent and subnormal).
TEST(IntervalRounding, UpAndDownAreNextafter) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  auto same = [](double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; };
  std::vector<double> values{0.0, -0.0, inf, -inf, std::numeric_limits<double>::max(),
                             -std::numeric_limits<double>::max(),
                             std::numeric_limits<double>::denorm_min(),
                             -std::numeric_limits<double>::denorm_min(), 1.0, -1.0};
  std::mt19937_64 rng(11);
  for (int i = 0; i < 1000000; ++i) {
    const std::uint64_t bits = rng();
    double v;
    std::memcpy(&v, &bits, sizeof v);
    if (!std::isnan(v)) values.push_back(v);
  }
  for (const double v : values) {
    ASSERT_TRUE(same(interval::up(v), std::nextafter(v, inf))) << v;
    ASSERT_TRUE(same(interval::down(v), std::nextafter(v, -inf))) << v;
  }
}

// A point enclosure holds the point discretization (SLICOT-free Pade in Eigen's exp) and is
// narrow: ~40 outward-rounded operations on entries of order 1, and one squaring, leave
// widths of a few hundred ulps (1e-13 absolute); the Pade result agrees to ~1e-15.
TEST(IntervalZoh, PointEnclosureHoldsTheDiscretization) {
  const RobotParams p = paper_robot_params();
  const LinearModel lin = exact_upright_linearization(p);
  const Discretization d = discretize_zoh(lin.A, lin.B, 0.005);
  const auto e = interval::zoh_enclosure(IMatrix(lin.A.cast<Interval>()),
                                         IMatrix(lin.B.cast<Interval>()), 0.005);
  expect_inside(d.Phi, e.Phi, "Phi");
  expect_inside(d.Gamma, e.Gamma, "Gamma");
  for (Eigen::Index i = 0; i < e.Phi.size(); ++i) EXPECT_LE(e.Phi(i).width(), 1e-13) << i;
}

// The mean-value form over a chassis-mass interval holds Phi at every mass inside (the model's
// own linearization, discretized by Eigen), and its width exceeds the true spread only to
// second order in the interval's width.
TEST(IntervalZoh, MeanValueFormHoldsEveryMemberAndIsSecondOrder) {
  const double T = 0.005, lo = 2.0, hi = 2.001;
  const IMatrix enclosure = mean_value_Phi(lo, hi, T);
  for (int k = 0; k <= 10; ++k) {
    RobotParams p = paper_robot_params();
    p.chassis_mass = lo + (hi - lo) * k / 10.0;
    expect_inside(discretized_Phi(p, T), enclosure, "Phi");
  }
  // The overestimate beyond the true spread (Phi is monotone in the mass over so short an
  // interval: its spread is |Phi(hi) - Phi(lo)|) is second order: a tenth of the width gives
  // at most a fiftieth of the excess (1/100 ideally, the rounding's 1e-13 aside).
  auto excess = [&](double width) {
    RobotParams a = paper_robot_params(), b = a;
    a.chassis_mass = lo, b.chassis_mass = lo + width;
    const Eigen::MatrixXd spread = (discretized_Phi(b, T) - discretized_Phi(a, T)).cwiseAbs();
    const IMatrix e = mean_value_Phi(lo, lo + width, T);
    double worst = 0.0;
    for (Eigen::Index i = 0; i < e.size(); ++i) worst = std::max(worst, e(i).width() - spread(i));
    return worst;
  };
  const double wide = excess(hi - lo), narrow = excess((hi - lo) / 10);
  EXPECT_GT(wide, 0.0);
  EXPECT_LE(narrow, wide / 50 + 1e-12) << wide << " " << narrow;
}

/// S diag(rho, 0.5, -0.4, [0.3 0.6; -0.6 0.3]) S^-1 with a fixed non-orthogonal S: spectral
/// radius max(rho, 0.67).
Eigen::MatrixXd with_radius(double rho) {
  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(5, 5);
  D(0, 0) = rho, D(1, 1) = 0.5, D(2, 2) = -0.4;
  D(3, 3) = D(4, 4) = 0.3, D(3, 4) = 0.6, D(4, 3) = -0.6;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::MatrixXd S = Eigen::MatrixXd::Identity(5, 5) * 2.0;
  for (Eigen::Index i = 0; i < S.size(); ++i) S(i) += u(rng);
  return S * D * S.inverse();
}

IMatrix widened(const Eigen::MatrixXd& m, double radius) {
  return m.unaryExpr([radius](double x) { return Interval(x - radius, x + radius); });
}

// Stein's test proves a Schur-stable enclosure and never one holding an unstable member: a
// point of radius 1.001, the hull of radius-0.99 and radius-1.002 matrices (which holds the
// latter), and a stable centre widened until its members reach radius > 1.
TEST(SchurStableProven, ProvesStableEnclosuresAndRejectsOnesWithAnUnstableMember) {
  EXPECT_TRUE(robust::schur_stable_proven(widened(with_radius(0.99), 1e-9)));
  EXPECT_TRUE(robust::schur_stable_proven(widened(with_radius(0.9999), 0.0)));
  EXPECT_FALSE(robust::schur_stable_proven(widened(with_radius(1.001), 0.0)));
  const Eigen::MatrixXd a = with_radius(0.99), b = with_radius(1.002);
  IMatrix hull(5, 5);
  for (Eigen::Index i = 0; i < hull.size(); ++i)
    hull(i) = Interval(std::min(a(i), b(i)), std::max(a(i), b(i)));
  EXPECT_FALSE(robust::schur_stable_proven(hull));
  // Entry perturbations of 0.05 reach spectral radius > 1 (the first eigenvalue's condition
  // number times 0.05 * 5 exceeds 0.01); the enclosure is not proven.
  EXPECT_FALSE(robust::schur_stable_proven(widened(a, 0.05)));
}

RobustRequest request_for(const std::string& type, double period_s, const std::string& vary) {
  ControllerSpec spec;
  spec.type = spec.label = type;
  spec.options.sample_period_s = period_s;
  return testing::controller_request(spec, vary);
}

/// The spectral radius of Phi - Gamma K on the model's own linearization (not the interval
/// code's closed form), as a rate: log(rho) / T.
double sampled_rate(const RobustRequest& r, const RobotParams& p) {
  const LinearModel lin = make_plant("exact", p)->linearize();
  const Discretization d = discretize_zoh(lin.A, lin.B, r.sample_period_s);
  const Eigen::MatrixXd M = d.Phi - d.Gamma * r.K;
  return std::log(M.eigenvalues().cwiseAbs().maxCoeff()) / r.sample_period_s;
}

// One parameter, LQR at 5 ms over the paper's mass range: the upper bound equals a bisection
// of the spectral radius along the chassis mass (the search bisects to 1e-6 relative, the
// bracket here to 1e-9: 1e-5 allowed), the certified lower bound is within 1 % below it, and
// every mass of a 200-point grid up to the lower bound is stable.
TEST(RobustSampled, LqrMarginEqualsABisectionOfTheSpectralRadius) {
  const RobustRequest r = request_for("lqr", 0.005, "chassis_mass=1.13..3.13");
  ASSERT_FALSE(r.controller);  // static feedback: K
  const RobustMargin m = robust_margin(r);
  ASSERT_FALSE(m.max_scale_reached);
  auto stable = [&](double mass) {
    RobotParams p = r.nominal;
    p.chassis_mass = mass;
    return sampled_rate(r, p) < 0.0;
  };
  const BisectionBracket b = bisect_bracket(1.13, 1.13 + 2.0 * m.upper * 1.001, 1e-9, 80, stable);
  EXPECT_NEAR(1.13 + 2.0 * m.upper, b.smallest_failed, 1e-5 * b.smallest_failed);
  ASSERT_TRUE(m.lower_certified);
  EXPECT_LE(m.upper - m.lower, 0.01 * m.upper);
  for (int i = 0; i <= 200; ++i) EXPECT_TRUE(stable(1.13 + 2.0 * m.lower * i / 200.0)) << i;
}

// Two parameters: the bounds against a 17 x 17 brute-force grid of the spectral radius
// (robust_grid.hpp: every grid point stable at the lower bound, no unstable point below 0.99
// of the upper bound). The destabilising point lies at the back-EMF's upper edge: both
// parameters matter (a box over chassis_mass and com_height ±20 % takes 35363 sub-boxes, a
// minute: docs/robustness.md).
TEST(RobustSampled, LqrBoundsAgreeWithABruteForceGrid) {
  const RobustRequest r =
      request_for("lqr", 0.005, "chassis_mass=1.13..3.13,motor_back_emf_constant=±10%");
  testing::expect_bounds_agree_with_grid(r, robust_margin(r), 16,
                                         [&](const RobotParams& p) { return sampled_rate(r, p); });
}

// A sub-box reaching 1 % past the destabilising mass holds unstable loops and is not proven,
// for the static loop and for lqg's (sensor rows, observer); a sub-box 1e-4 kg wide at the
// nominal mass is proven (lqg's 19-state loop is proven in one box up to about this width).
TEST(RobustSampled, EnclosureHoldingAnUnstableLoopIsNotProven) {
  for (const std::string type : {"lqr", "lqg"}) {
    RobustRequest r = request_for(type, 0.005, "chassis_mass=1.13..3.13");
    r.max_boxes = 1;  // only the destabilising point is needed here, not the proof
    const robust::SampledController c = robust::sampled_controller(r);
    const RobustMargin m = robust_margin(r);
    ASSERT_FALSE(m.max_scale_reached) << type;
    const double critical = m.point[0];
    EXPECT_FALSE(
        robust::sampled_loop_proven_stable(r, c, {Interval(0.99 * critical, 1.01 * critical)})
            .proven)
        << type;
    EXPECT_TRUE(robust::sampled_loop_proven_stable(r, c, {Interval(1.13, 1.1301)}).proven) << type;
  }
}

}  // namespace
}  // namespace twip
