// Controllers: the laws' defining identities, checked on the nominal linear model.
#include <cmath>
#include <random>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "twip/controllers/pismc.hpp"
#include "twip/controllers/state_feedback.hpp"
#include "twip/design/control_design.hpp"
#include "twip/models/reduced_models.hpp"

namespace twip {
namespace {

PismcDesign paper_pismc_design() {
  const LinearModel lin = ReducedDynamics{RobotParams{}}.linearization();
  Eigen::VectorXcd balance(4), heading(2);
  balance << -1, -9, -50, -80;
  heading << -100, -150;
  return {lin.A, lin.B, place_decoupled(lin.A, lin.B, balance, heading), paper_sliding_surface(),
          100.0};
}

TEST(Pismc, SlidingVariableObeysTheReachingLawOnTheNominalModel) {
  // sigma = C e - z, z' = C (A - B K) e; on e' = A e + B u the law must give
  // sigma' = C e' - z' = -eta^2 sgn(sigma) exactly (3.4). Entries of C (1e4) times
  // e' (1e3) give terms ~1e7, so 1e-6 absolute is ~1e-13 relative: round-off.
  const PismcDesign d = paper_pismc_design();
  const Pismc pismc(d);
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0.0, 0.3);
  for (int trial = 0; trial < 50; ++trial) {
    State e;
    for (int i = 0; i < 6; ++i) e[i] = n(rng);
    Eigen::VectorXd z(2);
    z << 100 * n(rng), 100 * n(rng);
    const Input u = pismc.law(0.0, e, z);
    const Eigen::Vector2d sigma = pismc.sliding_variable(e, z);
    const Eigen::Vector2d sigma_rate = d.C * (d.A * e + d.B * u) - pismc.state_rate(0.0, e, z);
    for (int i = 0; i < 2; ++i)
      EXPECT_NEAR(sigma_rate[i], -d.eta * d.eta * (sigma[i] > 0 ? 1.0 : -1.0), 1e-6);
  }
}

TEST(Pismc, BoundaryLayerMakesTheReachingLawLinearInside) {
  PismcDesign d = paper_pismc_design();
  d.boundary_layer = 1e6;  // |sigma| well inside the layer
  const Pismc pismc(d);
  State e;
  e << 0.01, -0.02, 0.03, 0.1, -0.05, 0.2;
  Eigen::VectorXd z = Eigen::VectorXd::Zero(2);
  const Eigen::Vector2d sigma = pismc.sliding_variable(e, z);
  ASSERT_LT(sigma.cwiseAbs().maxCoeff(), d.boundary_layer);
  const Input u = pismc.law(0.0, e, z);
  const Eigen::Vector2d sigma_rate = d.C * (d.A * e + d.B * u) - pismc.state_rate(0.0, e, z);
  const Eigen::Vector2d expected = -d.eta * d.eta * sigma / d.boundary_layer;
  EXPECT_NEAR(sigma_rate[0], expected[0], 1e-8);  // round-off of ~1e4-sized terms
  EXPECT_NEAR(sigma_rate[1], expected[1], 1e-8);
}

TEST(Pismc, OnTheSurfaceTheEquivalentControlIsStateFeedback) {
  // sigma = 0 => sgn = 0 => u = -K e, and the sliding dynamics are A - B K (3.8).
  const PismcDesign d = paper_pismc_design();
  const Pismc pismc(d);
  State e;
  e << 0.1, 0.2, -0.1, 0.3, 0.05, -0.2;
  Eigen::VectorXd z = d.C * e;  // puts sigma exactly at 0
  const Input u = pismc.law(0.0, e, z);
  const Input expected = -d.K * e;
  EXPECT_NEAR((u - expected).norm(), 0.0, 1e-12 * expected.norm());
}

TEST(Pismc, RejectsSingularCB) {
  PismcDesign d = paper_pismc_design();
  d.C.row(1) = d.C.row(0);
  EXPECT_THROW(Pismc{d}, std::invalid_argument);
  d = paper_pismc_design();
  d.eta = 0.0;
  EXPECT_THROW(Pismc{d}, std::invalid_argument);
}

TEST(StateFeedback, TracksTheReferenceAndSaturates) {
  GainMatrix K = GainMatrix::Zero();
  K(0, kS) = 2.0;
  K(1, kHeading) = -3.0;
  ControllerOptions options;
  ReferencePoint p;
  p.t_s = 1.0;
  p.s_m = 0.5;
  p.v_mps = 0.1;
  p.heading_rad = 0.2;
  options.reference.points = {p};
  const StateFeedback sf("pp", K, options);
  State y = State::Zero();
  y[kS] = 0.4;
  y[kHeading] = 0.1;
  const Eigen::VectorXd none;
  // Before the reference point: reference is rest at the origin.
  EXPECT_DOUBLE_EQ(sf.voltages(0.5, y, none)[kVR], -2.0 * 0.4);
  // At t = 2: s_ref = 0.5 + 0.1 * 1 = 0.6, heading_ref = 0.2.
  EXPECT_NEAR(sf.voltages(2.0, y, none)[kVR], -2.0 * (0.4 - 0.6), 1e-15);
  EXPECT_NEAR(sf.voltages(2.0, y, none)[kVL], 3.0 * (0.1 - 0.2), 1e-15);
  ControllerOptions limited = options;
  limited.saturation_V = 0.1;
  const StateFeedback sat("pp", K, limited);
  EXPECT_DOUBLE_EQ(sat.voltages(2.0, y, none)[kVR], 0.1);
  EXPECT_DOUBLE_EQ(sat.voltages(2.0, y, none)[kVL], -0.1);
  // The offset is added before the supply limit bounds the sum.
  EXPECT_DOUBLE_EQ(sat.voltages(2.0, y, none, Input(-5.0, 0.0))[kVR], -0.1);
}

TEST(Reference, IsPiecewiseLinearFromItsPoints) {
  Reference r;
  r.points = {{0.0, 0.0, 0.0, 0.0, 0.0}, {2.0, 1.0, 0.5, 0.3, -0.1}};
  EXPECT_EQ(r.at(1.0), State::Zero());
  const State at3 = r.at(3.0);
  EXPECT_DOUBLE_EQ(at3[kS], 1.5);
  EXPECT_DOUBLE_EQ(at3[kV], 0.5);
  EXPECT_DOUBLE_EQ(at3[kHeading], 0.2);
  EXPECT_DOUBLE_EQ(at3[kHeadingRate], -0.1);
  EXPECT_EQ(at3[kPitch], 0.0);
}

}  // namespace
}  // namespace twip
