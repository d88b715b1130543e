// LQI (twip/controllers/lqi.hpp): integral action holds slopes and constant torques at zero
// position error where LQR keeps an offset; conditional integration stops windup.
#include <cmath>

#include <gtest/gtest.h>

#include "twip/controllers/lqi.hpp"
#include "twip/controllers/state_feedback.hpp"
#include "twip/design/control_design.hpp"
#include "twip/models/models.hpp"
#include "twip/sim/simulate.hpp"
#include "integral_action_support.hpp"

namespace twip {
namespace {

struct Weights {
  Eigen::Matrix<double, 6, 6> Q = testing::bryson_Q();
  Eigen::Matrix2d R = testing::bryson_R();
};

/// s at the end of a 20 s continuous run from rest under `scenario`'s constant disturbance.
double final_position(const Controller& controller, const Scenario& scenario,
                      const std::string& model) {
  const auto plant = make_plant(model, RobotParams{});
  const Trajectory t = simulate(*plant, controller, scenario);
  EXPECT_EQ(t.status, RunStatus::ok) << t.reason;
  return t.samples.back().y[kS];
}

TEST(Lqi, HoldsASlopeAndAConstantTorqueWithZeroPositionError) {
  const RobotParams robot;
  const LinearModel lin = make_plant("reduced", robot)->linearize();
  const Weights w;
  const LqiGain gain = lqi_gain(lin, w.Q, 1000.0, w.R);
  const Lqi lqi("lqi", gain, true, {});
  const StateFeedback plain("lqr", lqr(lin.A, lin.B, w.Q, w.R).K, {});
  for (const Scenario& scenario : testing::constant_disturbances()) {
    const double lqr_offset = final_position(plain, scenario, "reduced");
    const double lqi_offset = final_position(lqi, scenario, "reduced");
    // LQR's static offset is centimetres; the integrator's slowest closed-loop mode has
    // decayed by 20 s to e^(-20 |Re p|), checked below to be < 1e-4 of the offset.
    EXPECT_GT(std::abs(lqr_offset), 0.005);
    EXPECT_LT(std::abs(lqi_offset), 1e-4 * std::abs(lqr_offset) + 1e-7);
  }
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(7, 7), B = Eigen::MatrixXd::Zero(7, 2), K(2, 7);
  A.topLeftCorner<6, 6>() = lin.A;
  A(6, kS) = 1.0;
  B.topRows<6>() = lin.B;
  K << gain.K, gain.integral_gain;
  EXPECT_LT(std::exp(20.0 * closed_loop_rate(A, B, K, 0.0)), 1e-4);
}

}  // namespace
}  // namespace twip
