// Robust stability of loops closed through a controller's linear part (robust_stability.hpp,
// robust_polynomial.hpp closed_loop_polynomial): pismc with a boundary layer (continuous,
// certified by the interval Routh test of degree 8) and lqg (runs only sampled: certified by
// the Stein test of its sampled loop) against an independent bisection of the loop rate, a brute-force grid, and the
// nonlinear simulation beyond the destabilising point.
#include <algorithm>
#include <cmath>
#include <random>

#include <gtest/gtest.h>
#include <Eigen/Dense>

#include "../src/analysis/robust_continuous.hpp"
#include "../src/analysis/robust_polynomial.hpp"
#include "../src/analysis/robust_sampled.hpp"
#include "robust_grid.hpp"
#include "twip/analysis/margins_output.hpp"
#include "twip/analysis/region_of_attraction.hpp"
#include "twip/analysis/robust_stability.hpp"
#include "twip/experiment/bisect.hpp"
#include "twip/experiment/controller_kinds.hpp"
#include "twip/experiment/run_pipeline.hpp"
#include "twip/models/models.hpp"

namespace twip {
namespace {

/// PISMC with boundary layer 0.5 (the kind's example, continuous): its linear part inside
/// the layer, u = -(K + R C) e + R z, z' = C (A - B K) e, R = (C B)^-1 eta^2 / phi.
ControllerSpec pismc_spec() {
  ControllerSpec spec;
  spec.type = spec.label = "pismc";
  spec.kind<PismcOptions>().boundary_layer = 0.5;
  return spec;
}

ControllerSpec lqg_spec() {
  ControllerSpec spec;
  spec.type = spec.label = "lqg";
  spec.options.sample_period_s = 0.005;
  return spec;
}

RobustRequest request_for(const ControllerSpec& spec, const std::string& vary) {
  return testing::controller_request(spec, vary);
}

/// The slowest rate of the continuous loop [[A - B D, -B C], [B_c, A_c]] written out here from
/// the controller's linear part and the model's own linearization (not controller_loop).
double direct_rate(const RobustRequest& r, const RobotParams& p) {
  const LinearModel lin = make_plant("exact", p)->linearize();
  const LinearCompensator c = r.controller->linear_part(0.0)->compensator;
  const Eigen::Index nz = c.A.rows();
  Eigen::MatrixXd M(6 + nz, 6 + nz);
  M << lin.A - lin.B * c.D, -lin.B * c.C, c.B, c.A;
  return M.eigenvalues().real().maxCoeff();
}

// One parameter: the upper bound equals a bisection of the loop rate along the COM height (to the
// search's bisection tolerance, robust_grid.hpp), and the
// certified lower bound is within 1 % below it.
TEST(RobustDynamic, PismcOneParameterMarginEqualsItsBisection) {
  const RobustRequest r = request_for(pismc_spec(), "com_height=0.07..0.57");
  ASSERT_TRUE(r.controller);  // a state of its own: not folded into a static K
  const RobustMargin m = robust_margin(r);
  testing::expect_upper_is_com_height_bisection(
      m, [&](const RobotParams& p) { return direct_rate(r, p) < 0.0; }, r.nominal);
  ASSERT_TRUE(m.lower_certified);
  EXPECT_LE(m.lower, m.upper);
  EXPECT_LE(m.upper - m.lower, 0.01 * m.upper);
}

// lqg runs only sampled: its sampled loop's upper bound equals a bisection of the sampled
// closed loop's spectral radius (controller_loop on the model's linearization) along the
// COM height; no lower bound is claimed.
TEST(RobustDynamic, LqgSampledUpperBoundEqualsItsBisection) {
  const RobustRequest r = request_for(lqg_spec(), "com_height=0.07..0.57");
  ASSERT_TRUE(r.controller);
  const RobustMargin m = robust_margin(r);
  ASSERT_FALSE(m.max_scale_reached);
  // The sampled loop's Stein proof (robust_sampled.hpp), with the sensor rows and the
  // observer's 8 states in the loop, within 1 % below.
  ASSERT_TRUE(m.lower_certified);
  EXPECT_LE(m.upper - m.lower, 0.01 * m.upper);
  testing::expect_upper_is_com_height_bisection(
      m,
      [&](const RobotParams& p) {
        const Loop loop = *controller_loop(*r.controller, make_plant("exact", p)->linearize(), p,
                                           r.sample_period_s, 0.0);
        return closed_loop_matrix(loop).eigenvalues().cwiseAbs().maxCoeff() < 1.0;
      },
      r.nominal);
}

// Two parameters: the bounds against a 21 x 21 brute-force grid of the closed loop written
// out from the compensator (robust_grid.hpp).
TEST(RobustDynamic, PismcBoundsAgreeWithABruteForceGrid) {
  const RobustRequest r = request_for(pismc_spec(), "com_height=±50%,chassis_mass=±50%");
  testing::expect_bounds_agree_with_grid(r, robust_margin(r), 20,
                                         [&](const RobotParams& p) { return direct_rate(r, p); });
}

/// Whether a run of `spec` designed on the nominal robot (design_controller on it, then
/// run_designed on robot p, as a study runs a nominal design on a varied robot) from 0.01 rad
/// for `duration_s` recovers: status ok and back at rest (judge_recovery's default
/// criterion, twip roa's).
bool recovers(const ControllerSpec& spec, const RobotParams& nominal, const RobotParams& p,
              double duration_s) {
  RunSpecification run;
  run.model = "exact";
  run.controller = spec;
  run.robot = p;
  run.scenario.scenario.initial_state[kPitch] = 0.01;
  run.scenario.scenario.duration_s = duration_s;
  const DesignedController d =
      design_controller(spec, "exact", nominal, {}, 0.0, std::nullopt, {"test", "about"});
  const Trajectory t = run_designed(run, d).run.trajectory;
  RecoveryCriterion criterion;
  criterion.duration_s = duration_s;
  return t.status == RunStatus::ok && judge_recovery(t, criterion).recovered;
}

/// The robot at `factor` times the destabilising point's deviation from the nominal.
RobotParams beyond(const RobustRequest& r, const RobustMargin& m, double factor) {
  RobotParams p = r.nominal;
  for (size_t i = 0; i < r.ranges.size(); ++i) {
    double RobotParams::*member = find_robot_param(r.ranges[i].key)->member;
    p.*member += factor * (m.point[i] - r.nominal.*member);
  }
  return p;
}

// Beyond the destabilising point (1.2 times its deviation) the nonlinear exact run with the
// controller designed on the nominal robot does not recover from 0.01 rad (it falls, or
// pismc's sat(sigma / phi) bounds the growth into a lasting oscillation), where the nominal
// robot recovers. The linear loop grows there as e^(rate t); the run lasts
// max(10 s, 3 ln(1.2 / 0.01) / rate) (capped at 300 s): the linear growth alone would take
// the pitch from 0.01 rad past the 1.2 rad fall limit three times over. One parameter, so the
// point is the box's upper end.
TEST(RobustDynamic, DestabilisingPointMakesTheNonlinearRunDiverge) {
  for (const ControllerSpec& spec : {pismc_spec(), lqg_spec()}) {
    const RobustRequest r = request_for(spec, "com_height=0.07..0.57");
    const RobustMargin m = robust_margin(r);
    const RobotParams p = beyond(r, m, 1.2);
    const double rate = loop_rate_at(r, p);
    ASSERT_GT(rate, 0.0) << spec.type;
    const double duration = std::clamp(3.0 * std::log(1.2 / 0.01) / rate, 10.0, 300.0);
    ASSERT_TRUE(recovers(spec, r.nominal, r.nominal, duration)) << spec.type;
    EXPECT_FALSE(recovers(spec, r.nominal, p, duration))
        << spec.type << " rate " << rate << " duration " << duration;
  }
}

// The degree-8 polynomial of pismc's loop has the closed loop's eigenvalues as roots; with
// no compensator state it is the static proof's degree-6 polynomial (the two agree).
TEST(RobustDynamic, ClosedLoopPolynomialHasTheLoopsEigenvalues) {
  const RobustRequest r = request_for(pismc_spec(), "com_height=±20%");
  const LinearCompensator c = r.controller->linear_part(0.0)->compensator;
  const auto eq = robust::upright_equations(robust::upright_params<double>(r.nominal));
  const robust::PolyN<double> poly = robust::closed_loop_polynomial(eq, c.A, c.B, c.C, c.D);
  ASSERT_EQ(poly.size(), 9u);
  const LinearModel lin = exact_upright_linearization(r.nominal);
  Eigen::MatrixXd M(8, 8);
  M << lin.A - lin.B * c.D, -lin.B * c.C, c.B, c.A;
  // det(mass) det(s I - M) at points away from the roots (pole placement puts double poles,
  // whose computed eigenvalues are only sqrt(eps) accurate): equal to 1e-9 of the terms' sum
  // (the expansion's rounding, relative to the largest term).
  const double det_mass = (eq.mass[0][0] * eq.mass[1][1] - eq.mass[0][1] * eq.mass[1][0]) * eq.mass[2][2];
  for (const std::complex<double> s : {std::complex<double>(0.5, 0.0), {0.0, 2.0}, {-3.0, 4.0}, {50.0, 0.0}}) {
    std::complex<double> value = 0.0, scale = 0.0;
    for (size_t j = poly.size(); j-- > 0;)
      value = value * s + poly[j], scale = scale * std::abs(s) + std::abs(poly[j]);
    const std::complex<double> expected =
        det_mass * (s * Eigen::MatrixXcd::Identity(8, 8) - M.cast<std::complex<double>>()).determinant();
    EXPECT_LE(std::abs(value - expected), 1e-9 * std::abs(scale)) << s;
  }
  EXPECT_TRUE(robust::routh_stable(poly));
  const Eigen::MatrixXd K = c.D, none(0, 0);
  const auto six = robust::characteristic_polynomial(eq, Eigen::Matrix<double, 2, 6>(K));
  const auto same = robust::closed_loop_polynomial(eq, none, Eigen::MatrixXd(0, 6),
                                                   Eigen::MatrixXd(2, 0), K);
  ASSERT_EQ(same.size(), 7u);
  for (int j = 0; j < 7; ++j) EXPECT_NEAR(same[j], six[j], 1e-12 * std::abs(six[j])) << j;
}

// A wrong certificate is rejected: split into 64 equal com_height intervals from the nominal
// to 1 % beyond the destabilising point, the interval holding the point is never proven (its
// enclosure holds an unstable loop); up to 10 % short of it every one of 64 is.
TEST(RobustDynamic, EnclosureHoldingAnUnstableLoopIsNotProven) {
  const RobustRequest r = request_for(pismc_spec(), "com_height=0.07..0.57");
  const RobustMargin m = robust_margin(r);
  const LinearCompensator c = r.controller->linear_part(0.0)->compensator;
  auto proven = [&](double lo, double hi) {
    auto p = robust::upright_params<interval::Interval>(r.nominal);
    p.l = interval::Interval(lo, hi);
    return robust::kharitonov_stable(
        robust::closed_loop_polynomial(robust::upright_equations(p), c.A, c.B, c.C, c.D));
  };
  const double point = m.point[0], nominal = r.nominal.com_height;
  auto pieces_proven = [&](double end) {
    int count = 0;
    for (int i = 0; i < 64; ++i)
      count += proven(nominal + (end - nominal) * i / 64, nominal + (end - nominal) * (i + 1) / 64);
    return count;
  };
  EXPECT_LT(pieces_proven(nominal + 1.01 * (point - nominal)), 64);
  EXPECT_FALSE(proven(point * (1 - 1e-9), nominal + 1.01 * (point - nominal)));
  EXPECT_EQ(pieces_proven(nominal + 0.9 * (point - nominal)), 64);
}

/// The loop polynomial at the request's varied parameters `p` (ranges' order), each a point
/// enclosed (so the exact value lies inside) or an interval (the plain evaluation).
robust::PolyN<interval::Interval> plain_polynomial(const RobustRequest& r,
                                                   const std::vector<interval::Interval>& p) {
  const robust::UprightEquations<interval::Interval> eq =
      robust::upright_equations(robust::params_with(r, p));
  if (!r.controller) {
    const auto c = robust::characteristic_polynomial(eq, r.K);
    return {c.begin(), c.end()};
  }
  const LinearCompensator c = r.controller->linear_part(0.0)->compensator;
  return robust::closed_loop_polynomial(eq, c.A, c.B, c.C, c.D);
}

// The continuous proof's mean-value enclosure (robust_continuous.hpp) holds the polynomial of
// every robot in its box: at 30 random robots of sub-boxes of three sizes inside five
// parameters ±20 %, for static feedback (lqr, degree 6) and a compensator (pismc φ = 0.5,
// degree 8), each robot's coefficients (evaluated in intervals at the point: the exact value
// is inside) meet the enclosure; so do the 32 vertices. It lies inside the plain evaluation
// and, on the smallest sub-boxes (1 % of the box), overestimates the range the samples reach
// by at most a tenth of the plain one's overestimation (second order against first).
TEST(RobustDynamic, MeanValueEnclosureHoldsEveryRobotOfItsBox) {
  using interval::Interval;
  const std::string vary =
      "chassis_mass=±20%,com_height=±20%,chassis_pitch_inertia=±20%,motor_torque_constant=±20%,"
      "motor_resistance=±20%";
  ControllerSpec lqr;
  lqr.type = lqr.label = "lqr";
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (const ControllerSpec& spec : {lqr, pismc_spec()}) {
    const RobustRequest r = request_for(spec, vary);
    for (const double size : {1.0, 0.1, 0.01}) {
      std::vector<Interval> box;  // a sub-box of [0.8, 1.2] x nominal, `size` of its width
      for (const ParameterRange& range : r.ranges) {
        const double p0 = r.nominal.*(find_robot_param(range.key)->member);
        const double lo = 0.8 + 0.4 * (1.0 - size) * unit(rng);
        box.emplace_back(p0 * lo, p0 * (lo + 0.4 * size));
      }
      std::optional<size_t> split;
      const auto enclosure = robust::loop_polynomial(r, box, split);
      const auto plain = plain_polynomial(r, box);
      ASSERT_EQ(enclosure.size(), plain.size());
      ASSERT_TRUE(split.has_value());
      std::vector<double> lowest(plain.size(), INFINITY), highest(plain.size(), -INFINITY);
      for (int sample = 0; sample < 32 + 30; ++sample) {  // the 32 vertices, then inside
        std::vector<Interval> point;
        for (size_t i = 0; i < box.size(); ++i)
          point.emplace_back(sample < 32 ? ((sample >> i) & 1 ? box[i].hi : box[i].lo)
                                         : box[i].lo + box[i].width() * unit(rng));
        const auto at = plain_polynomial(r, point);
        for (size_t k = 0; k < at.size(); ++k) {
          EXPECT_LE(enclosure[k].lo, at[k].hi) << spec.type << " size " << size << " c" << k;
          EXPECT_GE(enclosure[k].hi, at[k].lo) << spec.type << " size " << size << " c" << k;
          lowest[k] = std::min(lowest[k], at[k].mid()), highest[k] = std::max(highest[k], at[k].mid());
        }
      }
      for (size_t k = 0; k < plain.size(); ++k) {
        EXPECT_GE(enclosure[k].lo, plain[k].lo);
        EXPECT_LE(enclosure[k].hi, plain[k].hi);
        const double reached = highest[k] - lowest[k];
        if (!(size == 0.01 && reached > 1e-9 * interval::magnitude(plain[k]))) continue;
        // Overestimation past the reached range (measured: lqr 2-5 % against the plain
        // form's 110-490 %; pismc, whose reaching gain ~1e6 wraps the derivatives too,
        // 1.5-1550 % against 26-104000 %).
        const double mean_value = enclosure[k].width() / reached - 1.0;
        EXPECT_LE(mean_value, 0.1 * (plain[k].width() / reached - 1.0)) << spec.type << " c" << k;
        if (spec.type == "lqr") EXPECT_LE(mean_value, 0.1) << "c" << k;
      }
    }
  }
}

}  // namespace
}  // namespace twip
