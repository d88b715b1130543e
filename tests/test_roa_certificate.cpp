// The certified inner estimate of the region of attraction (twip/analysis/roa_certificate.hpp):
// the closed form it is built on against exact's own derivative and linearization; levels
// proven, and levels too large rejected by the same code; the certified set inside the
// simulated region along rays; the refusals.
#include <cmath>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../src/analysis/exact_planar.hpp"
#include "roa_support.hpp"
#include "test_support.hpp"
#include "twip/analysis/region_of_attraction.hpp"
#include "twip/analysis/roa_certificate.hpp"
#include "twip/errors.hpp"
#include "twip/models/models.hpp"

namespace twip {
namespace {

using testing::paper_lqr_loop;
using testing::paper_lqr_on_exact;

RobotParams perturbed(int k) {
  RobotParams p = paper_robot_params();
  const double f = 1.0 + 0.1 * std::sin(1.7 * k + 0.3);
  p.chassis_mass *= f, p.com_height /= f, p.wheel_radius *= 2.0 - f, p.motor_resistance *= f * f;
  return p;
}

// The closed form of the straight-motion rows (exact_planar.hpp) is exact's: values and the
// dual-number Jacobian against Plant::derivative_at and the analytic Plant::linearize_about
// of `exact`, at states away from upright on perturbed robots, six of them with the gear and
// friction. 1e-12 relative: both evaluate
// the same formulas in double (the mass matrix solved by LU there, Cramer here), a few
// roundings of terms of size |F| / det apart.
TEST(RoaCertificate, ClosedFormIsExactsStraightMotion) {
  for (int k = 0; k < 12; ++k) {
    RobotParams robot = perturbed(k);
    if (k >= 6) {  // the actuator's gear and friction (smooth Coulomb included)
      robot.gear_ratio = 1.0 + 0.3 * k, robot.gear_efficiency = 0.95 - 0.05 * (k - 6);
      robot.motor_viscous_friction = 1e-5 * k, robot.bearing_viscous_friction = 3e-4 * (k - 5);
      robot.motor_coulomb_friction = k % 2 ? 2e-4 : 0.0, robot.bearing_coulomb_friction = 1e-3;
      robot.friction_smoothing_speed = 0.5 * (k - 4);
    }
    const auto plant = make_plant("exact", robot, {});
    const State y = (State() << 0.3 * k, 0.4 - 0.2 * k, 0.5 * std::sin(k + 1.0),
                     1.5 * std::cos(2.0 * k), 0.0, 0.0).finished();
    const double u = 4.0 * std::sin(3.0 * k + 0.5);
    const State dy = plant->derivative_at(y, Input(u, u));
    const LinearModel lin = plant->linearize_about(y, Input(u, u));
    const auto acc = planar::jacobian_accelerations(
        planar::Coefficients<double>(robot), {y[kS], y[kV], y[kPitch], y[kPitchRate]}, u);
    const int rows[2] = {kV, kPitchRate};
    for (int r = 0; r < 2; ++r) {
      const double scale = 1.0 + lin.A.row(rows[r]).cwiseAbs().maxCoeff();
      EXPECT_NEAR(acc[r].v, dy[rows[r]], 1e-12 * scale) << "k " << k << " row " << rows[r];
      for (int j = 0; j < 4; ++j)
        EXPECT_NEAR(acc[r].d[j], lin.A(rows[r], j), 1e-12 * scale) << "k " << k << " col " << j;
      EXPECT_NEAR(acc[r].d[4], lin.B(rows[r], 0) + lin.B(rows[r], 1), 1e-12 * scale);
    }
    // The subspace is invariant: with heading = heading_rate = 0 and V_R = V_L nothing turns.
    EXPECT_EQ(dy[kHeading], 0.0);
    EXPECT_EQ(dy[kHeadingRate], 0.0);
  }
}

const std::array<double, 4> kScale{0.3, 0.3, 0.1, 1.0};  // one of default_scales()

// The controller's gain structure makes the subspace invariant (V_R = V_L there); what the
// certificate does not cover is refused by name.
TEST(RoaCertificate, CoversStaticSymmetricFeedbackOnExactAndRefusesTheRest) {
  const RecoverySimulator sim(paper_lqr_on_exact(), RecoveryCriterion{});
  const GainMatrix& K = sim.designed().K;
  const auto K4 = straight_motion_gain(K);
  ASSERT_TRUE(K4.has_value());
  for (int j = 0; j < 4; ++j) EXPECT_NEAR((*K4)[j], K(0, j), 1e-9 * K.cwiseAbs().maxCoeff());
  GainMatrix turning = K;
  turning(0, kPitch) *= 1.01;  // V_R != V_L when leaning: straight motion would turn
  EXPECT_FALSE(straight_motion_gain(turning).has_value());
  const auto refused = [](RunSpecification run, const std::string& needle) {
    const RecoverySimulator s(run, RecoveryCriterion{});
    try {
      certificate_loop(s.spec(), s.designed());
      ADD_FAILURE() << "not refused: " << needle;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  // The reason from what each kind builds: a state of its own, or sensors through an estimator.
  refused(paper_lqr_on_exact("pismc"), "pismc: has a state of its own");
  refused(paper_lqr_on_exact("lqi"), "lqi: has a state of its own");
  refused(paper_lqr_on_exact("lqg", 0.005), "lqg: reads sensors");
  refused(paper_lqr_on_exact("complementary", 0.005), "complementary: reads sensors");
  RunSpecification delayed = paper_lqr_on_exact();  // sampled is covered, a delay is not
  delayed.controller.options.sample_period_s = 0.01;
  delayed.scenario.scenario.measurement.delay_s = 0.005;
  refused(delayed, "measurement delay");
  RunSpecification noisy = paper_lqr_on_exact();
  noisy.controller.options.sample_period_s = 0.01;
  noisy.scenario.scenario.measurement.noise_std[kPitch] = 1e-3;
  refused(noisy, "measurement noise");
  // At 30 ms the straight-motion loop is still stable but the heading loop is not (the
  // pitch ray's outer limit is ~5e-8 rad: rounding's asymmetry grows): no region to certify.
  RunSpecification slow = paper_lqr_on_exact();
  slow.controller.options.sample_period_s = 0.03;
  refused(slow, "not stable");
  RunSpecification reduced = paper_lqr_on_exact();
  reduced.model = "reduced";
  refused(reduced, "model");
  RunSpecification dead_band = paper_lqr_on_exact();  // exact_planar.hpp: smooth terms only
  dead_band.robot.motor_voltage_dead_band = 0.2;
  refused(dead_band, "motor_voltage_dead_band");
}

// A level is proven by the branch and bound; the same code rejects a level that holds a state
// from which the simulation falls (1.5 x V at the pitch ray's smallest failed scale, where the
// 10 s run does not recover): such a level cannot satisfy V' < 0 on its whole set.
TEST(RoaCertificate, ProvesASmallLevelAndRejectsOneHoldingAFallingState) {
  const CertificateLoop loop = paper_lqr_loop();
  const LyapunovCandidate v = lyapunov_candidate(loop, kScale);
  BranchAndBound bb;
  bb.max_boxes = 3000;
  // 0.002: a quarter of the level this scaling reaches with 2000 boxes (docs/robustness.md).
  const LevelTest small = test_level(loop, v.P, 0.002, bb);
  EXPECT_EQ(small.verdict, LevelVerdict::proven) << small.boxes;
  const RecoverySimulator sim(paper_lqr_on_exact(), RecoveryCriterion{});
  State d = State::Zero();
  d[kPitch] = 1.0;
  const RayLimit outer = ray_limit(sim, d, RaySearch{});
  ASSERT_FALSE(sim.attempt(outer.smallest_failed * d).recovered);
  const double falling_level = 1.5 * outer.smallest_failed * outer.smallest_failed * v.P(2, 2);
  const LevelTest large = test_level(loop, v.P, falling_level, bb);
  EXPECT_NE(large.verdict, LevelVerdict::proven);
  // Far too large: the shells' sample points find V' >= 0 inside the set.
  const LevelTest huge = test_level(loop, v.P, 100.0 * falling_level, bb);
  ASSERT_EQ(huge.verdict, LevelVerdict::refuted);
  EXPECT_LE(huge.counterexample.dot(v.P * huge.counterexample), 100.0 * falling_level);
}

// The certified set lies inside the simulated region: along each of the four rays, the run
// from 0.999 x the certified extent recovers, and the extent is below the outer limit.
TEST(RoaCertificate, CertifiedExtentsRecoverInSimulation) {
  const CertificateLoop loop = paper_lqr_loop();
  CertifyRequest request;
  request.rays = {{0, 0, 1, 0}, {0, 0, 1, -3}, {0, 1, 0, 0}, {0, -2, 1, 0}};
  request.scales = {kScale};
  request.bb.max_boxes = 1000;
  const RoaCertificate cert = certify_roa(loop, request);
  const CertifiedLevel& c = cert.candidates.at(0);
  ASSERT_GT(c.level, 0.0);
  EXPECT_GT(c.rejected_level, c.level);
  EXPECT_LE(c.rejected_level, c.level * (1.0 + request.level_tolerance) * (1.0 + 1e-12));
  const RecoverySimulator sim(paper_lqr_on_exact(), RecoveryCriterion{});
  for (size_t k = 0; k < request.rays.size(); ++k) {
    const auto& r = request.rays[k];
    const State d = (State() << r[0], r[1], r[2], r[3], 0.0, 0.0).finished();
    EXPECT_NEAR(c.extents[k], ray_extent(c.lyapunov.P, c.level, r), 0.0);
    EXPECT_TRUE(sim.attempt(0.999 * c.extents[k] * d).recovered) << k;
    EXPECT_LT(c.extents[k], ray_limit(sim, d, RaySearch{}).largest_recovered) << k;
  }
}

// With the actuator's gear and friction (a 0.9-efficient 1:1 gear, bearing viscous and smooth
// Coulomb friction) the certificate is proven on exact's own law, and its extents recover in
// simulation along pitch and v.
TEST(RoaCertificate, CoversTheGearAndFriction) {
  RunSpecification run = paper_lqr_on_exact();
  run.robot.gear_efficiency = 0.9;
  run.robot.bearing_viscous_friction = 2e-3;
  run.robot.bearing_coulomb_friction = 2e-3;
  run.robot.friction_smoothing_speed = 0.5;
  const RecoverySimulator sim(run, RecoveryCriterion{});
  const CertificateLoop loop = certificate_loop(sim.spec(), sim.designed());
  CertifyRequest request;
  request.rays = {{0, 0, 1, 0}, {0, 1, 0, 0}};
  request.scales = {kScale};
  request.bb.max_boxes = 1000;
  const CertifiedLevel c = certify_roa(loop, request).candidates.at(0);
  ASSERT_GT(c.level, 0.0);
  for (size_t k = 0; k < request.rays.size(); ++k) {
    const auto& r = request.rays[k];
    const State d = (State() << r[0], r[1], r[2], r[3], 0.0, 0.0).finished();
    EXPECT_TRUE(sim.attempt(0.999 * c.extents[k] * d).recovered) << k;
    EXPECT_LT(c.extents[k], ray_limit(sim, d, RaySearch{}).largest_recovered) << k;
  }
}

// `twip roa --certify-level` runs the same test: a level that holds a falling state is not
// proven, a small one is; --certify on a loop without a region (30 ms: heading unstable) is
// refused before any simulation.
TEST(RoaCertificate, CommandLineTestsTheGivenLevel) {
  using testing::run_cli;
  const auto dir = std::filesystem::temp_directory_path();
  const auto level = [&](const std::string& c) {
    const auto r = run_cli({"roa", "--model", "exact", "--controller", "lqr", "--saturation", "12",
                            "--ray", "pitch=1", "--certify-level", c, "--certify-scale",
                            "s=0.3,v=0.3,pitch=0.1,pitch_rate=1", "--certify-boxes", "3000",
                            "--json", "--jobs", "1"},
                           dir);
    EXPECT_EQ(r.exit_code, 0) << testing::describe(r);
    return nlohmann::json::parse(r.out)["certificate"];
  };
  const auto small = level("0.002");
  EXPECT_TRUE(small["proven"].get<bool>());
  EXPECT_EQ(small["level"].get<double>(), 0.002);
  // Its pitch extent is sqrt(0.5 / P_pitch,pitch) = 0.158 rad > the pitch ray's failed 0.1358.
  const auto large = level("0.5");
  EXPECT_FALSE(large["proven"].get<bool>());
  EXPECT_EQ(large["rejected_level"].get<double>(), 0.5);
  const auto bad = run_cli({"roa", "--model", "exact", "--controller", "lqr", "--control-dt",
                            "0.03", "--certify"},
                           dir);
  EXPECT_EQ(bad.exit_code, 2) << testing::describe(bad);
  EXPECT_NE(bad.err.find("control_dt 0.03"), std::string::npos) << bad.err;
}

}  // namespace
}  // namespace twip
